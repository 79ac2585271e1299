//! Scenario files (`NAME.scenario.json`): a recorded moment (the world,
//! the game state, every robot with its scripts, pose estimate, role and
//! script state), how long to run, and what counts as success. `studio
//! scenario-from` writes them from recordings; `robot scenario
//! NAME.scenario.json` runs them like the built-in scenarios; the files
//! in the repository's `scenarios/` run in the test suite.
//!
//! The scripts are found by name: the behaviors in `--behaviors`, the
//! projects in `--projects` (by default the working copy's), so a file
//! tests whichever version of the team it is run against.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::game::Team;
use crate::scenario::{ScenarioReport, ScenarioRun};
use crate::sim::WorldEvent;
use crate::whatif::moment::{Moment, MomentError, Scripts, start};

/// What counts as success.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Success {
    /// `side` scores.
    Goal { side: Team },
    /// `side` concedes no goal for the whole run.
    NoGoalAgainst { side: Team },
    /// The ball gets out of `side`'s own half.
    BallLeavesOwnHalf { side: Team },
    /// The scenario's robot (the moment's subject) kicks within `seconds`.
    KickWithin { seconds: f64 },
}

impl Success {
    pub fn describe(&self) -> String {
        match self {
            Success::Goal { side } => format!("the {} side scores", side.as_str()),
            Success::NoGoalAgainst { side } => {
                format!("the {} side concedes no goal", side.as_str())
            }
            Success::BallLeavesOwnHalf { side } => {
                format!("the ball leaves the {} side's own half", side.as_str())
            }
            Success::KickWithin { seconds } => {
                format!("the robot kicks within {seconds} s")
            }
        }
    }
}

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Simulated seconds of each run.
    pub seconds: f64,
    pub success: Success,
    /// Seeds the test suite runs (each must succeed); default 1, 2, 3.
    #[serde(default = "default_test_seeds")]
    pub test_seeds: Vec<u64>,
    pub moment: Moment,
}

/// Robots a scenario may start.
const MAX_ROBOTS: usize = 20;

fn default_test_seeds() -> Vec<u64> {
    vec![1, 2, 3]
}

/// Why a scenario file cannot run; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioFileError {
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {why}", path.display())]
    Invalid { path: PathBuf, why: String },
    #[error("{}: {source}", path.display())]
    Start {
        path: PathBuf,
        source: Box<MomentError>,
    },
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl ScenarioFile {
    pub fn load(path: &Path) -> Result<ScenarioFile, ScenarioFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioFileError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let invalid = |why: String| ScenarioFileError::Invalid {
            path: path.to_path_buf(),
            why,
        };
        let mut de = serde_json::Deserializer::from_str(&text);
        let file: ScenarioFile = serde_path_to_error::deserialize(&mut de)
            .map_err(|e| invalid(format!("{e} (line {})", e.inner().line())))?;
        if !(file.seconds > 0.0 && file.seconds <= 600.0) {
            return Err(invalid(format!(
                "seconds is {}: give 0 < seconds <= 600",
                file.seconds
            )));
        }
        if file.moment.robots.len() > MAX_ROBOTS {
            return Err(invalid(format!(
                "moment.robots has {} robots, at most {MAX_ROBOTS} (two teams of the largest SPL size)",
                file.moment.robots.len()
            )));
        }
        if file.test_seeds.len() > 100 {
            return Err(invalid(format!(
                "test_seeds has {} seeds, at most 100",
                file.test_seeds.len()
            )));
        }
        if !file
            .moment
            .robots
            .iter()
            .any(|r| r.name == file.moment.subject)
        {
            return Err(invalid(format!(
                "moment.subject '{}' is none of moment.robots",
                file.moment.subject
            )));
        }
        Ok(file)
    }

    /// Write the file (pretty JSON, atomically).
    pub fn save(&self, path: &Path) -> Result<(), ScenarioFileError> {
        let mut text =
            serde_json::to_string_pretty(self).map_err(|e| ScenarioFileError::Invalid {
                path: path.to_path_buf(),
                why: e.to_string(),
            })?;
        text.push('\n');
        crate::fsutil::write_atomic(path, text.as_bytes()).map_err(|source| {
            ScenarioFileError::Write {
                path: path.to_path_buf(),
                source,
            }
        })
    }

    /// One run with `seed`.
    pub fn run(
        &self,
        path: &Path,
        seed: u64,
        scripts: &Scripts,
    ) -> Result<ScenarioRun, ScenarioFileError> {
        let (mut sim, _) =
            start(&self.moment, seed, self.seconds, scripts, scripts).map_err(|source| {
                ScenarioFileError::Start {
                    path: path.to_path_buf(),
                    source: Box::new(source),
                }
            })?;
        let start_ms = sim.world().time_ms();
        let ms = |sim: &crate::runner::SimRunner| sim.world().time_ms() - start_ms;
        let (home0, away0) = {
            let r = &sim.world().referee;
            (r.home_score, r.away_score)
        };
        let subject = sim.robot_index() as u32;
        let cycles = (self.seconds * 10.0).round() as u64;
        let (mut goal_ms, mut conceded_ms, mut kick_ms, mut left_ms) = (None, None, None, None);
        let mut errors = 0u64;
        for _ in 0..cycles {
            let (record, _) = sim.step().map_err(|e| ScenarioFileError::Start {
                path: path.to_path_buf(),
                source: Box::new(e.into()),
            })?;
            errors += record.errors.len() as u64;
            let t = ms(&sim);
            for e in sim.step_events() {
                if let WorldEvent::Kick { robot, .. } = e
                    && *robot == subject
                {
                    kick_ms.get_or_insert(t);
                }
            }
            let r = &sim.world().referee;
            let ball_x = sim.world().ball.position.x;
            match &self.success {
                Success::Goal { side } | Success::NoGoalAgainst { side } => {
                    let (mine, theirs) = match side {
                        Team::Home => (r.home_score > home0, r.away_score > away0),
                        Team::Away => (r.away_score > away0, r.home_score > home0),
                    };
                    if mine {
                        goal_ms.get_or_insert(t);
                    }
                    if theirs {
                        conceded_ms.get_or_insert(t);
                    }
                }
                Success::BallLeavesOwnHalf { side } => {
                    let out = match side {
                        Team::Home => ball_x > 0.0,
                        Team::Away => ball_x < 0.0,
                    };
                    if out {
                        left_ms.get_or_insert(t);
                    }
                }
                Success::KickWithin { .. } => {}
            }
            let decided = match &self.success {
                Success::Goal { .. } => goal_ms.is_some(),
                Success::NoGoalAgainst { .. } => conceded_ms.is_some(),
                Success::BallLeavesOwnHalf { .. } => left_ms.is_some(),
                Success::KickWithin { seconds } => kick_ms.is_some() || t as f64 > seconds * 1000.0,
            };
            if decided {
                break;
            }
        }
        let success = match &self.success {
            Success::Goal { .. } => goal_ms.is_some(),
            Success::NoGoalAgainst { .. } => conceded_ms.is_none(),
            Success::BallLeavesOwnHalf { .. } => left_ms.is_some(),
            Success::KickWithin { seconds } => {
                kick_ms.is_some_and(|k| k as f64 <= seconds * 1000.0)
            }
        };
        let ball = sim.world().ball.position;
        Ok(ScenarioRun {
            seed,
            success,
            details: serde_json::json!({
                "success_when": self.success.describe(),
                "goal_ms": goal_ms,
                "conceded_ms": conceded_ms,
                "kick_ms": kick_ms,
                "ball_left_half_ms": left_ms,
                "script_errors": errors,
                "sim_ms": ms(&sim),
                "final_ball": [ball.x.round(), ball.y.round()],
            }),
        })
    }

    /// Every seed, as `robot scenario` reports.
    pub fn run_many(
        &self,
        path: &Path,
        seeds: impl IntoIterator<Item = u64>,
        scripts: &Scripts,
    ) -> Result<ScenarioReport, ScenarioFileError> {
        let mut details = Vec::new();
        for seed in seeds {
            details.push(self.run(path, seed, scripts)?);
        }
        Ok(ScenarioReport {
            scenario: self.name.clone(),
            runs: details.len(),
            successes: details.iter().filter(|r| r.success).count(),
            failed_seeds: details
                .iter()
                .filter(|r| !r.success)
                .map(|r| r.seed)
                .collect(),
            details,
        })
    }
}

/// Is `name` a scenario file rather than a built-in scenario?
pub fn is_file_name(name: &str) -> bool {
    let path = Path::new(name);
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        || path.is_file()
}

/// A sensible success for a moment about `robot`: a keeper concedes no
/// goal; with the ball in its own half a player gets it out; else it
/// scores.
pub fn default_success(moment: &Moment) -> Success {
    let subject = moment.robots.iter().find(|r| r.name == moment.subject);
    let side = subject.map_or(Team::Home, |r| r.side);
    if subject.is_some_and(|r| r.player == 1) {
        return Success::NoGoalAgainst { side };
    }
    let ball_x = moment.world.ball[0];
    let own_half = match side {
        Team::Home => ball_x < 0.0,
        Team::Away => ball_x > 0.0,
    };
    if own_half {
        Success::BallLeavesOwnHalf { side }
    } else {
        Success::Goal { side }
    }
}
