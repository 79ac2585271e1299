//! The studio's window, three views over one state: the HFSM editor
//! (project tree, graph of the open machine, inspector with the code
//! editor, validation panel), the HBM editor (behavior files), and the
//! monitor of the connected robots (live, or a recording replayed), with
//! the robot connection bar above them all.
//!
//! State is split three ways (CONVENTIONS, "The studio"): [`Persisted`]
//! (saved by eframe, `#[serde(default)]`), the [`Document`] (the project,
//! a plain serde struct, with undo), and transient state (connections,
//! caches, the graph widget's view). Panels never change the document:
//! they push [`Action`]s, drained once per frame in [`StudioApp::apply`].

pub mod behaviors;
pub mod catalog;
pub mod commands;
pub mod dialogs;
pub mod document;
pub mod findings;
pub mod graph;
pub mod inspector;
pub mod lua_text;
pub mod monitor;
pub mod robots;
pub mod tree;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use protocol::TeamKey;
use runtime::hfsm::Project;
use runtime::hfsm::validate::has_errors;
use serde::{Deserialize, Serialize};

use crate::gen_cmd::{default_output, generate_document};
use crate::history::{FRAME_BOUNDS, LogEntry, Sample};
use crate::link::now_ms;
use crate::replay::{Mark, Recording, Replay};
use behaviors::BehaviorAction;
pub use commands::UiCommand;
use dialogs::{Dialog, Pending};
pub use document::{Document, StudioCommand, autosave_path};
use robots::SimKind;

/// What the studio starts with.
#[derive(Debug, Clone)]
pub struct StartOptions {
    /// The project to open (else the last one, else `projects/attacker.hfsm.json`).
    pub project: Option<PathBuf>,
    /// Start the embedded simulated robot and connect to it.
    pub embedded_robot: bool,
    /// How many simulated attackers to start (with `embedded_robot`).
    pub simulated: usize,
    /// Behaviors directory (else `behaviors/` beside the project's folder).
    pub behaviors: Option<PathBuf>,
    /// The team key for robots the user adds.
    pub key: Option<TeamKey>,
    /// Where the default project and the workspace's behaviors are.
    pub workspace: PathBuf,
}

impl StartOptions {
    pub fn new(workspace: &Path) -> Self {
        Self {
            project: None,
            embedded_robot: true,
            simulated: 1,
            behaviors: None,
            key: None,
            workspace: workspace.to_path_buf(),
        }
    }

    fn default_project(&self) -> PathBuf {
        self.workspace.join("projects").join("attacker.hfsm.json")
    }
}

/// Saved by eframe between runs.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Persisted {
    pub last_project: Option<PathBuf>,
    /// Robots the user added, `HOST:PORT`.
    pub robots: Vec<String>,
    /// The robot pushes go to (its label).
    pub selected_robot: Option<String>,
    /// The view shown.
    pub view: View,
}

/// The window's three views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum View {
    #[default]
    Hfsm,
    Behaviors,
    Monitor,
}

impl View {
    pub const ALL: [View; 3] = [View::Hfsm, View::Behaviors, View::Monitor];

    pub fn label(self) -> &'static str {
        match self {
            View::Hfsm => "HFSM editor",
            View::Behaviors => "Behaviors",
            View::Monitor => "Monitor",
        }
    }
}

/// What the replay timeline asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReplayAction {
    Play(bool),
    Seek(u64),
    Speed(f64),
    Next(Mark),
    Robot(u32),
}

/// What is selected, in the tree and in the graph alike.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub enum Selection {
    #[default]
    None,
    Machine(String),
    State {
        machine: String,
        state: String,
    },
    Transition {
        machine: String,
        name: String,
    },
}

impl Selection {
    pub fn machine(&self) -> Option<&str> {
        match self {
            Selection::None => None,
            Selection::Machine(m)
            | Selection::State { machine: m, .. }
            | Selection::Transition { machine: m, .. } => Some(m),
        }
    }
}

/// What a panel asks for; carried out once per frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Edit(StudioCommand),
    Select(Selection),
    /// Select and put the code editor's cursor at this line.
    SelectLine(Selection, u32),
    /// Open a machine below the current one (a meta-state's machine).
    Descend(String),
    /// Show this machine (from the tree): the breadcrumbs become its path
    /// from the root.
    ShowMachine(String),
    /// Go back up to this breadcrumb.
    Breadcrumb(usize),
    Command(UiCommand),
    /// Open this file (after the unsaved-changes guard).
    OpenPath(PathBuf),
    NewPath(PathBuf),
    SaveAsPath(PathBuf),
    Recover(PathBuf),
    DiscardRecovery(PathBuf),
    /// The unsaved-changes guard's answer.
    Guard {
        save: bool,
        then: Pending,
    },
    CloseDialog,
    AddRobot(String),
    SelectRobot(String),
    RemoveRobot(String),
    View(View),
    Behavior(BehaviorAction),
    AddSimulated(SimKind),
    /// A two-team match with this many robots a team.
    StartMatch(u8),
    PauseSimulation(bool),
    RestartSimulation,
    /// Ask where to record / which recording to replay.
    AskRecord,
    AskReplay,
    StartRecording(PathBuf),
    StopRecording,
    OpenRecording(PathBuf),
    CloseReplay,
    Replay(ReplayAction),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

/// A line of the message list (bottom right) and the status bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub level: Level,
    pub text: String,
}

const MAX_MESSAGES: usize = 200;
const AUTOSAVE_AFTER: Duration = Duration::from_secs(1);

pub struct StudioApp {
    pub persisted: Persisted,
    pub doc: Document,
    pub selection: Selection,
    /// Breadcrumbs: the machines from the one first opened down to the one shown.
    pub path: Vec<String>,
    pub messages: Vec<Message>,
    pub findings: findings::FindingsCache,
    pub catalog: catalog::Catalog,
    pub robots: robots::Robots,
    pub dialog: Option<Dialog>,
    pub behaviors: behaviors::BehaviorEditor,
    pub monitor: monitor::MonitorState,
    /// A recording being replayed (the monitor shows it instead of live).
    pub replay: Option<Replay>,
    /// The replayed robot (its id).
    pub replay_robot: Option<u32>,
    /// (robot send time, arrival) to the frame first drawn on screen (ms),
    /// of the last frames shown live in the monitor.
    pub screen_latency: std::collections::VecDeque<(i64, i64)>,
    last_drawn_seq: Option<(String, u64)>,
    graph: graph::GraphView,
    editor: inspector::EditorState,
    actions: Vec<Action>,
    options: StartOptions,
    /// The document version last autosaved and when it changed last.
    autosaved: u64,
    changed_at: Instant,
    allow_close: bool,
    shown_title: String,
    started: Instant,
    /// Time from start to the end of the first frame.
    pub first_frame: Option<Duration>,
}

impl StudioApp {
    /// The studio as eframe creates it: persisted state from storage.
    pub fn new(cc: &eframe::CreationContext<'_>, options: StartOptions) -> Self {
        let persisted: Persisted = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        Self::with_state(&cc.egui_ctx, options, persisted)
    }

    pub fn with_state(ctx: &egui::Context, options: StartOptions, persisted: Persisted) -> Self {
        let started = Instant::now();
        let mut messages = Vec::new();
        let wanted = options
            .project
            .clone()
            .or_else(|| persisted.last_project.clone().filter(|p| p.is_file()))
            .unwrap_or_else(|| options.default_project());
        let doc = match Document::open(&wanted) {
            Ok(d) => d,
            Err(e) => {
                messages.push(Message {
                    level: Level::Error,
                    text: format!("cannot open the project: {e}"),
                });
                Document::new(Project::new("untitled"), None)
            }
        };
        let catalog = catalog::Catalog::new(behaviors_dir(&options, doc.path.as_deref()));
        let robots = robots::Robots::start(ctx, &options, &persisted, &mut messages);
        let mut app = Self {
            persisted,
            selection: Selection::None,
            path: Vec::new(),
            messages,
            findings: findings::FindingsCache::default(),
            catalog,
            robots,
            dialog: None,
            behaviors: behaviors::BehaviorEditor::default(),
            monitor: monitor::MonitorState::default(),
            replay: None,
            replay_robot: None,
            screen_latency: std::collections::VecDeque::new(),
            last_drawn_seq: None,
            graph: graph::GraphView::default(),
            editor: inspector::EditorState::default(),
            actions: Vec::new(),
            autosaved: doc.version,
            changed_at: Instant::now(),
            allow_close: false,
            shown_title: String::new(),
            started,
            first_frame: None,
            options,
            doc,
        };
        app.reset_view();
        app.offer_recovery();
        app
    }

    /// Show the root machine, nothing selected.
    fn reset_view(&mut self) {
        self.path = vec![self.doc.project.root.clone()];
        if self.doc.project.machine(&self.doc.project.root).is_none()
            && let Some(m) = self.doc.project.machines.first()
        {
            self.path = vec![m.name.clone()];
        }
        self.selection = Selection::None;
        if let Some(p) = &self.doc.path {
            self.persisted.last_project = Some(p.clone());
        }
    }

    /// An autosave newer than the project's file is offered back.
    fn offer_recovery(&mut self) {
        let Some(path) = self.doc.path.clone() else {
            return;
        };
        let auto = autosave_path(&path);
        let Ok(recovered) = Project::load(&auto) else {
            return;
        };
        if recovered == self.doc.project {
            let _ = std::fs::remove_file(&auto);
            return;
        }
        self.dialog = Some(Dialog::Recover {
            project: path,
            autosave: auto,
        });
    }

    pub fn say(&mut self, level: Level, text: impl Into<String>) {
        self.messages.push(Message {
            level,
            text: text.into(),
        });
        if self.messages.len() > MAX_MESSAGES {
            self.messages.remove(0);
        }
    }

    /// The machine shown in the graph.
    pub fn current_machine(&self) -> Option<&str> {
        self.path.last().map(String::as_str)
    }

    pub fn queue(&mut self, action: Action) {
        self.actions.push(action);
    }

    /// Carry out the queued actions (once per frame, after the panels).
    pub fn apply(&mut self, ctx: &egui::Context) {
        let actions = std::mem::take(&mut self.actions);
        if !actions.is_empty() {
            // The frame was drawn before the change: show the new state.
            ctx.request_repaint();
        }
        for a in actions {
            self.apply_one(ctx, a);
        }
        self.keep_view_valid();
    }

    #[allow(clippy::too_many_lines)] // one arm per action
    fn apply_one(&mut self, ctx: &egui::Context, action: Action) {
        match action {
            Action::Edit(cmd) => {
                let follow = cmd.clone();
                match self.doc.apply(cmd) {
                    Ok(()) => {
                        self.changed_at = Instant::now();
                        self.follow_edit(&follow);
                    }
                    Err(e) => self.say(Level::Error, e),
                }
            }
            Action::Select(s) => self.select(s),
            Action::SelectLine(s, line) => {
                self.select(s);
                self.editor.goto_line = Some(line);
            }
            Action::Descend(m) => {
                if self.doc.project.machine(&m).is_some() {
                    self.path.push(m.clone());
                    self.selection = Selection::Machine(m);
                }
            }
            Action::ShowMachine(m) => self.show_machine(&m),
            Action::Breadcrumb(i) => {
                self.path.truncate(i + 1);
                if let Some(m) = self.path.last() {
                    self.selection = Selection::Machine(m.clone());
                }
            }
            Action::Command(c) => self.run_command(ctx, c),
            Action::OpenPath(p) => self.guarded(ctx, Pending::Open(p)),
            Action::NewPath(p) => self.guarded(ctx, Pending::New(p)),
            Action::SaveAsPath(p) => {
                if self.save_to(&p) {
                    self.dialog = None;
                    self.persisted.last_project = Some(p.clone());
                    self.catalog = catalog::Catalog::new(behaviors_dir(&self.options, Some(&p)));
                }
            }
            Action::Recover(auto) => {
                match Project::load(&auto) {
                    Ok(p) => {
                        self.doc.recover(p);
                        self.say(
                            Level::Info,
                            format!("recovered the unsaved edits from {}", auto.display()),
                        );
                    }
                    Err(e) => self.say(Level::Error, format!("cannot recover: {e}")),
                }
                self.dialog = None;
                self.reset_view();
            }
            Action::DiscardRecovery(auto) => {
                let _ = std::fs::remove_file(&auto);
                self.dialog = None;
            }
            Action::Guard { save, then } => {
                self.dialog = None;
                if save {
                    let errors = self.behaviors.save_all();
                    let failed = !errors.is_empty();
                    for e in errors {
                        self.say(Level::Error, e);
                    }
                    if failed || (self.doc.dirty() && !self.save()) {
                        return;
                    }
                }
                if !save {
                    self.discard_autosave();
                }
                self.carry_out(ctx, then);
            }
            Action::CloseDialog => self.dialog = None,
            Action::AddRobot(addr) => {
                let addr = addr.trim().to_owned();
                match self.robots.add(ctx, &addr, self.options.key.clone()) {
                    Ok(label) => {
                        if !self.persisted.robots.contains(&addr) {
                            self.persisted.robots.push(addr);
                        }
                        self.persisted.selected_robot = Some(label.clone());
                        self.robots.select(&label);
                        self.say(Level::Info, format!("connecting to {label}"));
                    }
                    Err(e) => self.say(Level::Error, e),
                }
            }
            Action::SelectRobot(label) => {
                self.robots.select(&label);
                self.persisted.selected_robot = Some(label);
            }
            Action::RemoveRobot(label) => {
                self.robots.remove(&label);
                self.persisted.robots.retain(|r| *r != label);
            }
            Action::View(v) => self.persisted.view = v,
            Action::Behavior(b) => self.behavior_action(b),
            Action::AddSimulated(kind) => match self.robots.add_simulated(ctx, kind) {
                Ok(m) => self.say(Level::Info, m),
                Err(e) => self.say(Level::Error, e),
            },
            Action::StartMatch(players) => match self.robots.start_match(ctx, players) {
                Ok(m) => self.say(Level::Info, m),
                Err(e) => self.say(Level::Error, e),
            },
            Action::PauseSimulation(p) => {
                self.robots.pause_simulation(p);
                self.say(
                    Level::Info,
                    if p {
                        "simulation paused"
                    } else {
                        "simulation resumed"
                    },
                );
            }
            Action::RestartSimulation => {
                for r in self.robots.restart_simulation(ctx) {
                    match r {
                        Ok(m) => self.say(Level::Info, m),
                        Err(e) => self.say(Level::Error, e),
                    }
                }
            }
            Action::AskRecord => {
                let dir = self.options.workspace.join("recordings");
                let name = format!("session-{}.mcap", now_ms() / 1000);
                self.dialog = Some(Dialog::path(
                    dialogs::PathKind::Record,
                    dir.join(name).display().to_string(),
                ));
            }
            Action::AskReplay => {
                let last = self
                    .robots
                    .recording_status()
                    .map(|r| r.0)
                    .or_else(|| self.replay.as_ref().map(|r| r.rec.path.clone()));
                self.dialog = Some(Dialog::path(
                    dialogs::PathKind::Replay,
                    last.map_or_else(String::new, |p| p.display().to_string()),
                ));
            }
            Action::StartRecording(p) => {
                if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
                    let _ = std::fs::create_dir_all(dir);
                }
                match self.robots.start_recording(&p) {
                    Ok(()) => {
                        self.dialog = None;
                        self.say(Level::Info, format!("recording to {}", p.display()));
                    }
                    Err(e) => {
                        self.dialog = Some(Dialog::path_with_error(
                            dialogs::PathKind::Record,
                            p.display().to_string(),
                            e,
                        ));
                    }
                }
            }
            Action::StopRecording => match self.robots.stop_recording() {
                Ok(m) => self.say(Level::Info, m),
                Err(e) => self.say(Level::Error, e),
            },
            Action::OpenRecording(p) => self.open_recording(&p),
            Action::CloseReplay => {
                self.replay = None;
                self.say(Level::Info, "back to live telemetry");
            }
            Action::Replay(r) => self.replay_action(r),
        }
    }

    /// Open a recording for replay in the monitor.
    pub fn open_recording(&mut self, p: &Path) {
        match Recording::open(p) {
            Ok(rec) => {
                self.dialog = None;
                self.say(
                    Level::Info,
                    format!(
                        "replaying {} ({} frame(s) of {} robot(s), {:.0} s)",
                        p.display(),
                        rec.frames(),
                        rec.robots.len(),
                        (rec.end_ms - rec.start_ms) as f64 / 1000.0
                    ),
                );
                if let Some(why) = &rec.damaged {
                    self.say(Level::Error, format!("{}: {why}", p.display()));
                }
                self.replay_robot = rec.robots.keys().next().copied();
                self.replay = Some(Replay::new(rec));
                self.persisted.view = View::Monitor;
            }
            Err(e) => {
                self.dialog = Some(Dialog::path_with_error(
                    dialogs::PathKind::Replay,
                    p.display().to_string(),
                    format!("{e:#}"),
                ));
            }
        }
    }

    fn replay_action(&mut self, a: ReplayAction) {
        let Some(r) = self.replay.as_mut() else {
            return;
        };
        match a {
            ReplayAction::Play(on) => r.play(on),
            ReplayAction::Seek(t) => r.seek(t),
            ReplayAction::Speed(x) => r.speed = x,
            ReplayAction::Robot(id) => self.replay_robot = Some(id),
            ReplayAction::Next(mark) => match r.rec.next_mark(r.cursor_ms, mark) {
                Some(t) => r.seek(t),
                None => {
                    let what = match mark {
                        Mark::ScriptError => "script error",
                        Mark::Transition => "HFSM transition",
                    };
                    self.say(Level::Info, format!("no {what} after this moment"));
                }
            },
        }
    }

    /// The behaviors directory of the current project.
    pub fn behaviors_dir(&self) -> PathBuf {
        self.catalog.dir().to_path_buf()
    }

    fn behavior_action(&mut self, b: BehaviorAction) {
        match b {
            BehaviorAction::Open(name) => {
                let dir = self.behaviors_dir();
                if let Err(e) = self.behaviors.open(&dir, &name) {
                    self.say(Level::Error, e);
                }
            }
            BehaviorAction::Close(i) => self.behaviors.close(i),
            BehaviorAction::Save => match self.behaviors.save() {
                Ok(m) => {
                    self.catalog.invalidate();
                    self.say(Level::Info, m);
                }
                Err(e) => self.say(Level::Error, e),
            },
            BehaviorAction::Push => {
                let r = self.behaviors.pushable().and_then(|(name, src)| {
                    self.robots.push_behavior(&name, src).map(|r| (name, r))
                });
                match r {
                    Ok((name, robot)) => {
                        self.say(Level::Info, format!("pushing {name} to {robot}…"));
                    }
                    Err(e) => self.say(Level::Error, e),
                }
            }
            BehaviorAction::RunAlone => {
                let Some(name) = self.behaviors.current().map(|t| t.name.clone()) else {
                    self.say(Level::Error, "no behavior open to run");
                    return;
                };
                match self.robots.run_behavior(&name) {
                    Ok(robot) => self.say(Level::Info, format!("{robot}: running {name} alone…")),
                    Err(e) => self.say(Level::Error, e),
                }
            }
            BehaviorAction::RunHfsm => {
                let name = self
                    .robots
                    .selected()
                    .and_then(|c| c.shared().hello.as_ref().and_then(|h| h.hfsm.clone()))
                    .or_else(|| {
                        self.doc
                            .path
                            .as_deref()
                            .map(runtime::runner::hfsm_script_name)
                    });
                let Some(name) = name else {
                    self.say(
                        Level::Error,
                        "no HFSM to run: push one from the HFSM editor",
                    );
                    return;
                };
                match self.robots.run_hfsm(&name) {
                    Ok(robot) => {
                        self.say(Level::Info, format!("{robot}: running the HFSM {name}…"));
                    }
                    Err(e) => self.say(Level::Error, e),
                }
            }
        }
    }

    fn select(&mut self, s: Selection) {
        if let Some(m) = s.machine()
            && self.current_machine() != Some(m)
        {
            let m = m.to_owned();
            self.show_machine(&m);
        }
        self.selection = s;
    }

    /// Breadcrumbs for `machine`: its path of meta-states from the root,
    /// or the machine alone when the root does not reach it.
    fn show_machine(&mut self, machine: &str) {
        if let Some(i) = self.path.iter().position(|m| m == machine) {
            self.path.truncate(i + 1);
        } else {
            self.path = machine_path(&self.doc.project, machine);
        }
        self.selection = Selection::Machine(machine.to_owned());
    }

    /// After an edit: names in the selection and breadcrumbs follow renames.
    fn follow_edit(&mut self, cmd: &StudioCommand) {
        match cmd {
            StudioCommand::RenameMachine { from, to } => {
                for m in &mut self.path {
                    if m == from {
                        m.clone_from(to);
                    }
                }
                if self.selection.machine() == Some(from) {
                    self.selection = match std::mem::take(&mut self.selection) {
                        Selection::Machine(_) => Selection::Machine(to.clone()),
                        Selection::State { state, .. } => Selection::State {
                            machine: to.clone(),
                            state,
                        },
                        Selection::Transition { name, .. } => Selection::Transition {
                            machine: to.clone(),
                            name,
                        },
                        Selection::None => Selection::None,
                    };
                }
            }
            StudioCommand::AddMachine { name } => self.show_machine(name),
            StudioCommand::RenameState { machine, from, to }
                if self.selection
                    == (Selection::State {
                        machine: machine.clone(),
                        state: from.clone(),
                    }) =>
            {
                self.selection = Selection::State {
                    machine: machine.clone(),
                    state: to.clone(),
                };
            }
            StudioCommand::RenameTransition { machine, from, to }
                if self.selection
                    == (Selection::Transition {
                        machine: machine.clone(),
                        name: from.clone(),
                    }) =>
            {
                self.selection = Selection::Transition {
                    machine: machine.clone(),
                    name: to.clone(),
                };
            }
            StudioCommand::AddState { machine, name, .. } => {
                self.selection = Selection::State {
                    machine: machine.clone(),
                    state: name.clone(),
                };
            }
            StudioCommand::AddTransition { machine, name, .. } => {
                self.selection = Selection::Transition {
                    machine: machine.clone(),
                    name: name.clone(),
                };
            }
            _ => {}
        }
    }

    /// Drop breadcrumbs and selections that undo, delete or rename removed.
    fn keep_view_valid(&mut self) {
        let p = &self.doc.project;
        self.path.retain(|m| p.machine(m).is_some());
        if self.path.is_empty() {
            let first = p
                .machine(&p.root)
                .map(|m| m.name.clone())
                .or_else(|| p.machines.first().map(|m| m.name.clone()));
            self.path.extend(first);
        }
        let valid = match &self.selection {
            Selection::None => true,
            Selection::Machine(m) => p.machine(m).is_some(),
            Selection::State { machine, state } => {
                p.machine(machine).is_some_and(|m| m.state(state).is_some())
            }
            Selection::Transition { machine, name } => p
                .machine(machine)
                .is_some_and(|m| m.transitions.iter().any(|t| t.name == *name)),
        };
        if !valid {
            self.selection = Selection::None;
        }
    }

    fn run_command(&mut self, ctx: &egui::Context, c: UiCommand) {
        match c {
            UiCommand::Undo => {
                if let Some(l) = self.doc.undo_label() {
                    self.doc.undo();
                    self.say(Level::Info, format!("undid: {l}"));
                }
            }
            UiCommand::Redo => {
                if let Some(l) = self.doc.redo_label() {
                    self.doc.redo();
                    self.say(Level::Info, format!("redid: {l}"));
                }
            }
            UiCommand::Save => {
                self.save();
            }
            UiCommand::SaveAs => {
                self.dialog = Some(Dialog::path(
                    dialogs::PathKind::SaveAs,
                    self.suggested_path("copy"),
                ));
            }
            UiCommand::Open => {
                self.dialog = Some(Dialog::path(
                    dialogs::PathKind::Open,
                    self.doc
                        .path
                        .as_deref()
                        .map_or_else(String::new, |p| p.display().to_string()),
                ));
            }
            UiCommand::New => {
                self.dialog = Some(Dialog::path(
                    dialogs::PathKind::New,
                    self.suggested_path("untitled"),
                ));
            }
            UiCommand::Generate => {
                self.generate();
            }
            UiCommand::Push => self.push(),
            UiCommand::Quit => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
        }
    }

    /// `projects/<name>.hfsm.json` beside the current project.
    fn suggested_path(&self, name: &str) -> String {
        let dir = self.doc.path.as_deref().and_then(Path::parent).map_or_else(
            || self.options.workspace.join("projects"),
            Path::to_path_buf,
        );
        let taken = |n: &str| dir.join(format!("{n}.hfsm.json")).exists();
        let n = document::fresh_name(taken, name);
        dir.join(format!("{n}.hfsm.json")).display().to_string()
    }

    /// Run `then` now, or after asking what to do with unsaved changes.
    fn guarded(&mut self, ctx: &egui::Context, then: Pending) {
        if self.doc.dirty() {
            self.dialog = Some(Dialog::Unsaved { then });
        } else {
            self.dialog = None;
            self.carry_out(ctx, then);
        }
    }

    fn carry_out(&mut self, ctx: &egui::Context, then: Pending) {
        match then {
            Pending::Open(p) => match Document::open(&p) {
                Ok(d) => {
                    self.doc = d;
                    self.catalog = catalog::Catalog::new(behaviors_dir(&self.options, Some(&p)));
                    self.autosaved = self.doc.version;
                    self.reset_view();
                    self.say(Level::Info, format!("opened {}", p.display()));
                    self.offer_recovery();
                }
                Err(e) => {
                    self.say(Level::Error, format!("cannot open: {e}"));
                    self.dialog = Some(Dialog::path_with_error(
                        dialogs::PathKind::Open,
                        p.display().to_string(),
                        e.to_string(),
                    ));
                }
            },
            Pending::New(p) => {
                if p.exists() {
                    self.dialog = Some(Dialog::path_with_error(
                        dialogs::PathKind::New,
                        p.display().to_string(),
                        format!(
                            "{} exists already: open it, or choose another name",
                            p.display()
                        ),
                    ));
                    return;
                }
                let name = p
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let name = name.strip_suffix(".hfsm.json").unwrap_or(&name).to_owned();
                let mut d = Document::new(Project::new(&name), None);
                if let Err(e) = d.save_as(&p) {
                    self.dialog = Some(Dialog::path_with_error(
                        dialogs::PathKind::New,
                        p.display().to_string(),
                        format!("cannot create {}: {e}", p.display()),
                    ));
                    return;
                }
                self.doc = d;
                self.catalog = catalog::Catalog::new(behaviors_dir(&self.options, Some(&p)));
                self.autosaved = self.doc.version;
                self.reset_view();
                self.say(Level::Info, format!("created {}", p.display()));
            }
            Pending::Close => {
                self.allow_close = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    fn discard_autosave(&self) {
        if let Some(p) = &self.doc.path {
            let _ = std::fs::remove_file(autosave_path(p));
        }
    }

    /// Save to the document's file (or ask where); true when saved.
    pub fn save(&mut self) -> bool {
        match self.doc.path.clone() {
            Some(p) => self.save_to(&p),
            None => {
                self.dialog = Some(Dialog::path(
                    dialogs::PathKind::SaveAs,
                    self.suggested_path("untitled"),
                ));
                false
            }
        }
    }

    fn save_to(&mut self, p: &Path) -> bool {
        match self.doc.save_as(p) {
            Ok(()) => {
                self.autosaved = self.doc.version;
                self.say(Level::Info, format!("saved {}", p.display()));
                true
            }
            Err(e) => {
                self.say(Level::Error, format!("cannot save {}: {e}", p.display()));
                false
            }
        }
    }

    /// The generated Lua of the document, or why not.
    fn generated(&mut self, what: &str) -> Option<(PathBuf, String)> {
        let Some(path) = self.doc.path.clone() else {
            self.say(Level::Error, format!("not {what}: save the project first"));
            return None;
        };
        let findings = self.findings.get(&self.doc, &self.catalog);
        if has_errors(findings) {
            let n = findings
                .iter()
                .filter(|f| f.severity == runtime::hfsm::Severity::Error)
                .count();
            let first = findings
                .first()
                .map(|f| format!("{}: {}", f.location.describe(), f.message))
                .unwrap_or_default();
            self.say(
                Level::Error,
                format!("not {what}: {n} error(s) remain, first {first}"),
            );
            return None;
        }
        match generate_document(&self.doc.project, &path) {
            Ok(lua) => Some((path, lua)),
            Err(e) => {
                self.say(Level::Error, format!("not {what}: {e}"));
                None
            }
        }
    }

    /// Write the generated Lua next to the project; its path when written.
    pub fn generate(&mut self) -> Option<PathBuf> {
        let (path, lua) = self.generated("generated")?;
        let out = default_output(&path);
        match runtime::fsutil::write_atomic(&out, lua.as_bytes()) {
            Ok(()) => {
                self.say(Level::Info, format!("generated {}", out.display()));
                Some(out)
            }
            Err(e) => {
                self.say(Level::Error, format!("cannot write {}: {e}", out.display()));
                None
            }
        }
    }

    /// Push the project to the selected robot (it generates the Lua and
    /// keeps the project as its file) and run it. Refused here while the
    /// project has errors.
    fn push(&mut self) {
        let Some((path, _lua)) = self.generated("pushed") else {
            return;
        };
        let name = runtime::runner::hfsm_script_name(&path);
        match self.robots.push_hfsm(&name, self.doc.project.to_json()) {
            Ok(robot) => self.say(Level::Info, format!("pushing {name} to {robot}…")),
            Err(e) => self.say(Level::Error, format!("not pushed: {e}")),
        }
    }

    /// Shortcuts first, so that text fields do not see them.
    /// In the HBM editor Save and Push act on the behavior file, and the
    /// text editor keeps its own undo.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        let view = self.persisted.view;
        for c in UiCommand::ALL {
            let action = match (view, c) {
                (View::Hfsm, c) => Action::Command(c),
                (View::Behaviors, UiCommand::Save) => Action::Behavior(BehaviorAction::Save),
                (View::Behaviors, UiCommand::Push) => Action::Behavior(BehaviorAction::Push),
                (_, UiCommand::Undo | UiCommand::Redo | UiCommand::Generate | UiCommand::Push) => {
                    continue;
                }
                (_, c) => Action::Command(c),
            };
            if let Some(s) = c.shortcut()
                && ctx.input_mut(|i| i.consume_shortcut(&s))
            {
                self.queue(action);
            }
        }
    }

    fn autosave(&mut self) {
        if self.doc.version != self.autosaved && self.changed_at.elapsed() >= AUTOSAVE_AFTER {
            if let Err(e) = self.doc.autosave() {
                self.say(Level::Error, format!("autosave failed: {e}"));
            }
            self.autosaved = self.doc.version;
        }
    }

    fn close_guard(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested())
            && !self.allow_close
            && (self.doc.dirty() || self.behaviors.dirty())
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.dialog = Some(Dialog::Unsaved {
                then: Pending::Close,
            });
        }
    }

    fn title(&self) -> String {
        let name = self
            .doc
            .path
            .as_deref()
            .map_or_else(|| "untitled".to_owned(), |p| p.display().to_string());
        format!(
            "{}{name} — ThinkingCap Studio",
            if self.doc.dirty() { "● " } else { "" }
        )
    }

    /// One frame of the whole window.
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.shortcuts(&ctx);
        self.close_guard(&ctx);
        let mut actions = std::mem::take(&mut self.actions);
        for r in self.robots.poll() {
            self.say(r.level, r.text);
        }
        self.catalog.refresh(self.robots.selected_scripts());
        let findings = self.findings.get(&self.doc, &self.catalog).to_vec();
        if let Some(r) = self.replay.as_mut() {
            r.tick(Instant::now());
            if r.playing {
                ctx.request_repaint();
            }
        }
        let menu = commands::MenuState {
            view: self.persisted.view,
            recording: self.robots.recording_status().is_some(),
            replaying: self.replay.is_some(),
            paused: self.robots.simulation_paused(),
            simulated: self.robots.simulations(),
        };
        egui::Panel::top("menu").show(ui, |ui| {
            commands::menu_bar(ui, &self.doc, menu, &mut actions);
        });
        egui::Panel::top("robots").show(ui, |ui| {
            self.robots.bar(ui, &mut actions);
        });
        match self.persisted.view {
            View::Hfsm => self.hfsm_view(ui, &findings, &mut actions),
            View::Behaviors => self.behaviors_view(ui, &mut actions),
            View::Monitor => self.monitor_view(ui, &mut actions),
        }
        if let Some(d) = self.dialog.as_mut() {
            d.show(&ctx, &mut actions);
        }
        self.actions = actions;
        self.apply(&ctx);
        self.autosave();
        let title = self.title();
        if title != self.shown_title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.shown_title = title;
        }
        if self.first_frame.is_none() {
            self.first_frame = Some(self.started.elapsed());
        }
        // Autosave and robot health need a clock even when nothing moves.
        ctx.request_repaint_after(Duration::from_millis(500));
    }

    fn hfsm_view(
        &mut self,
        ui: &mut egui::Ui,
        findings: &[runtime::hfsm::Finding],
        actions: &mut Vec<Action>,
    ) {
        let active = self
            .robots
            .selected()
            .and_then(|c| c.shared().telemetry().and_then(|t| t.hfsm_path.clone()));
        let Self {
            doc,
            selection,
            path,
            messages,
            catalog,
            graph,
            editor,
            ..
        } = self;
        egui::Panel::bottom("status")
            .resizable(true)
            .default_size(150.0)
            .show(ui, |ui| {
                findings::panel(ui, findings, messages, actions);
            });
        egui::Panel::left("tree")
            .resizable(true)
            .default_size(240.0)
            .show(ui, |ui| {
                tree::show(ui, &doc.project, selection, path, findings, actions);
            });
        egui::Panel::right("inspector")
            .resizable(true)
            .default_size(420.0)
            .show(ui, |ui| {
                inspector::show(ui, doc, selection, editor, catalog, findings, actions);
            });
        graph.active_path = active;
        egui::CentralPanel::default_margins().show(ui, |ui| {
            graph.show(ui, doc, path, selection, findings, actions);
        });
    }

    fn behaviors_view(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        egui::Panel::bottom("behavior-messages")
            .resizable(true)
            .default_size(110.0)
            .show(ui, |ui| findings::messages_list(ui, &self.messages));
        let conn = self.robots.selected();
        let shared = conn.map(robots::Connection::shared);
        let name = self.behaviors.current().map(|t| t.name.clone());
        let side = behaviors::RobotSide {
            label: conn.map(|c| c.label.as_str()),
            push: shared
                .as_ref()
                .zip(name.as_ref())
                .and_then(|(s, n)| s.behavior_push.get(n)),
            run: shared.as_ref().and_then(|s| s.run.as_ref()),
            behavior: shared
                .as_ref()
                .and_then(|s| s.telemetry())
                .map(|t| t.behavior.as_str()),
            hfsm: shared
                .as_ref()
                .and_then(|s| s.telemetry())
                .and_then(|t| t.hfsm_path.as_deref()),
            errors: shared
                .as_ref()
                .map(|s| s.history.logs.iter().collect())
                .unwrap_or_default(),
        };
        let mut out = Vec::new();
        behaviors::show(
            ui,
            &mut self.behaviors,
            self.catalog.files(),
            &side,
            &mut out,
        );
        drop(side);
        drop(shared);
        actions.extend(out.into_iter().map(Action::Behavior));
    }

    fn monitor_view(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let now = now_ms();
        // The log lines of every robot (live) or of the recording.
        let mut logs: Vec<(String, LogEntry)> = Vec::new();
        let robot_labels: Vec<String>;
        if let Some(r) = &self.replay {
            robot_labels = r
                .rec
                .robots
                .keys()
                .map(|id| format!("robot {id}"))
                .collect();
            logs.extend(
                r.rec
                    .logs_at(r.cursor_ms)
                    .iter()
                    .map(|e| (format!("robot {}", e.robot), e.clone())),
            );
        } else {
            robot_labels = self.robots.list.iter().map(|c| c.label.clone()).collect();
            for c in &self.robots.list {
                let s = c.shared();
                logs.extend(s.history.logs.iter().map(|e| (c.label.clone(), e.clone())));
            }
            logs.sort_by_key(|(_, e)| e.received_ms);
        }
        egui::Panel::bottom("log-console")
            .resizable(true)
            .default_size(170.0)
            .show(ui, |ui| {
                monitor::log_console(ui, &logs, &mut self.monitor, &robot_labels);
            });
        if let Some(r) = &self.replay {
            egui::Panel::top("timeline").show(ui, |ui| timeline(ui, r, self.replay_robot, actions));
        }
        egui::Panel::left("robots-list")
            .resizable(true)
            .default_size(230.0)
            .show(ui, |ui| match &self.replay {
                Some(r) => replay_robots(ui, r, self.replay_robot, actions),
                None => robots_list(ui, &self.robots, now, actions),
            });
        let monitor = &mut self.monitor;
        egui::CentralPanel::default_margins().show(ui, |ui| {
            if let Some(r) = &self.replay {
                let Some(id) = self.replay_robot else {
                    ui.label("The recording has no robot.");
                    return;
                };
                let frames = r.rec.frames_at(id, r.cursor_ms, FRAME_BOUNDS);
                let label = format!("robot {id} (replay)");
                let view = monitor::RobotView {
                    label: &label,
                    frames,
                    now_ms: r.cursor_ms,
                    rate_hz: rate(frames, r.cursor_ms),
                    latency_ms: frames.last().map(Sample::latency_ms),
                };
                monitor::show(ui, &view, monitor);
                return;
            }
            let Some(c) = self.robots.selected() else {
                ui.heading("No robot");
                ui.label("Add a robot in the bar above, or start a simulated one from the Simulation menu.");
                return;
            };
            let mut s = c.shared();
            let rate_hz = s.history.rate_hz(now, 2000);
            let latency_ms = s.history.latency_ms(30);
            if let Some(latest) = s.history.latest() {
                let key = (c.label.clone(), latest.frame.seq);
                if self.last_drawn_seq.as_ref() != Some(&key) {
                    self.screen_latency.push_back((
                        now as i64 - latest.frame.sent_ms as i64,
                        now as i64 - latest.received_ms as i64,
                    ));
                    if self.screen_latency.len() > 10_000 {
                        self.screen_latency.pop_front();
                    }
                    self.last_drawn_seq = Some(key);
                }
            }
            let view = monitor::RobotView {
                label: &c.label,
                frames: s.history.frames.as_slice(),
                now_ms: now,
                rate_hz,
                latency_ms,
            };
            monitor::show(ui, &view, monitor);
        });
    }
}

impl eframe::App for StudioApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.persisted);
    }
}

/// Frames per second over the two seconds before `now_ms`.
fn rate(frames: &[Sample], now_ms: u64) -> f64 {
    let from = now_ms.saturating_sub(2000);
    frames
        .iter()
        .rev()
        .take_while(|s| s.received_ms >= from)
        .count() as f64
        / 2.0
}

/// Every connected robot with its health: messages/s, last seen, latency.
fn robots_list(ui: &mut egui::Ui, robots: &robots::Robots, now: u64, actions: &mut Vec<Action>) {
    ui.strong("Robots");
    for c in &robots.list {
        let s = c.shared();
        let (color, health) = robots::health(&s);
        let selected = robots.selected.as_deref() == Some(c.label.as_str());
        ui.horizontal(|ui| {
            let r = ui
                .selectable_label(
                    selected,
                    egui::RichText::new(format!("🔴 {}", c.label)).color(color),
                )
                .on_hover_text(format!("{} — {health}", c.addr));
            if r.clicked() {
                actions.push(Action::SelectRobot(c.label.clone()));
            }
            if ui
                .small_button("✖")
                .on_hover_text(format!("remove {}", c.label))
                .clicked()
            {
                actions.push(Action::RemoveRobot(c.label.clone()));
            }
        });
        let seen = s.last_seen.map_or_else(
            || "never".to_owned(),
            |t| format!("{:.1} s ago", t.elapsed().as_secs_f64()),
        );
        ui.label(
            egui::RichText::new(format!(
                "   {:.1} msg/s · seen {seen} · latency {}",
                s.history.rate_hz(now, 2000),
                s.history
                    .latency_ms(30)
                    .map_or_else(|| "-".to_owned(), |l| format!("{l} ms"))
            ))
            .small(),
        );
        if let Some(t) = s.telemetry() {
            ui.label(
                egui::RichText::new(format!(
                    "   {} · {}",
                    t.hfsm_path.as_deref().unwrap_or("-"),
                    if t.behavior.is_empty() {
                        "-"
                    } else {
                        &t.behavior
                    }
                ))
                .small()
                .weak(),
            );
        }
    }
    ui.separator();
    ui.weak("Add robots by address in the bar above; the Simulation menu starts simulated ones.");
}

fn replay_robots(ui: &mut egui::Ui, r: &Replay, selected: Option<u32>, actions: &mut Vec<Action>) {
    ui.strong("Robots in the recording");
    for (id, frames) in &r.rec.robots {
        // A second robot with the same id is named with its address.
        let name = r
            .rec
            .labels
            .get(id)
            .map_or_else(|| id.to_string(), Clone::clone);
        let label = format!("robot {name} ({} frames)", frames.len());
        if ui.selectable_label(selected == Some(*id), label).clicked() {
            actions.push(Action::Replay(ReplayAction::Robot(*id)));
        }
    }
}

/// The replay timeline: play/pause, speed, scrub, jumps.
fn timeline(ui: &mut egui::Ui, r: &Replay, robot: Option<u32>, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        ui.strong("Replay");
        ui.label(
            r.rec
                .path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
        );
        let play = if r.playing { "Pause" } else { "⏵ Play" };
        if ui.button(play).clicked() {
            actions.push(Action::Replay(ReplayAction::Play(!r.playing)));
        }
        let mut speed = r.speed;
        egui::ComboBox::from_id_salt("replay-speed")
            .selected_text(format!("{speed}×"))
            .show_ui(ui, |ui| {
                for x in [0.25, 0.5, 1.0, 2.0, 4.0, 8.0] {
                    ui.selectable_value(&mut speed, x, format!("{x}×"));
                }
            });
        if (speed - r.speed).abs() > f64::EPSILON {
            actions.push(Action::Replay(ReplayAction::Speed(speed)));
        }
        let mut pos = r.position_s();
        ui.spacing_mut().slider_width = 320.0;
        // No rounding of the value (a rounding slider moves the cursor by
        // itself): the position is shown beside it.
        let slider =
            ui.add(egui::Slider::new(&mut pos, 0.0..=r.duration_s().max(0.001)).show_value(false));
        ui.label(format!(
            "{:.1} s of {:.1} s",
            r.position_s(),
            r.duration_s()
        ));
        if slider.changed() {
            actions.push(Action::Replay(ReplayAction::Seek(
                r.rec.start_ms + (pos * 1000.0).round() as u64,
            )));
        }
        if ui.button("Next script error").clicked() {
            actions.push(Action::Replay(ReplayAction::Next(Mark::ScriptError)));
        }
        if ui.button("Next HFSM transition").clicked() {
            actions.push(Action::Replay(ReplayAction::Next(Mark::Transition)));
        }
        if let Some(s) = robot.and_then(|id| r.rec.frame_at(id, r.cursor_ms)) {
            ui.weak(format!("cycle {}", s.frame.cycle));
        }
        if ui.button("Back to live").clicked() {
            actions.push(Action::CloseReplay);
        }
    });
}

/// The behaviors directory for a project.
fn behaviors_dir(options: &StartOptions, project: Option<&Path>) -> PathBuf {
    match project {
        Some(p) => crate::check::behaviors_dir_for(p, options.behaviors.as_deref()),
        None => options
            .behaviors
            .clone()
            .unwrap_or_else(|| options.workspace.join("behaviors")),
    }
}

/// The machines from the root down to `machine` through meta-states
/// (breadth first), or `[machine]` when the root does not reach it.
pub fn machine_path(p: &Project, machine: &str) -> Vec<String> {
    let mut queue = std::collections::VecDeque::from([vec![p.root.clone()]]);
    let mut seen = std::collections::BTreeSet::new();
    while let Some(chain) = queue.pop_front() {
        let Some(last) = chain.last() else { continue };
        if last == machine {
            return chain;
        }
        if !seen.insert(last.clone()) {
            continue;
        }
        if let Some(m) = p.machine(last) {
            for s in &m.states {
                if let Some(sub) = &s.machine {
                    let mut next = chain.clone();
                    next.push(sub.clone());
                    queue.push_back(next);
                }
            }
        }
    }
    vec![machine.to_owned()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn machine_paths_go_through_meta_states() {
        let mut p = Project::new("t");
        document::apply(
            &mut p,
            &StudioCommand::AddMachine {
                name: "Score".into(),
            },
        )
        .unwrap();
        document::apply(
            &mut p,
            &StudioCommand::AddMachine {
                name: "Kick".into(),
            },
        )
        .unwrap();
        document::apply(
            &mut p,
            &StudioCommand::AddState {
                machine: "Main".into(),
                name: "S".into(),
                pos: [0.0, 0.0],
                meta: Some("Score".into()),
            },
        )
        .unwrap();
        document::apply(
            &mut p,
            &StudioCommand::AddState {
                machine: "Score".into(),
                name: "K".into(),
                pos: [0.0, 0.0],
                meta: Some("Kick".into()),
            },
        )
        .unwrap();
        assert_eq!(machine_path(&p, "Kick"), ["Main", "Score", "Kick"]);
        assert_eq!(machine_path(&p, "Main"), ["Main"]);
        document::apply(
            &mut p,
            &StudioCommand::AddMachine {
                name: "Alone".into(),
            },
        )
        .unwrap();
        assert_eq!(machine_path(&p, "Alone"), ["Alone"]);
    }
}
