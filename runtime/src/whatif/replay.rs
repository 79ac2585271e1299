//! Counterfactual replay, open loop: the given HFSM project and behaviors
//! run on a robot's recorded inputs, cycle by cycle, in a fresh sandboxed
//! Lua state seeded from the recording, and their decisions are compared
//! with the recorded ones (`studio replay-diff`, the window's "Replay
//! with my edits").
//!
//! Open loop: the recorded world does not react to the replayed
//! decisions — a robot that would have turned left still sees what it saw
//! when it turned right. The replay answers "what would my scripts have
//! decided *here*", not "what would have happened".
//!
//! Seeding: the first cycle compared (and the first after a gap in the
//! recording) starts from the recorded script state — the HFSM's active
//! path, `getBehaviorInfo`'s activations, the booking and the persistent
//! globals (`chaos.setGlobal`). The scripts' own plain Lua globals are
//! not recorded: they start empty.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use protocol::tape::{CycleTape, DECISION_FIELDS, TapeDecision, TapeGlobal};
use serde::{Deserialize, Serialize};

use crate::lua::{LoadStrategy, LuaHost, LuaLimits, ScriptStore};
use crate::recording::read::{RobotTapes, TapeFile};
use crate::think::ThinkJob;

/// What to re-run and where.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReplayOptions {
    /// The HFSM project (or generated Lua) to run in place of the recorded
    /// one; None keeps the recorded name, found in `behaviors`.
    pub hfsm: Option<PathBuf>,
    pub behaviors: PathBuf,
    /// The robot (its name in the recording); None: the first.
    pub robot: Option<String>,
    /// Seconds from the start of the recording.
    pub from_s: Option<f64>,
    pub to_s: Option<f64>,
}

/// The decision fields a person reads first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DecisionView {
    pub hfsm_path: Option<String>,
    pub behavior: String,
    pub setpoints: [f64; 3],
    pub kick: Option<String>,
}

impl From<&TapeDecision> for DecisionView {
    fn from(d: &TapeDecision) -> Self {
        Self {
            hfsm_path: d.hfsm_path.clone(),
            behavior: d.behavior.clone(),
            setpoints: d.setpoints,
            kick: d.kick.clone(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Divergence {
    /// The robot's cycle number.
    pub cycle: u64,
    /// Robot time, ms.
    pub t_ms: u64,
    /// Seconds from the start of the recording.
    pub at_s: f64,
    pub recorded: DecisionView,
    pub replayed: DecisionView,
    /// The fields that differ.
    pub fields: Vec<String>,
}

/// One replayed cycle (for the window's second lane).
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayedCycle {
    /// Log time in the recording, ms.
    pub log_ms: u64,
    pub cycle: u64,
    pub replayed: TapeDecision,
    pub differs: Vec<&'static str>,
}

/// What `studio replay-diff --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayReport {
    pub recording: String,
    pub robot: String,
    pub cycles: u64,
    pub diverged_cycles: u64,
    pub first_divergence: Option<Divergence>,
    /// Per decision field, the cycles in which it differs.
    pub fields: BTreeMap<String, u64>,
    /// Places where the recording lost cycles (the replay starts again
    /// from the recorded state after each).
    pub gaps: u64,
    /// Seedings whose persistent globals could not be known exactly (the
    /// tape that carried their last change was lost).
    pub inexact_seeds: u64,
    /// Recorded cycles whose scripts did not run in time (late, overrun,
    /// paused): they depend on timing, so they are not compared, and the
    /// replay starts again from the recorded state after each.
    #[serde(default)]
    pub stood: u64,
    /// Cycles replayed per second of wall time.
    pub cycles_per_second: f64,
    /// Always "open loop": the recorded world does not react.
    pub mode: String,
}

/// Why a replay cannot run; each says what to do.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    #[error("{0}")]
    Recording(String),
    #[error("behaviors directory {0} does not exist (pass --behaviors DIR)")]
    NoBehaviors(String),
    #[error("HFSM file {0} does not exist")]
    NoHfsm(String),
    #[error("{0}")]
    Project(String),
    #[error("cannot start Lua for the replay: {0}")]
    Host(#[from] crate::lua::HostError),
    #[error("{} cycle {cycle}: {why}", path.display())]
    Tape {
        path: PathBuf,
        cycle: u64,
        why: String,
    },
    #[error("no cycles between {from} s and {to} s of {} (it spans {span:.1} s)", path.display())]
    Empty {
        path: PathBuf,
        from: f64,
        to: f64,
        span: f64,
    },
}

/// The replay of one robot, cycle by cycle.
pub struct Replayer {
    host: LuaHost,
    /// The high-level script run in place of the recorded one.
    high_level: Option<String>,
    /// The replayed project's name inside its Lua (`HFSM[name]`).
    project_name: Option<String>,
    last_cycle: Option<u64>,
    /// The last globals a tape carried: (revision, values).
    globals: Option<(u64, Vec<(String, TapeGlobal)>)>,
    pub gaps: u64,
    pub inexact_seeds: u64,
    /// Start again from the next tape's recorded state (after a cycle
    /// whose scripts did not run in time).
    reseed: bool,
}

impl Replayer {
    pub fn new(options: &ReplayOptions) -> Result<Replayer, ReplayError> {
        if !options.behaviors.is_dir() {
            return Err(ReplayError::NoBehaviors(
                options.behaviors.display().to_string(),
            ));
        }
        let mut store = ScriptStore::new(&options.behaviors, LoadStrategy::Bytecode);
        let (high_level, project_name) = match &options.hfsm {
            Some(path) => {
                if !path.is_file() {
                    return Err(ReplayError::NoHfsm(path.display().to_string()));
                }
                let name = crate::runner::hfsm_script_name(path);
                store.register_external(&name, path.clone());
                let project = crate::hfsm::model::Project::load(path).ok().map(|p| p.name);
                (Some(name), project)
            }
            None => (None, None),
        };
        let limits = LuaLimits::default();
        store.set_max_bytes(limits.script_bytes);
        Ok(Replayer {
            host: LuaHost::new(store, limits)?,
            high_level,
            project_name,
            last_cycle: None,
            globals: None,
            gaps: 0,
            inexact_seeds: 0,
            reseed: false,
        })
    }

    /// Take note of a tape that is not replayed (before the window): its
    /// globals, if it carries them.
    pub fn pass_over(&mut self, tape: &CycleTape) {
        if let Some(g) = &tape.seed.globals {
            self.globals = Some((tape.seed.globals_rev, g.clone()));
        }
    }

    /// A recorded cycle whose scripts did not run in time: not replayed
    /// (what they would have done depends on timing); the next cycle
    /// starts from its recorded state (a late job may have run after all).
    pub fn stood(&mut self, tape: &CycleTape) {
        self.pass_over(tape);
        self.last_cycle = Some(tape.cycle);
        self.reseed = true;
    }

    /// Replay one cycle: the replayed decisions.
    pub fn cycle(&mut self, tape: &CycleTape) -> Result<TapeDecision, String> {
        self.pass_over(tape);
        let fresh = self.reseed || self.last_cycle.is_none_or(|c| c + 1 != tape.cycle);
        if fresh {
            if self.last_cycle.is_some() && !self.reseed {
                self.gaps += 1;
            }
            self.seed(tape)?;
            self.reseed = false;
        }
        self.last_cycle = Some(tape.cycle);
        let inputs =
            crate::tape::inputs_from_tape(&tape.inputs, tape.t_ms).map_err(|e| e.to_string())?;
        let hbm = crate::tape::hbm_from_tape(&tape.job).map_err(|e| e.to_string())?;
        let high_level = match (&tape.job.high_level, &self.high_level) {
            (Some(_), Some(mine)) => Some(mine.clone()),
            (recorded, _) => recorded.clone(),
        };
        let job = ThinkJob {
            inputs,
            behavior: tape.job.behavior.clone(),
            high_level,
            hbm,
            fallback: tape.job.fallback.clone(),
            // A replay is simulated time: the budgets alone decide.
            deadline: None,
            exprs: std::sync::Arc::from(Vec::new()),
            eval_only: false,
            tape: false,
            pushes: Vec::new(),
        };
        let thought = crate::think::think(&mut self.host, job);
        Ok(crate::tape::decision(&thought.pass, &thought.events))
    }

    fn seed(&mut self, tape: &CycleTape) -> Result<(), String> {
        let mut seed = tape.seed.clone();
        // An edited copy of the project under another name takes the
        // recorded one's state.
        if let Some(name) = &self.project_name
            && seed.hfsm.len() == 1
            && seed.hfsm[0].0 != *name
        {
            seed.hfsm[0].0.clone_from(name);
        }
        let globals = match &self.globals {
            Some((rev, values)) => {
                if *rev != tape.seed.globals_rev {
                    self.inexact_seeds += 1;
                }
                Some(values.as_slice())
            }
            None => {
                if tape.seed.globals_rev != 0 {
                    self.inexact_seeds += 1;
                }
                Some(&[][..])
            }
        };
        self.host.apply_seed(&seed, globals)
    }
}

/// Seconds from the start of the recording of a tape.
fn at_s(file: &TapeFile, log_ms: u64) -> f64 {
    log_ms.saturating_sub(file.start_ms) as f64 / 1000.0
}

/// Replay a robot of `file` with `options`; `each` sees every replayed
/// cycle (the window keeps them for its lane).
pub fn replay_diff(
    file: &TapeFile,
    options: &ReplayOptions,
    mut each: impl FnMut(ReplayedCycle),
) -> Result<ReplayReport, ReplayError> {
    let robot: &RobotTapes = file
        .robot(options.robot.as_deref())
        .map_err(ReplayError::Recording)?;
    let from = options.from_s.unwrap_or(0.0);
    let to = options.to_s.unwrap_or(f64::INFINITY);
    let mut replayer = Replayer::new(options)?;
    let mut report = ReplayReport {
        recording: file.path.display().to_string(),
        robot: robot.name.clone(),
        cycles: 0,
        diverged_cycles: 0,
        first_divergence: None,
        fields: DECISION_FIELDS
            .iter()
            .map(|f| ((*f).to_owned(), 0))
            .collect(),
        gaps: 0,
        inexact_seeds: 0,
        stood: 0,
        cycles_per_second: 0.0,
        mode: "open loop".into(),
    };
    let started = Instant::now();
    for (log_ms, tape) in &robot.tapes {
        let at = at_s(file, *log_ms);
        if at < from {
            replayer.pass_over(tape);
            continue;
        }
        if at > to {
            break;
        }
        if tape.out.stood {
            replayer.stood(tape);
            report.stood += 1;
            continue;
        }
        let replayed = replayer.cycle(tape).map_err(|why| ReplayError::Tape {
            path: file.path.clone(),
            cycle: tape.cycle,
            why,
        })?;
        let differs = tape.out.differences(&replayed);
        report.cycles += 1;
        if !differs.is_empty() {
            report.diverged_cycles += 1;
            for f in &differs {
                *report.fields.entry((*f).to_owned()).or_default() += 1;
            }
            if report.first_divergence.is_none() {
                report.first_divergence = Some(Divergence {
                    cycle: tape.cycle,
                    t_ms: tape.t_ms,
                    at_s: at,
                    recorded: DecisionView::from(&tape.out),
                    replayed: DecisionView::from(&replayed),
                    fields: differs.iter().map(|f| (*f).to_owned()).collect(),
                });
            }
        }
        each(ReplayedCycle {
            log_ms: *log_ms,
            cycle: tape.cycle,
            replayed,
            differs,
        });
    }
    if report.cycles == 0 {
        let span = robot.tapes.last().map_or(0.0, |(t, _)| at_s(file, *t));
        return Err(ReplayError::Empty {
            path: file.path.clone(),
            from,
            to,
            span,
        });
    }
    report.gaps = replayer.gaps;
    report.inexact_seeds = replayer.inexact_seeds;
    report.cycles_per_second = report.cycles as f64 / started.elapsed().as_secs_f64().max(1e-9);
    Ok(report)
}

/// Open `path` (only the robot asked for) and replay it.
pub fn replay_file(path: &Path, options: &ReplayOptions) -> Result<ReplayReport, ReplayError> {
    let want = options.robot.clone();
    let file = TapeFile::open(path, |name| want.as_deref().is_none_or(|w| w == name))
        .map_err(|e| ReplayError::Recording(e.to_string()))?;
    replay_diff(&file, options, |_| {})
}
