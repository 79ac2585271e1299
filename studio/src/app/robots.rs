//! Robot connections: the embedded simulated robots (one attacker started
//! by default, more from the Simulation menu) and any robot the user adds
//! by address. Each connection is a worker thread that owns its link
//! client (the network never runs on the UI thread); it writes the robot's
//! hello, its bounded telemetry and log history and the outcome of pushes
//! and runs into a shared slot the panels read, feeds the recording when
//! one runs, and reports results over a channel. A new datum asks egui for
//! a repaint.

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use protocol::TeamKey;
use protocol::studio_to_robot::{Include, ScriptKind};
use protocol::telemetry::TelemetryView;
use runtime::embedded::{EmbeddedConfig, EmbeddedMatch, EmbeddedRobot};
use runtime::matchplay::MatchConfig;

use super::{Action, Level, Message, Persisted, StartOptions};
use crate::history::{History, LogEntry, Sample};
use crate::link::{Client, Event, LinkError, RobotHello, now_ms, render_rejection};
use crate::record::Recorder;

pub const EMBEDDED_LABEL: &str = "simulated robot";
/// Every cycle (the robot sends at most one frame per cycle).
const TELEMETRY_HZ: f64 = 30.0;
const RENEW: Duration = Duration::from_secs(2);
const HELLO_RETRY: Duration = Duration::from_secs(2);
const PUSH_TIMEOUT: Duration = Duration::from_secs(10);

/// The outcome of the last push to a robot.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PushState {
    Busy(String),
    Accepted(String),
    Rejected(String),
}

/// What the worker knows, read by the UI.
#[derive(Debug, Default)]
pub struct Shared {
    pub hello: Option<RobotHello>,
    pub error: Option<String>,
    pub last_seen: Option<Instant>,
    /// Telemetry and log lines, bounded.
    pub history: History,
    pub scripts: Vec<String>,
    /// The last HFSM push.
    pub push: Option<PushState>,
    /// The last push of each behavior file.
    pub behavior_push: BTreeMap<String, PushState>,
    /// The last run command ("Run alone", "Run HFSM").
    pub run: Option<PushState>,
}

impl Shared {
    /// The latest telemetry frame.
    pub fn telemetry(&self) -> Option<&TelemetryView> {
        self.history.latest().map(|s| s.frame.as_ref())
    }

    pub fn robot_id(&self) -> Option<u32> {
        self.hello.as_ref().map(|h| h.robot_id)
    }
}

enum Job {
    /// An HFSM project (its JSON): the robot generates the Lua.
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
}

/// A recording in progress, fed by every connection's worker.
pub struct RecordingSink {
    pub recorder: Recorder,
    pub path: PathBuf,
    pub started: Instant,
    pub error: Option<String>,
}

pub type SharedRecording = Arc<Mutex<Option<RecordingSink>>>;

pub struct Connection {
    pub label: String,
    pub addr: SocketAddr,
    pub shared: Arc<Mutex<Shared>>,
    jobs: Sender<Job>,
}

impl Connection {
    fn start(
        ctx: &egui::Context,
        label: String,
        addr: SocketAddr,
        key: Option<TeamKey>,
        reports: Sender<Message>,
        recording: SharedRecording,
    ) -> Result<Connection, String> {
        let shared = Arc::new(Mutex::new(Shared::default()));
        let (jobs, rx) = mpsc::channel();
        let worker = Worker {
            label: label.clone(),
            addr,
            key,
            jobs: rx,
            shared: Arc::clone(&shared),
            reports,
            recording,
            ctx: ctx.clone(),
        };
        // The worker ends when the connection (its job sender) is dropped.
        std::thread::Builder::new()
            .name(format!("robot {label}"))
            .spawn(move || worker.run())
            .map_err(|e| format!("cannot start the network thread for {label}: {e}"))?;
        Ok(Connection {
            label,
            addr,
            shared,
            jobs,
        })
    }

    pub fn shared(&self) -> std::sync::MutexGuard<'_, Shared> {
        self.shared.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

struct Worker {
    label: String,
    addr: SocketAddr,
    key: Option<TeamKey>,
    jobs: Receiver<Job>,
    shared: Arc<Mutex<Shared>>,
    reports: Sender<Message>,
    recording: SharedRecording,
    ctx: egui::Context,
}

impl Worker {
    fn with<R>(&self, f: impl FnOnce(&mut Shared) -> R) -> R {
        let r = f(&mut self.shared.lock().unwrap_or_else(PoisonError::into_inner));
        self.ctx.request_repaint();
        r
    }

    fn run(self) {
        let mut client = match Client::new(self.addr, self.key.clone()) {
            Ok(c) => c,
            Err(e) => {
                self.with(|s| s.error = Some(format!("cannot open a socket: {e}")));
                return;
            }
        };
        let mut connected = false;
        let mut hello_at: Option<Instant> = None;
        let mut renewed = Instant::now();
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
                    match client.hello(Duration::from_millis(800)) {
                        Ok(h) => {
                            let scripts = h.scripts.iter().map(|s| s.name.clone()).collect();
                            self.with(|s| {
                                s.hello = Some(h);
                                s.scripts = scripts;
                                s.error = None;
                            });
                            connected = client.subscribe(TELEMETRY_HZ, Include::default()).is_ok();
                            renewed = Instant::now();
                        }
                        Err(e) => self.with(|s| s.error = Some(e.to_string())),
                    }
                }
                continue;
            }
            if renewed.elapsed() >= RENEW {
                renewed = Instant::now();
                if let Err(e) = client.subscribe(TELEMETRY_HZ, Include::default()) {
                    self.with(|s| s.error = Some(e.to_string()));
                }
            }
            match client.next_event(Duration::from_millis(20)) {
                Ok(Some(Event::Telemetry { frame, received_ms })) => {
                    let view = Arc::new(TelemetryView::from(frame.as_ref()));
                    let from = self.addr.to_string();
                    self.record(|r| r.telemetry(&from, &view, received_ms));
                    self.with(|s| {
                        s.history.push_frame(Sample {
                            received_ms,
                            frame: view,
                        });
                        s.last_seen = Some(Instant::now());
                        s.error = None;
                    });
                }
                Ok(Some(Event::Log(lines))) => {
                    let received_ms = now_ms();
                    let robot = self.with(|s| s.robot_id()).unwrap_or(0);
                    let from = self.addr.to_string();
                    for line in &lines {
                        self.record(|r| r.log(&from, robot, line, received_ms));
                    }
                    self.with(|s| {
                        for line in lines {
                            s.history.push_log(LogEntry {
                                received_ms,
                                robot,
                                line,
                            });
                        }
                    });
                }
                Ok(None) => {}
                Err(e) => self.with(|s| s.error = Some(e.to_string())),
            }
        }
    }

    /// Write to the recording, if one runs; a write error ends it.
    fn record(&self, f: impl FnOnce(&mut Recorder) -> anyhow::Result<()>) {
        let mut guard = self
            .recording
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        if let Some(sink) = guard.as_mut()
            && sink.error.is_none()
            && let Err(e) = f(&mut sink.recorder)
        {
            sink.error = Some(format!("cannot write {}: {e:#}", sink.path.display()));
        }
    }

    fn job(&self, client: &mut Client, job: Job) {
        match job {
            Job::PushHfsm { name, source } => self.push(client, &name, &source),
            Job::PushBehavior { name, source } => self.push_behavior(client, &name, &source),
            Job::RunBehavior(name) => {
                let r = client.run_behavior(&name, PUSH_TIMEOUT);
                self.ran(&format!("run {name} alone"), r);
            }
            Job::RunHfsm(name) => {
                let r = client.run_hfsm(&name, PUSH_TIMEOUT);
                self.ran(&format!("run the HFSM {name}"), r);
            }
        }
    }

    fn ran(&self, what: &str, r: Result<String, LinkError>) {
        let (state, level, text) = match r {
            Ok(m) => (
                PushState::Accepted(m.clone()),
                Level::Info,
                format!("{}: {m}", self.label),
            ),
            Err(e) => {
                let why = match &e {
                    LinkError::Rejected(r) => render_rejection(r),
                    other => other.to_string(),
                };
                (
                    PushState::Rejected(why.clone()),
                    Level::Error,
                    format!("{}: cannot {what}: {why}", self.label),
                )
            }
        };
        self.with(|s| s.run = Some(state));
        let _ = self.reports.send(Message { level, text });
    }

    fn push_behavior(&self, client: &mut Client, name: &str, source: &str) {
        self.with(|s| {
            s.behavior_push
                .insert(name.to_owned(), PushState::Busy(format!("pushing {name}…")));
        });
        let outcome = client.push(ScriptKind::Behavior, name, source, PUSH_TIMEOUT);
        let state = self.pushed(client, name, outcome);
        self.with(|s| {
            s.behavior_push.insert(name.to_owned(), state);
        });
    }

    fn push(&self, client: &mut Client, name: &str, source: &str) {
        self.with(|s| s.push = Some(PushState::Busy(format!("pushing {name}…"))));
        let outcome = client
            .push(ScriptKind::Project, name, source, PUSH_TIMEOUT)
            .and_then(|pushed| {
                client
                    .run_hfsm(name, PUSH_TIMEOUT)
                    .map(|ran| format!("{pushed}; {ran}"))
            });
        let state = self.pushed(client, name, outcome);
        self.with(|s| s.push = Some(state));
    }

    /// After a push: report the outcome, refresh the robot's script list;
    /// the state to show.
    fn pushed(
        &self,
        client: &mut Client,
        name: &str,
        outcome: Result<String, LinkError>,
    ) -> PushState {
        let (state, level, text) = match outcome {
            Ok(msg) => (
                PushState::Accepted(msg.clone()),
                Level::Info,
                format!("{}: {msg}", self.label),
            ),
            Err(LinkError::Rejected(r)) => {
                let why = render_rejection(&r);
                (
                    PushState::Rejected(why.clone()),
                    Level::Error,
                    format!("{} rejected {name}: {why}", self.label),
                )
            }
            Err(e) => (
                PushState::Rejected(e.to_string()),
                Level::Error,
                format!("{}: {name} not pushed: {e}", self.label),
            ),
        };
        if let Ok(l) = client.list(Duration::from_secs(2)) {
            let names = l.into_iter().map(|s| s.name).collect::<Vec<_>>();
            self.with(|s| s.scripts = names);
        }
        let _ = self.reports.send(Message { level, text });
        state
    }
}

/// The kinds of simulated robot the Simulation menu starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimKind {
    /// `projects/attacker.hfsm.json` against a ball (the default robot).
    Attacker,
    /// `projects/goalie.hfsm.json`.
    Goalkeeper,
}

impl SimKind {
    pub const ALL: [SimKind; 2] = [SimKind::Attacker, SimKind::Goalkeeper];

    fn project(self) -> &'static str {
        match self {
            SimKind::Attacker => "attacker.hfsm.json",
            SimKind::Goalkeeper => "goalie.hfsm.json",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            SimKind::Attacker => "attacker",
            SimKind::Goalkeeper => "goalkeeper",
        }
    }
}

/// An embedded simulated robot and what it takes to start it again.
pub struct Simulated {
    pub label: String,
    pub kind: SimKind,
    pub robot: EmbeddedRobot,
    config: EmbeddedConfig,
}

/// A simulated two-team match and the labels of its robots' connections.
pub struct SimulatedMatch {
    pub labels: Vec<String>,
    pub game: EmbeddedMatch,
    config: MatchConfig,
    tag: String,
}

pub struct Robots {
    pub list: Vec<Connection>,
    pub selected: Option<String>,
    pub simulated: Vec<Simulated>,
    pub matches: Vec<SimulatedMatch>,
    /// The recording in progress, if any (fed by every worker).
    pub recording: SharedRecording,
    reports: (Sender<Message>, Receiver<Message>),
    add_text: String,
    workspace: PathBuf,
    next_id: u32,
}

impl Robots {
    pub fn start(
        ctx: &egui::Context,
        options: &StartOptions,
        persisted: &Persisted,
        messages: &mut Vec<Message>,
    ) -> Robots {
        let mut r = Robots {
            list: Vec::new(),
            selected: None,
            simulated: Vec::new(),
            matches: Vec::new(),
            recording: Arc::new(Mutex::new(None)),
            reports: mpsc::channel(),
            add_text: String::new(),
            workspace: options.workspace.clone(),
            next_id: 1,
        };
        if options.embedded_robot {
            for _ in 0..options.simulated.max(1) {
                match r.add_simulated(ctx, SimKind::Attacker) {
                    Ok(m) => messages.push(Message {
                        level: Level::Info,
                        text: m,
                    }),
                    Err(e) => messages.push(Message {
                        level: Level::Error,
                        text: e,
                    }),
                }
            }
        }
        for addr in &persisted.robots {
            if let Err(e) = r.add(ctx, addr, options.key.clone()) {
                messages.push(Message {
                    level: Level::Error,
                    text: e,
                });
            }
        }
        r.selected = persisted
            .selected_robot
            .clone()
            .filter(|s| r.list.iter().any(|c| c.label == *s))
            .or_else(|| r.list.first().map(|c| c.label.clone()));
        r
    }

    /// Start a simulated robot on loopback with a generated key and
    /// connect to it; the message to show.
    pub fn add_simulated(&mut self, ctx: &egui::Context, kind: SimKind) -> Result<String, String> {
        let id = self.next_id;
        self.next_id += 1;
        let label = if id == 1 {
            EMBEDDED_LABEL.to_owned()
        } else {
            format!("simulated {} {id}", kind.name())
        };
        let config = EmbeddedConfig {
            key: Some(TeamKey::generate()),
            hfsm: Some(self.workspace.join("projects").join(kind.project())),
            id,
            seed: u64::from(id),
            ..EmbeddedConfig::loopback(
                &format!("studio-robot-{id}"),
                &self.workspace.join("behaviors"),
            )
        };
        let robot = EmbeddedRobot::start(config.clone())
            .map_err(|e| format!("the {label} did not start: {e:#}"))?;
        let conn = Connection::start(
            ctx,
            label.clone(),
            robot.addr,
            config.key.clone(),
            self.reports.0.clone(),
            Arc::clone(&self.recording),
        )?;
        let text = format!("{label} running {} on {}", kind.project(), robot.addr);
        self.list.push(conn);
        self.simulated.push(Simulated {
            label: label.clone(),
            kind,
            robot,
            config,
        });
        if self.selected.is_none() {
            self.selected = Some(label);
        }
        Ok(text)
    }

    /// Start a simulated match of two teams of `players` (goalkeepers run
    /// `projects/goalie`, the others `projects/fieldplayer`) and connect
    /// to every robot; the message to show.
    pub fn start_match(&mut self, ctx: &egui::Context, players: u8) -> Result<String, String> {
        let n = self.matches.len() + 1;
        let projects = self.workspace.join("projects");
        let field = projects.join("fieldplayer.hfsm.json");
        let mut config = MatchConfig::new(
            field.clone(),
            field,
            projects.join("goalie.hfsm.json"),
            self.workspace.join("behaviors"),
        );
        config.players = players;
        config.seed = n as u64;
        let tag = format!("studio-match-{n}");
        let game = EmbeddedMatch::start(config.clone(), &tag)
            .map_err(|e| format!("the match did not start: {e:#}"))?;
        let labels = self.connect_match(ctx, n, &game);
        let text = format!(
            "match {n} running: {} robots ({})",
            labels.len(),
            labels.join(", ")
        );
        self.matches.push(SimulatedMatch {
            labels,
            game,
            config,
            tag,
        });
        Ok(text)
    }

    fn connect_match(
        &mut self,
        ctx: &egui::Context,
        n: usize,
        game: &EmbeddedMatch,
    ) -> Vec<String> {
        let mut labels = Vec::new();
        for (name, addr) in &game.robots {
            let label = format!("match {n} {name}");
            match Connection::start(
                ctx,
                label.clone(),
                *addr,
                None,
                self.reports.0.clone(),
                Arc::clone(&self.recording),
            ) {
                Ok(conn) => {
                    self.list.push(conn);
                    labels.push(label);
                }
                Err(text) => {
                    let _ = self.reports.0.send(Message {
                        level: Level::Error,
                        text,
                    });
                }
            }
        }
        if self.selected.is_none() {
            self.selected = labels.first().cloned();
        }
        labels
    }

    /// Pause or resume every simulated robot and match.
    pub fn pause_simulation(&self, paused: bool) {
        for s in &self.simulated {
            s.robot.set_paused(paused);
        }
        for m in &self.matches {
            m.game.set_paused(paused);
        }
    }

    pub fn simulation_paused(&self) -> bool {
        self.simulated
            .first()
            .map(|s| s.robot.is_paused())
            .or_else(|| self.matches.first().map(|m| m.game.is_paused()))
            .unwrap_or(false)
    }

    /// Simulated robots and matches running.
    pub fn simulations(&self) -> usize {
        self.simulated.len() + self.matches.len()
    }

    /// Start every simulated robot again from its initial world (same
    /// labels, new ports); the connections follow.
    pub fn restart_simulation(&mut self, ctx: &egui::Context) -> Vec<Result<String, String>> {
        let old = std::mem::take(&mut self.simulated);
        let mut out = Vec::new();
        for s in old {
            let Simulated {
                label,
                kind,
                robot,
                config,
            } = s;
            self.list.retain(|c| c.label != label);
            drop(robot);
            match EmbeddedRobot::start(config.clone()) {
                Ok(robot) => {
                    match Connection::start(
                        ctx,
                        label.clone(),
                        robot.addr,
                        config.key.clone(),
                        self.reports.0.clone(),
                        Arc::clone(&self.recording),
                    ) {
                        Ok(conn) => {
                            self.list.push(conn);
                            out.push(Ok(format!("{label} restarted on {}", robot.addr)));
                        }
                        Err(e) => out.push(Err(e)),
                    }
                    self.simulated.push(Simulated {
                        label,
                        kind,
                        robot,
                        config,
                    });
                }
                Err(e) => out.push(Err(format!("{label} did not restart: {e:#}"))),
            }
        }
        let matches = std::mem::take(&mut self.matches);
        for (i, m) in matches.into_iter().enumerate() {
            let SimulatedMatch {
                labels,
                game,
                config,
                tag,
            } = m;
            self.list.retain(|c| !labels.contains(&c.label));
            drop(game);
            match EmbeddedMatch::start(config.clone(), &tag) {
                Ok(game) => {
                    let labels = self.connect_match(ctx, i + 1, &game);
                    out.push(Ok(format!("match {} restarted", i + 1)));
                    self.matches.push(SimulatedMatch {
                        labels,
                        game,
                        config,
                        tag,
                    });
                }
                Err(e) => out.push(Err(format!("match {} did not restart: {e:#}", i + 1))),
            }
        }
        self.list
            .sort_by_key(|c| !self.simulated.iter().any(|s| s.label == c.label));
        out
    }

    /// Connect to `HOST:PORT`; its label.
    pub fn add(
        &mut self,
        ctx: &egui::Context,
        addr: &str,
        key: Option<TeamKey>,
    ) -> Result<String, String> {
        if self.list.iter().any(|c| c.label == addr) {
            return Ok(addr.to_owned());
        }
        let sock = crate::robot_cmd::resolve(addr).map_err(|e| format!("{e:#}"))?;
        let conn = Connection::start(
            ctx,
            addr.to_owned(),
            sock,
            key,
            self.reports.0.clone(),
            Arc::clone(&self.recording),
        )?;
        self.list.push(conn);
        Ok(addr.to_owned())
    }

    pub fn select(&mut self, label: &str) {
        if self.list.iter().any(|c| c.label == label) {
            self.selected = Some(label.to_owned());
        }
    }

    /// Disconnect a robot (a simulated one is stopped too).
    pub fn remove(&mut self, label: &str) {
        self.list.retain(|c| c.label != label);
        self.simulated.retain(|s| s.label != label);
        if self.selected.as_deref() == Some(label) {
            self.selected = self.list.first().map(|c| c.label.clone());
        }
    }

    pub fn selected(&self) -> Option<&Connection> {
        let label = self.selected.as_deref()?;
        self.list.iter().find(|c| c.label == label)
    }

    /// The behaviors the selected robot has.
    pub fn selected_scripts(&self) -> Vec<String> {
        self.selected()
            .map(|c| c.shared().scripts.clone())
            .unwrap_or_default()
    }

    fn send(&self, job: Job) -> Result<String, String> {
        let c = self
            .selected()
            .ok_or_else(|| "no robot selected: add one in the robot bar".to_owned())?;
        c.jobs
            .send(job)
            .map_err(|_| format!("the connection to {} has ended", c.label))?;
        Ok(c.label.clone())
    }

    /// Queue a push of an HFSM to the selected robot; its label.
    pub fn push_hfsm(&self, name: &str, source: String) -> Result<String, String> {
        self.send(Job::PushHfsm {
            name: name.to_owned(),
            source,
        })
    }

    /// Queue a push of a behavior file to the selected robot; its label.
    pub fn push_behavior(&self, name: &str, source: String) -> Result<String, String> {
        self.send(Job::PushBehavior {
            name: name.to_owned(),
            source,
        })
    }

    pub fn run_behavior(&self, name: &str) -> Result<String, String> {
        self.send(Job::RunBehavior(name.to_owned()))
    }

    pub fn run_hfsm(&self, name: &str) -> Result<String, String> {
        self.send(Job::RunHfsm(name.to_owned()))
    }

    /// Start recording every robot's telemetry to `path` (MCAP).
    pub fn start_recording(&self, path: &Path) -> Result<(), String> {
        let mut guard = self
            .recording
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        if let Some(s) = guard.as_ref() {
            return Err(format!("already recording to {}", s.path.display()));
        }
        let recorder = Recorder::create(path).map_err(|e| format!("{e:#}"))?;
        *guard = Some(RecordingSink {
            recorder,
            path: path.to_path_buf(),
            started: Instant::now(),
            error: None,
        });
        Ok(())
    }

    /// Finish the recording; what was written.
    pub fn stop_recording(&self) -> Result<String, String> {
        let sink = self
            .recording
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take()
            .ok_or_else(|| "not recording".to_owned())?;
        let RecordingSink {
            recorder,
            path,
            started,
            error,
        } = sink;
        let n = recorder.messages;
        recorder
            .finish()
            .map_err(|e| format!("cannot finish {}: {e:#}", path.display()))?;
        if let Some(e) = error {
            return Err(e);
        }
        Ok(format!(
            "recorded {n} message(s) in {:.0} s to {}",
            started.elapsed().as_secs_f64(),
            path.display()
        ))
    }

    /// The recording's path and length so far, if one runs.
    pub fn recording_status(&self) -> Option<(PathBuf, Duration, u64, Option<String>)> {
        let guard = self
            .recording
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        guard.as_ref().map(|s| {
            (
                s.path.clone(),
                s.started.elapsed(),
                s.recorder.messages,
                s.error.clone(),
            )
        })
    }

    /// Results of the workers since last asked.
    pub fn poll(&self) -> Vec<Message> {
        self.reports.1.try_iter().collect()
    }

    pub fn bar(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.horizontal_wrapped(|ui| {
            ui.strong("Robots");
            for c in &self.list {
                let s = c.shared();
                let (dot, health) = health(&s);
                let selected = self.selected.as_deref() == Some(c.label.as_str());
                let text = egui::RichText::new(format!("🔴 {}", c.label)).color(dot);
                let r = ui
                    .selectable_label(selected, text)
                    .on_hover_text(format!("{} — {health}", c.addr));
                if r.clicked() {
                    actions.push(Action::SelectRobot(c.label.clone()));
                }
                r.context_menu(|ui| {
                    if ui.button("Remove").clicked() {
                        actions.push(Action::RemoveRobot(c.label.clone()));
                        ui.close();
                    }
                });
            }
            ui.separator();
            let label = ui.label("Add robot");
            let r = ui
                .add(
                    egui::TextEdit::singleline(&mut self.add_text)
                        .hint_text("HOST:PORT")
                        .desired_width(140.0),
                )
                .labelled_by(label.id);
            let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if (ui.button("Connect").clicked() || enter) && !self.add_text.trim().is_empty() {
                actions.push(Action::AddRobot(std::mem::take(&mut self.add_text)));
            }
            ui.separator();
            if self.simulation_paused() {
                ui.colored_label(AMBER, "simulation paused");
            }
            if let Some((path, t, n, err)) = self.recording_status() {
                match err {
                    Some(e) => ui.colored_label(RED, e),
                    None => ui.colored_label(
                        RED,
                        format!(
                            "🔴 REC {} ({:.0} s, {n} messages)",
                            path.file_name().map_or_else(
                                || path.display().to_string(),
                                |f| f.to_string_lossy().into_owned()
                            ),
                            t.as_secs_f64()
                        ),
                    ),
                };
            }
            if let Some(c) = self.selected() {
                let s = c.shared();
                let (_, health) = health(&s);
                ui.label(format!("{}: {health}", c.label));
                if let Some(t) = s.telemetry() {
                    ui.label(format!(
                        "HFSM {} · behavior {}",
                        t.hfsm_path.as_deref().unwrap_or("-"),
                        if t.behavior.is_empty() {
                            "-"
                        } else {
                            &t.behavior
                        }
                    ));
                }
                match &s.push {
                    Some(PushState::Busy(m)) => {
                        ui.spinner();
                        ui.label(m);
                    }
                    Some(PushState::Accepted(m)) => {
                        ui.colored_label(GREEN, format!("accepted: {m}"));
                    }
                    Some(PushState::Rejected(m)) => {
                        ui.colored_label(ui.visuals().error_fg_color, format!("rejected: {m}"));
                    }
                    None => {}
                }
            } else {
                ui.weak("no robot: add one to push to");
            }
        });
    }
}

pub const GREEN: egui::Color32 = egui::Color32::from_rgb(80, 190, 110);
pub const AMBER: egui::Color32 = egui::Color32::from_rgb(230, 170, 50);
pub const RED: egui::Color32 = egui::Color32::from_rgb(230, 70, 70);

/// A status colour and a line: connected with telemetry, waiting, or why not.
pub fn health(s: &Shared) -> (egui::Color32, String) {
    match (&s.hello, s.last_seen) {
        (Some(h), Some(t)) if t.elapsed() < Duration::from_secs(3) => (
            GREEN,
            format!(
                "connected (robot {} of {}), {} frame(s), last {:.1} s ago",
                h.robot_id,
                h.team,
                s.history.frames.pushed,
                t.elapsed().as_secs_f64()
            ),
        ),
        (Some(_), Some(t)) => (
            AMBER,
            format!("silent for {:.0} s", t.elapsed().as_secs_f64()),
        ),
        (Some(_), None) => (AMBER, "connected, waiting for telemetry".to_owned()),
        (None, _) => (
            RED,
            s.error.clone().unwrap_or_else(|| "connecting…".to_owned()),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn health_reads_the_shared_state() {
        let mut s = Shared::default();
        assert_eq!(health(&s).0, RED);
        s.error = Some("no answer".into());
        assert_eq!(health(&s).1, "no answer");
        s.hello = Some(RobotHello {
            robot_id: 1,
            team: "t".into(),
            player: 1,
            script_cache: String::new(),
            scripts: Vec::new(),
            hfsm: None,
        });
        assert_eq!(health(&s).0, AMBER);
        s.last_seen = Some(Instant::now());
        assert_eq!(health(&s).0, GREEN);
    }
}
