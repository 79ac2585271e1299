//! Named simulator scenarios: each is a plain function used both by a
//! `#[test]` and by `robot scenario NAME` (the HULKs habit: one scenario,
//! demo and test). Placements are drawn from the seed.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

mod basic;
mod cdb;
pub mod file;
mod score;
mod shots;

use crate::cycle::ControllerConfig;
use crate::geometry::{Field, Point, Pose};
use crate::lua::LoadStrategy;
use crate::rng::Rng;
use crate::runner::{RunError, SimRunConfig, SimRunner};

/// The outcome of one run of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioRun {
    pub seed: u64,
    pub success: bool,
    pub details: serde_json::Value,
}

/// What `robot scenario` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioReport {
    pub scenario: String,
    pub runs: usize,
    pub successes: usize,
    pub failed_seeds: Vec<u64>,
    pub details: Vec<ScenarioRun>,
}

#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("unknown scenario '{0}' (known: {known})", known = NAMES.join(", "))]
    Unknown(String),
    #[error(transparent)]
    Run(#[from] RunError),
}

/// The scenarios `robot scenario` knows.
pub const NAMES: [&str; 10] = [
    "lookball",
    "faceball",
    "go2ball",
    "alignbnet1",
    "dokick",
    "gm_lookball",
    "gm_go2ball",
    "shots",
    "cdb",
    "score",
];

/// The behaviors directory: `./behaviors` when it exists, else the
/// workspace's own.
pub fn default_behaviors_dir() -> PathBuf {
    let local = PathBuf::from("behaviors");
    if local.is_dir() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join("behaviors")
    }
}

pub(crate) fn runner(
    behavior: &str,
    seed: u64,
    dir: &Path,
    seconds: f64,
    robot: Pose,
    ball: Point<Field>,
) -> Result<SimRunner, RunError> {
    SimRunner::new(SimRunConfig {
        seconds,
        seed,
        behaviors_dir: dir.to_path_buf(),
        strategy: LoadStrategy::Bytecode,
        watch: false,
        controller: ControllerConfig {
            behavior: behavior.to_owned(),
            ..ControllerConfig::default()
        },
        robot_start: robot,
        ball_start: ball,
        ..SimRunConfig::default()
    })
}

/// Options some scenarios take.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScenarioOptions {
    /// The HFSM to run (scenario `score`).
    pub hfsm: Option<PathBuf>,
    /// Put the opponent's goalkeeper in the net (scenario `score`).
    pub goalie: bool,
}

/// The HFSM projects directory: `./projects` when it exists, else the
/// workspace's own.
pub fn default_projects_dir() -> PathBuf {
    let local = PathBuf::from("projects");
    if local.is_dir() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join("projects")
    }
}

/// Run scenario `name` once with `seed`.
pub fn run(name: &str, seed: u64, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    run_with(name, seed, dir, &ScenarioOptions::default())
}

/// Run scenario `name` once with `seed` and `options`.
pub fn run_with(
    name: &str,
    seed: u64,
    dir: &Path,
    options: &ScenarioOptions,
) -> Result<ScenarioRun, ScenarioError> {
    let mut rng = Rng::fork(seed, name);
    match name {
        "lookball" => basic::lookball(seed, &mut rng, dir),
        "faceball" => basic::faceball(seed, &mut rng, dir),
        "go2ball" => basic::go2ball(seed, &mut rng, dir),
        "alignbnet1" => basic::alignbnet1(seed, &mut rng, dir),
        "dokick" => basic::dokick(seed, &mut rng, dir),
        "gm_lookball" => basic::localise("lookball", seed, &mut rng, dir),
        "gm_go2ball" => basic::localise("go2ball", seed, &mut rng, dir),
        "shots" => shots::shots(seed, &mut rng, dir),
        "cdb" => cdb::cdb(seed, &mut rng, dir),
        "score" => score::score(seed, &mut rng, dir, options),
        other => Err(ScenarioError::Unknown(other.to_owned())),
    }
}

/// Run `name` for every seed.
pub fn run_many(
    name: &str,
    seeds: impl IntoIterator<Item = u64>,
    dir: &Path,
) -> Result<ScenarioReport, ScenarioError> {
    run_many_with(name, seeds, dir, &ScenarioOptions::default())
}

/// Run `name` for every seed, with `options`.
pub fn run_many_with(
    name: &str,
    seeds: impl IntoIterator<Item = u64>,
    dir: &Path,
    options: &ScenarioOptions,
) -> Result<ScenarioReport, ScenarioError> {
    let mut details = Vec::new();
    for seed in seeds {
        details.push(run_with(name, seed, dir, options)?);
    }
    Ok(ScenarioReport {
        scenario: name.to_owned(),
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

#[cfg(test)]
mod tests {
    use super::*;

    fn check(name: &str) -> ScenarioReport {
        let report = run_many(name, 1..=20, &default_behaviors_dir()).unwrap();
        assert!(
            report.successes >= 18,
            "{name}: {}/{} succeeded; failing seeds {:?}; details {}",
            report.successes,
            report.runs,
            report.failed_seeds,
            serde_json::to_string(&report.details).unwrap()
        );
        report
    }

    #[test]
    fn scenario_lookball() {
        check("lookball");
    }

    #[test]
    fn scenario_faceball() {
        check("faceball");
    }

    #[test]
    fn scenario_alignbnet1() {
        check("alignbnet1");
    }

    #[test]
    fn scenario_go2ball() {
        check("go2ball");
    }

    #[test]
    fn scenario_dokick() {
        check("dokick");
    }

    #[test]
    fn scenario_gm_lookball() {
        check("gm_lookball");
    }

    #[test]
    fn scenario_gm_go2ball() {
        check("gm_go2ball");
    }

    #[test]
    fn unknown_scenario_is_an_error_naming_the_known_ones() {
        let err = run("nope", 1, &default_behaviors_dir()).unwrap_err();
        assert!(err.to_string().contains("go2ball"), "{err}");
    }
}
