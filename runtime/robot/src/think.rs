//! Steps 4–5 of the control cycle, the Lua part: the high-level script
//! (if any) selects the low-level behavior, which then runs with its
//! hierarchy (HBM). This runs on the robot's script thread
//! (the watchdog's), never on the control thread: a [`ThinkJob`] goes
//! in with the cycle's inputs, a [`Thought`] comes back.

use std::time::Instant;

use crate::cm::SetPoints;
use crate::hbm::{self, HbmConfig, HbmNode};
use crate::hfsm::explain::TransitionTest;
use crate::lua::chaos::ChaosInputs;
use crate::lua::{LuaHost, ScriptError, ScriptErrorKind, ScriptEvent};
use crate::pam::Needs;

/// What the scripts of one cycle get.
#[derive(Debug, Clone)]
pub struct ThinkJob {
    pub inputs: ChaosInputs,
    /// The low-level behavior run when no high-level script selects one.
    pub behavior: String,
    /// The high-level (HFSM) script, if any.
    pub high_level: Option<String>,
    pub hbm: HbmConfig,
    /// Run instead of a behavior that is disabled (or in place of a
    /// disabled HFSM), if it is not disabled itself.
    pub fallback: Option<String>,
    /// When the scripts must be done, in real time (none in simulated
    /// time: the deterministic budgets alone bound them).
    pub deadline: Option<Instant>,
    /// Read-only expressions to evaluate after the scripts (the
    /// debugger's watches and conditions; usually none).
    pub exprs: std::sync::Arc<[String]>,
    /// Only evaluate `exprs`, against the last cycle's inputs: no script
    /// runs (the debugger's one-shot `eval`, also while paused).
    pub eval_only: bool,
    /// Take the scripts' state before they run, for the cycle's tape.
    pub tape: bool,
    /// Studios' pushes to put in place first (compiled, and written to
    /// disk when accepted), on the thread that runs the scripts.
    pub pushes: Vec<Push>,
}

/// A studio's push: a behavior (or the terms file), or a project with the
/// Lua generated from it.
#[derive(Debug, Clone)]
pub struct Push {
    /// The caller's number for it (what its outcome comes back with).
    pub id: u64,
    pub name: String,
    pub source: String,
    pub project: Option<crate::lua::scripts::PushedProject>,
}

/// What became of a push: the version in place and, for a project, the
/// file it was saved as; or why it was refused.
#[derive(Debug, Clone)]
pub struct PushOutcome {
    pub id: u64,
    pub name: String,
    pub result: Result<(u32, Option<std::path::PathBuf>), ScriptError>,
}

impl Push {
    /// Put it in place on `host`.
    fn apply(self, host: &mut LuaHost) -> PushOutcome {
        let result = match &self.project {
            Some(project) => host
                .replace_project(&self.name, &self.source, project)
                .map(|(v, path)| (v, Some(path))),
            None => host.replace(&self.name, &self.source).map(|v| (v, None)),
        };
        PushOutcome {
            id: self.id,
            name: self.name,
            result,
        }
    }
}

/// The outcome of the behavior steps of one cycle.
#[derive(Debug, Default, Clone)]
pub struct BehaviorPass {
    /// The set-points and needs may be used (no error on the way).
    pub ok: bool,
    pub behavior: String,
    pub hfsm_path: Option<String>,
    pub needs: Needs,
    pub setpoints: SetPoints,
    pub errors: Vec<ScriptError>,
    pub log: Vec<String>,
    pub hbm: Option<HbmNode>,
    pub hfsm_transitions: Vec<TransitionTest>,
    pub booking: Option<bool>,
    /// The fallback behavior ran in place of a disabled script.
    pub fallback: bool,
    /// The scripts did not run this cycle (late, overrun, paused by the
    /// debugger, a state being rebuilt): the robot stood.
    pub stood: bool,
}

/// What the scripts of one cycle did.
#[derive(Debug, Default, Clone)]
pub struct Thought {
    pub pass: BehaviorPass,
    /// Script files replaced, rejected or removed on the way.
    pub events: Vec<ScriptEvent>,
    pub instructions: u64,
    /// Bytes used by the Lua state afterwards.
    pub memory: usize,
    /// The job's expressions' values, in its order.
    pub values: Vec<Result<serde_json::Value, String>>,
    /// The scripts' state before the cycle (with [`ThinkJob::tape`]).
    pub seed: Option<protocol::tape::TapeSeed>,
    /// What became of the job's pushes, in their order.
    pub pushed: Vec<PushOutcome>,
}

impl Thought {
    /// A cycle without the scripts' outputs: these errors only.
    pub fn failed(errors: Vec<ScriptError>) -> Self {
        Self {
            pass: BehaviorPass {
                ok: false,
                stood: true,
                errors,
                ..BehaviorPass::default()
            },
            ..Self::default()
        }
    }
}

/// Run the scripts of one cycle on `host` (its pushes first).
pub fn think(host: &mut LuaHost, mut job: ThinkJob) -> Thought {
    let pushed: Vec<PushOutcome> = std::mem::take(&mut job.pushes)
        .into_iter()
        .map(|p| p.apply(host))
        .collect();
    if job.eval_only {
        return Thought {
            values: job.exprs.iter().map(|e| host.eval(e)).collect(),
            pushed,
            ..Thought::default()
        };
    }
    host.sync_line_hook();
    let seed = job.tape.then(|| host.tape_seed(job.inputs.now_ms));
    let mut events = host.apply_changes();
    host.begin_cycle_until(job.inputs, job.deadline);
    let mut pass = run_behaviors(
        host,
        &job.behavior,
        job.high_level.as_deref(),
        job.hbm,
        &mut events,
    );
    let disabled = pass
        .errors
        .iter()
        .any(|e| e.kind == ScriptErrorKind::Disabled);
    if disabled && let Some(fallback) = job.fallback.as_deref() {
        // The fallback stands in for the whole step (the HFSM's path and
        // log of this cycle are kept for the monitor).
        let mut alone = run_behaviors(host, fallback, None, job.hbm, &mut events);
        if alone.ok {
            alone.errors = std::mem::take(&mut pass.errors);
            alone.fallback = true;
            alone.hfsm_path = pass.hfsm_path.take();
            alone.hfsm_transitions = std::mem::take(&mut pass.hfsm_transitions);
            let mut log = std::mem::take(&mut pass.log);
            log.append(&mut alone.log);
            alone.log = log;
            pass = alone;
        }
    }
    if host.tripped() == Some(ScriptErrorKind::Memory) {
        // Whatever the scripts held is garbage now: give it back (once).
        if let Err(e) = host.lua().gc_collect() {
            pass.log.push(format!(
                "garbage collection after a memory error failed: {e}"
            ));
        }
    }
    let instructions = host.instructions_used();
    let values = job.exprs.iter().map(|e| host.eval(e)).collect();
    Thought {
        pass,
        events,
        instructions,
        memory: host.used_memory(),
        values,
        seed,
        pushed,
    }
}

/// The high-level script (if any) selects the low-level behavior, which
/// then runs with its hierarchy. Outputs of a failed step are dropped.
fn run_behaviors(
    host: &mut LuaHost,
    behavior: &str,
    high_level: Option<&str>,
    hbm_config: HbmConfig,
    events: &mut Vec<ScriptEvent>,
) -> BehaviorPass {
    let mut pass = BehaviorPass {
        ok: true,
        behavior: behavior.to_owned(),
        ..BehaviorPass::default()
    };
    if let Some(high) = high_level {
        let (result, event) = host.run_hfsm(high);
        events.extend(event);
        if let Err(e) = result {
            pass.errors.push(e);
            pass.ok = false;
        }
        // The high-level step selects; its needs, kicks and log count.
        if let Some(b) = host.peek_selected_behavior() {
            pass.behavior = b;
        }
    }
    // No behavior selected (an HFSM state that selects none): stand.
    if pass.ok && !pass.behavior.is_empty() {
        match hbm::step::run(host, &pass.behavior.clone(), hbm_config, events) {
            Ok(tree) => {
                pass.setpoints = SetPoints {
                    vlin: tree.output.go.unwrap_or(0.0),
                    vlat: tree.output.strafe.unwrap_or(0.0),
                    vrot: tree.output.turn.unwrap_or(0.0),
                    kick: None,
                };
                pass.hbm = Some(tree);
            }
            Err(e) => {
                pass.errors.push(e);
                pass.ok = false;
            }
        }
    }
    let out = host.take_outputs();
    if pass.ok {
        pass.setpoints.kick = out.chosen_kick();
        pass.needs = out.needs;
    }
    pass.hfsm_path = out.hfsm_path;
    pass.hfsm_transitions = out.hfsm_transitions;
    pass.booking = out.booking;
    pass.log = out.log;
    if out.log_dropped > 0 {
        pass.log.push(format!(
            "[{} more log lines this cycle were dropped]",
            out.log_dropped
        ));
    }
    pass
}
