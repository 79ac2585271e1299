//! Carrying out what the panels asked for: every [`Action`] queued in a
//! frame is applied here once the panels are drawn, one small method per
//! kind of action (editing and navigation, robots and simulations,
//! recording, behavior files); file operations are in `files`, replay
//! control in `replay_ui`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::behaviors::BehaviorAction;
use super::dialogs::{self, Dialog};
use super::{Action, Level, Selection, StudioApp, StudioCommand, UiCommand, View, machine_path};
use crate::link::now_ms;
use crate::services::Message;

impl StudioApp {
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

    fn apply_one(&mut self, ctx: &egui::Context, action: Action) {
        match action {
            Action::Edit(cmd) => self.edit(cmd),
            a @ (Action::PasteText(_)
            | Action::Group { .. }
            | Action::ApplyLayout
            | Action::CompareSaved
            | Action::AskCompare
            | Action::ComparePath(_)
            | Action::StopComparing) => self.editing_action(a),
            Action::RenameBehavior { from, to } => self.rename_behavior(&from, &to),
            Action::NewBehavior(name) => self.new_behavior(&name),
            Action::MatchView(m) => self.match_view = m,
            Action::Select(s) => self.select(s),
            Action::SelectLine(s, line, column) => {
                self.select(s);
                self.editor.goto_line = Some((line, column));
            }
            Action::Descend(m) => {
                if self.doc.project().machine(&m).is_some() {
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
            Action::OpenPath(p) => self.guarded(ctx, dialogs::Pending::Open(p)),
            Action::NewPath(p, t) => self.guarded(ctx, dialogs::Pending::New(p, t)),
            Action::SaveAsPath(p) => self.save_as(&p),
            Action::Recover(auto) => self.recover(&auto),
            Action::DiscardRecovery(auto) => self.discard_recovery(&auto),
            Action::Guard { save, then } => self.answer_guard(ctx, save, then),
            Action::CloseDialog => self.dialog = None,
            Action::AddRobot(addr) => self.add_robot(&addr),
            Action::SelectRobot(label) => {
                self.robots.select(&label);
                self.persisted.selected_robot = Some(label);
            }
            Action::RemoveRobot(label) => {
                self.robots.remove(&label);
                self.persisted.robots.retain(|r| *r != label);
            }
            Action::View(v) => self.persisted.view = v,
            Action::Theme(t) => self.persisted.theme = t,
            Action::Behavior(b) => self.behavior_action(b),
            Action::AddSimulated(kind) => {
                let r = self.robots.add_simulated(kind);
                self.report(r);
            }
            Action::StartMatch(players) => {
                let r = self.robots.start_match(players);
                self.report(r);
            }
            Action::PauseSimulation(p) => {
                self.robots.simulations.pause(p);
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
                for r in self.robots.restart_simulation() {
                    self.report(r.map(|s| format!("restarted: {s}")));
                }
            }
            Action::AskRecord => self.ask_record(),
            Action::AskReplay => self.ask_replay(),
            Action::StartRecording(p) => self.start_recording(&p),
            Action::StopRecording => self.stop_recording(),
            Action::OpenRecording(p) => self.open_recording(&p),
            Action::CloseReplay => {
                self.clear_what_if();
                self.what_if_job = None;
                self.replay = None;
                self.say(Level::Info, "back to live telemetry");
            }
            Action::Replay(r) => self.replay_action(r),
            Action::BookmarkLive => self.bookmark_live(),
            Action::ShowScriptLine(script, line) => self.show_script_line(&script, line),
            a @ (Action::Debug(_)
            | Action::ToggleBreakpoint(_)
            | Action::SetTransitionBreakpoint(..)
            | Action::AdoptRobotBreakpoints
            | Action::AdoptWindowBreakpoints
            | Action::AddConditionalBreakpoint(_)
            | Action::RemoveBreakpoint(_)
            | Action::EnableBreakpoint(..)
            | Action::AddWatch(_)
            | Action::RemoveWatch(_)) => self.debug_action(a),
        }
    }

    /// Open `script` at `line`: the open project's generated file goes to
    /// the state or transition whose code the line is in; anything else
    /// is a behavior file.
    fn show_script_line(&mut self, script: &str, line: u32) {
        if script == self.editor.code_debug.hfsm_script {
            let Some((path, code_line)) = self.editor.code_debug.locate(line) else {
                self.say(
                    Level::Info,
                    format!("{script}.lua:{line} is the HFSM engine's code, not a state's or transition's"),
                );
                return;
            };
            if let Some(sel) = super::code_debug::selection_of(self.doc.project(), &path) {
                self.persisted.view = super::View::Hfsm;
                self.select(sel);
                self.editor.goto_line = Some((code_line, 1));
            }
            return;
        }
        let dir = self.behaviors_dir();
        match self.behaviors.open(&dir, script) {
            Ok(()) => {
                self.persisted.view = super::View::Behaviors;
                self.behaviors.go_to(line);
            }
            Err(e) => self.say(Level::Error, e.to_string()),
        }
    }

    /// The debugger's actions: a command to the selected robot, or a change
    /// of the window's breakpoints or watches, which go to it whole.
    fn debug_action(&mut self, action: Action) {
        use protocol::debug::{Breakpoint, BreakpointKind, DebugCommand};
        /// What goes to the robot after the change.
        enum Send {
            Command(DebugCommand),
            Breakpoints,
            Watches,
        }
        let send = match action {
            Action::Debug(c) => Send::Command(c),
            Action::ToggleBreakpoint(kind) => {
                let before = self.breakpoints.len();
                self.breakpoints.retain(|b| b.kind != kind);
                if self.breakpoints.len() == before {
                    self.breakpoints.push(Breakpoint::new(kind));
                }
                Send::Breakpoints
            }
            Action::SetTransitionBreakpoint(transition, when) => {
                self.breakpoints.retain(|b| {
                    !matches!(&b.kind, BreakpointKind::Transition { transition: t, .. } if *t == transition)
                });
                if let Some(when) = when {
                    self.breakpoints
                        .push(Breakpoint::new(BreakpointKind::Transition {
                            transition,
                            when,
                        }));
                }
                Send::Breakpoints
            }
            Action::AdoptWindowBreakpoints => Send::Breakpoints,
            Action::AdoptRobotBreakpoints => {
                let Some(theirs) = self
                    .robots
                    .selected()
                    .and_then(|c| c.status().debug.as_ref())
                    .map(|d| d.breakpoints.iter().map(|b| b.breakpoint.clone()).collect())
                else {
                    return;
                };
                self.breakpoints = theirs;
                return;
            }
            Action::AddConditionalBreakpoint(expr) => {
                if let Err(e) = runtime::lua::eval::check(&expr) {
                    self.say(Level::Error, format!("pause when {expr}: {e}"));
                    return;
                }
                self.breakpoints
                    .push(Breakpoint::new(BreakpointKind::When { expr, state: None }));
                Send::Breakpoints
            }
            Action::RemoveBreakpoint(i) => {
                if i < self.breakpoints.len() {
                    self.breakpoints.remove(i);
                }
                Send::Breakpoints
            }
            Action::EnableBreakpoint(i, on) => {
                if let Some(b) = self.breakpoints.get_mut(i) {
                    b.enabled = on;
                }
                Send::Breakpoints
            }
            Action::AddWatch(expr) => {
                if let Err(e) = runtime::lua::eval::check(&expr) {
                    self.say(Level::Error, format!("watch {expr}: {e}"));
                    return;
                }
                if !self.watches.contains(&expr) {
                    self.watches.push(expr);
                }
                Send::Watches
            }
            Action::RemoveWatch(i) => {
                if i < self.watches.len() {
                    self.watches.remove(i);
                }
                Send::Watches
            }
            _ => return,
        };
        let command = match send {
            Send::Command(c) => c,
            Send::Breakpoints => DebugCommand::SetBreakpoints {
                breakpoints: self.breakpoints.clone(),
            },
            Send::Watches => DebugCommand::Watch {
                expressions: self.watches.clone(),
            },
        };
        if let Err(e) = self.robots.debug(command) {
            self.say(Level::Error, e.to_string());
        }
    }

    /// Say how something went: its outcome, or why not.
    fn report<T: std::fmt::Display, E: std::fmt::Display>(&mut self, r: Result<T, E>) {
        let m = match r {
            Ok(done) => Message::info(done.to_string()),
            Err(e) => Message::error(e.to_string()),
        };
        self.say(m.level, m.text);
    }

    pub(super) fn edit(&mut self, cmd: StudioCommand) {
        let follow = cmd.clone();
        let renamed = self.renamed_paths(&cmd, true);
        match self.doc.apply(cmd) {
            Ok(notes) => {
                self.changed_at = Instant::now();
                self.follow_edit(&follow);
                if let (Some(old), Some(new)) = (renamed, self.renamed_paths(&follow, false)) {
                    self.breakpoints_follow(&old, &new);
                }
                for n in notes {
                    self.say(Level::Info, n);
                }
            }
            Err(e) => self.say(Level::Error, e.to_string()),
        }
    }

    fn add_robot(&mut self, addr: &str) {
        let addr = addr.trim().to_owned();
        match self.robots.add(&addr, self.options.key.clone()) {
            Ok(label) => {
                if !self.persisted.robots.contains(&addr) {
                    self.persisted.robots.push(addr);
                }
                self.persisted.selected_robot = Some(label.clone());
                self.robots.select(&label);
                self.say(Level::Info, format!("connecting to {label}"));
            }
            Err(e) => self.say(Level::Error, e.to_string()),
        }
    }

    fn ask_record(&mut self) {
        let dir = self.options.workspace.join("recordings");
        let name = format!("session-{}.mcap", now_ms() / 1000);
        self.dialog = Some(Dialog::path(
            dialogs::PathKind::Record,
            dir.join(name).display().to_string(),
        ));
    }

    fn ask_replay(&mut self) {
        let last = self
            .robots
            .recording
            .status()
            .map(|s| s.path)
            .or_else(|| self.last_recording.clone())
            .or_else(|| self.replay.as_ref().map(|r| r.rec.path.clone()));
        self.dialog = Some(Dialog::path(
            dialogs::PathKind::Replay,
            last.map_or_else(String::new, |p| p.display().to_string()),
        ));
    }

    /// For a rename: the HFSM path (a state's, or the root's) and the
    /// transition prefix it changes, before (`before`: the old names) or
    /// after the edit.
    fn renamed_paths(&self, cmd: &StudioCommand, before: bool) -> Option<(Option<String>, String)> {
        let p = self.doc.project();
        let pick = |from: &String, to: &String| if before { from.clone() } else { to.clone() };
        match cmd {
            StudioCommand::RenameState { machine, from, to } => Some((
                super::state_path(p, machine, &pick(from, to)),
                String::new(),
            )),
            StudioCommand::RenameMachine { from, to } => {
                let name = pick(from, to);
                let root = (p.root == name).then(|| name.clone());
                Some((root, format!("{name}/")))
            }
            StudioCommand::RenameTransition { machine, from, to } => {
                Some((None, format!("{machine}/{}", pick(from, to))))
            }
            _ => None,
        }
    }

    /// The window's breakpoints follow a rename: state paths through the
    /// renamed state or root, transitions of the renamed machine or the
    /// renamed transition. They go to the robot again when any changed.
    fn breakpoints_follow(
        &mut self,
        old: &(Option<String>, String),
        new: &(Option<String>, String),
    ) {
        use protocol::debug::BreakpointKind;
        let swap = |text: &str, from: &str, to: &str, whole: bool| -> Option<String> {
            if from.is_empty() || from == to {
                return None;
            }
            if text == from {
                return Some(to.to_owned());
            }
            let rest = text.strip_prefix(from)?;
            (whole || rest.starts_with('/')).then(|| format!("{to}{rest}"))
        };
        let mut changed = false;
        for b in &mut self.breakpoints {
            let moved = match &mut b.kind {
                BreakpointKind::State { path }
                | BreakpointKind::When {
                    state: Some(path), ..
                } => match (&old.0, &new.0) {
                    (Some(o), Some(n)) => swap(path, o, n, false).map(|x| *path = x),
                    _ => None,
                },
                BreakpointKind::Transition { transition, .. } => {
                    // "M/" renames every transition of M; "M/T" one.
                    swap(transition, &old.1, &new.1, old.1.ends_with('/')).map(|x| *transition = x)
                }
                _ => None,
            };
            changed |= moved.is_some();
        }
        if changed && self.robots.selected().is_some() {
            self.debug_action(Action::AdoptWindowBreakpoints);
        }
    }

    /// Open the comparison with `p` (the saved file, or another).
    pub(super) fn compare_with(&mut self, p: &Path, saved: bool) {
        match super::compare_ui::Comparison::with_file(p, saved) {
            Ok(mut c) => {
                c.refresh(&self.doc);
                self.say(
                    Level::Info,
                    format!("{} difference(s) from {}", c.changes.len(), c.against),
                );
                self.compare = Some(c);
                self.dialog = None;
            }
            Err(e) => {
                let text = format!("cannot compare with {}: {e}", p.display());
                if saved {
                    self.say(Level::Error, text);
                } else {
                    self.dialog = Some(Dialog::path_with_error(
                        dialogs::PathKind::Compare,
                        p.display().to_string(),
                        text,
                    ));
                }
            }
        }
    }

    fn stop_recording(&mut self) {
        let r = self.robots.recording.stop();
        if let Ok(done) = &r {
            // Open recording… offers it next.
            self.last_recording = Some(done.path.clone());
        }
        self.report(r);
    }

    fn start_recording(&mut self, p: &Path) {
        match self.robots.recording.start(p) {
            Ok(()) => {
                self.dialog = None;
                self.live_bookmarks = 0;
                self.say(Level::Info, format!("recording to {}", p.display()));
            }
            Err(e) => {
                self.dialog = Some(Dialog::path_with_error(
                    dialogs::PathKind::Record,
                    p.display().to_string(),
                    e.to_string(),
                ));
            }
        }
    }

    /// Bookmark this moment of the live recording under the name typed
    /// in the robot bar, or "bookmark N" when none was typed.
    fn bookmark_live(&mut self) {
        let typed = std::mem::take(&mut self.live_bookmark_name);
        let name = if typed.trim().is_empty() {
            format!("bookmark {}", self.live_bookmarks + 1)
        } else {
            typed.trim().to_owned()
        };
        match self.robots.recording.bookmark(&name) {
            Ok(_) => {
                self.live_bookmarks += 1;
                self.say(
                    Level::Info,
                    format!(
                        "bookmarked this moment as '{name}'; the recording keeps it when it ends"
                    ),
                );
            }
            Err(e) => self.say(Level::Error, e.to_string()),
        }
    }

    /// The behaviors directory of the current project.
    pub fn behaviors_dir(&self) -> PathBuf {
        self.catalog.dir().to_path_buf()
    }

    pub(super) fn behavior_action(&mut self, b: BehaviorAction) {
        match b {
            BehaviorAction::Open(name) => {
                let dir = self.behaviors_dir();
                if let Err(e) = self.behaviors.open(&dir, &name) {
                    self.say(Level::Error, e.to_string());
                }
            }
            BehaviorAction::Close(i) => self.behaviors.close(i),
            BehaviorAction::AskNew => {
                self.dialog = Some(Dialog::NewBehavior(
                    super::rename_behavior::NewBehaviorForm::default(),
                ));
            }
            BehaviorAction::AskRename => match self.behaviors.current() {
                Some(t) => {
                    let form = super::rename_behavior::RenameForm::new(
                        self.doc.project(),
                        &self.behaviors_dir(),
                        &t.name.clone(),
                    );
                    self.dialog = Some(Dialog::RenameBehavior(form));
                }
                None => self.say(Level::Error, "open the behavior to rename"),
            },
            BehaviorAction::Breakpoint(kind) => self.debug_action(Action::ToggleBreakpoint(kind)),
            BehaviorAction::Save => match self.behaviors.save() {
                Ok(path) => {
                    self.catalog.invalidate();
                    self.say(Level::Info, format!("saved {}", path.display()));
                }
                Err(e) => self.say(Level::Error, e.to_string()),
            },
            BehaviorAction::Push => {
                // What runs on the robot is what is on disk: save first
                // (a file that does not compile is neither saved nor pushed).
                if self
                    .behaviors
                    .current()
                    .is_some_and(|t| t.dirty() && t.issue.is_none())
                {
                    match self.behaviors.save() {
                        Ok(path) => {
                            self.catalog.invalidate();
                            self.say(Level::Info, format!("saved {}", path.display()));
                        }
                        Err(e) => {
                            self.say(Level::Error, e.to_string());
                            return;
                        }
                    }
                }
                let r = match self.behaviors.pushable() {
                    Ok((name, src)) => self
                        .robots
                        .push_behavior(&name, src)
                        .map(|robot| format!("pushing {name} to {robot}…"))
                        .map_err(|e| e.to_string()),
                    Err(e) => Err(e.to_string()),
                };
                self.report(r);
            }
            BehaviorAction::RunAlone => {
                let Some(name) = self.behaviors.current().map(|t| t.name.clone()) else {
                    self.say(Level::Error, "no behavior open to run");
                    return;
                };
                let r = self.robots.run_behavior(&name);
                self.report(r.map(|robot| format!("{robot}: running {name} alone…")));
            }
            BehaviorAction::RunHfsm => {
                let name = self
                    .robots
                    .selected()
                    .and_then(|c| c.status().hello.as_ref().and_then(|h| h.hfsm.clone()))
                    .or_else(|| self.doc.path().map(runtime::runner::hfsm_script_name));
                let Some(name) = name else {
                    self.say(
                        Level::Error,
                        "no HFSM to run: push one from the HFSM editor",
                    );
                    return;
                };
                let r = self.robots.run_hfsm(&name);
                self.report(r.map(|robot| format!("{robot}: running the HFSM {name}…")));
            }
        }
    }

    pub(super) fn select(&mut self, s: Selection) {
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
    pub(super) fn show_machine(&mut self, machine: &str) {
        if let Some(i) = self.path.iter().position(|m| m == machine) {
            self.path.truncate(i + 1);
        } else {
            self.path = machine_path(self.doc.project(), machine);
        }
        self.selection = Selection::Machine(machine.to_owned());
    }

    /// After an edit: names in the selection and breadcrumbs follow renames.
    pub(super) fn follow_edit(&mut self, cmd: &StudioCommand) {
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
                        Selection::States { states, .. } => Selection::States {
                            machine: to.clone(),
                            states,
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
            StudioCommand::AddState { machine, name, .. }
            | StudioCommand::AddBehaviorState { machine, name, .. }
            | StudioCommand::NewMachineState {
                machine,
                state: name,
                ..
            } => {
                self.selection = Selection::State {
                    machine: machine.clone(),
                    state: name.clone(),
                };
                // A new state is named next: the keyboard goes there.
                self.editor.focus_name = true;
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
    pub(super) fn keep_view_valid(&mut self) {
        let p = self.doc.project();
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
            Selection::States { machine, states } => {
                // Keep the states that are still there.
                if let Some(m) = p.machine(machine) {
                    let left: Vec<String> = states
                        .iter()
                        .filter(|s| m.state(s).is_some())
                        .cloned()
                        .collect();
                    if left.len() != states.len() {
                        self.selection = Selection::of_states(machine, left);
                    }
                    true
                } else {
                    false
                }
            }
        };
        if !valid {
            self.selection = Selection::None;
        }
    }

    /// Shortcuts first, so that text fields do not see them.
    /// In the HBM editor Save and Push act on the behavior file, and the
    /// text editor keeps its own undo.
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        if let Some(c) = super::debug_ui::shortcuts(ctx, self.in_script()) {
            self.queue(Action::Debug(c));
        }
        if self.persisted.view == View::Monitor
            && let Some(r) = &self.replay
            && let Some(a) = super::replay_ui::replay_keys(ctx, r)
        {
            self.queue(Action::Replay(a));
        }
        if self.replay.is_none()
            && self.robots.recording.is_recording()
            && !ctx.egui_wants_keyboard_input()
            && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::B))
        {
            self.queue(Action::BookmarkLive);
        }
        let view = self.persisted.view;
        let typing = ctx.egui_wants_keyboard_input();
        if view == View::Hfsm && !typing {
            // The clipboard comes as events, not keys (the platform
            // reads the system clipboard for a paste).
            let events = ctx.input_mut(|i| {
                let mut out = Vec::new();
                i.events.retain(|e| match e {
                    egui::Event::Copy => {
                        out.push(Action::Command(UiCommand::Copy));
                        false
                    }
                    egui::Event::Cut => {
                        out.push(Action::Command(UiCommand::Cut));
                        false
                    }
                    egui::Event::Paste(text) => {
                        out.push(Action::PasteText(text.clone()));
                        false
                    }
                    _ => true,
                });
                out
            });
            for a in events {
                self.queue(a);
            }
            // Ctrl+Y redoes too, as on most editors.
            if ctx.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, egui::Key::Y)) {
                self.queue(Action::Command(UiCommand::Redo));
            }
        }
        for c in UiCommand::ALL {
            if c.on_selection() && (typing || view != View::Hfsm) {
                continue;
            }
            let action = match (view, c) {
                (View::Hfsm, c) => Action::Command(c),
                (View::Behaviors, UiCommand::Save) => Action::Behavior(BehaviorAction::Save),
                (View::Behaviors, UiCommand::Push) => Action::Behavior(BehaviorAction::Push),
                (
                    _,
                    UiCommand::Undo
                    | UiCommand::Redo
                    | UiCommand::Generate
                    | UiCommand::Push
                    | UiCommand::Find
                    | UiCommand::QuickOpen,
                ) => {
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
}
