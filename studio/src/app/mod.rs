//! The studio's window: the HFSM editor (project tree, graph of the open
//! machine, inspector with the code editor, validation panel) and the
//! robot connection bar.
//!
//! State is split three ways (CONVENTIONS, "The studio"): [`Persisted`]
//! (saved by eframe, `#[serde(default)]`), the [`Document`] (the project,
//! a plain serde struct, with undo), and transient state (connections,
//! caches, the graph widget's view). Panels never change the document:
//! they push [`Action`]s, drained once per frame in [`StudioApp::apply`].

pub mod catalog;
pub mod commands;
pub mod dialogs;
pub mod document;
pub mod findings;
pub mod graph;
pub mod inspector;
pub mod lua_text;
pub mod robots;
pub mod tree;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use protocol::TeamKey;
use runtime::hfsm::Project;
use runtime::hfsm::validate::has_errors;
use serde::{Deserialize, Serialize};

use crate::gen_cmd::{default_output, generate_document};
pub use commands::UiCommand;
use dialogs::{Dialog, Pending};
pub use document::{Document, StudioCommand, autosave_path};

/// What the studio starts with.
#[derive(Debug, Clone)]
pub struct StartOptions {
    /// The project to open (else the last one, else `projects/attacker.hfsm.json`).
    pub project: Option<PathBuf>,
    /// Start the embedded simulated robot and connect to it.
    pub embedded_robot: bool,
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
                if save && !self.save() {
                    return;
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

    /// Push the generated Lua to the selected robot and run it.
    fn push(&mut self) {
        let Some((path, lua)) = self.generated("pushed") else {
            return;
        };
        let name = runtime::runner::hfsm_script_name(&path);
        match self.robots.push_hfsm(&name, lua) {
            Ok(robot) => self.say(Level::Info, format!("pushing {name} to {robot}…")),
            Err(e) => self.say(Level::Error, format!("not pushed: {e}")),
        }
    }

    /// Shortcuts first, so that text fields do not see them.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        for c in UiCommand::ALL {
            if let Some(s) = c.shortcut()
                && ctx.input_mut(|i| i.consume_shortcut(&s))
            {
                self.queue(Action::Command(c));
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
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close && self.doc.dirty() {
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
        let Self {
            persisted: _,
            doc,
            selection,
            path,
            messages,
            findings: _,
            catalog,
            robots,
            dialog,
            graph,
            editor,
            actions: _,
            options: _,
            autosaved: _,
            changed_at: _,
            allow_close: _,
            shown_title: _,
            started: _,
            first_frame: _,
        } = self;

        egui::Panel::top("menu").show(ui, |ui| {
            commands::menu_bar(ui, doc, &mut actions);
        });
        egui::Panel::top("robots").show(ui, |ui| {
            robots.bar(ui, &mut actions);
        });
        egui::Panel::bottom("status")
            .resizable(true)
            .default_size(150.0)
            .show(ui, |ui| {
                findings::panel(ui, &findings, messages, &mut actions);
            });
        egui::Panel::left("tree")
            .resizable(true)
            .default_size(240.0)
            .show(ui, |ui| {
                tree::show(ui, &doc.project, selection, path, &findings, &mut actions);
            });
        egui::Panel::right("inspector")
            .resizable(true)
            .default_size(420.0)
            .show(ui, |ui| {
                inspector::show(ui, doc, selection, editor, catalog, &findings, &mut actions);
            });
        egui::CentralPanel::default_margins().show(ui, |ui| {
            graph.show(ui, doc, path, selection, &findings, &mut actions);
        });
        if let Some(d) = dialog.as_mut() {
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
}

impl eframe::App for StudioApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.persisted);
    }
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
