//! Robot connections: the embedded simulated robot (started by default)
//! and any robot the user adds by address. Each connection is a worker
//! thread that owns its link client (the network never runs on the UI
//! thread); it keeps the robot's hello, its latest telemetry and the
//! outcome of the last push in a shared slot the bar reads, and reports
//! results over a channel. A new datum asks egui for a repaint.

use std::net::SocketAddr;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use protocol::TeamKey;
use protocol::studio_to_robot::{Include, ScriptKind};
use protocol::telemetry::TelemetryView;
use runtime::embedded::{EmbeddedConfig, EmbeddedRobot};

use super::{Action, Level, Message, Persisted, StartOptions};
use crate::link::{Client, Event, LinkError, RobotHello, render_rejection};

pub const EMBEDDED_LABEL: &str = "simulated robot";
const TELEMETRY_HZ: f64 = 2.0;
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
    pub telemetry: Option<TelemetryView>,
    pub frames: u64,
    pub scripts: Vec<String>,
    pub push: Option<PushState>,
}

enum Job {
    PushHfsm { name: String, source: String },
}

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
    ) -> Connection {
        let shared = Arc::new(Mutex::new(Shared::default()));
        let (jobs, rx) = mpsc::channel();
        let worker = Worker {
            label: label.clone(),
            addr,
            key,
            jobs: rx,
            shared: Arc::clone(&shared),
            reports,
            ctx: ctx.clone(),
        };
        // The worker ends when the connection (its job sender) is dropped.
        let _ = std::thread::Builder::new()
            .name(format!("robot {label}"))
            .spawn(move || worker.run());
        Connection {
            label,
            addr,
            shared,
            jobs,
        }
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
                Ok(Job::PushHfsm { name, source }) => self.push(&mut client, &name, &source),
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
            match client.next_event(Duration::from_millis(100)) {
                Ok(Some(Event::Telemetry { frame, .. })) => {
                    let view = TelemetryView::from(frame.as_ref());
                    self.with(|s| {
                        s.telemetry = Some(view);
                        s.last_seen = Some(Instant::now());
                        s.frames += 1;
                        s.error = None;
                    });
                }
                Ok(Some(Event::Log(_)) | None) => {}
                Err(e) => self.with(|s| s.error = Some(e.to_string())),
            }
        }
    }

    fn push(&self, client: &mut Client, name: &str, source: &str) {
        self.with(|s| s.push = Some(PushState::Busy(format!("pushing {name}…"))));
        let outcome = client
            .push(ScriptKind::Hfsm, name, source, PUSH_TIMEOUT)
            .and_then(|pushed| {
                client
                    .run_hfsm(name, PUSH_TIMEOUT)
                    .map(|ran| format!("{pushed}; {ran}"))
            });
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
        let scripts = client
            .list(Duration::from_secs(2))
            .ok()
            .map(|l| l.into_iter().map(|s| s.name).collect::<Vec<_>>());
        self.with(|s| {
            s.push = Some(state);
            if let Some(l) = scripts {
                s.scripts = l;
            }
        });
        let _ = self.reports.send(Message { level, text });
    }
}

pub struct Robots {
    pub list: Vec<Connection>,
    pub selected: Option<String>,
    pub embedded: Option<EmbeddedRobot>,
    reports: (Sender<Message>, Receiver<Message>),
    add_text: String,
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
            embedded: None,
            reports: mpsc::channel(),
            add_text: String::new(),
        };
        if options.embedded_robot {
            let key = TeamKey::generate();
            let config = EmbeddedConfig {
                key: Some(key.clone()),
                ..EmbeddedConfig::loopback("studio-robot", &options.workspace.join("behaviors"))
            };
            match EmbeddedRobot::start(config) {
                Ok(robot) => {
                    let conn = Connection::start(
                        ctx,
                        EMBEDDED_LABEL.to_owned(),
                        robot.addr,
                        Some(key),
                        r.reports.0.clone(),
                    );
                    messages.push(Message {
                        level: Level::Info,
                        text: format!("{EMBEDDED_LABEL} running on {}", robot.addr),
                    });
                    r.list.push(conn);
                    r.embedded = Some(robot);
                }
                Err(e) => messages.push(Message {
                    level: Level::Error,
                    text: format!("the {EMBEDDED_LABEL} did not start: {e:#}"),
                }),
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
        let conn = Connection::start(ctx, addr.to_owned(), sock, key, self.reports.0.clone());
        self.list.push(conn);
        Ok(addr.to_owned())
    }

    pub fn select(&mut self, label: &str) {
        if self.list.iter().any(|c| c.label == label) {
            self.selected = Some(label.to_owned());
        }
    }

    pub fn remove(&mut self, label: &str) {
        self.list
            .retain(|c| c.label != label || c.label == EMBEDDED_LABEL);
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

    /// Queue a push of an HFSM to the selected robot; its label.
    pub fn push_hfsm(&self, name: &str, source: String) -> Result<String, String> {
        let c = self
            .selected()
            .ok_or_else(|| "no robot selected: add one in the robot bar".to_owned())?;
        c.jobs
            .send(Job::PushHfsm {
                name: name.to_owned(),
                source,
            })
            .map_err(|_| format!("the connection to {} has ended", c.label))?;
        Ok(c.label.clone())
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
                if c.label != EMBEDDED_LABEL {
                    r.context_menu(|ui| {
                        if ui.button("Remove").clicked() {
                            actions.push(Action::RemoveRobot(c.label.clone()));
                            ui.close();
                        }
                    });
                }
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
            if let Some(c) = self.selected() {
                let s = c.shared();
                let (_, health) = health(&s);
                ui.label(format!("{}: {health}", c.label));
                if let Some(t) = &s.telemetry {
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

const GREEN: egui::Color32 = egui::Color32::from_rgb(80, 190, 110);
const AMBER: egui::Color32 = egui::Color32::from_rgb(230, 170, 50);
const RED: egui::Color32 = egui::Color32::from_rgb(230, 70, 70);

/// A status colour and a line: connected with telemetry, waiting, or why not.
fn health(s: &Shared) -> (egui::Color32, String) {
    match (&s.hello, s.last_seen) {
        (Some(h), Some(t)) if t.elapsed() < Duration::from_secs(3) => (
            GREEN,
            format!(
                "connected (robot {} of {}), {} frame(s), last {:.1} s ago",
                h.robot_id,
                h.team,
                s.frames,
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
