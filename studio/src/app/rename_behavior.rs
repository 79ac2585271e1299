//! Rename a behavior file from the Behaviors view: the file, every
//! `setBehavior("…")` of the project and every `fuzzy.use(…, "…")` of the
//! other behavior files, with a preview of each line before anything is
//! written. The project's part is one undoable edit; the files are
//! renamed and rewritten on disk (Undo does not move them back, and the
//! message says so).

use std::path::Path;

use runtime::hfsm::edit::{rename_behavior, rename_behavior_in_code};

use super::edit_dialogs::dialog_field;
use super::{Action, Level, StudioApp, StudioCommand};

/// The dialog's state: the name asked for, and every line the rename
/// changes (place, line, the line now).
#[derive(Debug, Clone, PartialEq)]
pub struct RenameForm {
    pub from: String,
    pub to: String,
    pub error: Option<String>,
    sites: Vec<(String, u32, String)>,
    focused: bool,
}

impl RenameForm {
    /// The places `from` is named: the project's code, the other behavior
    /// files in `dir`.
    pub fn new(project: &runtime::hfsm::Project, dir: &Path, from: &str) -> Self {
        let mut probe = project.clone();
        let mut sites: Vec<(String, u32, String)> = rename_behavior(&mut probe, from, "\u{1}")
            .into_iter()
            .map(|s| (format!("project {}", s.place), s.line, s.before))
            .collect();
        for (name, text) in behavior_files(dir) {
            if name == from {
                continue;
            }
            let (_, lines) = rename_behavior_in_code(&text, from, "\u{1}");
            sites.extend(
                lines
                    .into_iter()
                    .map(|(line, before, _)| (format!("{name}.lua"), line, before)),
            );
        }
        Self {
            from: from.to_owned(),
            to: from.to_owned(),
            error: None,
            sites,
            focused: false,
        }
    }

    pub fn show(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading(format!("Rename the behavior {}", self.from));
        let (r, enter) = dialog_field(ui, "New name", &mut self.to, "", &mut self.focused);
        if r.changed() {
            self.error = None;
        }
        ui.label(format!(
            "{}.lua becomes {}.lua, and {} line(s) change:",
            self.from,
            self.to.trim(),
            self.sites.len()
        ));
        egui::ScrollArea::vertical()
            .max_height(260.0)
            .show(ui, |ui| {
                for (place, line, before) in &self.sites {
                    let (after, _) = rename_behavior_in_code(before, &self.from, self.to.trim());
                    ui.label(format!("{place} line {line}:"));
                    ui.monospace(format!("- {before}"));
                    ui.monospace(format!("+ {after}"));
                }
            });
        if let Some(e) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
        ui.horizontal(|ui| {
            if ui.button("Rename").clicked() || enter {
                actions.push(Action::RenameBehavior {
                    from: self.from.clone(),
                    to: self.to.trim().to_owned(),
                });
            }
            if ui.button("Cancel").clicked() {
                actions.push(Action::CloseDialog);
            }
        });
    }
}

/// The name of a behavior file to create.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NewBehaviorForm {
    pub name: String,
    pub error: Option<String>,
    focused: bool,
}

impl NewBehaviorForm {
    pub fn show(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("New behavior");
        ui.label("A file in the behaviors folder, with a rule to start from.");
        let (r, enter) = dialog_field(
            ui,
            "Behavior name",
            &mut self.name,
            "e.g. dribble",
            &mut self.focused,
        );
        if r.changed() {
            self.error = None;
        }
        if let Some(e) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
        ui.horizontal(|ui| {
            if ui.button("Create").clicked() || enter {
                actions.push(Action::NewBehavior(self.name.trim().to_owned()));
            }
            if ui.button("Cancel").clicked() {
                actions.push(Action::CloseDialog);
            }
        });
    }
}

/// What a new behavior file starts with: a comment (the insert list's
/// description) and rules that compile and run.
fn skeleton(name: &str) -> String {
    format!(
        "-- {name}: what this behavior does (this first comment is its description).\n\
         local ball = chaos.lps_getLpo(BALL)\n\
         local known = fuzzy.up(ball.anchoring, 0.1, 0.4)\n\
         \n\
         fuzzy.rule(known, TURN, \"none\")\n\
         fuzzy.rule(fuzzy.ALWAYS, GO, \"stop\")\n\
         fuzzy.rule(fuzzy.ALWAYS, STRAFE, \"none\")\n\
         fuzzy.need(fuzzy.ALWAYS, BALL)\n"
    )
}

/// The `.lua` files of `dir` but the terms file: (name, text).
fn behavior_files(dir: &Path) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let stem = name.strip_suffix(".lua")?.to_owned();
            let text = std::fs::read_to_string(e.path()).ok()?;
            Some((stem, text))
        })
        .collect();
    out.sort();
    out
}

impl StudioApp {
    /// The new-behavior dialog's answer: the file written, and opened.
    pub(super) fn new_behavior(&mut self, name: &str) {
        let dir = self.behaviors_dir();
        let path = dir.join(format!("{name}.lua"));
        let refused = if let Err(e) = runtime::names::ScriptName::new(name) {
            Some(e.to_string())
        } else if path.exists() {
            Some(format!(
                "{} exists already: open it, or choose another name",
                path.display()
            ))
        } else {
            std::fs::write(&path, skeleton(name))
                .err()
                .map(|e| format!("cannot write {}: {e}", path.display()))
        };
        if let Some(e) = refused {
            if let Some(super::dialogs::Dialog::NewBehavior(f)) = &mut self.dialog {
                f.error = Some(e);
            }
            return;
        }
        self.dialog = None;
        self.catalog.invalidate();
        match self.behaviors.open(&dir, name) {
            Ok(()) => self.say(Level::Info, format!("created {}", path.display())),
            Err(e) => self.say(Level::Error, e.to_string()),
        }
    }

    /// The rename dialog's answer.
    pub(super) fn rename_behavior(&mut self, from: &str, to: &str) {
        match self.try_rename_behavior(from, to) {
            Ok(text) => {
                self.dialog = None;
                self.say(Level::Info, text);
            }
            Err(e) => {
                if let Some(super::dialogs::Dialog::RenameBehavior(f)) = &mut self.dialog {
                    f.error = Some(e);
                } else {
                    self.say(Level::Error, e);
                }
            }
        }
    }

    fn try_rename_behavior(&mut self, from: &str, to: &str) -> Result<String, String> {
        runtime::names::ScriptName::new(to).map_err(|e| e.to_string())?;
        if to == from {
            return Err("that is its name already".into());
        }
        let dir = self.behaviors_dir();
        let (old, new) = (
            dir.join(format!("{from}.lua")),
            dir.join(format!("{to}.lua")),
        );
        if new.exists() {
            return Err(format!(
                "{} exists already: choose another name",
                new.display()
            ));
        }
        let others: Vec<(String, String)> = behavior_files(&dir)
            .into_iter()
            .filter(|(n, t)| n != from && !rename_behavior_in_code(t, from, to).1.is_empty())
            .collect();
        // Nothing is written over unsaved edits.
        let unsaved: Vec<String> = self
            .behaviors
            .tabs
            .iter()
            .filter(|t| t.dirty() && (t.name == from || others.iter().any(|(n, _)| *n == t.name)))
            .map(|t| format!("{}.lua", t.name))
            .collect();
        if !unsaved.is_empty() {
            return Err(format!(
                "save or undo the changes to {} first",
                unsaved.join(", ")
            ));
        }
        std::fs::rename(&old, &new).map_err(|e| format!("cannot rename {}: {e}", old.display()))?;
        let mut rewritten = Vec::new();
        for (name, text) in &others {
            let path = dir.join(format!("{name}.lua"));
            let (renamed, _) = rename_behavior_in_code(text, from, to);
            std::fs::write(&path, &renamed).map_err(|e| {
                format!("renamed the file, but cannot write {}: {e}", path.display())
            })?;
            rewritten.push(format!("{name}.lua"));
        }
        self.behaviors.renamed(from, to, &new, &dir);
        self.catalog.invalidate();
        let before = self.doc.version();
        self.edit(StudioCommand::RenameBehavior {
            from: from.to_owned(),
            to: to.to_owned(),
        });
        let project = if self.doc.version() == before {
            String::new()
        } else {
            " and the project's setBehavior calls (Undo takes those back, not the files)".to_owned()
        };
        let files = if rewritten.is_empty() {
            String::new()
        } else {
            format!(", rewrote {}", rewritten.join(", "))
        };
        Ok(format!("renamed {from}.lua to {to}.lua{files}{project}"))
    }
}

#[cfg(test)]
mod tests {
    use super::skeleton;

    /// A behavior name: what `setBehavior`, a file name and the robot all
    /// take (the one rule, `ScriptName`).
    fn valid_name(name: &str) -> bool {
        runtime::names::ScriptName::is_valid(name)
    }

    #[test]
    fn a_new_behavior_s_skeleton_compiles() {
        let src = skeleton("dribble");
        assert!(src.starts_with("-- dribble: "));
        assert!(runtime::lua::syntax::check_source(&src).is_ok(), "{src}");
    }

    #[test]
    fn behavior_names_are_file_and_call_safe() {
        assert!(valid_name("go2ball") && valid_name("gk_clear-2"));
        for bad in ["", "a b", "../x", "x.lua", "a\"b"] {
            assert!(!valid_name(bad), "{bad}");
        }
        // The robot refuses names over 64 bytes: so does the dialog.
        assert!(valid_name(&"b".repeat(64)));
        assert!(!valid_name(&"b".repeat(65)));
    }
}
