//! The guarantee that no script stalls, starves or kills the control loop.
//!
//! A robot's Lua state ([`LuaHost`]) lives on a script thread of its own.
//! Each cycle the control thread sends it the cycle's inputs and waits for
//! the scripts' outputs at most Lua's share of the cycle
//! ([`LuaLimits::wall_ms_per_cycle`], plus [`LuaLimits::grace_ms`] for a
//! thread that was not scheduled in time). Whatever a script does —
//! loop, backtrack, allocate, run C code for seconds — the control loop
//! goes on: a cycle without the scripts' answer stops the robot (zero
//! walk, no kick) and reports the script and line that was running.
//!
//! Offences (a tripped limit, or an overrun) are counted per script: after
//! [`LuaLimits::offences_to_disable`] within the window, the script is
//! disabled until a new version of it arrives, the Lua state is replaced
//! by a fresh one (whatever the offender left behind is gone; the
//! persistent globals stay), and the robot's fallback behavior stands in
//! for it. A script thread that does not come back within
//! [`LuaLimits::abandon_after_ms`] is abandoned: its state is dropped when
//! it finally returns, and a fresh state on a new thread takes over. At
//! most one abandoned thread is kept waiting; while it still runs, no
//! second one is abandoned and the robot stands — so the memory of the
//! scripts is bounded by twice [`LuaLimits::memory_bytes`].
//!
//! A harness whose world waits for its robots (a simulated match nobody
//! debugs, a tournament) may run the scripts on the calling thread
//! instead ([`ThinkOn::CallingThread`]): two thread crossings a cycle
//! saved, the same limits. See [`ThinkOn`] for what that gives up.
//!
//! All of the above is real time ([`Pacing::RealTime`]). In simulated
//! time ([`Pacing::Simulated`]) the wall clock decides nothing: the
//! control thread waits for the scripts however long the machine takes
//! to run them (the deterministic budgets bound what they may do), and
//! only a cycle whose script thread has *worked* — CPU time, which a
//! loaded machine or a stopped process does not inflate —
//! [`LuaLimits::stuck_after_ms`] is stuck: its scripts are asked to stop
//! ([`ScriptProgress::request_abort`]), the thread is abandoned if they
//! do not, and the robot keeps a [`StuckReport`], so the run can say it is
//! no longer reproducible.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::lua::globals::SharedGlobals;
use crate::lua::limits::{LuaLimits, Pacing, ScriptProgress};
use crate::lua::line_debug::{LineDebug, LineHook, LinePause, Resume};
use crate::lua::{HostError, LuaHost, ScriptError, ScriptErrorKind, ScriptEvent, ScriptStore};
use crate::think::{Push, PushOutcome, ThinkJob, Thought, think};

use mailbox::{Nothing, Receiver, Sender, mailbox};

enum Request {
    Think(u64, Box<LuaHost>, Box<ThinkJob>),
    /// Drop this state (if any) and build a fresh one.
    Build(Option<Box<LuaHost>>, Box<Recipe>),
}

enum Reply {
    Thought(u64, Box<LuaHost>, Box<Thought>),
    /// The job's script paused at a line (the debugger's); the host stays
    /// on the script thread until the pause is answered.
    Paused(u64),
    /// A fresh state, with what went wrong reading the terms file.
    Built(Result<(Box<LuaHost>, Option<ScriptError>), String>),
}

/// What a fresh Lua state is made of.
struct Recipe {
    store: ScriptStore,
    limits: LuaLimits,
    globals: SharedGlobals,
    disabled: BTreeMap<String, String>,
    lines: Arc<LineDebug>,
}

fn build(
    recipe: Recipe,
    progress: &Arc<ScriptProgress>,
    notify: &Arc<dyn Fn() + Send + Sync>,
) -> Result<(Box<LuaHost>, Option<ScriptError>), String> {
    let mut host = LuaHost::with_globals(recipe.store, recipe.limits, recipe.globals)
        .map_err(|e| e.to_string())?;
    host.set_progress(Arc::clone(progress));
    host.set_line_debug(LineHook {
        debug: recipe.lines,
        notify: Arc::clone(notify),
    });
    host.set_disabled(recipe.disabled);
    // A broken terms file: the built-in terms stay, and it is said.
    let terms = host.load_terms_file().err();
    Ok((Box::new(host), terms))
}

/// A script thread.
struct Worker {
    requests: Sender<Request>,
    replies: Receiver<Reply>,
    progress: Arc<ScriptProgress>,
    thread: JoinHandle<()>,
}

/// Script threads get a large stack: Lua's C recursion and the pattern
/// matcher's run on it. A thread that runs scripts itself
/// ([`ThinkOn::CallingThread`]) must have as much.
pub const STACK_BYTES: usize = 16 << 20;

/// Where a robot's scripts run each cycle.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ThinkOn {
    /// On the robot's own script thread: the control loop waits for them
    /// at most Lua's share of the cycle and goes on without them, even
    /// while a script is stuck where no hook reaches it. A robot, the
    /// studio's simulated robots, a match a studio can attach to.
    #[default]
    ScriptThread,
    /// On the thread that runs the cycle, which must have a stack of
    /// [`STACK_BYTES`]. For a harness whose world waits for its robots
    /// anyway: a simulated match without studio links, a tournament. The
    /// limits are the same — the count hook stops a script at its
    /// budgets, and offences disable it as before — and so are the
    /// results. What is given up is abandoning the thread: a C function
    /// that never returned would hold the harness's thread (none of the
    /// sandbox's does: the costly ones are charged before they run, Lua
    /// counts the work of the others as it goes, patterns run on a
    /// budgeted matcher); a match watches its thinking threads' CPU time
    /// and asks a stuck robot's scripts to stop, and gives the match up as
    /// void if they do not. While the debugger wants line events, the
    /// scripts run on the script thread, so a breakpoint still pauses
    /// them.
    CallingThread,
}

/// How long the control thread polls for the scripts' answer before it
/// sleeps on the channel, and how long a script thread polls for the next
/// job after answering. A normal think takes tens of microseconds: waking
/// a sleeping thread costs about as much, so both sides poll first — but
/// only while there are fewer script threads than cores (one robot on a
/// two-core machine) and the machine is not busy with other work. With
/// more (a match, the studio's simulated robots, a build running beside)
/// polling threads would take the cores from the ones doing the work.
/// The control thread also wakes a sleeping script thread at the start
/// of a cycle ([`Watchdog::prepare`]), so that the wake-up overlaps the
/// work before the job.
const CONTROL_POLL: Duration = Duration::from_millis(1);
const WORKER_POLL: Duration = Duration::from_micros(300);

/// Script threads alive in this process.
static LIVE_WORKERS: AtomicUsize = AtomicUsize::new(0);

fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get))
}

/// Whether waiting threads should spin: only while there are fewer
/// script threads than cores and the machine is not busy with other work.
fn may_poll() -> bool {
    LIVE_WORKERS.load(Ordering::Relaxed) < cores() && !load::busy()
}

/// How busy the machine is, sampled at most every [`load::EVERY`].
mod load {
    use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
    use std::time::{Duration, Instant};

    pub const EVERY: Duration = Duration::from_millis(100);

    static BUSY: AtomicBool = AtomicBool::new(false);
    static NEXT_NS: AtomicU64 = AtomicU64::new(0);

    fn nanos() -> u64 {
        static EPOCH: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
        let epoch = *EPOCH.get_or_init(Instant::now);
        u64::try_from(epoch.elapsed().as_nanos()).unwrap_or(u64::MAX)
    }

    /// More threads wanted to run than there are cores at the last
    /// sample. A spinning thread then takes a core from one that has work
    /// — on a loaded machine perhaps the very one it waits for.
    pub fn busy() -> bool {
        BUSY.load(Ordering::Relaxed)
    }

    /// Sample the load if it is due (a script thread does it after it
    /// answered, off the cycle's critical path; reading costs µs).
    pub fn sample(cores: usize) {
        let now = nanos();
        let next = NEXT_NS.load(Ordering::Relaxed);
        if now < next
            || NEXT_NS
                .compare_exchange(
                    next,
                    now + EVERY.as_nanos() as u64,
                    Ordering::Relaxed,
                    Ordering::Relaxed,
                )
                .is_err()
        {
            return;
        }
        let runnable = std::fs::read_to_string("/proc/loadavg")
            .ok()
            .and_then(|s| runnable(&s));
        BUSY.store(runnable.is_some_and(|r| r > cores), Ordering::Relaxed);
    }

    /// The runnable threads in `/proc/loadavg` ("0.52 0.58 0.59 3/467 12345").
    pub fn runnable(loadavg: &str) -> Option<usize> {
        loadavg
            .split_whitespace()
            .nth(3)?
            .split('/')
            .next()?
            .parse()
            .ok()
    }

    #[cfg(test)]
    mod tests {
        #[test]
        fn the_runnable_count_is_read_from_loadavg() {
            assert_eq!(super::runnable("0.52 0.58 0.59 3/467 12345\n"), Some(3));
            assert_eq!(super::runnable("0.52 0.58 0.59"), None);
            assert_eq!(super::runnable("a b c x/y"), None);
        }
    }
}

/// Counts a script thread as alive for as long as it is held.
struct Alive;

impl Alive {
    fn new() -> Self {
        LIVE_WORKERS.fetch_add(1, Ordering::Relaxed);
        Alive
    }
}

impl Drop for Alive {
    fn drop(&mut self) {
        LIVE_WORKERS.fetch_sub(1, Ordering::Relaxed);
    }
}

/// How long to spin for a value before sleeping: `poll` when polling
/// pays, else not at all.
fn spin(poll: Duration) -> Duration {
    if may_poll() { poll } else { Duration::ZERO }
}

impl Worker {
    fn start(robot: u32) -> std::io::Result<Worker> {
        let (requests, rx) = mailbox::<Request>();
        let (tx, replies) = mailbox::<Reply>();
        let tx = Arc::new(tx);
        let progress = Arc::new(ScriptProgress::default());
        let p = Arc::clone(&progress);
        // How a script paused at a line tells the control thread (which
        // waits for this job's reply): the host keeps this, the thread
        // owns the sender.
        let notify: Arc<dyn Fn() + Send + Sync> = {
            let tx = Arc::downgrade(&tx);
            let p = Arc::clone(&progress);
            Arc::new(move || {
                if let Some(tx) = tx.upgrade() {
                    let _ = tx.send(Reply::Paused(p.job.load(Ordering::Acquire)));
                }
            })
        };
        let thread = std::thread::Builder::new()
            .name(format!("robot-{robot}-lua"))
            .stack_size(STACK_BYTES)
            .spawn(move || {
                let _alive = Alive::new();
                let _ = p.cpu.set(tc_base::thread_cpu::ThreadCpu::current());
                loop {
                    let request = match rx.receive(spin(WORKER_POLL), None) {
                        Ok(r) => r,
                        // The job follows: spin for it.
                        Err(Nothing::Nudged) => continue,
                        Err(_) => return,
                    };
                    let reply = match request {
                        Request::Think(id, mut host, job) => {
                            p.job.store(id, Ordering::Release);
                            let thought = think(&mut host, *job);
                            p.job.store(0, Ordering::Release);
                            Reply::Thought(id, host, Box::new(thought))
                        }
                        Request::Build(old, recipe) => {
                            drop(old);
                            Reply::Built(build(*recipe, &p, &notify))
                        }
                    };
                    if p.abandoned.load(Ordering::Acquire) {
                        return; // the state goes with this thread
                    }
                    if tx.send(reply).is_err() {
                        return;
                    }
                    if LIVE_WORKERS.load(Ordering::Relaxed) < cores() {
                        load::sample(cores());
                    }
                }
            })?;
        Ok(Worker {
            requests,
            replies,
            progress,
            thread,
        })
    }
}

/// The host is out on the script thread past its cycle.
#[derive(Debug, Clone)]
struct Away {
    since: Instant,
    script: String,
    line: Option<u32>,
}

/// A cycle whose scripts the stuck guard stopped (simulated time): from
/// then on the run is not a function of its inputs alone.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StuckReport {
    /// The script that was running, and its line when known.
    pub script: String,
    pub line: Option<u32>,
    /// Robot time of the cycle, ms.
    pub t_ms: u64,
    /// What the guard measured: CPU time (or, where it cannot be read,
    /// wall time) of the cycle's scripts, ms.
    pub used_ms: u64,
    /// What became of the scripts: stopped at the next hook, or their
    /// thread abandoned.
    pub outcome: String,
}

/// Stuck reports kept (a run that is not reproducible says so with the
/// first ones).
const MAX_STUCK_REPORTS: usize = 16;

/// Script threads given up on and still running, at most: each holds a
/// Lua state of at most [`LuaLimits::lua_state_bytes`] until its call
/// returns (asked to stop, it does at its next hook).
pub const MAX_LOST_THREADS: usize = 4;

/// What the watchdog counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WatchdogStats {
    /// Cycles the control loop went on without the scripts' answer.
    pub overruns: u64,
    /// Of those, cycles the script thread had not even started (not
    /// scheduled in time: not the script's fault).
    pub late_starts: u64,
    /// Script threads given up on.
    pub abandoned: u64,
    /// Fresh Lua states built after the first.
    pub fresh_states: u64,
    /// Scripts disabled.
    pub disabled: u64,
    /// Cycles whose scripts ran on the calling thread
    /// ([`ThinkOn::CallingThread`]).
    #[serde(default)]
    pub calling_thread_cycles: u64,
    /// Cycles whose scripts the stuck guard stopped (simulated time).
    #[serde(default)]
    pub stuck: u64,
}

/// A disabled script.
#[derive(Debug, Clone, PartialEq)]
pub struct Disabled {
    pub reason: String,
}

/// A robot's Lua state behind the watchdog.
pub struct Watchdog {
    limits: LuaLimits,
    robot: u32,
    /// The state, when it is home (between cycles).
    host: Option<Box<LuaHost>>,
    worker: Worker,
    away: Option<Away>,
    /// A fresh state is being built.
    building: bool,
    /// A script was disabled while the state was away: replace the state
    /// as soon as it is back.
    rebuild_due: bool,
    /// Script threads given up on, still running (at most
    /// [`MAX_LOST_THREADS`]).
    lost: Vec<Worker>,
    /// How to make a fresh store (the files are the same).
    store_template: ScriptStore,
    globals: SharedGlobals,
    next_job: u64,
    offences: BTreeMap<String, Vec<u64>>,
    disabled: BTreeMap<String, Disabled>,
    /// Errors the late scripts reported when they came back.
    late_errors: Vec<ScriptError>,
    /// The debugger's line breakpoints, shared with every Lua state.
    lines: Arc<LineDebug>,
    /// The job whose script is paused at a line (its host is away).
    paused: Option<u64>,
    think_on: ThinkOn,
    pacing: Pacing,
    stuck: Vec<StuckReport>,
    /// Studios' pushes waiting for the next job (they are compiled where
    /// the scripts run, never on the control thread), those out with a
    /// job, and what became of them.
    pushes: Vec<Push>,
    in_flight: Vec<(u64, String)>,
    pushed: Vec<PushOutcome>,
    pub stats: WatchdogStats,
}

/// What the scripts of a cycle came to (the common case, `Done`, is not
/// boxed: it is moved once per cycle).
#[derive(Debug)]
#[allow(clippy::large_enum_variant)]
pub enum Thinking {
    Done(Thought),
    /// Paused at a line ([`Watchdog::line_pause`] says where): the cycle
    /// goes on with [`Watchdog::resume`].
    Paused,
}

impl Watchdog {
    /// Build the first Lua state (on its script thread) over `store`.
    pub fn new(store: ScriptStore, limits: LuaLimits, robot: u32) -> Result<Self, HostError> {
        let template = store.template();
        let worker = Worker::start(robot).map_err(|e| {
            HostError::Lua(mlua::Error::runtime(format!(
                "cannot start the script thread: {e}"
            )))
        })?;
        let globals = LuaHost::new_globals(&limits);
        let lines = Arc::new(LineDebug::default());
        let recipe = Recipe {
            store,
            limits,
            globals: Arc::clone(&globals),
            disabled: BTreeMap::new(),
            lines: Arc::clone(&lines),
        };
        worker
            .requests
            .send(Request::Build(None, Box::new(recipe)))
            .map_err(|_| HostError::Lua(mlua::Error::runtime("the script thread died")))?;
        let (host, terms_error) = match worker.replies.receive(Duration::ZERO, None) {
            Ok(Reply::Built(Ok(built))) => built,
            Ok(Reply::Built(Err(e))) => return Err(HostError::Lua(mlua::Error::runtime(e))),
            _ => {
                return Err(HostError::Lua(mlua::Error::runtime(
                    "the script thread died",
                )));
            }
        };
        Ok(Self {
            limits,
            robot,
            host: Some(host),
            worker,
            away: None,
            building: false,
            rebuild_due: false,
            lost: Vec::new(),
            store_template: template,
            globals,
            next_job: 1,
            offences: BTreeMap::new(),
            disabled: BTreeMap::new(),
            late_errors: terms_error.into_iter().collect(),
            lines,
            paused: None,
            think_on: ThinkOn::default(),
            pacing: Pacing::default(),
            stuck: Vec::new(),
            pushes: Vec::new(),
            in_flight: Vec::new(),
            pushed: Vec::new(),
            stats: WatchdogStats::default(),
        })
    }

    pub fn limits(&self) -> LuaLimits {
        self.limits
    }

    /// Where the scripts run from the next cycle on.
    pub fn set_think_on(&mut self, on: ThinkOn) {
        self.think_on = on;
    }

    pub fn think_on(&self) -> ThinkOn {
        self.think_on
    }

    /// Put `push` in place with the next job the scripts get (a cycle's,
    /// or [`Watchdog::apply_pushes`]): on the thread that runs them, under
    /// the compiler's own budget.
    pub fn queue_push(&mut self, push: Push) {
        self.pushes.push(push);
    }

    /// Pushes queued or out with a job, not yet answered.
    pub fn pushes_pending(&self) -> bool {
        !self.pushes.is_empty() || !self.in_flight.is_empty()
    }

    /// What became of pushes since the last call.
    pub fn take_pushed(&mut self) -> Vec<PushOutcome> {
        std::mem::take(&mut self.pushed)
    }

    /// Put the queued pushes in place now, without running a cycle (a
    /// robot the debugger holds): a job of its own on the script thread,
    /// waited for as a cycle is.
    pub fn apply_pushes(&mut self, now_ms: u64) {
        if self.pushes.is_empty() || self.host.is_none() || self.paused.is_some() {
            return;
        }
        let job = ThinkJob {
            inputs: crate::lua::chaos::ChaosInputs::default(),
            behavior: String::new(),
            high_level: None,
            hbm: crate::hbm::HbmConfig::default(),
            fallback: None,
            deadline: None,
            exprs: Arc::from(Vec::new()),
            eval_only: true,
            tape: false,
            pushes: Vec::new(),
        };
        let _ = self.think(job, now_ms);
    }

    /// Collect what the script thread sent back meanwhile (a late cycle's
    /// answer, a fresh state): for a robot that runs no cycle.
    pub fn poll(&mut self, now_ms: u64) {
        self.collect(Instant::now(), now_ms);
    }

    /// The outcomes of a job's pushes are home: a script that was
    /// disabled runs again from its new version, a project is known to
    /// the states to come.
    fn pushes_home(&mut self, thought: &mut Thought) {
        self.in_flight.clear();
        for outcome in std::mem::take(&mut thought.pushed) {
            if let Ok((_, path)) = &outcome.result {
                if let Some(path) = path {
                    self.store_template
                        .register_external(&outcome.name, path.clone());
                }
                self.lift(&outcome.name);
            }
            self.pushed.push(outcome);
        }
    }

    /// A job's pushes are lost with its thread.
    fn pushes_lost(&mut self) {
        for (id, name) in std::mem::take(&mut self.in_flight) {
            self.pushed.push(PushOutcome {
                id,
                name: name.clone(),
                result: Err(ScriptError::new(
                    ScriptErrorKind::Overrun,
                    &name,
                    None,
                    "the robot's script thread hung while putting it in place and was replaced; push again",
                )),
            });
        }
    }

    /// Real time or simulated time, from the next cycle on.
    pub fn set_pacing(&mut self, pacing: Pacing) {
        self.pacing = pacing;
    }

    pub fn pacing(&self) -> Pacing {
        self.pacing
    }

    /// The cycles the stuck guard stopped (the first
    /// [`MAX_STUCK_REPORTS`]; `stats.stuck` counts them all). None at
    /// all: in simulated time, the run was decided by its inputs alone.
    pub fn stuck_reports(&self) -> &[StuckReport] {
        &self.stuck
    }

    /// Where the scripts of the current state say they are: a harness
    /// that runs them on its own thread ([`ThinkOn::CallingThread`])
    /// stops them with [`ScriptProgress::request_abort`] when that thread
    /// is stuck.
    pub fn progress(&self) -> Arc<ScriptProgress> {
        Arc::clone(&self.worker.progress)
    }

    /// Whether this cycle's scripts run on the calling thread.
    fn here(&self) -> bool {
        self.think_on == ThinkOn::CallingThread && !self.lines.wants_lines()
    }

    /// The Lua state, when it is home (not out on a late cycle or being
    /// built).
    pub fn host(&self) -> Option<&LuaHost> {
        self.host.as_deref()
    }

    pub fn host_mut(&mut self) -> Option<&mut LuaHost> {
        self.host.as_deref_mut()
    }

    /// `name` is the project file `path` (for the Lua states to come).
    pub fn register_external(&mut self, name: &str, path: std::path::PathBuf) {
        self.store_template.register_external(name, path);
    }

    /// Where the script `name` is read from.
    pub fn path_of(&self, name: &str) -> std::path::PathBuf {
        self.store_template.path_of(name)
    }

    /// The robot's persistent globals (they outlive every Lua state).
    pub fn globals(&self) -> &SharedGlobals {
        &self.globals
    }

    /// Scripts disabled now.
    pub fn disabled(&self) -> &BTreeMap<String, Disabled> {
        &self.disabled
    }

    /// A new version of `name` is in place: it may run again.
    pub fn lift(&mut self, name: &str) {
        self.offences.remove(name);
        if self.disabled.remove(name).is_some() {
            self.share_disabled();
        }
    }

    fn share_disabled(&mut self) {
        let list = self.disabled_list();
        if let Some(h) = &mut self.host {
            h.set_disabled(list);
        }
    }

    fn disabled_list(&self) -> BTreeMap<String, String> {
        self.disabled
            .iter()
            .map(|(k, d)| (k.clone(), d.reason.clone()))
            .collect()
    }

    /// Take the host back if it returned, give up on it if it is gone too
    /// long, collect a fresh state.
    fn collect(&mut self, now: Instant, now_ms: u64) {
        self.lost.retain(|w| !w.thread.is_finished());
        while let Ok(reply) = self.worker.replies.try_recv() {
            self.take_reply(reply, now_ms);
        }
        let Some(away) = self.away.clone() else {
            return;
        };
        if now.duration_since(away.since) < Duration::from_millis(self.limits.abandon_after_ms) {
            return;
        }
        let reason = format!(
            "its script thread hung ({}) and was abandoned after {} ms",
            describe(&away.script, away.line),
            self.limits.abandon_after_ms
        );
        self.abandon(&away.script, reason);
    }

    /// Give up on the script thread (its state out on a late cycle); a
    /// fresh state on a new one takes over. The abandoned thread is asked
    /// to stop, and ends at its next hook; at most [`MAX_LOST_THREADS`]
    /// are kept waiting (the memory bound): beyond that the robot stands
    /// until one ends. False when it could not be abandoned now.
    fn abandon(&mut self, script: &str, reason: String) -> bool {
        self.lost.retain(|w| !w.thread.is_finished());
        if self.lost.len() >= MAX_LOST_THREADS {
            return false;
        }
        let Ok(fresh) = Worker::start(self.robot) else {
            return false;
        };
        let old = std::mem::replace(&mut self.worker, fresh);
        old.progress.abandoned.store(true, Ordering::Release);
        old.progress.request_abort();
        self.lost.push(old);
        self.pushes_lost();
        self.stats.abandoned += 1;
        self.away = None;
        self.disable(script, reason);
        self.rebuild_due = false;
        self.rebuild(None);
        true
    }

    /// A reply of the script thread outside a cycle's wait.
    fn take_reply(&mut self, reply: Reply, now_ms: u64) {
        match reply {
            Reply::Thought(_, host, mut thought) => {
                // A late cycle's answer: its outputs are stale, its
                // errors (and its pushes' outcomes) are news.
                self.host = Some(host);
                self.away = None;
                self.pushes_home(&mut thought);
                let errors: Vec<ScriptError> = thought.pass.errors;
                if self.account(&errors, &thought.events, now_ms)
                    || std::mem::take(&mut self.rebuild_due)
                {
                    let old = self.host.take();
                    self.rebuild(old);
                }
                self.late_errors.extend(errors);
            }
            Reply::Paused(_) => {
                // A script paused after its cycle was given up on: its
                // outputs are stale, let it run out.
                self.lines.resume(Resume::Continue);
            }
            Reply::Built(Ok((host, terms_error))) => {
                self.host = Some(host);
                self.building = false;
                self.share_disabled();
                self.late_errors.extend(terms_error);
            }
            Reply::Built(Err(e)) => {
                self.building = false;
                self.late_errors.push(ScriptError::new(
                    ScriptErrorKind::Runtime,
                    "lua",
                    None,
                    format!("cannot build a fresh Lua state: {e}"),
                ));
            }
        }
    }

    /// Ask for a fresh state (dropping `old`, if given, on the script
    /// thread).
    fn rebuild(&mut self, old: Option<Box<LuaHost>>) {
        let store = match self.store_template.fresh() {
            Ok(s) => s,
            Err(e) => {
                self.late_errors.push(ScriptError::new(
                    ScriptErrorKind::Io,
                    "lua",
                    None,
                    format!("cannot watch the behaviors for a fresh Lua state: {e}"),
                ));
                return;
            }
        };
        let recipe = Recipe {
            store,
            limits: self.limits,
            globals: Arc::clone(&self.globals),
            disabled: self.disabled_list(),
            lines: Arc::clone(&self.lines),
        };
        if self
            .worker
            .requests
            .send(Request::Build(old, Box::new(recipe)))
            .is_ok()
        {
            self.building = true;
            self.stats.fresh_states += 1;
        }
    }

    fn disable(&mut self, script: &str, reason: String) {
        // The debugger's expressions are no script to disable (the
        // debugger drops a condition that runs out of its budget).
        if script.is_empty()
            || script == crate::lua::eval::EXPRESSIONS
            || self.disabled.contains_key(script)
        {
            return;
        }
        self.disabled.insert(script.to_owned(), Disabled { reason });
        self.stats.disabled += 1;
    }

    /// Count the offences among `errors`; new versions lift a disabling.
    /// Returns true when a script was disabled (a fresh state is due).
    fn account(&mut self, errors: &[ScriptError], events: &[ScriptEvent], now_ms: u64) -> bool {
        for e in events {
            if let ScriptEvent::Replaced { name, .. } = e {
                self.lift(name);
            }
        }
        let mut newly = false;
        for e in errors.iter().filter(|e| e.kind.is_offence()) {
            let window = self.limits.offence_window_ms;
            let times = self.offences.entry(e.behavior.clone()).or_default();
            times.retain(|&t| t + window > now_ms);
            times.push(now_ms);
            if times.len() >= self.limits.offences_to_disable as usize
                && !self.disabled.contains_key(&e.behavior)
            {
                let reason = format!(
                    "disabled after {} offences in {} s (last: {e}); push or save a new version to run it again",
                    times.len(),
                    window / 1000
                );
                self.disable(&e.behavior.clone(), reason);
                newly = true;
            }
        }
        newly
    }

    /// A cycle is starting: wake the script thread now if it sleeps, so
    /// that it is spinning when the job comes (waking a thread costs more
    /// than the work before the job). Only while polling pays.
    pub fn prepare(&self) {
        if self.host.is_some() && !self.here() && may_poll() {
            self.worker.requests.nudge();
        }
    }

    /// Pause the scripts at these lines (script name, line).
    pub fn set_line_breakpoints(&self, lines: Vec<(String, u32)>) {
        self.lines.set_breakpoints(lines);
    }

    /// Where the scripts are paused, if they are.
    pub fn line_pause(&self) -> Option<LinePause> {
        self.paused.and_then(|_| self.lines.paused())
    }

    /// Run the scripts of one cycle, waiting for them at most Lua's share
    /// of the cycle; a pause at a line is let go at once (for callers that
    /// cannot hold a cycle: see [`Watchdog::think_or_pause`]).
    pub fn think(&mut self, job: ThinkJob, now_ms: u64) -> Thought {
        let mut outcome = self.think_or_pause(job, now_ms);
        loop {
            match outcome {
                Thinking::Done(t) => return t,
                Thinking::Paused => outcome = self.resume(Resume::Continue, now_ms),
            }
        }
    }

    /// Run the scripts of one cycle, waiting for them at most Lua's share
    /// of the cycle (plus the grace): their thought, or the news that
    /// they paused at a line breakpoint. Always returns within that time.
    pub fn think_or_pause(&mut self, mut job: ThinkJob, now_ms: u64) -> Thinking {
        let start = Instant::now();
        let wait_until =
            start + Duration::from_millis(self.limits.wall_ms_per_cycle + self.limits.grace_ms);
        self.collect(start, now_ms);
        // A fresh state takes milliseconds: wait for it rather than stand
        // a cycle — in real time at most Lua's share, in simulated time
        // until it is there (however long a busy machine takes to build
        // it: standing would make the run depend on the machine).
        let until = match self.pacing {
            Pacing::RealTime => Some(wait_until),
            Pacing::Simulated => None,
        };
        while self.host.is_none() && self.building {
            match self.worker.replies.receive(Duration::ZERO, until) {
                Ok(reply) => self.take_reply(reply, now_ms),
                Err(Nothing::Nudged) => {}
                Err(_) => break,
            }
        }
        let Some(host) = self.host.take() else {
            return Thinking::Done(self.without_lua(now_ms));
        };
        job.deadline = match self.pacing {
            Pacing::RealTime => Some(start + Duration::from_millis(self.limits.wall_ms_per_cycle)),
            Pacing::Simulated => None,
        };
        job.pushes = std::mem::take(&mut self.pushes);
        self.in_flight = job.pushes.iter().map(|p| (p.id, p.name.clone())).collect();
        if self.here() {
            return Thinking::Done(self.think_here(host, job, now_ms));
        }
        let id = self.next_job;
        self.next_job += 1;
        if let Err(Request::Think(_, host, job)) =
            self.worker
                .requests
                .send(Request::Think(id, host, Box::new(job)))
        {
            self.host = Some(host);
            self.pushes = job.pushes;
            self.in_flight.clear();
            return Thinking::Done(self.without_lua(now_ms));
        }
        self.await_thought(id, start, now_ms)
    }

    /// Let the paused script go on (`how`) and wait for the rest of its
    /// cycle as [`Watchdog::think_or_pause`] does.
    pub fn resume(&mut self, how: Resume, now_ms: u64) -> Thinking {
        let Some(id) = self.paused.take() else {
            return Thinking::Done(self.without_lua(now_ms));
        };
        self.lines.resume(how);
        self.await_thought(id, Instant::now(), now_ms)
    }

    /// Wait for job `id`'s answer, from `start` at most Lua's share of
    /// the cycle and the grace (in simulated time: until it comes, or the
    /// stuck guard fires).
    fn await_thought(&mut self, id: u64, start: Instant, now_ms: u64) -> Thinking {
        if self.pacing == Pacing::Simulated {
            return self.await_simulated(id, start, now_ms);
        }
        let wait_until =
            start + Duration::from_millis(self.limits.wall_ms_per_cycle + self.limits.grace_ms);
        loop {
            match self
                .worker
                .replies
                .receive(spin(CONTROL_POLL), Some(wait_until))
            {
                Ok(Reply::Thought(got, host, thought)) => {
                    self.host = Some(host);
                    if got != id {
                        continue; // a stale one (cannot happen: one job at a time)
                    }
                    return Thinking::Done(self.thought_home(*thought, now_ms));
                }
                Ok(Reply::Paused(got)) if got == id => {
                    self.paused = Some(id);
                    return Thinking::Paused;
                }
                Ok(reply) => self.take_reply(reply, now_ms),
                Err(_) => break,
            }
        }
        Thinking::Done(self.overrun(id, start, now_ms))
    }

    /// In simulated time: wait for job `id`'s answer as long as the
    /// script thread works on it, until it has used the stuck guard's CPU
    /// time; then ask the scripts to stop and, if they do not within as
    /// long again, abandon the thread.
    fn await_simulated(&mut self, id: u64, start: Instant, now_ms: u64) -> Thinking {
        const LOOK_EVERY: Duration = Duration::from_millis(25);
        let cpu = self.worker.progress.cpu.get().cloned();
        let worked = move || cpu.as_ref().and_then(tc_base::thread_cpu::ThreadCpu::used);
        let from = worked();
        let limit = Duration::from_millis(self.limits.stuck_after_ms);
        let used = |from: Option<Duration>| match (from, worked()) {
            (Some(a), Some(b)) => b.saturating_sub(a),
            _ => start.elapsed(),
        };
        let mut asked: Option<(Instant, Duration)> = None;
        loop {
            match self
                .worker
                .replies
                .receive(spin(CONTROL_POLL), Some(Instant::now() + LOOK_EVERY))
            {
                Ok(Reply::Thought(got, host, thought)) => {
                    self.host = Some(host);
                    if got != id {
                        continue;
                    }
                    return Thinking::Done(self.thought_home(*thought, now_ms));
                }
                Ok(Reply::Paused(got)) if got == id => {
                    self.paused = Some(id);
                    return Thinking::Paused;
                }
                Ok(reply) => {
                    self.take_reply(reply, now_ms);
                    continue;
                }
                Err(Nothing::Closed) => break,
                Err(_) => {}
            }
            if self.lines.paused().is_some() {
                continue; // the debugger's pause is not work
            }
            let spent = used(from);
            match asked {
                None if spent >= limit => {
                    self.worker.progress.request_abort();
                    asked = Some((Instant::now(), spent));
                }
                Some((at, spent_then)) if at.elapsed() >= limit => {
                    let (script, line) = self.worker.progress.location();
                    let script = if script.is_empty() {
                        "lua".to_owned()
                    } else {
                        script
                    };
                    self.note_stuck(StuckReport {
                        script: script.clone(),
                        line,
                        t_ms: now_ms,
                        used_ms: spent_then.as_millis() as u64,
                        outcome: "its script thread did not stop when asked and was abandoned"
                            .into(),
                    });
                    self.away = Some(Away {
                        since: start,
                        script: script.clone(),
                        line,
                    });
                    let reason = format!(
                        "it was stuck ({}) for over {} ms of CPU and its thread was abandoned",
                        describe(&script, line),
                        self.limits.stuck_after_ms
                    );
                    self.stats.overruns += 1;
                    self.abandon(&script, reason);
                    let mut error = ScriptError::new(
                        ScriptErrorKind::Stuck,
                        &script,
                        None,
                        format!(
                            "stuck for over {} ms of CPU in one cycle; its thread was abandoned (this run is no longer reproducible)",
                            self.limits.stuck_after_ms
                        ),
                    );
                    error.line = line;
                    let mut errors = std::mem::take(&mut self.late_errors);
                    errors.push(error);
                    return Thinking::Done(Thought::failed(errors));
                }
                _ => {}
            }
        }
        Thinking::Done(self.without_lua(now_ms))
    }

    /// Keep a stuck cycle's report.
    fn note_stuck(&mut self, report: StuckReport) {
        self.stats.stuck += 1;
        if self.stuck.len() < MAX_STUCK_REPORTS {
            self.stuck.push(report);
        }
    }

    /// The cycle's thought, with the state home: offences counted (a
    /// disabling replaces the state), earlier late errors added.
    fn thought_home(&mut self, mut thought: Thought, now_ms: u64) -> Thought {
        self.pushes_home(&mut thought);
        if let Some(e) = thought
            .pass
            .errors
            .iter()
            .find(|e| e.kind == ScriptErrorKind::Stuck)
        {
            let report = StuckReport {
                script: e.behavior.clone(),
                line: e.line,
                t_ms: now_ms,
                used_ms: self.limits.stuck_after_ms,
                outcome: "stopped at its next hook".into(),
            };
            self.note_stuck(report);
        }
        if self.account(&thought.pass.errors, &thought.events, now_ms) {
            let old = self.host.take();
            self.rebuild(old);
        }
        thought.pass.errors.append(&mut self.late_errors);
        thought
    }

    /// Run the cycle's scripts on this thread ([`ThinkOn::CallingThread`]).
    /// A panic in the host loses the state, not the harness: a fresh one
    /// is built as after a disabling.
    fn think_here(&mut self, mut host: Box<LuaHost>, job: ThinkJob, now_ms: u64) -> Thought {
        self.stats.calling_thread_cycles += 1;
        let id = self.next_job;
        self.next_job += 1;
        let progress = Arc::clone(&self.worker.progress);
        progress.job.store(id, Ordering::Release);
        let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| think(&mut host, job)));
        progress.job.store(0, Ordering::Release);
        match ran {
            Ok(thought) => {
                self.host = Some(host);
                self.thought_home(thought, now_ms)
            }
            Err(panic) => {
                drop(host);
                self.pushes_lost();
                self.rebuild(None);
                let why = panic
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_owned())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "a panic".to_owned());
                let mut errors = std::mem::take(&mut self.late_errors);
                errors.push(ScriptError::new(
                    ScriptErrorKind::Runtime,
                    "lua",
                    None,
                    format!("the scripts' host failed ({why}); a fresh Lua state is being built"),
                ));
                Thought::failed(errors)
            }
        }
    }

    /// The scripts are late: the loop goes on without them.
    fn overrun(&mut self, id: u64, start: Instant, now_ms: u64) -> Thought {
        self.stats.overruns += 1;
        let started = self.worker.progress.job.load(Ordering::Acquire) == id;
        let (script, line) = self.worker.progress.location();
        let script = if script.is_empty() {
            "lua".to_owned()
        } else {
            script
        };
        self.away = Some(Away {
            since: start,
            script: script.clone(),
            line,
        });
        let mut error = ScriptError::new(
            ScriptErrorKind::Overrun,
            &script,
            None,
            if started {
                format!(
                    "did not finish within Lua's share of the cycle ({} ms); the robot stands until it does",
                    self.limits.wall_ms_per_cycle
                )
            } else {
                "the script thread was not scheduled in time; the robot stands this cycle".into()
            },
        );
        error.line = line;
        if started {
            // Disabled now: the state is replaced once it is back.
            self.rebuild_due |= self.account(std::slice::from_ref(&error), &[], now_ms);
        } else {
            self.stats.late_starts += 1;
            error.kind = ScriptErrorKind::Runtime;
        }
        let mut errors = std::mem::take(&mut self.late_errors);
        errors.push(error);
        Thought::failed(errors)
    }

    /// A cycle while the state is away or being built.
    fn without_lua(&mut self, _now_ms: u64) -> Thought {
        let paused = self.paused.and_then(|_| self.lines.paused());
        // A pause at a line is the debugger's, not an overrun.
        if paused.is_none() {
            self.stats.overruns += 1;
        }
        let mut errors = std::mem::take(&mut self.late_errors);
        let message = match (&self.away, paused) {
            (_, Some(p)) => format!(
                "the scripts are paused at {}.lua:{} by the debugger",
                p.script, p.line
            ),
            (Some(a), None) => format!(
                "still running {} since {} ms; the robot stands",
                describe(&a.script, a.line),
                a.since.elapsed().as_millis()
            ),
            (None, None) if !self.lost.is_empty() && !self.building => {
                "Lua is off until an abandoned script thread ends; the robot stands".into()
            }
            (None, None) => "a fresh Lua state is being built; the robot stands".into(),
        };
        errors.push(ScriptError::new(
            ScriptErrorKind::Overrun,
            "lua",
            None,
            message,
        ));
        Thought::failed(errors)
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        // A script paused at a line is let go (with an error), so that its
        // thread ends.
        self.lines.close();
    }
}

fn describe(script: &str, line: Option<u32>) -> String {
    match line {
        Some(l) if !script.is_empty() => format!("{script}, line {l}"),
        _ if !script.is_empty() => script.to_owned(),
        _ => "a script".to_owned(),
    }
}

mod mailbox;

#[cfg(test)]
mod tests;
