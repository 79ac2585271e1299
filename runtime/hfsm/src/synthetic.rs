//! Synthetic projects of a given size, for benches and scale tests: the
//! size a real team's project reaches (hundreds of states, ten levels).
//!
//! Machine `k` has `sizes[k]` states `S0…`; state `S0` of every machine but
//! the last is a meta-state running the next machine, so the project nests
//! `sizes.len()` levels deep. Each state has code that reads the LPS and
//! selects a behavior, and three transitions: to the next state, back to
//! `S1`, and a jump across the machine (`(7s + 3) mod n`), so a layout has
//! cycles and crossings to deal with. States sit on a grid.

use serde_json::Map;

use crate::canonical::Layout;
use crate::model::{FORMAT, Machine, Project, State, Transition};

/// A project with machines of `sizes` states, nested in that order.
pub fn project(sizes: &[usize]) -> Project {
    let machines = sizes
        .iter()
        .enumerate()
        .map(|(k, &n)| machine(k, n, k + 1 < sizes.len()))
        .collect();
    Project {
        format: FORMAT.into(),
        name: "synthetic".into(),
        root: "M0".into(),
        machines,
        extra: Map::new(),
        layout: Layout::default(),
    }
}

fn machine(k: usize, n: usize, nested: bool) -> Machine {
    let mut states = Vec::new();
    let mut transitions = Vec::new();
    for s in 0..n {
        let (code, machine) = if s == 0 && nested {
            (None, Some(format!("M{}", k + 1)))
        } else {
            (
                Some(format!(
                    "local ball = chaos.lps_getLpo(BALL)\nif ball.rho < {} then chaos.setBehavior(\"go2ball\") else chaos.setBehavior(\"faceball\") end",
                    300 + 10 * s
                )),
                None,
            )
        };
        states.push(State {
            name: format!("S{s}"),
            code,
            machine,
            pos: Some([(s % 20) as f64 * 240.0, (s / 20) as f64 * 170.0]),
            extra: Map::new(),
        });
        let mut link = |name: String, to: usize, priority: i64, code: String| {
            transitions.push(Transition {
                name,
                from: format!("S{s}"),
                to: format!("S{to}"),
                priority,
                code,
                extra: Map::new(),
            });
        };
        link(
            format!("T{s}"),
            (s + 1) % n,
            (s % 3) as i64,
            format!(
                "return chaos.lps_getLpo(BALL).anchoring > {:.2}",
                s as f64 / n as f64
            ),
        );
        link(
            format!("Back{s}"),
            1 % n,
            5,
            format!("return chaos.getBehaviorInfo().timer > {}", 1000 + s),
        );
        link(
            format!("Jump{s}"),
            (7 * s + 3) % n,
            6,
            format!("return chaos.lps_getLpo(NET1).rho < {}", 500 + s),
        );
    }
    Machine {
        name: format!("M{k}"),
        initial: format!("S{}", 1 % n),
        states,
        transitions,
        extra: Map::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::{Context, has_errors, validate};

    #[test]
    fn a_500_state_project_of_10_levels_is_valid() {
        let p = project(&[50; 10]);
        assert_eq!(
            p.machines.iter().map(|m| m.states.len()).sum::<usize>(),
            500
        );
        assert_eq!(p.machines.len(), 10);
        let findings = validate(&p, &Context::default());
        assert!(!has_errors(&findings), "{findings:?}");
    }
}
