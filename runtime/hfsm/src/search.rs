//! Search over a project: the names of machines, states and transitions
//! and every line of state and transition code, case-insensitive, in
//! project order. Each hit says where it is (machine, state or
//! transition, line and column) and shows its line.

use crate::model::Project;

/// Where a hit is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Place {
    Machine,
    State(String),
    Transition(String),
}

/// One occurrence of the searched text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Hit {
    pub machine: String,
    pub place: Place,
    /// In code: its line (1-based) and column (1-based, in characters);
    /// `None` for a name.
    pub line: Option<(u32, u32)>,
    /// The name, or the code's line, trimmed.
    pub text: String,
}

/// At most this many hits are returned (a search for "e" in a big project
/// must stay quick to show).
pub const MAX_HITS: usize = 500;

/// Every hit of `query` (empty or blank: none), names before code within
/// each element.
pub fn search(p: &Project, query: &str) -> Vec<Hit> {
    let q = query.trim().to_lowercase();
    let mut hits = Vec::new();
    if q.is_empty() {
        return hits;
    }
    let mut push = |h: Hit| {
        if hits.len() < MAX_HITS {
            hits.push(h);
        }
    };
    for m in &p.machines {
        if m.name.to_lowercase().contains(&q) {
            push(Hit {
                machine: m.name.clone(),
                place: Place::Machine,
                line: None,
                text: m.name.clone(),
            });
        }
        for s in &m.states {
            let place = Place::State(s.name.clone());
            if s.name.to_lowercase().contains(&q) {
                push(Hit {
                    machine: m.name.clone(),
                    place: place.clone(),
                    line: None,
                    text: s.name.clone(),
                });
            }
            if let Some(code) = &s.code {
                code_hits(code, &q, &mut |line, text| {
                    push(Hit {
                        machine: m.name.clone(),
                        place: place.clone(),
                        line: Some(line),
                        text,
                    });
                });
            }
        }
        for t in &m.transitions {
            let place = Place::Transition(t.name.clone());
            if t.name.to_lowercase().contains(&q) {
                push(Hit {
                    machine: m.name.clone(),
                    place: place.clone(),
                    line: None,
                    text: t.name.clone(),
                });
            }
            code_hits(&t.code, &q, &mut |line, text| {
                push(Hit {
                    machine: m.name.clone(),
                    place: place.clone(),
                    line: Some(line),
                    text,
                });
            });
        }
    }
    hits
}

/// The lines of `code` holding `q` (lower case): (line, column) and the
/// line trimmed; the first occurrence of each line.
fn code_hits(code: &str, q: &str, found: &mut dyn FnMut((u32, u32), String)) {
    for (i, line) in code.lines().enumerate() {
        let lower = line.to_lowercase();
        if let Some(at) = lower.find(q) {
            // The column in characters of the original line (lower-casing
            // can change byte lengths, rarely; count in the lowered text).
            let col = lower[..at].chars().count() + 1;
            found(
                (
                    u32::try_from(i + 1).unwrap_or(u32::MAX),
                    u32::try_from(col).unwrap_or(u32::MAX),
                ),
                line.trim().to_owned(),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn attacker() -> Project {
        Project::from_json(
            include_str!("../../../projects/attacker.hfsm.json"),
            "attacker.hfsm.json",
        )
        .unwrap()
    }

    #[test]
    fn names_and_code_lines_are_found_with_their_place_line_and_column() {
        let p = attacker();
        let hits = search(&p, "DOKICK");
        assert!(hits.iter().any(|h| h.machine == "Score"
            && h.place == Place::State("DoKick".into())
            && h.line.is_none()));
        // The state's code selects the behavior dokick.
        let code = hits
            .iter()
            .find(|h| h.place == Place::State("DoKick".into()) && h.line.is_some())
            .expect("the code line");
        let text = &p.machine("Score").unwrap().state("DoKick").unwrap().code;
        let (line, col) = code.line.unwrap();
        let src = text
            .as_deref()
            .unwrap()
            .lines()
            .nth(line as usize - 1)
            .unwrap();
        assert_eq!(
            src.to_lowercase()
                .chars()
                .skip(col as usize - 1)
                .take(6)
                .collect::<String>(),
            "dokick"
        );
        assert!(code.text.contains("dokick"));
    }

    #[test]
    fn blank_queries_find_nothing_and_hits_are_bounded() {
        let p = attacker();
        assert!(search(&p, "  ").is_empty());
        assert!(search(&p, "no such thing anywhere").is_empty());
        assert!(search(&p, "a").len() <= MAX_HITS);
        let transitions = search(&p, "ballfar");
        assert!(
            transitions
                .iter()
                .any(|h| h.place == Place::Transition("BallFar".into()))
        );
    }
}
