//! Per-robot limits of the Lua host and the budget of one cycle.
//!
//! The budget counts VM instructions with a count hook and, for the C
//! functions the hook cannot see (string building, table shifting,
//! pattern matching, garbage collection), a charge in instruction
//! equivalents taken before or while they work. Once a limit trips, the
//! hook and every charge keep failing until the next cycle, so a script
//! that catches the error with `pcall` is still stopped.
//!
//! The limits here bound the Lua work; the watchdog (one layer up) bounds what
//! the control loop waits for it, whatever the Lua work does.
//!
//! How long a cycle's scripts may take depends on the [`Pacing`]: in real
//! time (a robot on the field, `--realtime`, the studio's robots) Lua's
//! share of the cycle is wall time; in simulated time (every run that is
//! not paced: `robot sim`, matches, tournaments, scenarios, forks,
//! replays) only the deterministic budgets decide — instructions and the
//! charges for C work, memory, log lines — so that a run is a function of
//! its inputs whatever the machine is doing. There a wall-clock guard is
//! kept for one thing only: a call that is really stuck (it has used
//! [`LuaLimits::stuck_after_ms`] of CPU time in one cycle); when it fires,
//! the run says it is no longer reproducible.

use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::lua::error::ScriptErrorKind;

/// Every limit of a robot's scripts, with defaults for a 100 ms cycle on
/// a small robot. Serialised as JSON for `robot sim --lua-limits FILE`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LuaLimits {
    /// VM instructions allowed per control cycle (all scripts together).
    pub instructions_per_cycle: u64,
    /// Lua's share of a cycle, ms of wall time: the scripts of one cycle
    /// are stopped after this long, and the control loop waits for them
    /// at most this plus [`LuaLimits::grace_ms`].
    pub wall_ms_per_cycle: u64,
    /// How much longer the control loop waits for a script thread that
    /// was not scheduled in time, ms.
    pub grace_ms: u64,
    /// Everything scripts can fill, bytes: the Lua state, the persistent
    /// globals, the log lines and the HFSM path of a cycle together.
    pub memory_bytes: usize,
    /// The count hook runs every this many instructions.
    pub hook_interval: u32,
    /// Log lines (`print`, `chaos.log`) kept per cycle; the rest are
    /// counted as dropped.
    pub log_lines_per_cycle: usize,
    /// Bytes of one log line; a longer one is cut and says how much.
    pub log_line_bytes: usize,
    /// Bytes of the HFSM path reported with `setHfsmState`.
    pub hfsm_path_bytes: usize,
    /// Persistent globals (`chaos.setGlobal`): how many, and their bytes.
    pub globals_count: usize,
    pub globals_bytes: usize,
    /// The largest script file or pushed script, bytes.
    pub script_bytes: usize,
    /// Offences (a tripped limit or a cycle overrun) of one script within
    /// [`LuaLimits::offence_window_ms`] that disable it.
    pub offences_to_disable: u32,
    pub offence_window_ms: u64,
    /// A script thread not back after this long is abandoned and a fresh
    /// Lua state takes over, ms.
    pub abandon_after_ms: u64,
    /// In simulated time: CPU time one cycle's scripts may use before they
    /// count as stuck and are stopped (a call the budgets cannot price;
    /// the run is then no longer reproducible), ms.
    pub stuck_after_ms: u64,
}

/// What bounds the time a cycle's scripts take.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pacing {
    /// The robot runs in real time: Lua's share of a cycle is wall time
    /// ([`LuaLimits::wall_ms_per_cycle`]), and the control loop goes on
    /// without scripts that are late.
    #[default]
    RealTime,
    /// A simulated run, not paced: only the deterministic budgets bound a
    /// cycle's scripts, and the control loop waits for them (a stuck call
    /// aside, see [`LuaLimits::stuck_after_ms`]).
    Simulated,
}

impl Default for LuaLimits {
    fn default() -> Self {
        Self {
            instructions_per_cycle: 2_000_000,
            wall_ms_per_cycle: 40,
            grace_ms: 20,
            memory_bytes: 16 << 20,
            hook_interval: 1000,
            log_lines_per_cycle: 32,
            log_line_bytes: 512,
            hfsm_path_bytes: 256,
            globals_count: 256,
            globals_bytes: 64 << 10,
            script_bytes: 1 << 20,
            offences_to_disable: 3,
            offence_window_ms: 10_000,
            abandon_after_ms: 1000,
            stuck_after_ms: 2000,
        }
    }
}

impl LuaLimits {
    /// Bytes of host buffers a script can fill besides the Lua state:
    /// globals, one cycle's log lines (kept twice: being filled and on
    /// the way out) and the HFSM path.
    pub fn host_buffer_bytes(&self) -> usize {
        self.globals_bytes
            + 2 * self.log_lines_per_cycle * (self.log_line_bytes + 64)
            + self.hfsm_path_bytes
    }

    /// The memory limit of the Lua state itself.
    pub fn lua_state_bytes(&self) -> usize {
        self.memory_bytes
            .saturating_sub(self.host_buffer_bytes())
            .max(1 << 20)
    }

    /// Check the limits make sense (for a configuration file).
    pub fn validate(&self) -> Result<(), LimitsError> {
        let checks = [
            (
                self.instructions_per_cycle > 0,
                "instructions_per_cycle must be > 0",
            ),
            (self.wall_ms_per_cycle > 0, "wall_ms_per_cycle must be > 0"),
            (
                self.memory_bytes >= 2 << 20,
                "memory_bytes must be at least 2 MiB",
            ),
            (self.hook_interval > 0, "hook_interval must be > 0"),
            (
                self.log_line_bytes >= 16,
                "log_line_bytes must be at least 16",
            ),
            (
                self.hfsm_path_bytes >= 16,
                "hfsm_path_bytes must be at least 16",
            ),
            (
                self.script_bytes >= 1024,
                "script_bytes must be at least 1024",
            ),
            (
                self.offences_to_disable > 0,
                "offences_to_disable must be > 0",
            ),
            (
                self.abandon_after_ms >= self.wall_ms_per_cycle,
                "abandon_after_ms must be at least wall_ms_per_cycle",
            ),
            (
                self.stuck_after_ms >= 100,
                "stuck_after_ms must be at least 100",
            ),
        ];
        match checks.iter().find(|(ok, _)| !ok) {
            Some((_, rule)) => Err(LimitsError(rule)),
            None => Ok(()),
        }
    }
}

/// A limit that breaks its rule (the rule, as the message).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct LimitsError(pub &'static str);

/// Instruction equivalents charged per byte a C function builds or moves
/// (one VM instruction costs about as much as copying 16 bytes).
pub const BYTES_PER_INSTRUCTION: u64 = 16;

/// Where the scripts are, as the script thread last said: read by the
/// control thread when the scripts are late.
#[derive(Debug, Default)]
pub struct ScriptProgress {
    /// The job being worked on (0: idle).
    pub job: AtomicU64,
    /// The script running, and the line the count hook last saw in it.
    pub script: Mutex<String>,
    pub line: AtomicU32,
    /// The thread was given up on: it drops its state when done.
    pub abandoned: AtomicBool,
    /// Stop the running scripts at once (the stuck guard fired): the
    /// count hook and every charge fail until the next cycle.
    pub abort: AtomicBool,
    /// The CPU clock of the thread that runs the scripts (a script
    /// thread sets it when it starts).
    pub cpu: std::sync::OnceLock<tc_base::thread_cpu::ThreadCpu>,
}

impl ScriptProgress {
    /// The script running and its line, as far as known.
    pub fn location(&self) -> (String, Option<u32>) {
        let script = self.script.lock().map(|s| s.clone()).unwrap_or_default();
        let line = self.line.load(Ordering::Relaxed);
        (script, (line > 0).then_some(line))
    }

    /// Ask the running scripts to stop (from any thread).
    pub fn request_abort(&self) {
        self.abort.store(true, Ordering::Release);
    }

    fn aborting(&self) -> bool {
        self.abort.load(Ordering::Acquire)
    }

    /// A script starts running.
    pub fn enter(&self, name: &str) {
        if let Ok(mut s) = self.script.lock() {
            s.clear();
            s.push_str(name);
        }
        self.line.store(0, Ordering::Relaxed);
    }
}

/// How long into a cycle's scripts the count hook starts to record the
/// running line for the watchdog (an overrun is tens of milliseconds).
const TRACK_LINE_AFTER: Duration = Duration::from_millis(1);
/// In simulated time (no deadline): the instructions after which the
/// hook records the line (only a stuck call is reported there, long
/// after).
const TRACK_LINE_AFTER_INSTRUCTIONS: u64 = 100_000;

/// The budget of the running cycle, kept in the Lua state's app data.
#[derive(Debug, Clone)]
pub struct CycleBudget {
    pub limits: LuaLimits,
    pub used: u64,
    pub deadline: Option<Instant>,
    /// The last cycle ran in real time (it had a deadline).
    pub realtime: bool,
    pub tripped: Option<ScriptErrorKind>,
    /// Told where the scripts are, when a watchdog listens.
    pub progress: Option<Arc<ScriptProgress>>,
}

impl CycleBudget {
    pub fn new(limits: LuaLimits) -> Self {
        Self {
            limits,
            used: 0,
            deadline: None,
            realtime: true,
            tripped: None,
            progress: None,
        }
    }

    /// Start a new cycle: full budget, Lua's share of wall time from now.
    pub fn reset(&mut self) {
        self.reset_until(Some(
            Instant::now() + Duration::from_millis(self.limits.wall_ms_per_cycle),
        ));
    }

    /// Start a new cycle with the given wall-time deadline (none: in
    /// simulated time, the deterministic budgets alone).
    pub fn reset_until(&mut self, deadline: Option<Instant>) {
        self.used = 0;
        self.tripped = None;
        self.deadline = deadline;
        self.realtime = deadline.is_some();
        if let Some(p) = &self.progress {
            p.abort.store(false, Ordering::Release);
        }
    }

    /// Count `n` instructions (or equivalents); returns the limit that is
    /// exceeded, if any.
    pub fn charge(&mut self, n: u64) -> Option<ScriptErrorKind> {
        if self.tripped.is_some() {
            return self.tripped;
        }
        self.charge_at_time(n, self.deadline.map(|_| Instant::now()))
    }

    /// [`CycleBudget::charge`] with the clock read by the caller (`None`
    /// when there is no deadline).
    fn charge_at_time(&mut self, n: u64, now: Option<Instant>) -> Option<ScriptErrorKind> {
        if self.tripped.is_some() {
            return self.tripped;
        }
        self.used = self.used.saturating_add(n);
        if self.progress.as_ref().is_some_and(|p| p.aborting()) {
            self.tripped = Some(ScriptErrorKind::Stuck);
        } else if self.used > self.limits.instructions_per_cycle {
            self.tripped = Some(ScriptErrorKind::Budget);
        } else if let (Some(d), Some(now)) = (self.deadline, now)
            && now > d
        {
            self.tripped = Some(ScriptErrorKind::WallTime);
        }
        self.tripped
    }

    /// Whether the scripts have run long enough in this cycle that the
    /// watchdog may need to say where they are: the line is looked up from
    /// then on only (a lookup costs more than the rest of the hook).
    fn tracks_line(&self, now: Option<Instant>) -> bool {
        match (self.deadline, now) {
            (Some(d), Some(now)) => {
                let budget = Duration::from_millis(self.limits.wall_ms_per_cycle);
                now + budget >= d + TRACK_LINE_AFTER
            }
            _ => self.used >= TRACK_LINE_AFTER_INSTRUCTIONS,
        }
    }

    /// The work Lua may still count before the count hook must run at
    /// once (none once a limit has tripped).
    pub fn work_left(&self) -> u64 {
        if self.tripped.is_some() {
            0
        } else {
            self.limits.instructions_per_cycle.saturating_sub(self.used)
        }
    }

    /// Would charging `n` more trip the instruction budget?
    pub fn would_exceed(&self, n: u64) -> bool {
        self.used.saturating_add(n) > self.limits.instructions_per_cycle
    }

    /// Mark the cycle as out of memory (a memory error was raised).
    pub fn trip_memory(&mut self) {
        if self.tripped.is_none() {
            self.tripped = Some(ScriptErrorKind::Memory);
        }
    }

    pub fn message(&self, kind: ScriptErrorKind) -> String {
        match kind {
            ScriptErrorKind::WallTime => format!(
                "script aborted: Lua's share of the cycle ({} ms) exceeded",
                self.limits.wall_ms_per_cycle
            ),
            ScriptErrorKind::Memory => format!(
                "script aborted: out of memory (the scripts' limit is {} MiB)",
                self.limits.memory_bytes >> 20
            ),
            ScriptErrorKind::Stuck => format!(
                "script stopped: it used over {} ms of CPU in one cycle (a call the budgets cannot price); this run is no longer reproducible",
                self.limits.stuck_after_ms
            ),
            _ => format!(
                "script aborted: instruction budget of {} per cycle exceeded (runaway loop?)",
                self.limits.instructions_per_cycle
            ),
        }
    }
}

/// Install the count hook on `lua` (and, with `lines`, the line events
/// of the debugger's line breakpoints). The budget lives in the app data.
pub fn install_hook(
    lua: &mlua::Lua,
    interval: u32,
    lines: Option<crate::lua::line_debug::LineHook>,
) -> mlua::Result<()> {
    let n = u64::from(interval);
    let mut triggers = mlua::HookTriggers::new().every_nth_instruction(interval);
    if lines.is_some() {
        triggers = triggers.every_line();
    }
    lua.set_hook(triggers, move |lua, debug| {
        if debug.event() == mlua::debug::DebugEvent::Line {
            if let Some(lines) = &lines {
                lines.on_line(lua, debug)?;
            }
            return Ok(mlua::VmState::Continue);
        }
        let verdict = lua.app_data_mut::<CycleBudget>().and_then(|mut b| {
            let now = b.deadline.map(|_| Instant::now());
            if let Some(p) = &b.progress
                && b.tracks_line(now)
            {
                let line = debug.current_line().unwrap_or(0);
                p.line
                    .store(u32::try_from(line).unwrap_or(0), Ordering::Relaxed);
            }
            // The work Lua counted since (see `work`) is part of the charge.
            let mut verdict = None;
            crate::lua::work::settle_with(lua, |done| {
                verdict = b
                    .charge_at_time(n.saturating_add(done), now)
                    .map(|k| b.message(k));
                b.work_left()
            });
            verdict
        });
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
    })
}

/// Charge `n` instruction equivalents from inside a library function: an
/// error naming the limit, located at the calling line, when the budget
/// trips.
pub fn charge(lua: &mlua::Lua, n: u64) -> mlua::Result<()> {
    charge_at(lua, n, 1)
}

/// [`charge`] for a function called through `level - 1` wrappers.
pub fn charge_at(lua: &mlua::Lua, n: u64, level: usize) -> mlua::Result<()> {
    let verdict = lua.app_data_mut::<CycleBudget>().and_then(|mut b| {
        let mut verdict = None;
        crate::lua::work::settle_with(lua, |done| {
            verdict = b.charge(n.saturating_add(done)).map(|k| b.message(k));
            b.work_left()
        });
        verdict
    });
    match verdict {
        Some(msg) => Err(crate::lua::chaos::error_at(lua, level, msg)),
        None => Ok(()),
    }
}

/// Add the work Lua counted so far to the cycle's budget: the limit that
/// has tripped, if one has. (A table function stopped by a spent budget
/// raises before the count hook could see it: this is how the host and
/// `pcall` know.)
pub fn settle(lua: &mlua::Lua) -> Option<ScriptErrorKind> {
    let mut b = lua.app_data_mut::<CycleBudget>()?;
    crate::lua::work::settle_with(lua, |done| {
        b.charge(done);
        b.work_left()
    });
    b.tripped
}

/// Start a cycle on `lua`: a full budget (with `deadline` in real time),
/// and Lua's count of work started again with the whole budget ahead.
pub fn begin(lua: &mlua::Lua, deadline: Option<Instant>) {
    if let Some(mut b) = lua.app_data_mut::<CycleBudget>() {
        b.reset_until(deadline);
        let left = b.work_left();
        crate::lua::work::settle_with(lua, |_| left);
    }
}

/// Run `f` — the host's own work on the state (compiling a script, an
/// expression of the debugger) — with a budget of its own: `work`
/// instruction equivalents, no wall-clock limit in simulated time (in real
/// time, `wall` if given). The cycle's budget is as it was afterwards:
/// what `f` cost is not the scripts', nor the other way round. The result
/// of `f`, and the limit that tripped in it, if one did.
pub fn with_own_budget<R>(
    lua: &mlua::Lua,
    work: u64,
    wall: Option<Duration>,
    f: impl FnOnce() -> R,
) -> (R, Option<ScriptErrorKind>) {
    // What the scripts did so far is theirs.
    let saved = lua.app_data_mut::<CycleBudget>().map(|mut b| {
        crate::lua::work::settle_with(lua, |done| {
            b.used = b.used.saturating_add(done);
            b.work_left()
        });
        let saved = (
            b.used,
            b.deadline,
            b.tripped,
            b.limits.instructions_per_cycle,
        );
        b.used = 0;
        b.limits.instructions_per_cycle = work;
        b.tripped = None;
        b.deadline = match wall {
            Some(w) if b.realtime => Some(Instant::now() + w),
            _ => None,
        };
        let left = b.work_left();
        crate::lua::work::settle_with(lua, |_| left);
        saved
    });
    let result = f();
    let tripped = lua.app_data_mut::<CycleBudget>().and_then(|mut b| {
        let mut tripped = b.tripped;
        crate::lua::work::settle_with(lua, |done| {
            b.used = b.used.saturating_add(done);
            if tripped.is_none() && b.used > b.limits.instructions_per_cycle {
                tripped = Some(ScriptErrorKind::Budget);
            }
            0
        });
        if let Some((used, deadline, was, instructions)) = saved {
            b.used = used;
            b.deadline = deadline;
            b.tripped = was;
            b.limits.instructions_per_cycle = instructions;
        }
        let left = b.work_left();
        crate::lua::work::settle_with(lua, |_| left);
        tripped
    });
    (result, tripped)
}

/// Charge for `bytes` built or moved by a C function, plus `items` steps.
pub fn charge_bytes(lua: &mlua::Lua, bytes: u64, items: u64) -> mlua::Result<()> {
    charge(lua, bytes / BYTES_PER_INSTRUCTION + items)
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
        b.trip_memory();
        assert_eq!(b.charge(0), Some(ScriptErrorKind::Memory));
    }

    #[test]
    fn a_passed_deadline_trips_as_wall_time() {
        let mut b = CycleBudget::new(LuaLimits::default());
        b.reset_until(Some(
            Instant::now()
                .checked_sub(Duration::from_millis(1))
                .unwrap(),
        ));
        assert_eq!(b.charge(1), Some(ScriptErrorKind::WallTime));
    }

    #[test]
    fn the_default_limits_fit_inside_the_memory_bound() {
        let l = LuaLimits::default();
        assert!(l.validate().is_ok());
        assert_eq!(l.lua_state_bytes() + l.host_buffer_bytes(), l.memory_bytes);
        assert!(
            l.wall_ms_per_cycle + l.grace_ms < 100,
            "the loop keeps its 10 Hz"
        );
        let bad = LuaLimits {
            abandon_after_ms: 1,
            ..l
        };
        assert!(bad.validate().is_err());
    }
}
