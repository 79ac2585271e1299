//! The studio's window, three views over one state: the HFSM editor
//! (project tree, graph of the open machine, inspector with the code
//! editor, validation panel), the HBM editor (behavior files), and the
//! monitor of the connected robots (live, or a recording replayed), with
//! the robot connection bar above them all.
//!
//! State is split three ways: [`Persisted`] (saved by eframe,
//! `#[serde(default)]`), the [`Document`] (the project, a plain serde
//! struct, with undo), and transient state (caches, the graph widget's
//! view, the fleet of robot connections from `services`). Panels never
//! change state: they push [`Action`]s, carried out once per frame in
//! [`StudioApp::apply`] (`dispatch`). File operations are in `files`, the
//! three views in `views`, replay control in `replay_ui`.

pub mod behaviors;
pub mod catalog;
mod code_debug;
pub mod commands;
pub mod compare_ui;
mod debug_ui;
pub mod dialogs;
mod dispatch;
pub mod document;
mod edit_dialogs;
mod edits;
mod files;
pub mod findings;
pub mod graph;
pub mod inspector;
pub mod lua_text;
mod match_ui;
pub mod monitor;
mod rename_behavior;
mod replay_ui;
pub mod robots;
mod search_ui;
mod selection_ui;
pub mod templates;
mod timeline_ui;
pub mod tree;
mod views;
mod whatif_ui;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use protocol::TeamKey;
use runtime::hfsm::Project;
use serde::{Deserialize, Serialize};

use crate::replay::{Mark, Replay};
use crate::services::Waker;
use crate::services::fleet::Fleet;
use crate::services::simulation::SimKind;
pub use crate::services::{Level, Message};
use behaviors::BehaviorAction;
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
    /// Light or dark.
    pub theme: Theme,
}

/// The window's colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Theme {
    #[default]
    Dark,
    Light,
}

impl Theme {
    pub fn egui(self) -> egui::Theme {
        match self {
            Theme::Dark => egui::Theme::Dark,
            Theme::Light => egui::Theme::Light,
        }
    }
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
#[derive(Debug, Clone, PartialEq)]
pub enum ReplayAction {
    Play(bool),
    Seek(u64),
    Speed(f64),
    /// To the next (previous) mark of this kind, or of any kind.
    Next(Option<Mark>),
    Previous(Option<Mark>),
    /// Which kind of mark the arrows and keys go to (None: any).
    Filter(Option<Mark>),
    Robot(u32),
    /// Bookmark the cursor's moment with this name.
    Bookmark(String),
    /// Write the bookmarks into the recording's file.
    SaveBookmarks,
    /// Re-run the open project and behaviors (saved or not) on the
    /// replayed robot's recorded inputs.
    WhatIf,
    /// Forget the replay with the edits.
    ClearWhatIf,
    /// Start the two arms of a fork at the cursor as simulated robots.
    Fork,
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
    /// Two or more states of one machine (Shift/Ctrl-click, box).
    States {
        machine: String,
        states: Vec<String>,
    },
}

impl Selection {
    pub fn machine(&self) -> Option<&str> {
        match self {
            Selection::None => None,
            Selection::Machine(m)
            | Selection::State { machine: m, .. }
            | Selection::Transition { machine: m, .. }
            | Selection::States { machine: m, .. } => Some(m),
        }
    }

    /// The selected states and their machine (one or several).
    pub fn states(&self) -> Option<(&str, Vec<&str>)> {
        match self {
            Selection::State { machine, state } => Some((machine, vec![state.as_str()])),
            Selection::States { machine, states } => {
                Some((machine, states.iter().map(String::as_str).collect()))
            }
            _ => None,
        }
    }

    /// Whether `state` of `machine` is among the selected.
    pub fn has_state(&self, machine: &str, state: &str) -> bool {
        self.states()
            .is_some_and(|(m, s)| m == machine && s.contains(&state))
    }

    /// The selection of these states of `machine`: the machine when there
    /// are none, a state when there is one.
    pub fn of_states(machine: &str, mut states: Vec<String>) -> Selection {
        let mut seen = std::collections::BTreeSet::new();
        states.retain(|s| seen.insert(s.clone()));
        match states.len() {
            0 => Selection::Machine(machine.to_owned()),
            1 => Selection::State {
                machine: machine.to_owned(),
                state: states.remove(0),
            },
            _ => Selection::States {
                machine: machine.to_owned(),
                states,
            },
        }
    }

    /// This selection with `state` added, or taken out when it was in
    /// (Shift/Ctrl-click); a state of another machine starts afresh.
    pub fn toggled(&self, machine: &str, state: &str) -> Selection {
        let mut now: Vec<String> = match self.states() {
            Some((m, s)) if m == machine => s.into_iter().map(str::to_owned).collect(),
            _ => Vec::new(),
        };
        if let Some(i) = now.iter().position(|s| s == state) {
            now.remove(i);
        } else {
            now.push(state.to_owned());
        }
        Selection::of_states(machine, now)
    }
}

/// What a panel asks for; carried out once per frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Edit(StudioCommand),
    Select(Selection),
    /// Select and put the code editor's cursor at this line.
    SelectLine(Selection, u32, u32),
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
    NewPath(PathBuf, templates::Template),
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
    /// Switch to this theme (remembered).
    Theme(Theme),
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
    /// Bookmark this moment of the live recording.
    BookmarkLive,
    /// A debugger command for the selected robot.
    Debug(protocol::debug::DebugCommand),
    /// Set or clear this breakpoint (a state's, a line's).
    ToggleBreakpoint(protocol::debug::BreakpointKind),
    /// Stop on this transition (MACHINE/NAME) when it…, or never (None).
    SetTransitionBreakpoint(String, Option<protocol::debug::TransitionWhen>),
    /// Take the selected robot's own breakpoints (set from elsewhere, a
    /// terminal) as the window's.
    AdoptRobotBreakpoints,
    /// Send the window's breakpoints to the selected robot again (after a
    /// rename moved some).
    AdoptWindowBreakpoints,
    /// Open a script's code at a line: a behavior file, or the state or
    /// transition of the open project a generated line belongs to.
    ShowScriptLine(String, u32),
    /// A conditional breakpoint ("pause when …").
    AddConditionalBreakpoint(String),
    /// Remove the breakpoint at this index of the list.
    RemoveBreakpoint(usize),
    /// Turn the breakpoint at this index on or off.
    EnableBreakpoint(usize, bool),
    AddWatch(String),
    RemoveWatch(usize),
    /// Paste this text (the system clipboard's, with Ctrl+V).
    PasteText(String),
    /// Group the selected states: the dialog's answer.
    Group {
        new_machine: String,
        meta: String,
        initial: String,
    },
    /// Apply the auto-layout to the machine shown (the dialog's answer).
    ApplyLayout,
    /// Compare the project with its saved file, or ask for another.
    CompareSaved,
    AskCompare,
    ComparePath(PathBuf),
    StopComparing,
    /// Create this behavior file (the dialog's answer).
    NewBehavior(String),
    /// Show the whole field of this match (or close it: None).
    MatchView(Option<usize>),
    /// Rename a behavior file and every call of it (the dialog's answer).
    RenameBehavior {
        from: String,
        to: String,
    },
}

const MAX_MESSAGES: usize = 200;
pub(super) const AUTOSAVE_AFTER: Duration = Duration::from_secs(1);

pub struct StudioApp {
    pub persisted: Persisted,
    pub doc: Document,
    pub selection: Selection,
    /// Breadcrumbs: the machines from the one first opened down to the one shown.
    pub path: Vec<String>,
    pub messages: Vec<Message>,
    pub findings: findings::FindingsCache,
    pub catalog: catalog::Catalog,
    /// The robots: connections, simulations, recorder.
    pub robots: Fleet,
    /// The robot bar's address field.
    add_robot_text: String,
    /// The name the next live bookmark gets (empty: numbered).
    live_bookmark_name: String,
    /// Live bookmarks made so far in this recording (for their default names).
    live_bookmarks: usize,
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
    /// The breakpoints the window sets on the selected robot.
    pub breakpoints: Vec<protocol::debug::Breakpoint>,
    /// The watch expressions the window sets on the selected robot.
    pub watches: Vec<String>,
    /// The text fields of the debug panel, and Step N's N.
    pub debug_ui: DebugUi,
    /// The robots whose last frame said paused, and why (to notice a new
    /// pause, or a step to another line).
    paused_robots: std::collections::BTreeMap<String, String>,
    /// Where generation puts the open project's code, for its version.
    fragments: Option<(u64, Option<Vec<runtime::hfsm::codegen::Fragment>>)>,
    /// The replay with the user's edits, running or done, and the
    /// replayed robot's lanes with it.
    pub what_if: Option<crate::whatif::WhatIf>,
    pub what_if_job: Option<crate::whatif::WhatIfJob>,
    what_if_lanes: Vec<crate::timeline::Lane>,
    /// Forks started from replays: (the recorded arm's label, the edits').
    pub fork_pairs: Vec<(String, String)>,
    /// The theme the context has now.
    applied_theme: Option<Theme>,
    /// The last fragment copied in this window (the menu's Paste; Ctrl+V
    /// pastes the system clipboard's).
    pub clipboard: Option<String>,
    /// Find (Ctrl+F).
    pub search: search_ui::SearchPanel,
    /// The file the project is compared with, and the differences.
    pub compare: Option<compare_ui::Comparison>,
    /// The match whose whole field is shown (its number).
    pub match_view: Option<usize>,
    /// The recording this window made last (Open recording… offers it).
    last_recording: Option<PathBuf>,
    /// The HFSM script names of the projects beside the open one (for its
    /// file), which are not behaviors.
    project_scripts: Option<(Option<PathBuf>, Vec<String>)>,
}

/// The debug panel's own fields.
#[derive(Debug, Clone)]
pub struct DebugUi {
    pub watch_text: String,
    pub when_text: String,
    pub step_n: u32,
}

impl Default for DebugUi {
    fn default() -> Self {
        Self {
            watch_text: String::new(),
            when_text: String::new(),
            step_n: 10,
        }
    }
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
        let catalog = catalog::Catalog::new(behaviors_dir(&options, doc.path()));
        let waker: Waker = {
            let ctx = ctx.clone();
            Arc::new(move || ctx.request_repaint())
        };
        let robots = robots::start(&options, &persisted, waker, &mut messages);
        let mut app = Self {
            persisted,
            selection: Selection::None,
            path: Vec::new(),
            messages,
            findings: findings::FindingsCache::default(),
            catalog,
            robots,
            add_robot_text: String::new(),
            live_bookmark_name: String::new(),
            live_bookmarks: 0,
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
            autosaved: doc.version(),
            changed_at: Instant::now(),
            allow_close: false,
            shown_title: String::new(),
            started,
            first_frame: None,
            breakpoints: Vec::new(),
            watches: Vec::new(),
            debug_ui: DebugUi::default(),
            paused_robots: std::collections::BTreeMap::new(),
            fragments: None,
            what_if: None,
            what_if_job: None,
            what_if_lanes: Vec::new(),
            fork_pairs: Vec::new(),
            applied_theme: None,
            clipboard: None,
            search: search_ui::SearchPanel::default(),
            compare: None,
            project_scripts: None,
            last_recording: None,
            match_view: None,
            options,
            doc,
        };
        app.reset_view();
        app.offer_recovery();
        app
    }

    /// Show the root machine, nothing selected.
    pub(super) fn reset_view(&mut self) {
        let project = self.doc.project();
        self.path = vec![project.root.clone()];
        if project.machine(&project.root).is_none()
            && let Some(m) = project.machines.first()
        {
            self.path = vec![m.name.clone()];
        }
        self.selection = Selection::None;
        if let Some(p) = self.doc.path() {
            // Remembered absolute: the next start may be in another folder.
            self.persisted.last_project =
                Some(std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()));
        }
    }

    /// A robot that has just paused is said, and selected (its snapshot
    /// is what the user wants to see).
    /// Whether the selected robot is paused inside a script (at a line).
    pub(super) fn in_script(&self) -> bool {
        self.robots
            .selected()
            .and_then(|c| c.status().debug.as_ref())
            .is_some_and(|d| d.paused && !d.stack.is_empty())
    }

    /// Give the editors the breakpoints and where the selected robot is
    /// paused (in their own lines).
    fn share_breakpoints(&mut self) {
        use protocol::debug::BreakpointKind;
        self.editor.state_breakpoints = self
            .breakpoints
            .iter()
            .filter(|b| b.enabled)
            .filter_map(|b| match &b.kind {
                BreakpointKind::State { path } => Some(path.clone()),
                _ => None,
            })
            .collect();
        self.editor.transition_breakpoints = self
            .breakpoints
            .iter()
            .filter(|b| b.enabled)
            .filter_map(|b| match &b.kind {
                BreakpointKind::Transition { transition, when } => {
                    Some((transition.clone(), *when))
                }
                _ => None,
            })
            .collect();
        let version = self.doc.version();
        if self.fragments.as_ref().is_none_or(|(v, _)| *v != version) {
            self.fragments = Some((version, code_debug::fragments(self.doc.project())));
        }
        let script = self
            .doc
            .path()
            .map(runtime::runner::hfsm_script_name)
            .unwrap_or_default();
        let robot = self
            .robots
            .selected()
            .and_then(|c| c.status().debug.as_ref());
        self.editor.code_debug = code_debug::CodeDebug::new(
            &self.breakpoints,
            robot,
            script,
            self.fragments.as_ref().and_then(|(_, f)| f.clone()),
        );
    }

    fn notice_pauses(&mut self) {
        let now: Vec<(String, String)> = self
            .robots
            .connections
            .iter()
            .filter_map(|c| {
                let reason = c.status().telemetry()?.paused.clone()?;
                Some((c.label.clone(), reason))
            })
            .collect();
        for (label, reason) in &now {
            let before = self.paused_robots.get(label).cloned();
            if before.is_none() {
                self.say(Level::Info, format!("{label} paused: {reason}"));
                if self.robots.selected.as_deref() != Some(label) {
                    self.robots.select(label);
                    self.persisted.selected_robot = Some(label.clone());
                }
            }
            // A new pause, or a step to another place: the snapshot (with
            // the call stack) is asked for.
            if before.as_ref() != Some(reason)
                && self.robots.selected.as_deref() == Some(label)
                && let Err(e) = self.robots.debug(protocol::debug::DebugCommand::Status)
            {
                self.say(Level::Error, e.to_string());
            }
        }
        self.paused_robots = now.into_iter().collect();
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
    /// The graph's layer for the machine shown (tests put the pointer
    /// where that layer draws a node).
    pub fn graph_layer(&self) -> egui::LayerId {
        egui::LayerId::new(
            egui::Order::Background,
            self.graph.id(self.current_machine().unwrap_or_default()),
        )
    }

    /// The selected robot's scripts that are behaviors: not its HFSM
    /// programs (the one it runs, the open project's, the projects beside
    /// it), which a push puts among its scripts too.
    fn robot_behaviors(&mut self) -> Vec<String> {
        let here = self.doc.path().map(Path::to_path_buf);
        if self.project_scripts.as_ref().map(|(p, _)| p) != Some(&here) {
            let names = here.as_deref().map(project_scripts).unwrap_or_default();
            self.project_scripts = Some((here, names));
        }
        let running = self
            .robots
            .selected()
            .and_then(|c| c.status().hello.as_ref().and_then(|h| h.hfsm.clone()));
        let mut projects: Vec<String> = running.into_iter().collect();
        projects.extend(
            self.project_scripts
                .iter()
                .flat_map(|(_, n)| n.iter().cloned()),
        );
        self.robots
            .selected_scripts()
            .iter()
            .filter(|s| !projects.contains(s))
            .cloned()
            .collect()
    }

    /// The match view's window, when one is open and its match runs.
    fn show_match_view(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        let Some(number) = self.match_view else {
            return;
        };
        let Some(m) = self
            .robots
            .simulations
            .matches
            .iter()
            .find(|m| m.number == number)
        else {
            self.match_view = None;
            return;
        };
        let robots: Vec<match_ui::MatchRobot<'_>> = m
            .labels
            .iter()
            .map(|label| match_ui::MatchRobot {
                label,
                frame: self
                    .robots
                    .connections
                    .iter()
                    .find(|c| c.label == *label)
                    .and_then(|c| c.status().telemetry()),
                selected: self.robots.selected.as_deref() == Some(label.as_str()),
            })
            .collect();
        let mut open = true;
        match_ui::window(
            ctx,
            number,
            &robots,
            &mut self.monitor.show_truth,
            &mut open,
            actions,
        );
        if !open {
            actions.push(Action::MatchView(None));
        }
    }

    /// The part of the machine in the graph's view (graph units).
    pub fn graph_viewport(&self) -> egui::Rect {
        self.graph.viewport()
    }

    /// How `name` (a state or transition of `machine`) differs from the
    /// file compared with, if a comparison is open.
    pub fn diff_mark(&self, machine: &str, name: &str) -> Option<compare_ui::Mark> {
        self.compare.as_ref().and_then(|c| c.mark(machine, name))
    }

    /// Where the graph drew `state`'s node last frame, on screen.
    pub fn node_rect(&self, state: &str) -> Option<egui::Rect> {
        self.graph.node_rect(state)
    }

    pub fn current_machine(&self) -> Option<&str> {
        self.path.last().map(String::as_str)
    }

    pub fn queue(&mut self, action: Action) {
        self.actions.push(action);
    }

    fn title(&self) -> String {
        let name = self
            .doc
            .path()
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
        // What the workers sent since the last frame, into the histories
        // the window owns; drawing below reads those without a lock.
        for m in self.robots.drain() {
            self.say(m.level, m.text);
        }
        self.notice_pauses();
        let robot_behaviors = self.robot_behaviors();
        self.catalog.refresh(&robot_behaviors);
        let findings = self.findings.get(&self.doc, &self.catalog).to_vec();
        if let Some(r) = self.replay.as_mut() {
            r.tick(Instant::now());
            if r.playing {
                ctx.request_repaint();
            }
        }
        if self.poll_what_if() {
            ctx.request_repaint();
        }
        if self.applied_theme != Some(self.persisted.theme) {
            ctx.set_theme(self.persisted.theme.egui());
            self.applied_theme = Some(self.persisted.theme);
        }
        let menu = commands::MenuState {
            theme: self.persisted.theme,
            view: self.persisted.view,
            recording: self.robots.recording.is_recording(),
            replaying: self.replay.is_some(),
            paused: self.robots.simulations.paused(),
            simulated: self.robots.simulations.count(),
            comparing: self.compare.is_some(),
        };
        egui::Panel::top("menu").show(ui, |ui| {
            commands::menu_bar(ui, &self.doc, menu, &mut actions);
        });
        egui::Panel::top("robots").show(ui, |ui| {
            robots::bar(
                ui,
                &self.robots,
                (&mut self.add_robot_text, &mut self.live_bookmark_name),
                &mut actions,
            );
        });
        let paused = self.robots.selected().and_then(|c| {
            let t = c.status().telemetry()?;
            Some((c.label.clone(), t.paused.clone()?, t.cycle))
        });
        let in_script = self.in_script();
        if let Some((label, reason, cycle)) = paused {
            egui::Panel::top("paused").show(ui, |ui| {
                debug_ui::paused_bar(
                    ui,
                    &label,
                    &reason,
                    cycle,
                    in_script,
                    &mut self.debug_ui,
                    &mut actions,
                );
            });
        }
        self.share_breakpoints();
        if let Some(c) = &mut self.compare {
            c.refresh(&self.doc);
        }
        self.graph.diff_marks = self
            .compare
            .as_ref()
            .map(|c| c.marks.clone())
            .unwrap_or_default();
        match self.persisted.view {
            View::Hfsm => self.hfsm_view(ui, &findings, &mut actions),
            View::Behaviors => self.behaviors_view(ui, &mut actions),
            View::Monitor => self.monitor_view(ui, &mut actions),
        }
        if self.persisted.view == View::Hfsm {
            self.search.show(&ctx, &self.doc, &mut actions);
            if let Some(c) = &mut self.compare {
                c.show(&ctx, &mut actions);
            }
        }
        self.show_match_view(&ctx, &mut actions);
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
}

impl eframe::App for StudioApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frame_ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.persisted);
    }
}

/// The HFSM script names of `project` and of the projects beside it: a
/// robot holds these among its scripts once they were pushed, and they
/// are no behaviors.
pub(super) fn project_scripts(project: &Path) -> Vec<String> {
    let mut names = vec![runtime::runner::hfsm_script_name(project)];
    let dir = project.parent().map(Path::to_path_buf).unwrap_or_default();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = e.path();
        if path.to_string_lossy().ends_with(".hfsm.json") {
            names.push(runtime::runner::hfsm_script_name(&path));
        }
    }
    names.sort();
    names.dedup();
    names
}

/// The behaviors directory for a project.
pub(super) fn behaviors_dir(options: &StartOptions, project: Option<&Path>) -> PathBuf {
    match project {
        Some(p) => crate::check::behaviors_dir_for(p, options.behaviors.as_deref()),
        None => options
            .behaviors
            .clone()
            .unwrap_or_else(|| options.workspace.join("behaviors")),
    }
}

/// The HFSM path of `state` of `machine` as the robot reports it: the
/// root machine's name, the meta-states down to `machine`, the state
/// (breadth first; None when the root does not reach the machine).
pub fn state_path(p: &Project, machine: &str, state: &str) -> Option<String> {
    let mut queue = std::collections::VecDeque::from([(p.root.clone(), p.root.clone())]);
    let mut seen = std::collections::HashSet::new();
    while let Some((m, path)) = queue.pop_front() {
        if !seen.insert(m.clone()) {
            continue;
        }
        let Some(here) = p.machine(&m) else { continue };
        if m == machine {
            return Some(format!("{path}/{state}"));
        }
        for s in &here.states {
            if let Some(sub) = &s.machine {
                queue.push_back((sub.clone(), format!("{path}/{}", s.name)));
            }
        }
    }
    None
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
    fn the_projects_beside_the_open_one_are_no_behaviors() {
        let ws = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../projects");
        let names = project_scripts(&ws.join("attacker.hfsm.json"));
        for p in ["attacker", "goalie", "fieldplayer"] {
            let script = runtime::runner::hfsm_script_name(&ws.join(format!("{p}.hfsm.json")));
            assert!(names.contains(&script), "{script} in {names:?}");
        }
        assert!(!names.iter().any(|n| n == "go2ball"));
    }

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
