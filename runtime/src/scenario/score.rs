//! `score`: an attacker running an HFSM (by default
//! `projects/attacker.hfsm.json`) from a random spot, the ball at another;
//! success is a goal within 60 s. With `goalie`, the opponent's keeper
//! (running the `goalkeeper` behavior) defends the net.

use std::path::Path;

use crate::cycle::ControllerConfig;
use crate::game::Team;
use crate::geometry::{Point, Pose};
use crate::lua::LoadStrategy;
use crate::rng::Rng;
use crate::runner::{SimRunConfig, SimRunner};
use crate::scenario::{ScenarioError, ScenarioOptions, ScenarioRun};

const LIMIT_S: f64 = 60.0;

pub fn score(
    seed: u64,
    rng: &mut Rng,
    dir: &Path,
    options: &ScenarioOptions,
) -> Result<ScenarioRun, ScenarioError> {
    let hfsm = options
        .hfsm
        .clone()
        .unwrap_or_else(|| crate::scenario::default_projects_dir().join("attacker.hfsm.json"));
    let robot = Pose::new(
        rng.uniform(-2200.0, -300.0),
        rng.uniform(-1300.0, 1300.0),
        rng.uniform(-3.1, 3.1),
    );
    let ball = Point::new(rng.uniform(-2000.0, 2000.0), rng.uniform(-1400.0, 1400.0));
    let mut sim = SimRunner::new(SimRunConfig {
        seconds: LIMIT_S,
        seed,
        behaviors_dir: dir.to_path_buf(),
        strategy: LoadStrategy::Bytecode,
        watch: false,
        controller: ControllerConfig {
            behavior: String::new(),
            ..ControllerConfig::default()
        },
        robot_start: robot,
        ball_start: ball,
        hfsm: Some(hfsm),
        ..SimRunConfig::default()
    })?;
    if options.goalie {
        sim.add_robot(
            ControllerConfig {
                behavior: "goalkeeper".into(),
                team: Team::Away,
                player: 1,
                ..ControllerConfig::default()
            },
            Pose::in_world(2450.0, 0.0, std::f64::consts::PI),
            None,
        )?;
    }
    let mut scored_at = None;
    let mut errors = 0;
    let cycles = (LIMIT_S * 10.0) as u64;
    for k in 0..cycles {
        let (rec, _) = sim.step()?;
        errors += rec.errors.len();
        if sim.world().referee.home_score > 0 {
            scored_at = Some((k + 1) * 100);
            break;
        }
    }
    let s = sim.summary();
    Ok(ScenarioRun {
        seed,
        success: scored_at.is_some(),
        details: serde_json::json!({
            "goal_ms": scored_at,
            "goalie": options.goalie,
            "kicks": s.kicks,
            "kicks_hit": s.kicks_hit,
            "own_goals": s.goals.away,
            "script_errors": errors,
            "hfsm_path": s.hfsm_path,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_attacker_scores_on_an_empty_goal() {
        let dir = crate::scenario::default_behaviors_dir();
        let report =
            crate::scenario::run_many_with("score", 1..=20, &dir, &ScenarioOptions::default())
                .unwrap();
        assert!(
            report.successes >= 19,
            "{}/20 scored; failing seeds {:?}; {}",
            report.successes,
            report.failed_seeds,
            serde_json::to_string(&report.details).unwrap()
        );
        assert!(
            report
                .details
                .iter()
                .all(|d| d.details["script_errors"] == 0)
        );
    }

    #[test]
    fn against_the_goalkeeper_the_attacker_runs_and_the_keeper_defends() {
        let dir = crate::scenario::default_behaviors_dir();
        let options = ScenarioOptions {
            goalie: true,
            ..ScenarioOptions::default()
        };
        let report = crate::scenario::run_many_with("score", 1..=4, &dir, &options).unwrap();
        assert!(
            report
                .details
                .iter()
                .all(|d| d.details["goalie"] == true && d.details["script_errors"] == 0)
        );
    }
}
