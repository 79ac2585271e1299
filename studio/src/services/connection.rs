//! One robot connection: a worker thread that owns its link client (the
//! network never runs on the UI thread) and a handle the window keeps.
//!
//! The worker says hello until the robot answers, subscribes to its
//! telemetry and renews the subscription, carries out pushes and runs,
//! and feeds the recording. It hands the window two kinds of news:
//! outcomes (hello, errors, push and run results, script lists) on an
//! unbounded channel — they are rare and none may be lost — and frames and
//! log lines on a bounded one: while the window is not drawing (minimised)
//! the newest data are dropped and counted rather than piling up without
//! limit. [`Connection::drain`] moves both into the [`Status`] the window
//! owns and draws from.

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, SyncSender, TrySendError};
use std::time::{Duration, Instant};

use protocol::TeamKey;
use protocol::studio_to_robot::{Include, ScriptKind};
use protocol::telemetry::TelemetryView;

use super::recording::Recording;
use super::{Message, Waker};
use crate::history::{History, LogEntry, Sample};
use crate::link::{Client, Event, LinkError, RobotHello, now_ms, render_rejection};

/// Every cycle (the robot sends at most one frame per cycle).
const TELEMETRY_HZ: f64 = 30.0;
const RENEW: Duration = Duration::from_secs(2);
const HELLO_RETRY: Duration = Duration::from_secs(2);
const PUSH_TIMEOUT: Duration = Duration::from_secs(10);
/// Frames and log batches waiting for the window: two minutes at 30 Hz.
pub const DATA_QUEUE: usize = 3600;

/// The outcome of the last push or run on a robot.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PushState {
    Busy(String),
    Accepted(String),
    Rejected(String),
}

/// What the window knows about a robot: written only by
/// [`Connection::drain`] on the UI thread, read while drawing.
#[derive(Debug, Default)]
pub struct Status {
    pub hello: Option<RobotHello>,
    pub error: Option<String>,
    pub last_seen: Option<Instant>,
    /// Telemetry and log lines, bounded.
    pub history: History,
    pub scripts: Vec<String>,
    /// Each script's content hash on the robot (16 hex digits), to tell
    /// whether it runs what the editor holds.
    pub script_hashes: std::collections::BTreeMap<String, String>,
    /// The last HFSM push.
    pub push: Option<PushState>,
    /// The last push of each behavior file.
    pub behavior_push: BTreeMap<String, PushState>,
    /// The last run command ("Run alone", "Run HFSM").
    pub run: Option<PushState>,
    /// Frames and log batches dropped because the window did not drain
    /// them in time.
    pub dropped: u64,
    /// The robot debugger's last answer.
    pub debug: Option<protocol::debug::DebugState>,
    /// The robot's persistent globals as the telemetry's moving window
    /// showed them last (bounded by the robot's own count).
    pub globals: BTreeMap<String, serde_json::Value>,
}

impl Status {
    /// The robot's scripts, their names and content hashes.
    fn set_scripts(&mut self, list: &[protocol::robot_to_studio::ScriptInfo]) {
        self.scripts = list.iter().map(|i| i.name.clone()).collect();
        self.script_hashes = list
            .iter()
            .map(|i| (i.name.clone(), i.hash.clone()))
            .collect();
    }

    /// The latest telemetry frame.
    pub fn telemetry(&self) -> Option<&TelemetryView> {
        self.history.latest().map(|s| s.frame.as_ref())
    }

    pub fn robot_id(&self) -> Option<u32> {
        self.hello.as_ref().map(|h| h.robot_id)
    }
}

/// Work for the worker.
enum Job {
    /// An HFSM project (its JSON): the robot generates the Lua, then runs it.
    PushHfsm {
        name: String,
        source: String,
    },
    PushBehavior {
        name: String,
        source: String,
    },
    RunBehavior(String),
    RunHfsm(String),
    Debug(protocol::debug::DebugCommand),
}

/// Rare news from the worker: none is dropped.
#[derive(Debug)]
enum Update {
    Hello(RobotHello),
    Error(Option<String>),
    Scripts(Vec<protocol::robot_to_studio::ScriptInfo>),
    Push(PushState),
    BehaviorPush(String, PushState),
    Run(PushState),
    Debug(Box<protocol::debug::DebugState>),
    Say(Message),
}

/// Frequent news: dropped (and counted) when the window falls behind.
#[derive(Debug)]
pub enum Datum {
    Frame(Sample),
    Logs(Vec<LogEntry>),
}

/// The sending end of a connection's data queue: what the worker uses,
/// and what a bench or test uses to feed a connection as a robot would.
#[derive(Clone)]
pub struct Feed {
    data: SyncSender<Datum>,
    dropped: Arc<AtomicU64>,
    waker: Waker,
}

impl Feed {
    /// Queue a datum for the window; false when it was dropped because
    /// the queue is full (or the connection is gone).
    pub fn send(&self, d: Datum) -> bool {
        match self.data.try_send(d) {
            Ok(()) => {
                (self.waker)();
                true
            }
            Err(TrySendError::Full(_)) => {
                self.dropped.fetch_add(1, Ordering::Relaxed);
                false
            }
            Err(TrySendError::Disconnected(_)) => false,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ConnectionError {
    #[error("cannot start the network thread for {label}: {source}")]
    Spawn {
        label: String,
        source: std::io::Error,
    },
    #[error("the connection to {0} has ended")]
    Ended(String),
}

/// The window's handle of one robot connection. Dropping it ends the
/// worker (its job channel closes).
pub struct Connection {
    pub label: String,
    pub addr: SocketAddr,
    jobs: Sender<Job>,
    updates: Receiver<Update>,
    data: Receiver<Datum>,
    feed: Feed,
    status: Status,
}

impl Connection {
    /// Start the worker for the robot at `addr`.
    pub fn start(
        label: String,
        addr: SocketAddr,
        key: Option<TeamKey>,
        recording: Recording,
        waker: Waker,
    ) -> Result<Connection, ConnectionError> {
        Self::start_with_queue(label, addr, key, recording, waker, DATA_QUEUE)
    }

    /// [`Connection::start`] with a data queue of `queue` entries.
    pub fn start_with_queue(
        label: String,
        addr: SocketAddr,
        key: Option<TeamKey>,
        recording: Recording,
        waker: Waker,
        queue: usize,
    ) -> Result<Connection, ConnectionError> {
        let (jobs, job_rx) = mpsc::channel();
        let (update_tx, updates) = mpsc::channel();
        let (data_tx, data) = mpsc::sync_channel(queue);
        let feed = Feed {
            data: data_tx,
            dropped: Arc::new(AtomicU64::new(0)),
            waker: Arc::clone(&waker),
        };
        let worker = Worker {
            label: label.clone(),
            addr,
            key,
            jobs: job_rx,
            updates: update_tx,
            feed: feed.clone(),
            recording,
            waker,
            robot_id: None,
            error: None,
        };
        std::thread::Builder::new()
            .name(format!("robot {label}"))
            .spawn(move || worker.run())
            .map_err(|source| ConnectionError::Spawn {
                label: label.clone(),
                source,
            })?;
        Ok(Connection {
            label,
            addr,
            jobs,
            updates,
            data,
            feed,
            status: Status::default(),
        })
    }

    /// What the window knows about the robot (as of the last drain).
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// The status and its frames, oldest first, as one slice (for plots).
    pub fn status_and_frames(&mut self) -> (&Status, &[Sample]) {
        self.status.history.frames.as_slice();
        let s = &self.status;
        (s, s.history.frames.as_contiguous())
    }

    /// A sender into this connection's data queue, as the worker has.
    pub fn feed(&self) -> Feed {
        self.feed.clone()
    }

    /// Move what the worker sent into the status; the messages to show.
    pub fn drain(&mut self) -> Vec<Message> {
        let mut said = Vec::new();
        let s = &mut self.status;
        for u in self.updates.try_iter() {
            match u {
                Update::Hello(h) => {
                    s.set_scripts(&h.scripts);
                    s.hello = Some(h);
                }
                Update::Error(e) => s.error = e,
                Update::Scripts(list) => s.set_scripts(&list),
                Update::Push(p) => s.push = Some(p),
                Update::BehaviorPush(name, p) => {
                    s.behavior_push.insert(name, p);
                }
                Update::Run(p) => s.run = Some(p),
                Update::Debug(d) => s.debug = Some(*d),
                Update::Say(m) => said.push(m),
            }
        }
        for d in self.data.try_iter() {
            match d {
                Datum::Frame(f) => {
                    // A robot restarted with fewer globals: start over.
                    let fresh = f
                        .frame
                        .globals
                        .iter()
                        .filter(|g| !s.globals.contains_key(&g.expr));
                    if s.globals.len() + fresh.count() > f.frame.globals_count as usize {
                        s.globals.clear();
                    }
                    for g in &f.frame.globals {
                        s.globals.insert(g.expr.clone(), g.value.clone());
                    }
                    s.history.push_frame(f);
                    s.last_seen = Some(Instant::now());
                    s.error = None;
                }
                Datum::Logs(lines) => {
                    for l in lines {
                        s.history.push_log(l);
                    }
                }
            }
        }
        s.dropped = self.feed.dropped.load(Ordering::Relaxed);
        said
    }

    fn send(&self, job: Job) -> Result<(), ConnectionError> {
        self.jobs
            .send(job)
            .map_err(|_| ConnectionError::Ended(self.label.clone()))
    }

    /// Queue a push of an HFSM project (then a run of it).
    pub fn push_hfsm(&self, name: &str, source: String) -> Result<(), ConnectionError> {
        self.send(Job::PushHfsm {
            name: name.to_owned(),
            source,
        })
    }

    /// Queue a push of a behavior file.
    pub fn push_behavior(&self, name: &str, source: String) -> Result<(), ConnectionError> {
        self.send(Job::PushBehavior {
            name: name.to_owned(),
            source,
        })
    }

    pub fn run_behavior(&self, name: &str) -> Result<(), ConnectionError> {
        self.send(Job::RunBehavior(name.to_owned()))
    }

    pub fn run_hfsm(&self, name: &str) -> Result<(), ConnectionError> {
        self.send(Job::RunHfsm(name.to_owned()))
    }

    /// Queue a debugger command; its answer becomes the status's `debug`.
    pub fn debug(&self, command: protocol::debug::DebugCommand) -> Result<(), ConnectionError> {
        self.send(Job::Debug(command))
    }
}

struct Worker {
    label: String,
    addr: SocketAddr,
    key: Option<TeamKey>,
    jobs: Receiver<Job>,
    updates: Sender<Update>,
    feed: Feed,
    recording: Recording,
    waker: Waker,
    robot_id: Option<u32>,
    /// The error last reported (a repeated one is not sent again).
    error: Option<String>,
}

impl Worker {
    fn update(&self, u: Update) {
        // The window may be gone; then nobody needs the news.
        if self.updates.send(u).is_ok() {
            (self.waker)();
        }
    }

    /// Report an error (or its end) once, not every time it recurs.
    fn error(&mut self, e: Option<String>) {
        if self.error != e {
            self.error.clone_from(&e);
            self.update(Update::Error(e));
        }
    }

    fn run(mut self) {
        let mut client = match Client::new(self.addr, self.key.clone()) {
            Ok(c) => c,
            Err(e) => {
                self.error(Some(format!("cannot open a socket: {e}")));
                return;
            }
        };
        let mut connected = false;
        let mut hello_at: Option<Instant> = None;
        let mut renewed = Instant::now();
        let mut subscribed = self.include();
        loop {
            let wait = if connected {
                Duration::ZERO
            } else {
                Duration::from_millis(100)
            };
            match self.jobs.recv_timeout(wait) {
                Ok(job) => self.job(&mut client, job),
                Err(RecvTimeoutError::Disconnected) => return,
                Err(RecvTimeoutError::Timeout) => {}
            }
            if !connected {
                if hello_at.is_none_or(|t| t.elapsed() >= HELLO_RETRY) {
                    hello_at = Some(Instant::now());
                    connected = self.hello(&mut client);
                    renewed = Instant::now();
                }
                continue;
            }
            // Renew the subscription in time, and at once when a recording
            // starts or stops (it asks for the cycles' tapes).
            let include = self.include();
            if renewed.elapsed() >= RENEW || include != subscribed {
                renewed = Instant::now();
                subscribed = include;
                if let Err(e) = client.subscribe(TELEMETRY_HZ, include) {
                    self.error(Some(e.to_string()));
                }
            }
            match client.next_event(Duration::from_millis(20)) {
                Ok(Some(event)) => self.event(event),
                Ok(None) => {}
                Err(e) => self.error(Some(e.to_string())),
            }
        }
    }

    /// Say hello and subscribe; whether telemetry now flows.
    fn hello(&mut self, client: &mut Client) -> bool {
        match client.hello(Duration::from_millis(800)) {
            Ok(h) => {
                self.robot_id = Some(h.robot_id);
                self.update(Update::Hello(h));
                self.error(None);
                match client.subscribe(TELEMETRY_HZ, self.include()) {
                    Ok(()) => true,
                    Err(e) => {
                        self.error(Some(e.to_string()));
                        false
                    }
                }
            }
            Err(e) => {
                self.error(Some(e.to_string()));
                false
            }
        }
    }

    /// What the subscription asks for: the tapes too while recording.
    fn include(&self) -> Include {
        Include {
            tape: self.recording.is_recording(),
            ..Include::default()
        }
    }

    fn event(&mut self, event: Event) {
        let from = self.addr.to_string();
        match event {
            Event::Tape { tape, received_ms } => {
                self.recording.tape(&from, &tape, received_ms);
            }
            Event::Telemetry { frame, received_ms } => {
                let view = Arc::new(TelemetryView::from(frame.as_ref()));
                self.recording.telemetry(&from, &view, received_ms);
                // Telemetry flowing ends a link error.
                self.error = None;
                self.feed.send(Datum::Frame(Sample {
                    received_ms,
                    frame: view,
                }));
            }
            Event::Log(lines) => {
                let received_ms = now_ms();
                let robot = self.robot_id.unwrap_or(0);
                for line in &lines {
                    self.recording.log(&from, robot, line, received_ms);
                }
                self.feed.send(Datum::Logs(
                    lines
                        .into_iter()
                        .map(|line| LogEntry {
                            received_ms,
                            robot,
                            line,
                        })
                        .collect(),
                ));
            }
        }
    }

    fn job(&self, client: &mut Client, job: Job) {
        match job {
            Job::PushHfsm { name, source } => {
                self.update(Update::Push(PushState::Busy(format!("pushing {name}…"))));
                let outcome = client
                    .push(ScriptKind::Project, &name, &source, PUSH_TIMEOUT)
                    .and_then(|pushed| {
                        client
                            .run_hfsm(&name, PUSH_TIMEOUT)
                            .map(|ran| format!("{pushed}; {ran}"))
                    });
                let state = self.pushed(client, &name, outcome);
                self.update(Update::Push(state));
            }
            Job::PushBehavior { name, source } => {
                self.update(Update::BehaviorPush(
                    name.clone(),
                    PushState::Busy(format!("pushing {name}…")),
                ));
                let outcome = client.push(ScriptKind::Behavior, &name, &source, PUSH_TIMEOUT);
                let state = self.pushed(client, &name, outcome);
                self.update(Update::BehaviorPush(name, state));
            }
            Job::RunBehavior(name) => {
                let r = client.run_behavior(&name, PUSH_TIMEOUT);
                self.ran(&format!("run {name} alone"), r);
            }
            Job::RunHfsm(name) => {
                let r = client.run_hfsm(&name, PUSH_TIMEOUT);
                self.ran(&format!("run the HFSM {name}"), r);
            }
            Job::Debug(command) => {
                let timeout = match &command {
                    // A step is answered once its cycles have run.
                    protocol::debug::DebugCommand::Step { cycles } => {
                        PUSH_TIMEOUT + Duration::from_millis(200) * *cycles
                    }
                    _ => PUSH_TIMEOUT,
                };
                match client.debug(command, timeout) {
                    Ok(state) => self.update(Update::Debug(Box::new(state))),
                    Err(e) => {
                        let why = match &e {
                            LinkError::Rejected(r) => render_rejection(r),
                            other => other.to_string(),
                        };
                        self.update(Update::Say(Message::error(format!(
                            "{}: debugger: {why}",
                            self.label
                        ))));
                    }
                }
            }
        }
    }

    fn ran(&self, what: &str, r: Result<String, LinkError>) {
        let (state, message) = match r {
            Ok(m) => (
                PushState::Accepted(m.clone()),
                Message::info(format!("{}: {m}", self.label)),
            ),
            Err(e) => {
                let why = match &e {
                    LinkError::Rejected(r) => render_rejection(r),
                    other => other.to_string(),
                };
                (
                    PushState::Rejected(why.clone()),
                    Message::error(format!("{}: cannot {what}: {why}", self.label)),
                )
            }
        };
        self.update(Update::Run(state));
        self.update(Update::Say(message));
    }

    /// After a push: report the outcome, refresh the robot's script list;
    /// the state to show.
    fn pushed(
        &self,
        client: &mut Client,
        name: &str,
        outcome: Result<String, LinkError>,
    ) -> PushState {
        let (state, message) = match outcome {
            Ok(msg) => (
                PushState::Accepted(msg.clone()),
                Message::info(format!("{}: {msg}", self.label)),
            ),
            Err(LinkError::Rejected(r)) => {
                let why = render_rejection(&r);
                (
                    PushState::Rejected(why.clone()),
                    Message::error(format!("{} rejected {name}: {why}", self.label)),
                )
            }
            Err(e) => (
                PushState::Rejected(e.to_string()),
                Message::error(format!("{}: {name} not pushed: {e}", self.label)),
            ),
        };
        match client.list(Duration::from_secs(2)) {
            Ok(l) => self.update(Update::Scripts(l)),
            Err(e) => self.update(Update::Say(Message::error(format!(
                "{}: cannot refresh the script list after the push: {e}",
                self.label
            )))),
        }
        self.update(Update::Say(message));
        state
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use protocol::telemetry::TelemetryFrame;
    use std::net::UdpSocket;

    fn sample(seq: u64) -> Sample {
        let f = TelemetryFrame {
            seq,
            lps: vec![[0.0; 6]; 7],
            ..TelemetryFrame::default()
        };
        Sample {
            received_ms: 1000 + seq,
            frame: Arc::new(TelemetryView::from(&f)),
        }
    }

    /// A connection to a socket that never answers: only what is fed
    /// reaches the status.
    fn silent(queue: usize) -> (Connection, UdpSocket) {
        let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
        let c = Connection::start_with_queue(
            "silent".into(),
            sock.local_addr().unwrap(),
            None,
            Recording::default(),
            super::super::no_waker(),
            queue,
        )
        .unwrap();
        (c, sock)
    }

    #[test]
    fn fed_frames_reach_the_status_only_when_drained() {
        let (mut c, _sock) = silent(16);
        let feed = c.feed();
        for k in 0..5 {
            assert!(feed.send(Datum::Frame(sample(k))));
        }
        assert!(c.status().telemetry().is_none(), "nothing before a drain");
        c.drain();
        assert_eq!(c.status().history.frames.len(), 5);
        assert_eq!(c.status().telemetry().map(|t| t.seq), Some(4));
        assert!(c.status().last_seen.is_some());
        assert_eq!(c.status().dropped, 0);
    }

    #[test]
    fn a_window_that_does_not_drain_holds_a_bounded_queue_and_counts_the_rest() {
        let (mut c, _sock) = silent(8);
        let feed = c.feed();
        let sent = (0..1000)
            .filter(|&k| feed.send(Datum::Frame(sample(k))))
            .count();
        assert_eq!(sent, 8);
        c.drain();
        assert_eq!(c.status().history.frames.len(), 8);
        assert_eq!(c.status().dropped, 992);
        // Drained, the queue takes new frames again.
        assert!(feed.send(Datum::Frame(sample(1000))));
        c.drain();
        assert_eq!(c.status().telemetry().map(|t| t.seq), Some(1000));
    }

    #[test]
    fn a_robot_that_does_not_answer_is_an_error_in_the_status() {
        let (mut c, _sock) = silent(8);
        let deadline = Instant::now() + Duration::from_secs(10);
        while c.status().error.is_none() {
            assert!(Instant::now() < deadline, "no error reported");
            c.drain();
            std::thread::sleep(Duration::from_millis(50));
        }
        let e = c.status().error.clone().unwrap();
        assert!(e.contains("no answer"), "{e}");
        assert!(c.status().hello.is_none());
    }
}
