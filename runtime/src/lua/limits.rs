//! Per-cycle limits of the Lua state: an instruction budget and a
//! wall-time check, enforced by a count hook. Once a limit trips, the hook
//! keeps failing until the next cycle, so a script that catches the error
//! with `pcall` is still stopped.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::lua::error::ScriptErrorKind;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LuaLimits {
    /// VM instructions allowed per control cycle (all scripts together).
    pub instructions_per_cycle: u64,
    /// Wall time allowed per control cycle, ms. The instruction budget is
    /// the main guard against runaway scripts; this one catches slow C
    /// calls (huge string operations) and is generous because a loaded or
    /// virtualised machine stalls a thread for tens of ms now and then.
    pub wall_ms_per_cycle: u64,
    /// Memory limit of the whole Lua state, bytes.
    pub memory_bytes: usize,
    /// The hook runs every this many instructions.
    pub hook_interval: u32,
}

impl Default for LuaLimits {
    fn default() -> Self {
        Self {
            instructions_per_cycle: 5_000_000,
            wall_ms_per_cycle: 500,
            memory_bytes: 64 << 20,
            hook_interval: 1000,
        }
    }
}

/// The budget of the running cycle, kept in the Lua state's app data.
#[derive(Debug, Clone)]
pub struct CycleBudget {
    pub limits: LuaLimits,
    pub used: u64,
    pub deadline: Option<Instant>,
    pub tripped: Option<ScriptErrorKind>,
}

impl CycleBudget {
    pub fn new(limits: LuaLimits) -> Self {
        Self {
            limits,
            used: 0,
            deadline: None,
            tripped: None,
        }
    }

    /// Start a new cycle: full budget, deadline from now.
    pub fn reset(&mut self) {
        self.used = 0;
        self.tripped = None;
        self.deadline = Some(Instant::now() + Duration::from_millis(self.limits.wall_ms_per_cycle));
    }

    /// Count `n` instructions; returns the limit that is exceeded, if any.
    pub fn charge(&mut self, n: u64) -> Option<ScriptErrorKind> {
        if self.tripped.is_some() {
            return self.tripped;
        }
        self.used += n;
        if self.used > self.limits.instructions_per_cycle {
            self.tripped = Some(ScriptErrorKind::Budget);
        } else if self.deadline.is_some_and(|d| Instant::now() > d) {
            self.tripped = Some(ScriptErrorKind::WallTime);
        }
        self.tripped
    }

    pub fn message(&self, kind: ScriptErrorKind) -> String {
        match kind {
            ScriptErrorKind::WallTime => format!(
                "script aborted: wall-time limit of {} ms per cycle exceeded",
                self.limits.wall_ms_per_cycle
            ),
            _ => format!(
                "script aborted: instruction budget of {} per cycle exceeded (runaway loop?)",
                self.limits.instructions_per_cycle
            ),
        }
    }
}

/// Install the count hook on `lua`. The budget lives in the app data.
pub fn install_hook(lua: &mlua::Lua, interval: u32) -> mlua::Result<()> {
    let n = u64::from(interval);
    lua.set_hook(
        mlua::HookTriggers::new().every_nth_instruction(interval),
        move |lua, debug| {
            let verdict = lua
                .app_data_mut::<CycleBudget>()
                .and_then(|mut b| b.charge(n).map(|k| b.message(k)));
            match verdict {
                Some(msg) => {
                    // Say where the script was when it was stopped.
                    let src = debug.source().short_src.map(std::borrow::Cow::into_owned);
                    Err(mlua::Error::runtime(match (src, debug.current_line()) {
                        (Some(src), Some(line)) => format!("{src}:{line}: {msg}"),
                        _ => msg,
                    }))
                }
                None => Ok(mlua::VmState::Continue),
            }
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_trips_and_stays_tripped_until_reset() {
        let mut b = CycleBudget::new(LuaLimits {
            instructions_per_cycle: 2500,
            ..LuaLimits::default()
        });
        b.reset();
        assert_eq!(b.charge(1000), None);
        assert_eq!(b.charge(1000), None);
        assert_eq!(b.charge(1000), Some(ScriptErrorKind::Budget));
        assert_eq!(b.charge(0), Some(ScriptErrorKind::Budget));
        b.reset();
        assert_eq!(b.charge(1000), None);
    }
}
