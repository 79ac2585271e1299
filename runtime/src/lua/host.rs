//! The Lua host of one robot: one sandboxed state, the `chaos` library, the
//! behavior scripts and the per-cycle limits.

use mlua::Lua;

use crate::lua::chaos::{self, BehaviorInfo, ChaosInputs, ChaosOutputs, ChaosState};
use crate::lua::error::{ScriptError, ScriptErrorKind};
use crate::lua::globals::Globals;
use crate::lua::limits::{CycleBudget, LuaLimits};
use crate::lua::sandbox;
use crate::lua::scripts::{ScriptEvent, ScriptStore, chunk_name};

pub struct LuaHost {
    lua: Lua,
    store: ScriptStore,
    limits: LuaLimits,
}

/// Errors building the host (not script errors).
#[derive(Debug, thiserror::Error)]
pub enum HostError {
    #[error("cannot create the Lua state: {0}")]
    Lua(#[from] mlua::Error),
}

impl LuaHost {
    pub fn new(store: ScriptStore, limits: LuaLimits) -> Result<Self, HostError> {
        let lua = sandbox::new_state(limits)?;
        chaos::install(&lua)?;
        Ok(Self { lua, store, limits })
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

    /// Start a cycle: fresh inputs, empty outputs, a full budget.
    pub fn begin_cycle(&mut self, inputs: ChaosInputs) {
        if let Some(mut s) = self.lua.app_data_mut::<ChaosState>() {
            s.inputs = inputs;
            s.outputs = ChaosOutputs::default();
        }
        if let Some(mut b) = self.lua.app_data_mut::<CycleBudget>() {
            b.reset();
        }
    }

    /// What `getBehaviorInfo()` answers for the next script run.
    pub fn set_behavior_info(&mut self, info: BehaviorInfo) {
        if let Some(mut s) = self.lua.app_data_mut::<ChaosState>() {
            s.behavior_info = info;
        }
    }

    /// Run behavior `name` once (its chunk). Returns the outcome and any
    /// script event the load caused.
    pub fn run(&mut self, name: &str) -> (Result<(), ScriptError>, Option<ScriptEvent>) {
        let (function, event) = match self.store.chunk(&self.lua, name) {
            Ok(x) => x,
            Err(e) => return (Err(e), None),
        };
        let result = function.call::<()>(()).map_err(|e| {
            let tripped = self
                .lua
                .app_data_ref::<CycleBudget>()
                .and_then(|b| b.tripped);
            let file = Some(self.store.path_of(name).display().to_string());
            let err = ScriptError::from_lua(&e, tripped, name, file, &chunk_name(name));
            if err.kind == ScriptErrorKind::Memory {
                // Whatever the script held is garbage now: give it back.
                let _ = self.lua.gc_collect();
            }
            err
        });
        (result, event)
    }

    /// The outputs of this cycle's scripts so far (and clears them).
    pub fn take_outputs(&mut self) -> ChaosOutputs {
        self.lua
            .app_data_mut::<ChaosState>()
            .map(|mut s| std::mem::take(&mut s.outputs))
            .unwrap_or_default()
    }

    /// Discard the outputs of a failed script.
    pub fn discard_outputs(&mut self) {
        let _ = self.take_outputs();
    }

    /// Apply behavior files changed on disk.
    pub fn apply_changes(&mut self) -> Vec<ScriptEvent> {
        self.store.apply_changes(&self.lua)
    }

    /// Replace a behavior's source (compiled first; atomic).
    pub fn replace(&mut self, name: &str, source: &str) -> Result<u32, ScriptError> {
        self.store.replace(&self.lua, name, source)
    }

    pub fn globals(&self) -> Globals {
        self.lua
            .app_data_ref::<ChaosState>()
            .map(|s| s.globals.clone())
            .unwrap_or_default()
    }

    /// Instructions used in the current cycle.
    pub fn instructions_used(&self) -> u64 {
        self.lua.app_data_ref::<CycleBudget>().map_or(0, |b| b.used)
    }

    /// Bytes used by the Lua state.
    pub fn used_memory(&self) -> usize {
        self.lua.used_memory()
    }
}
