//! File operations of the HFSM editor: open, new, save (as), the
//! unsaved-changes guard, autosave and recovery, generating the Lua and
//! pushing the project to the selected robot.

use std::path::{Path, PathBuf};

use runtime::hfsm::Project;
use runtime::hfsm::validate::has_errors;

use super::dialogs::{self, Dialog, Pending};
use super::{
    AUTOSAVE_AFTER, Document, Level, StudioApp, UiCommand, autosave_path, behaviors_dir, catalog,
    document,
};
use crate::gen_cmd::{default_output, generate_document};

impl StudioApp {
    /// An autosave newer than the project's file is offered back.
    pub(super) fn offer_recovery(&mut self) {
        let Some(path) = self.doc.path().map(Path::to_path_buf) else {
            return;
        };
        let auto = autosave_path(&path);
        let Ok(recovered) = Project::load(&auto) else {
            return;
        };
        if recovered == *self.doc.project() {
            let _ = std::fs::remove_file(&auto);
            return;
        }
        self.dialog = Some(Dialog::Recover {
            project: path,
            autosave: auto,
        });
    }

    pub(super) fn run_command(&mut self, ctx: &egui::Context, c: UiCommand) {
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
                        .path()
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
            c => self.selection_command(ctx, c),
        }
    }

    /// `projects/<name>.hfsm.json` beside the current project.
    pub(super) fn suggested_path(&self, name: &str) -> String {
        let dir = self.doc.path().and_then(Path::parent).map_or_else(
            || self.options.workspace.join("projects"),
            Path::to_path_buf,
        );
        let taken = |n: &str| dir.join(format!("{n}.hfsm.json")).exists();
        let n = document::fresh_name(taken, name);
        dir.join(format!("{n}.hfsm.json")).display().to_string()
    }

    /// Run `then` now, or after asking what to do with unsaved changes.
    pub(super) fn guarded(&mut self, ctx: &egui::Context, then: Pending) {
        if self.doc.dirty() {
            self.dialog = Some(Dialog::Unsaved { then });
        } else {
            self.dialog = None;
            self.carry_out(ctx, then);
        }
    }

    pub(super) fn carry_out(&mut self, ctx: &egui::Context, then: Pending) {
        match then {
            Pending::Open(p) => match Document::open(&p) {
                Ok(d) => {
                    self.doc = d;
                    self.catalog = catalog::Catalog::new(behaviors_dir(&self.options, Some(&p)));
                    self.autosaved = self.doc.version();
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
            Pending::New(p, template) => {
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
                let mut d = Document::new(template.project(&name), None);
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
                self.autosaved = self.doc.version();
                self.reset_view();
                self.say(Level::Info, format!("created {}", p.display()));
            }
            Pending::Close => {
                self.allow_close = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    pub(super) fn discard_autosave(&self) {
        if let Some(p) = self.doc.path() {
            let _ = std::fs::remove_file(autosave_path(p));
        }
    }

    /// Save to the document's file (or ask where); true when saved.
    pub fn save(&mut self) -> bool {
        match self.doc.path().map(Path::to_path_buf) {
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

    pub(super) fn save_to(&mut self, p: &Path) -> bool {
        match self.doc.save_as(p) {
            Ok(()) => {
                self.autosaved = self.doc.version();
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
    pub(super) fn generated(&mut self, what: &str) -> Option<(PathBuf, String)> {
        let Some(path) = self.doc.path().map(Path::to_path_buf) else {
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
        match generate_document(self.doc.project(), &path) {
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
    pub(super) fn push(&mut self) {
        let Some((path, _lua)) = self.generated("pushed") else {
            return;
        };
        let name = runtime::runner::hfsm_script_name(&path);
        match self.robots.push_hfsm(&name, self.doc.project().to_json()) {
            Ok(robot) => self.say(Level::Info, format!("pushing {name} to {robot}…")),
            Err(e) => self.say(Level::Error, format!("not pushed: {e}")),
        }
    }

    pub(super) fn autosave(&mut self) {
        if self.doc.version() != self.autosaved && self.changed_at.elapsed() >= AUTOSAVE_AFTER {
            if let Err(e) = self.doc.autosave() {
                self.say(Level::Error, format!("autosave failed: {e}"));
            }
            self.autosaved = self.doc.version();
        }
    }

    pub(super) fn close_guard(&mut self, ctx: &egui::Context) {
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

    /// Save to `p` and make it the document's file.
    pub(super) fn save_as(&mut self, p: &Path) {
        if self.save_to(p) {
            self.dialog = None;
            // Remembered absolute: the next start may be in another folder.
            self.persisted.last_project =
                Some(std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()));
            self.catalog = catalog::Catalog::new(behaviors_dir(&self.options, Some(p)));
        }
    }

    /// Take the edits of an autosave back.
    pub(super) fn recover(&mut self, auto: &Path) {
        match Project::load(auto) {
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

    pub(super) fn discard_recovery(&mut self, auto: &Path) {
        if let Err(e) = std::fs::remove_file(auto)
            && e.kind() != std::io::ErrorKind::NotFound
        {
            self.say(
                Level::Error,
                format!("cannot delete the autosave {}: {e}", auto.display()),
            );
        }
        self.dialog = None;
    }

    /// The unsaved-changes guard's answer: save (everything) or discard,
    /// then carry on with what waited.
    pub(super) fn answer_guard(&mut self, ctx: &egui::Context, save: bool, then: Pending) {
        self.dialog = None;
        if save {
            let errors = self.behaviors.save_all();
            let failed = !errors.is_empty();
            for e in errors {
                self.say(Level::Error, e.to_string());
            }
            if failed || (self.doc.dirty() && !self.save()) {
                return;
            }
        } else {
            self.discard_autosave();
        }
        self.carry_out(ctx, then);
    }
}
