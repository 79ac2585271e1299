//! Line breakpoints and stepping inside the scripts.
//!
//! The debugger (on the control thread) and the Lua state (on the script
//! thread) share one [`LineDebug`]: the control thread sets the line
//! breakpoints and answers a pause with a [`Resume`]; the script thread's
//! hook pauses the script at a breakpoint's line or at the end of a step,
//! captures the call stack with its locals and upvalues, says so
//! ([`LineHook::notify`], which tells the waiting control thread), and
//! waits for the answer *inside the hook* — the script is stopped in the
//! middle of its cycle. The control thread meanwhile holds the body still
//! (zero walk, no kick) and, in a simulation, the world; the cycle ends
//! once the script is let go.
//!
//! The cost: the line hook is installed only while a line breakpoint is
//! set or a step is under way; without one the scripts run under the
//! count hook alone, exactly as without a debugger. With one, each line
//! the scripts run costs a lock and a compare (the control-cycle bench
//! has the figure). Time spent paused is not charged to the cycle's
//! budget: the wall-time deadline moves by the pause.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use mlua::Lua;
use mlua::debug::Debug;
use protocol::debug::{LineStep, StackFrame};

use crate::lua::limits::CycleBudget;

/// How to go on from a pause inside a script.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resume {
    /// Run on (to the next breakpoint, if any).
    Continue,
    /// Step inside the script.
    Step(LineStep),
}

/// Where a script paused, with its call stack.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePause {
    /// The script's name (`go2ball`) and the line about to run.
    pub script: String,
    pub line: u32,
    /// Stopped at a breakpoint (else at the end of a step).
    pub at_breakpoint: bool,
    /// Innermost first.
    pub stack: Vec<StackFrame>,
}

#[derive(Debug, Clone, Copy)]
struct Stepping {
    step: LineStep,
    /// The stack depth where the step started.
    depth: usize,
}

#[derive(Debug, Default)]
struct Inner {
    /// (script name, line).
    breaks: Vec<(String, u32)>,
    step: Option<Stepping>,
    paused: Option<LinePause>,
    resume: Option<Resume>,
    closed: bool,
}

/// Line breakpoints, the pause and its answer, shared by the control
/// thread and the script thread of one robot.
#[derive(Debug, Default)]
pub struct LineDebug {
    inner: Mutex<Inner>,
    wake: Condvar,
    /// The hook needs line events: a breakpoint is set or a step runs.
    wants_lines: AtomicBool,
}

/// How long a paused hook sleeps between looks at whether its robot is
/// gone.
const PAUSE_POLL: Duration = Duration::from_millis(200);

impl LineDebug {
    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Pause at these lines (script name, line); none clears them.
    pub fn set_breakpoints(&self, breaks: Vec<(String, u32)>) {
        let mut inner = self.lock();
        inner.breaks = breaks;
        self.wants_lines.store(
            !inner.breaks.is_empty() || inner.step.is_some(),
            Ordering::Release,
        );
    }

    /// Whether the hook needs line events.
    pub fn wants_lines(&self) -> bool {
        self.wants_lines.load(Ordering::Acquire)
    }

    /// Where the script is paused, if it is.
    pub fn paused(&self) -> Option<LinePause> {
        self.lock().paused.clone()
    }

    /// Answer a pause (nothing happens when none is waiting).
    pub fn resume(&self, how: Resume) {
        let mut inner = self.lock();
        if inner.paused.is_some() {
            inner.resume = Some(how);
            self.wake.notify_all();
        }
    }

    /// A cycle's scripts start: a step left over from the last cycle
    /// (its scripts ended before the step did) is over.
    pub fn begin_cycle(&self) {
        let mut inner = self.lock();
        if inner.step.take().is_some() {
            self.wants_lines
                .store(!inner.breaks.is_empty(), Ordering::Release);
        }
    }

    /// The robot is going: a paused script is let go with an error.
    pub fn close(&self) {
        let mut inner = self.lock();
        inner.closed = true;
        self.wake.notify_all();
    }

    /// The hook's part at a line event: pause here if a breakpoint or a
    /// step says so, and wait for the answer. An error ends the script
    /// (the robot is going).
    fn on_line(
        &self,
        lua: &Lua,
        debug: &Debug,
        notify: &(dyn Fn() + Send + Sync),
    ) -> mlua::Result<()> {
        let Some(line) = debug.current_line().and_then(|l| u32::try_from(l).ok()) else {
            return Ok(());
        };
        let (at_breakpoint, script, depth) = {
            let inner = self.lock();
            let maybe_break = inner.breaks.iter().any(|(_, l)| *l == line);
            if !maybe_break && inner.step.is_none() {
                return Ok(());
            }
            // Only the scripts' own files: not the sandbox's wrappers nor
            // the debugger's expressions.
            let Some(script) = script_of(debug) else {
                return Ok(());
            };
            let at_breakpoint =
                maybe_break && inner.breaks.iter().any(|(s, l)| *l == line && *s == script);
            let mut depth = None;
            let step_ends = match inner.step {
                None => false,
                Some(Stepping {
                    step: LineStep::Into,
                    ..
                }) => true,
                Some(Stepping {
                    step: LineStep::Over,
                    depth: d,
                }) => *depth.insert(stack_depth(lua)) <= d,
                Some(Stepping {
                    step: LineStep::Out,
                    depth: d,
                }) => *depth.insert(stack_depth(lua)) < d,
            };
            if !at_breakpoint && !step_ends {
                return Ok(());
            }
            (at_breakpoint, script, depth)
        };
        let depth = depth.unwrap_or_else(|| stack_depth(lua));
        let pause = LinePause {
            script,
            line,
            at_breakpoint,
            stack: crate::lua::frames::capture(lua),
        };
        let since = Instant::now();
        let answer = self.wait(pause, notify);
        // The pause is not the script's time.
        if let Some(mut b) = lua.app_data_mut::<CycleBudget>()
            && let Some(d) = &mut b.deadline
        {
            *d += since.elapsed();
        }
        match answer {
            Some(Resume::Continue) => Ok(()),
            Some(Resume::Step(step)) => {
                let mut inner = self.lock();
                inner.step = Some(Stepping { step, depth });
                self.wants_lines.store(true, Ordering::Release);
                Ok(())
            }
            None => Err(mlua::Error::runtime(
                "the robot's debugger went away while this script was paused",
            )),
        }
    }

    /// Publish `pause`, tell the control thread and wait for its answer
    /// (None: the robot is going).
    fn wait(&self, pause: LinePause, notify: &(dyn Fn() + Send + Sync)) -> Option<Resume> {
        {
            let mut inner = self.lock();
            inner.step = None;
            inner.resume = None;
            inner.paused = Some(pause);
        }
        notify();
        let mut inner = self.lock();
        loop {
            if inner.closed {
                inner.paused = None;
                return None;
            }
            if let Some(r) = inner.resume.take() {
                inner.paused = None;
                return Some(r);
            }
            inner = self
                .wake
                .wait_timeout(inner, PAUSE_POLL)
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .0;
        }
    }
}

/// The script a running function belongs to: its chunk is `@NAME.lua`.
fn script_of(debug: &Debug) -> Option<String> {
    let source = debug.source();
    let name = source.source.as_deref()?.strip_prefix('@')?;
    Some(name.strip_suffix(".lua").unwrap_or(name).to_owned())
}

/// How many frames the running coroutine has.
fn stack_depth(lua: &Lua) -> usize {
    let mut depth = 0;
    while lua.inspect_stack(depth, |_| ()).is_some() {
        depth += 1;
    }
    depth
}

/// What the combined hook needs for line events: the shared state and
/// how to tell the control thread that the script paused.
#[derive(Clone)]
pub struct LineHook {
    pub debug: Arc<LineDebug>,
    pub notify: Arc<dyn Fn() + Send + Sync>,
}

impl LineHook {
    pub(crate) fn on_line(&self, lua: &Lua, debug: &Debug) -> mlua::Result<()> {
        self.debug.on_line(lua, debug, self.notify.as_ref())
    }
}

impl std::fmt::Debug for LineHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LineHook")
            .field("debug", &self.debug)
            .finish_non_exhaustive()
    }
}
