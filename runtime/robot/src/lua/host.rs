//! The Lua host of one robot: one sandboxed state with the `chaos` and
//! `fuzzy` libraries, the behavior scripts, the HBM output terms, the
//! per-cycle limits, and the activation bookkeeping behind
//! `getBehaviorInfo()`.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;
use std::time::Instant;

use mlua::Lua;

use crate::lua::chaos::{self, BehaviorInfo, ChaosInputs, ChaosOutputs, ChaosState, Frame};
use crate::lua::error::{ScriptError, ScriptErrorKind};
use crate::lua::globals::{GlobalBounds, GlobalValue, Globals, SharedGlobals};
use crate::lua::limits::{CycleBudget, LuaLimits};
use crate::lua::scripts::{ScriptEvent, ScriptStore, chunk_name};
use crate::lua::{fuzzy_api, sandbox};
use tc_fuzzy::terms::{DEFAULT_TERMS_SOURCE, TERMS_FILE, TermSet};

/// When a behavior became active and when it last ran.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Activation {
    since_ms: u64,
    started_cycle: u64,
    last_cycle: u64,
}

pub struct LuaHost {
    lua: Lua,
    store: ScriptStore,
    limits: LuaLimits,
    terms: TermSet,
    cycle: u64,
    now_ms: u64,
    activations: HashMap<String, Activation>,
    /// Scripts that may not run, with why.
    disabled: BTreeMap<String, String>,
    /// The read-only environment of debugger expressions (built on first use).
    readonly: Option<crate::lua::eval::ReadOnly>,
    /// The debugger's line breakpoints, and whether the hook takes line
    /// events now (only while breakpoints are set or a step runs).
    lines: Option<crate::lua::line_debug::LineHook>,
    lines_on: bool,
    /// The globals' revision and robot time when a tape last carried them.
    taped_globals: Option<(u64, u64)>,
}

/// A tape carries every global at least this often (ms), so a recording
/// that lost the tape of a change is right again soon after.
const GLOBALS_KEYFRAME_MS: u64 = 5000;

/// Bounds of what [`LuaHost::tape_seed`] reads of the HFSM table (a
/// script may have filled it with anything).
const SEED_PROJECTS: usize = 16;
const SEED_LEVELS: usize = 32;
const SEED_NAME_BYTES: usize = 128;

/// Instruction equivalents charged for each run of a script (the host's
/// own work around it: the frame, the activation, the call).
const RUN_OVERHEAD: u64 = 500;

/// Errors building the host (not script errors).
#[derive(Debug, thiserror::Error)]
pub enum HostError {
    #[error("cannot create the Lua state: {0}")]
    Lua(#[from] mlua::Error),
    #[error("{0}")]
    Terms(ScriptError),
}

impl LuaHost {
    /// A host over `store`, with the behaviors directory's terms file read
    /// (a broken one is an error here).
    pub fn new(store: ScriptStore, limits: LuaLimits) -> Result<Self, HostError> {
        let mut host = Self::with_globals(store, limits, Self::new_globals(&limits))?;
        host.load_terms_file().map_err(HostError::Terms)?;
        Ok(host)
    }

    /// A host whose persistent globals are `globals` (shared with the
    /// robot's earlier Lua states), with the built-in terms until
    /// [`LuaHost::load_terms_file`].
    pub fn with_globals(
        store: ScriptStore,
        limits: LuaLimits,
        globals: SharedGlobals,
    ) -> Result<Self, HostError> {
        let lua = sandbox::new_state(limits)?;
        chaos::install(&lua, globals, limits)?;
        fuzzy_api::install(&lua)?;
        sandbox::seal(&lua)?;
        let default_terms =
            evaluate_terms(DEFAULT_TERMS_SOURCE, "fuzzy_terms.lua (built in)", limits)
                .map_err(HostError::Terms)?;
        let mut host = Self {
            lua,
            store,
            limits,
            terms: default_terms,
            cycle: 0,
            now_ms: 0,
            activations: HashMap::new(),
            disabled: BTreeMap::new(),
            readonly: None,
            lines: None,
            lines_on: false,
            taped_globals: None,
        };
        host.share_terms();
        Ok(host)
    }

    /// Read the behaviors directory's terms file, if there is one. A broken
    /// one is returned as an error and the built-in terms stay (a robot
    /// does not refuse to play over its terms file).
    pub fn load_terms_file(&mut self) -> Result<(), ScriptError> {
        if self.store.path_of(TERMS_FILE).is_file() {
            self.reload_terms()?;
        }
        Ok(())
    }

    /// Fresh persistent globals within the limits' bounds.
    pub fn new_globals(limits: &LuaLimits) -> SharedGlobals {
        std::sync::Arc::new(std::sync::Mutex::new(Globals::with_bounds(GlobalBounds {
            count: limits.globals_count,
            bytes: limits.globals_bytes,
        })))
    }

    /// Tell `progress` which script runs and where (for a watchdog).
    pub fn set_progress(&mut self, progress: std::sync::Arc<crate::lua::limits::ScriptProgress>) {
        if let Some(mut b) = self.lua.app_data_mut::<CycleBudget>() {
            b.progress = Some(progress);
        }
    }

    /// Take line breakpoints from `lines` (a watchdog's debugger).
    pub fn set_line_debug(&mut self, lines: crate::lua::line_debug::LineHook) {
        self.lines = Some(lines);
    }

    /// Before a cycle's scripts: install the line hook if breakpoints
    /// were set, take it off once none are (so that without line
    /// breakpoints the scripts run under the count hook alone).
    pub fn sync_line_hook(&mut self) {
        let Some(lines) = &self.lines else { return };
        lines.debug.begin_cycle();
        let want = lines.debug.wants_lines();
        if want == self.lines_on {
            return;
        }
        let hook = want.then(|| lines.clone());
        if crate::lua::limits::install_hook(&self.lua, self.limits.hook_interval, hook).is_ok() {
            self.lines_on = want;
        }
    }

    /// Scripts that may not run now, with why.
    pub fn set_disabled(&mut self, disabled: BTreeMap<String, String>) {
        self.disabled = disabled;
    }

    /// Has a limit tripped this cycle?
    pub fn tripped(&self) -> Option<ScriptErrorKind> {
        crate::lua::limits::settle(&self.lua)
    }

    pub fn lua(&self) -> &Lua {
        &self.lua
    }

    pub fn store(&self) -> &ScriptStore {
        &self.store
    }

    pub fn store_mut(&mut self) -> &mut ScriptStore {
        &mut self.store
    }

    pub fn limits(&self) -> LuaLimits {
        self.limits
    }

    pub fn terms(&self) -> &TermSet {
        &self.terms
    }

    fn share_terms(&mut self) {
        let terms = self.terms.clone();
        if let Some(mut s) = self.lua.app_data_mut::<ChaosState>() {
            s.terms = Some(terms);
        }
    }

    /// Read the terms file of the behaviors directory: its text through
    /// the store (so its loading strategy and hot replacement apply), run
    /// in a state of its own ([`evaluate_terms`]).
    fn reload_terms(&mut self) -> Result<(), ScriptError> {
        self.store.chunk(&self.lua, TERMS_FILE)?;
        let source = self.store.source_of(TERMS_FILE).ok_or_else(|| {
            ScriptError::new(
                ScriptErrorKind::Io,
                TERMS_FILE,
                None,
                "the terms file is not loaded",
            )
        })?;
        let label = self.store.path_of(TERMS_FILE).display().to_string();
        self.terms = evaluate_terms(&source, &label, self.limits)?;
        self.share_terms();
        Ok(())
    }

    /// Start a cycle: fresh inputs, empty outputs, a full budget with Lua's
    /// share of the cycle from now.
    pub fn begin_cycle(&mut self, inputs: ChaosInputs) {
        let deadline =
            Instant::now() + std::time::Duration::from_millis(self.limits.wall_ms_per_cycle);
        self.begin_cycle_until(inputs, Some(deadline));
    }

    /// Start a cycle whose scripts must be done by `deadline` (none: in
    /// simulated time, only the deterministic budgets bound them).
    pub fn begin_cycle_until(&mut self, inputs: ChaosInputs, deadline: Option<Instant>) {
        self.cycle += 1;
        self.now_ms = inputs.now_ms;
        if let Some(mut s) = self.lua.app_data_mut::<ChaosState>() {
            s.inputs = inputs;
            s.outputs = ChaosOutputs::default();
        }
        crate::lua::limits::begin(&self.lua, deadline);
    }

    /// `getBehaviorInfo()` for `name` this cycle: a behavior that did not
    /// run in the previous cycle is (re)activated now.
    fn activate(&mut self, name: &str) -> BehaviorInfo {
        let (cycle, now) = (self.cycle, self.now_ms);
        let fresh = Activation {
            since_ms: now,
            started_cycle: cycle,
            last_cycle: cycle,
        };
        // The name is copied only the first time a behavior runs.
        let a = match self.activations.get_mut(name) {
            Some(a) => {
                if a.last_cycle + 1 < cycle {
                    *a = fresh;
                }
                a.last_cycle = cycle;
                a
            }
            None => self.activations.entry(name.to_owned()).or_insert(fresh),
        };
        BehaviorInfo {
            timer_ms: now.saturating_sub(a.since_ms),
            is_new: a.started_cycle == cycle,
        }
    }

    /// Run behavior `name` once (its chunk) at chain activation `chain`.
    /// Returns what it produced and any script event the load caused.
    pub fn run_script(
        &mut self,
        name: &str,
        chain: f64,
    ) -> (Result<Frame, ScriptError>, Option<ScriptEvent>) {
        let info = self.activate(name);
        self.run_with_info(name, chain, info)
    }

    /// Run the HFSM script `name`: `getBehaviorInfo()` inside it answers for
    /// the active HFSM state (restarted when the step enters a state), and a
    /// state entry makes every low-level behavior start a new activation.
    pub fn run_hfsm(&mut self, name: &str) -> (Result<Frame, ScriptError>, Option<ScriptEvent>) {
        let since = self
            .lua
            .app_data_ref::<ChaosState>()
            .and_then(|s| s.hfsm_state_since);
        let info = match since {
            Some(t) => {
                self.activate(name);
                BehaviorInfo {
                    timer_ms: self.now_ms.saturating_sub(t),
                    is_new: false,
                }
            }
            None => self.activate(name),
        };
        let result = self.run_with_info(name, 1.0, info);
        let entered = self
            .lua
            .app_data_ref::<ChaosState>()
            .is_some_and(|s| s.outputs.hfsm_entered);
        if entered {
            self.activations.retain(|k, _| k == name);
        }
        result
    }

    fn run_with_info(
        &mut self,
        name: &str,
        chain: f64,
        info: BehaviorInfo,
    ) -> (Result<Frame, ScriptError>, Option<ScriptEvent>) {
        let file = || Some(self.store.path_of(name).display().to_string());
        if let Some(why) = self.disabled.get(name) {
            return (
                Err(ScriptError::new(
                    ScriptErrorKind::Disabled,
                    name,
                    file(),
                    why.clone(),
                )),
                None,
            );
        }
        // After a tripped limit nothing more runs this cycle.
        let tripped = self
            .lua
            .app_data_mut::<CycleBudget>()
            .and_then(|mut b| b.charge(RUN_OVERHEAD).map(|k| (k, b.message(k))));
        if let Some((kind, msg)) = tripped {
            return (Err(ScriptError::new(kind, name, file(), msg)), None);
        }
        if let Some(b) = self.lua.app_data_ref::<CycleBudget>()
            && let Some(p) = &b.progress
        {
            p.enter(name);
        }
        let (function, event) = match self.store.chunk(&self.lua, name) {
            Ok(x) => x,
            Err(e) => return (Err(e), None),
        };
        if let Some(mut s) = self.lua.app_data_mut::<ChaosState>() {
            s.behavior_info = info;
            s.frame = Frame::new(chain);
        }
        let result = function.call::<()>(()).map_err(|e| {
            let tripped = crate::lua::limits::settle(&self.lua);
            let file = Some(self.store.path_of(name).display().to_string());
            let mut error = ScriptError::from_lua(&e, tripped, name, file, &chunk_name(name));
            if let Some(kind) = tripped
                && error.message.contains(crate::lua::work::SPENT)
            {
                // A table function or the compiler stopped by the spent
                // budget: the budget's own words.
                if let Some(b) = self.lua.app_data_ref::<CycleBudget>() {
                    error.message = b.message(kind);
                }
            }
            self.store.place_error(name, &mut error);
            error
        });

        let frame = self
            .lua
            .app_data_mut::<ChaosState>()
            .map(|mut s| std::mem::take(&mut s.frame))
            .unwrap_or_default();
        (result.map(|()| frame), event)
    }

    /// Evaluate a read-only expression (see [`crate::lua::eval`]) against
    /// this cycle's inputs; its value as JSON, or why not.
    pub fn eval(&mut self, expr: &str) -> Result<serde_json::Value, String> {
        if self.readonly.is_none() {
            let env = crate::lua::eval::ReadOnly::new(&self.lua)
                .map_err(|e| format!("cannot set up read-only expressions: {e}"))?;
            self.readonly = Some(env);
        }
        let lua = &self.lua;
        self.readonly.as_mut().map_or_else(
            || Err("no read-only environment".into()),
            |r| r.eval(lua, expr),
        )
    }

    /// The behavior selected with `chaos.setBehavior` so far this cycle.
    pub fn peek_selected_behavior(&self) -> Option<String> {
        self.lua
            .app_data_ref::<ChaosState>()
            .and_then(|s| s.outputs.behavior.clone())
    }

    /// The cycle-wide outputs of the scripts so far (and clears them).
    pub fn take_outputs(&mut self) -> ChaosOutputs {
        self.lua
            .app_data_mut::<ChaosState>()
            .map(|mut s| std::mem::take(&mut s.outputs))
            .unwrap_or_default()
    }

    /// Apply behavior files changed on disk; a changed terms file is read
    /// again (a broken one is reported and the old terms stay).
    pub fn apply_changes(&mut self) -> Vec<ScriptEvent> {
        let mut events = self.store.apply_changes(&self.lua);
        if events
            .iter()
            .any(|e| matches!(e, ScriptEvent::Replaced { name, .. } if name == TERMS_FILE))
            && let Err(error) = self.reload_terms()
        {
            events.push(ScriptEvent::Rejected { error });
        }
        events
    }

    /// Replace a behavior's source: compiled (and for the terms file,
    /// evaluated) first; written to disk only when accepted. A rejected
    /// version changes nothing, on disk or in memory.
    pub fn replace(&mut self, name: &str, source: &str) -> Result<u32, ScriptError> {
        if name == TERMS_FILE {
            let label = self.store.path_of(TERMS_FILE).display().to_string();
            let terms = evaluate_terms(source, &label, self.limits)?;
            let version = self.store.replace(&self.lua, name, source)?;
            self.terms = terms;
            self.share_terms();
            return Ok(version);
        }
        self.store.replace(&self.lua, name, source)
    }

    /// Replace the HFSM project `name` with the Lua `source` generated
    /// from `project` (see [`ScriptStore::replace_project`]).
    pub fn replace_project(
        &mut self,
        name: &str,
        source: &str,
        project: &crate::lua::scripts::PushedProject,
    ) -> Result<(u32, std::path::PathBuf), ScriptError> {
        self.store.replace_project(&self.lua, name, source, project)
    }

    /// A copy of the persistent globals.
    pub fn globals(&self) -> Globals {
        self.lua
            .app_data_ref::<ChaosState>()
            .and_then(|s| s.globals.lock().ok().map(|g| g.clone()))
            .unwrap_or_default()
    }

    /// The persistent globals, shared with later Lua states.
    pub fn shared_globals(&self) -> Option<SharedGlobals> {
        self.lua
            .app_data_ref::<ChaosState>()
            .map(|s| std::sync::Arc::clone(&s.globals))
    }

    /// Instructions used in the current cycle.
    pub fn instructions_used(&self) -> u64 {
        self.lua.app_data_ref::<CycleBudget>().map_or(0, |b| b.used)
    }

    /// Bytes used by the Lua state.
    pub fn used_memory(&self) -> usize {
        self.lua.used_memory()
    }

    /// The scripts' state now, before a cycle at robot time `now_ms`: what
    /// a fresh host needs to go on from here ([`LuaHost::apply_seed`]).
    /// The globals come along when they changed since the last seed taken
    /// (or every few seconds).
    pub fn tape_seed(&mut self, now_ms: u64) -> protocol::tape::TapeSeed {
        let (hfsm_since_ms, ball_booked, globals) = match self.lua.app_data_ref::<ChaosState>() {
            Some(s) => (
                s.hfsm_state_since,
                s.ball_booked,
                Some(Arc::clone(&s.globals)),
            ),
            None => (None, false, None),
        };
        let (rev, values) = globals
            .as_ref()
            .and_then(|g| g.lock().ok().map(|g| (g.rev(), g)))
            .map_or((0, None), |(rev, g)| {
                let due = match self.taped_globals {
                    Some((r, at)) => r != rev || now_ms >= at + GLOBALS_KEYFRAME_MS,
                    None => true,
                };
                let values = due.then(|| {
                    g.values()
                        .map(|(k, v)| (k.to_owned(), v.to_tape()))
                        .collect()
                });
                (rev, values)
            });
        if values.is_some() {
            self.taped_globals = Some((rev, now_ms));
        }
        let mut activations: Vec<_> = self
            .activations
            .iter()
            .map(|(name, a)| protocol::tape::TapeActivation {
                name: name.clone(),
                since_ms: a.since_ms,
                started: a.started_cycle,
                last: a.last_cycle,
            })
            .collect();
        activations.sort_by(|a, b| a.name.cmp(&b.name));
        protocol::tape::TapeSeed {
            hfsm: self.hfsm_paths(),
            hfsm_since_ms,
            host_cycle: self.cycle,
            activations,
            ball_booked,
            globals_rev: rev,
            globals: values,
        }
    }

    /// Every HFSM project's active path (`HFSM[project].path`), bounded.
    fn hfsm_paths(&self) -> Vec<(String, Vec<String>)> {
        let Ok(mlua::Value::Table(all)) = self.lua.globals().raw_get::<mlua::Value>("HFSM") else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for pair in all.pairs::<mlua::Value, mlua::Value>() {
            let Ok((mlua::Value::String(project), mlua::Value::Table(state))) = pair else {
                continue;
            };
            let Ok(mlua::Value::Table(path)) = state.raw_get::<mlua::Value>("path") else {
                continue;
            };
            let levels: Vec<String> = (1..=SEED_LEVELS)
                .map_while(|k| match path.raw_get::<mlua::Value>(k) {
                    Ok(mlua::Value::String(s)) if s.as_bytes().len() <= SEED_NAME_BYTES => {
                        Some(s.to_string_lossy())
                    }
                    _ => None,
                })
                .collect();
            let project = project.to_string_lossy();
            if project.len() <= SEED_NAME_BYTES {
                out.push((project, levels));
            }
            if out.len() >= SEED_PROJECTS {
                break;
            }
        }
        out.sort();
        out
    }

    /// Put the scripts' state to `seed` (a replay starting at a recorded
    /// cycle): the HFSM paths, `getBehaviorInfo`'s activations, the
    /// booking and, when given, the persistent globals. The scripts' own
    /// Lua globals other than the HFSM's are not in a seed.
    pub fn apply_seed(
        &mut self,
        seed: &protocol::tape::TapeSeed,
        globals: Option<&[(String, protocol::tape::TapeGlobal)]>,
    ) -> Result<(), String> {
        self.cycle = seed.host_cycle;
        self.activations = seed
            .activations
            .iter()
            .map(|a| {
                (
                    a.name.clone(),
                    Activation {
                        since_ms: a.since_ms,
                        started_cycle: a.started,
                        last_cycle: a.last,
                    },
                )
            })
            .collect();
        let shared = self.lua.app_data_mut::<ChaosState>().map(|mut s| {
            s.hfsm_state_since = seed.hfsm_since_ms;
            s.ball_booked = seed.ball_booked;
            Arc::clone(&s.globals)
        });
        if let (Some(values), Some(shared)) = (globals, shared) {
            let mut g = shared.lock().map_err(|_| "the globals are poisoned")?;
            g.restore(
                values
                    .iter()
                    .map(|(k, v)| (k.clone(), GlobalValue::from_tape(v))),
            )
            .map_err(|e| format!("the recorded globals do not fit this robot's limits: {e}"))?;
        }
        let hfsm = self.lua.create_table().map_err(|e| e.to_string())?;
        for (project, path) in &seed.hfsm {
            let state = self.lua.create_table().map_err(|e| e.to_string())?;
            let levels = self
                .lua
                .create_sequence_from(path.iter().map(String::as_str))
                .map_err(|e| e.to_string())?;
            state.raw_set("path", levels).map_err(|e| e.to_string())?;
            hfsm.raw_set(project.as_str(), state)
                .map_err(|e| e.to_string())?;
        }
        self.lua
            .globals()
            .raw_set("HFSM", hfsm)
            .map_err(|e| e.to_string())
    }
}

/// Evaluate a terms file's `source` (named `label` in errors) in a
/// sandboxed Lua state of its own, dropped afterwards, under one cycle's
/// budget in simulated time (instructions, Lua's own count of work,
/// memory; no wall clock): the table it returns as terms. Whatever the
/// file does — loop, allocate, reach for the API — it does to that state,
/// never to a robot's, and a rejected file leaves nothing behind.
pub fn evaluate_terms(
    source: &str,
    label: &str,
    limits: LuaLimits,
) -> Result<TermSet, ScriptError> {
    let failed = |e: mlua::Error| {
        ScriptError::new(
            ScriptErrorKind::Runtime,
            TERMS_FILE,
            Some(label.to_owned()),
            format!("cannot make a Lua state for the terms file: {e}"),
        )
    };
    let lua = sandbox::new_state(limits).map_err(failed)?;
    sandbox::seal(&lua).map_err(failed)?;
    crate::lua::limits::begin(&lua, None);
    parse_terms(&lua, source, label)
}

/// Evaluate a terms chunk given as source (text only).
fn parse_terms(lua: &Lua, source: &str, label: &str) -> Result<TermSet, ScriptError> {
    let table: mlua::Table = lua
        .load(source)
        .set_name(format!("={label}"))
        .set_mode(mlua::chunk::ChunkMode::Text)
        .eval()
        .map_err(|e| {
            let tripped = crate::lua::limits::settle(lua);
            let mut error =
                ScriptError::from_lua(&e, tripped, TERMS_FILE, Some(label.to_owned()), label);
            if let (Some(kind), Some(b)) = (tripped, lua.app_data_ref::<CycleBudget>()) {
                error.message = b.message(kind);
            }
            error
        })?;
    crate::lua::terms_table::term_set(&table).map_err(|m| {
        ScriptError::new(
            ScriptErrorKind::Runtime,
            TERMS_FILE,
            Some(label.to_owned()),
            m,
        )
    })
}
