//! The HBM editor: `behaviors/*.lua` in tabs, with syntax colouring, a
//! syntax check as you type (the line marked), a `chaos`/`fuzzy`
//! completion list, save (atomic), push to the selected robot (refused
//! while the file does not compile), "Run alone" and "Run HFSM", and the
//! robot's answer and runtime errors next to the file.

use std::path::{Path, PathBuf};

use egui::{Color32, RichText};
use runtime::lua::syntax::{SyntaxIssue, check_source};

use super::lua_text::{self, CodeRequest};
use crate::history::LogEntry;
use crate::services::connection::PushState;
use protocol::robot_to_studio::LogLevel;

/// An open behavior file.
#[derive(Debug, Clone)]
pub struct Tab {
    /// The behavior's name (the file stem).
    pub name: String,
    pub path: PathBuf,
    pub text: String,
    /// The text on disk (unsaved when different).
    pub saved: String,
    /// The syntax error of `text`, if any.
    pub issue: Option<SyntaxIssue>,
    checked: String,
}

impl Tab {
    pub fn dirty(&self) -> bool {
        self.text != self.saved
    }

    /// Write the text to the file atomically.
    fn save(&mut self) -> Result<(), BehaviorError> {
        runtime::fsutil::write_atomic(&self.path, self.text.as_bytes()).map_err(|source| {
            BehaviorError::Save {
                path: self.path.clone(),
                source,
            }
        })?;
        self.saved.clone_from(&self.text);
        Ok(())
    }

    /// Check the syntax again if the text changed since the last check.
    pub fn recheck(&mut self) {
        if self.checked != self.text {
            self.issue = check_source(&self.text).err();
            self.checked.clone_from(&self.text);
        }
    }
}

#[derive(Debug, Default)]
pub struct BehaviorEditor {
    pub tabs: Vec<Tab>,
    pub active: usize,
    /// Text to insert at the cursor (from the completion list).
    insert: Option<String>,
    goto_line: Option<(u32, u32)>,
    /// A tab whose close waits for "discard" (it has unsaved changes).
    confirm_close: Option<usize>,
}

/// Why the HBM editor could not do what it was asked.
#[derive(Debug, thiserror::Error)]
pub enum BehaviorError {
    #[error("no behavior open")]
    NoneOpen,
    #[error("cannot open {}: {source}", path.display())]
    Open {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot save {}: {source}", path.display())]
    Save {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{name} not pushed: {}:{}:{}: {} (fix the syntax error first)", path.display(), issue.line, issue.column, issue.message)]
    Syntax {
        name: String,
        path: PathBuf,
        issue: SyntaxIssue,
    },
}

/// What the HBM editor asks the app for.
#[derive(Debug, Clone, PartialEq)]
pub enum BehaviorAction {
    Open(String),
    Close(usize),
    Save,
    Push,
    RunAlone,
    RunHfsm,
    /// Set or clear a line breakpoint (the gutter was clicked).
    Breakpoint(protocol::debug::BreakpointKind),
    /// Rename the open behavior (asks, with a preview).
    AskRename,
    /// Create a behavior file (asks for its name).
    AskNew,
}

impl BehaviorEditor {
    /// Open `dir/<name>.lua` in a tab (or show its tab).
    pub fn open(&mut self, dir: &Path, name: &str) -> Result<(), BehaviorError> {
        if let Some(i) = self.tabs.iter().position(|t| t.name == name) {
            self.active = i;
            return Ok(());
        }
        let path = dir.join(format!("{name}.lua"));
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(source) => return Err(BehaviorError::Open { path, source }),
        };
        let mut tab = Tab {
            name: name.to_owned(),
            path,
            saved: text.clone(),
            text,
            issue: None,
            checked: String::new(),
        };
        tab.recheck();
        self.tabs.push(tab);
        self.active = self.tabs.len() - 1;
        Ok(())
    }

    /// After a rename on disk: the renamed file's tab takes its new name
    /// and path, and open tabs of rewritten files read them again.
    pub fn renamed(&mut self, from: &str, to: &str, path: &Path, dir: &Path) {
        for t in &mut self.tabs {
            if t.name == from {
                to.clone_into(&mut t.name);
                t.path = path.to_path_buf();
            } else if let Ok(text) = std::fs::read_to_string(dir.join(format!("{}.lua", t.name))) {
                t.saved.clone_from(&text);
                t.text = text;
            }
        }
    }

    /// Put the cursor of the current tab at `line`.
    pub fn go_to(&mut self, line: u32) {
        self.goto_line = Some((line, 1));
    }

    pub fn current(&self) -> Option<&Tab> {
        self.tabs.get(self.active)
    }

    pub fn current_mut(&mut self) -> Option<&mut Tab> {
        self.tabs.get_mut(self.active)
    }

    pub fn dirty(&self) -> bool {
        self.tabs.iter().any(Tab::dirty)
    }

    /// Save the current tab atomically; the file saved.
    pub fn save(&mut self) -> Result<PathBuf, BehaviorError> {
        let tab = self.current_mut().ok_or(BehaviorError::NoneOpen)?;
        tab.save()?;
        Ok(tab.path.clone())
    }

    /// Save every tab with changes; the errors.
    pub fn save_all(&mut self) -> Vec<BehaviorError> {
        self.tabs
            .iter_mut()
            .filter(|t| t.dirty())
            .filter_map(|t| t.save().err())
            .collect()
    }

    pub fn close(&mut self, i: usize) {
        if i < self.tabs.len() {
            if self.tabs[i].dirty() && self.confirm_close != Some(i) {
                self.confirm_close = Some(i);
                self.active = i;
                return;
            }
            self.tabs.remove(i);
            self.confirm_close = None;
            self.active = self.active.min(self.tabs.len().saturating_sub(1));
        }
    }

    /// The current tab's name and source for a push, or why not.
    pub fn pushable(&mut self) -> Result<(String, String), BehaviorError> {
        let tab = self.current_mut().ok_or(BehaviorError::NoneOpen)?;
        tab.recheck();
        if let Some(i) = &tab.issue {
            return Err(BehaviorError::Syntax {
                name: tab.name.clone(),
                path: tab.path.clone(),
                issue: i.clone(),
            });
        }
        Ok((tab.name.clone(), tab.text.clone()))
    }
}

/// What the editor shows of the selected robot.
pub struct RobotSide<'a> {
    pub label: Option<&'a str>,
    pub push: Option<&'a PushState>,
    pub run: Option<&'a PushState>,
    pub behavior: Option<&'a str>,
    pub hfsm: Option<&'a str>,
    /// Script errors of the selected robot (newest last).
    pub errors: Vec<&'a LogEntry>,
    /// Line breakpoints, and where the robot's script is paused.
    pub debug: &'a super::code_debug::CodeDebug,
    /// The open behavior's content hash on the robot, if it has it.
    pub robot_hash: Option<&'a str>,
}

/// Whether the robot runs the editor's version of a behavior: the same
/// content hash as the text (16 hex digits of FNV-1a, as the robot says).
pub fn version_note(robot_hash: Option<&str>, text: &str, saved: &str) -> (Color32, String) {
    let hash = |s: &str| format!("{:016x}", runtime::lua::syntax::content_hash(s));
    match robot_hash {
        None => (
            Color32::from_rgb(230, 170, 50),
            "not on the robot: Push sends it".to_owned(),
        ),
        Some(h) if h == hash(text) => (
            Color32::from_rgb(80, 190, 110),
            "the robot has this version".to_owned(),
        ),
        Some(h) if h == hash(saved) => (
            Color32::from_rgb(230, 170, 50),
            "the robot has the saved version, not your edits: Push sends them".to_owned(),
        ),
        Some(_) => (
            Color32::from_rgb(230, 170, 50),
            "the robot has another version of this file: Push sends the editor's".to_owned(),
        ),
    }
}

fn state_line(ui: &mut egui::Ui, what: &str, s: &PushState) {
    match s {
        PushState::Busy(m) => {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(m);
            });
        }
        PushState::Accepted(m) => {
            ui.colored_label(super::robots::GREEN, format!("{what} accepted: {m}"));
        }
        PushState::Rejected(m) => {
            ui.colored_label(ui.visuals().error_fg_color, format!("{what} rejected: {m}"));
        }
    }
}

/// The files the Behaviors view lists: the behaviors, and the terms file
/// when the directory has one.
pub struct Files<'a> {
    pub behaviors: &'a [(String, String)],
    pub terms: bool,
}

pub fn show(
    ui: &mut egui::Ui,
    ed: &mut BehaviorEditor,
    files: &Files<'_>,
    robot: &RobotSide<'_>,
    out: &mut Vec<BehaviorAction>,
) {
    file_list(ui, ed, files, out);
    completion_list(ui, ed);
    egui::CentralPanel::default_margins().show(ui, |ui| {
        if ed.tabs.is_empty() {
            ui.heading("No behavior open");
            ui.label("Pick a file on the left to edit it; Push sends it to the selected robot while it runs.");
            return;
        }
        tabs(ui, ed, out);
        toolbar(ui, ed, robot, out);
        code(ui, ed, robot, out);
    });
}

/// The behavior files, on the left.
fn file_list(
    ui: &mut egui::Ui,
    ed: &BehaviorEditor,
    files: &Files<'_>,
    out: &mut Vec<BehaviorAction>,
) {
    egui::Panel::left("behavior-files")
        .resizable(true)
        .default_size(200.0)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.strong("Behaviors");
                if ui
                    .small_button("+ New")
                    .on_hover_text("a new behavior file, from a skeleton")
                    .clicked()
                {
                    out.push(BehaviorAction::AskNew);
                }
            });
            egui::ScrollArea::vertical()
                .id_salt("behavior-file-list")
                .show(ui, |ui| {
                    if files.terms {
                        // The terms of GO, STRAFE and TURN the rules fire.
                        let name = runtime::lua::TERMS_FILE_NAME;
                        let open = ed.current().is_some_and(|t| t.name == name);
                        if ui
                            .selectable_label(
                                open,
                                RichText::new(format!("{name}.lua")).monospace(),
                            )
                            .on_hover_text(
                                "the output terms of GO, STRAFE and TURN that the fuzzy rules fire",
                            )
                            .clicked()
                        {
                            out.push(BehaviorAction::Open(name.to_owned()));
                        }
                        ui.separator();
                    }
                    for (name, doc) in files.behaviors {
                        let open = ed.current().is_some_and(|t| t.name == *name);
                        if ui
                            .selectable_label(
                                open,
                                RichText::new(format!("{name}.lua")).monospace(),
                            )
                            .on_hover_text(doc)
                            .clicked()
                        {
                            out.push(BehaviorAction::Open(name.clone()));
                        }
                    }
                });
        });
}

/// The `chaos` and `fuzzy` functions to insert, on the right.
fn completion_list(ui: &mut egui::Ui, ed: &mut BehaviorEditor) {
    egui::Panel::right("completion")
        .resizable(true)
        .default_size(320.0)
        .show(ui, |ui| {
            ui.strong("Insert");
            ui.weak("click to insert at the cursor");
            egui::ScrollArea::vertical()
                .id_salt("completion-list")
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    for (lib, docs) in [
                        ("fuzzy", runtime::lua::fuzzy_api::DOCS),
                        ("chaos", runtime::lua::chaos::DOCS),
                    ] {
                        egui::CollapsingHeader::new(lib)
                            .id_salt(("completion", lib))
                            .default_open(true)
                            .show(ui, |ui| {
                                for (name, call, doc) in docs {
                                    ui.horizontal(|ui| {
                                        if ui
                                            .button(
                                                RichText::new(format!("{lib}.{name}")).monospace(),
                                            )
                                            .on_hover_text(*call)
                                            .clicked()
                                        {
                                            ed.insert = Some((*call).to_owned());
                                        }
                                        ui.add(
                                            egui::Label::new(RichText::new(*doc).weak()).truncate(),
                                        );
                                    });
                                }
                            });
                    }
                });
        });
}

/// The open files' tabs and the unsaved-close question.
fn tabs(ui: &mut egui::Ui, ed: &mut BehaviorEditor, out: &mut Vec<BehaviorAction>) {
    ui.horizontal_wrapped(|ui| {
        for (i, t) in ed.tabs.iter().enumerate() {
            let title = format!("{}{}.lua", if t.dirty() { "* " } else { "" }, t.name);
            let r = ui.selectable_label(i == ed.active, title);
            if r.clicked() {
                ed.active = i;
            }
            if ui
                .small_button("✖")
                .on_hover_text(format!("close {}", t.name))
                .clicked()
            {
                out.push(BehaviorAction::Close(i));
            }
        }
    });
    if let Some(i) = ed.confirm_close {
        ui.horizontal(|ui| {
            ui.colored_label(
                super::robots::AMBER,
                format!(
                    "{}.lua has unsaved changes.",
                    ed.tabs.get(i).map_or("", |t| t.name.as_str())
                ),
            );
            if ui.button("Save").clicked() {
                ed.active = i;
                out.push(BehaviorAction::Save);
                ed.confirm_close = None;
            }
            if ui.button("Discard and close").clicked() {
                out.push(BehaviorAction::Close(i));
            }
            if ui.button("Keep open").clicked() {
                ed.confirm_close = None;
            }
        });
    }
}

/// Save, Push, Run alone, Run HFSM, and what the robot runs.
fn toolbar(
    ui: &mut egui::Ui,
    ed: &BehaviorEditor,
    robot: &RobotSide<'_>,
    out: &mut Vec<BehaviorAction>,
) {
    ui.horizontal(|ui| {
        if ui.button("Save (Ctrl+S)").clicked() {
            out.push(BehaviorAction::Save);
        }
        let has_error = ed.current().is_some_and(|t| t.issue.is_some());
        let push = ui.add_enabled(
            robot.label.is_some(),
            egui::Button::new("Push (Ctrl+Enter)"),
        );
        if push.clicked() {
            out.push(BehaviorAction::Push);
        }
        if has_error {
            push.on_hover_text("refused while the file has a syntax error");
        }
        if ui
            .add_enabled(robot.label.is_some(), egui::Button::new("Run alone"))
            .on_hover_text("the robot runs only this behavior (no HFSM)")
            .clicked()
        {
            out.push(BehaviorAction::RunAlone);
        }
        if ui
            .add_enabled(robot.label.is_some(), egui::Button::new("Run HFSM"))
            .on_hover_text("back to the project's HFSM")
            .clicked()
        {
            out.push(BehaviorAction::RunHfsm);
        }
        if ui
            .button("Rename…")
            .on_hover_text("rename the file and every call of it, with a preview")
            .clicked()
        {
            out.push(BehaviorAction::AskRename);
        }
        if let (Some(_), Some(t)) = (robot.label, ed.current()) {
            let (color, note) = version_note(robot.robot_hash, &t.text, &t.saved);
            ui.colored_label(color, note);
        }
        match robot.label {
            Some(l) => ui.weak(format!(
                "to {l}: running {}{}",
                robot.behavior.unwrap_or("-"),
                robot
                    .hfsm
                    .map(|h| format!(" under {h}"))
                    .unwrap_or_default()
            )),
            None => ui.weak("no robot selected"),
        };
    });
}

/// The code of the current tab, its syntax check, the robot's answers and
/// the file's runtime errors on the robot.
fn code(
    ui: &mut egui::Ui,
    ed: &mut BehaviorEditor,
    robot: &RobotSide<'_>,
    out: &mut Vec<BehaviorAction>,
) {
    let request = CodeRequest {
        insert: ed.insert.take(),
        goto_line: ed.goto_line.take(),
    };
    let Some(tab) = ed.tabs.get_mut(ed.active) else {
        return;
    };
    let bad: Vec<u32> = tab.issue.iter().map(|i| i.line).collect();
    let label = ui.label(RichText::new(tab.path.display().to_string()).weak());
    let id = ui.make_persistent_id(("behavior-code", &tab.name));
    let max_height = (ui.available_height() - 150.0).max(200.0);
    let marks = robot.debug.behavior_marks(&tab.name);
    let area = lua_text::code_area(
        ui,
        id,
        &mut tab.text,
        &bad,
        label.id,
        max_height,
        request,
        &marks,
    );
    if area.changed {
        tab.recheck();
    }
    if let Some(line) = area.toggle {
        out.push(BehaviorAction::Breakpoint(
            protocol::debug::BreakpointKind::Line {
                script: tab.name.clone(),
                line,
            },
        ));
    }
    if let (Some(line), Some(label)) = (marks.paused, robot.label) {
        ui.colored_label(
            super::robots::AMBER,
            format!("▶ {label} is paused before line {line}"),
        );
    }
    match &tab.issue {
        Some(i) => {
            let r = ui.add(
                egui::Label::new(
                    RichText::new(format!("line {}:{}: {}", i.line, i.column, i.message))
                        .color(ui.visuals().error_fg_color),
                )
                .sense(egui::Sense::click()),
            );
            if r.on_hover_text("click to go to the line").clicked() {
                ed.goto_line = Some((i.line, i.column));
            }
        }
        None => {
            ui.colored_label(Color32::from_rgb(80, 190, 110), "compiles");
        }
    }
    if let Some(p) = robot.push {
        state_line(ui, "push", p);
    }
    if let Some(r) = robot.run {
        state_line(ui, "run", r);
    }
    let name = tab.name.clone();
    let mine: Vec<&&LogEntry> = robot
        .errors
        .iter()
        .filter(|e| e.line.level == LogLevel::Error && e.line.behavior.as_deref() == Some(&name))
        .collect();
    if !mine.is_empty() {
        ui.label(RichText::new(format!("Runtime errors of {name} on the robot")).strong());
        for e in mine.iter().rev().take(5) {
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!("{:.1} s: {}", e.line.t_ms as f64 / 1000.0, e.line.text),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_s_version_is_told_by_its_content_hash() {
        let h = |s: &str| format!("{:016x}", runtime::lua::syntax::content_hash(s));
        let (saved, edited) = (
            "fuzzy.rule(a, GO, \"stop\")\n",
            "fuzzy.rule(b, GO, \"stop\")\n",
        );
        assert_eq!(
            version_note(Some(&h(edited)), edited, saved).1,
            "the robot has this version"
        );
        assert!(
            version_note(Some(&h(saved)), edited, saved)
                .1
                .contains("not your edits")
        );
        assert!(
            version_note(Some("0000000000000000"), edited, saved)
                .1
                .contains("another version")
        );
        assert!(
            version_note(None, edited, saved)
                .1
                .starts_with("not on the robot")
        );
    }
}
