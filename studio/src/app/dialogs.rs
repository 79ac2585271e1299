//! Modal dialogs: choosing a file path (open, new, save as), the
//! unsaved-changes guard and the offer to recover autosaved edits.

use std::path::PathBuf;

use super::Action;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathKind {
    Open,
    New,
    SaveAs,
    /// Where to record telemetry (MCAP).
    Record,
    /// A recording to replay.
    Replay,
    /// A project to compare the one edited with.
    Compare,
}

impl PathKind {
    fn title(self) -> &'static str {
        match self {
            PathKind::Open => "Open a project",
            PathKind::New => "New project",
            PathKind::SaveAs => "Save the project as",
            PathKind::Record => "Record the telemetry of every robot",
            PathKind::Replay => "Replay a recording",
            PathKind::Compare => "Compare the project with another file",
        }
    }

    fn what(self) -> (&'static str, &'static str) {
        match self {
            PathKind::Record | PathKind::Replay => (
                "Recording file (.mcap)",
                "type a path, e.g. recordings/session.mcap",
            ),
            _ => (
                "Project file (.hfsm.json)",
                "type a path, e.g. projects/name.hfsm.json",
            ),
        }
    }
    fn confirm(self) -> &'static str {
        match self {
            PathKind::Open => "Open",
            PathKind::New => "Create",
            PathKind::SaveAs => "Save",
            PathKind::Record => "Record",
            PathKind::Replay => "Replay",
            PathKind::Compare => "Compare",
        }
    }
}

/// What waits behind the unsaved-changes guard.
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    Open(PathBuf),
    New(PathBuf, super::templates::Template),
    Close,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Dialog {
    Path {
        kind: PathKind,
        text: String,
        error: Option<String>,
        /// For a new project: what it starts from.
        template: super::templates::Template,
    },
    Unsaved {
        then: Pending,
    },
    Recover {
        project: PathBuf,
        autosave: PathBuf,
    },
    /// Group the selected states: the names of the new machine and
    /// meta-state, and which state the machine starts in.
    Group(super::edit_dialogs::GroupForm),
    /// Lay the machine out anew? (how many states would move)
    Layout {
        machine: String,
        moving: usize,
    },
    /// Go to a machine or state by name (Ctrl+P).
    QuickOpen(super::edit_dialogs::QuickOpen),
    /// Rename a behavior, with a preview of every line it changes.
    RenameBehavior(super::rename_behavior::RenameForm),
    /// Name a new behavior file.
    NewBehavior(super::rename_behavior::NewBehaviorForm),
}

impl Dialog {
    pub fn path(kind: PathKind, text: String) -> Self {
        Dialog::Path {
            kind,
            text,
            error: None,
            template: super::templates::Template::default(),
        }
    }

    pub fn path_with_error(kind: PathKind, text: String, error: String) -> Self {
        Dialog::Path {
            kind,
            text,
            error: Some(error),
            template: super::templates::Template::default(),
        }
    }

    pub fn show(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        let modal = egui::Modal::new(egui::Id::new("studio-dialog")).show(ctx, |ui| {
            ui.set_min_width(480.0);
            match self {
                Dialog::Path {
                    kind,
                    text,
                    error,
                    template,
                } => path_form(ui, *kind, (text, template), error, actions),
                Dialog::Unsaved { then } => {
                    ui.heading("Unsaved changes");
                    ui.label(match then {
                        Pending::Close => {
                            "There are changes that are not saved (the project or behavior files). Save them before closing?"
                        }
                        _ => "The project has changes that are not saved. Save them first?",
                    });
                    ui.horizontal(|ui| {
                        if ui.button("Save").clicked() {
                            actions.push(Action::Guard {
                                save: true,
                                then: then.clone(),
                            });
                        }
                        if ui.button("Discard changes").clicked() {
                            actions.push(Action::Guard {
                                save: false,
                                then: then.clone(),
                            });
                        }
                        if ui.button("Cancel").clicked() {
                            actions.push(Action::CloseDialog);
                        }
                    });
                }
                Dialog::Group(form) => form.show(ui, actions),
                Dialog::Layout { machine, moving } => {
                    super::edit_dialogs::layout(ui, machine, *moving, actions);
                }
                Dialog::QuickOpen(q) => q.show(ui, actions),
                Dialog::RenameBehavior(f) => f.show(ui, actions),
                Dialog::NewBehavior(f) => f.show(ui, actions),
                Dialog::Recover { project, autosave } => {
                    ui.heading("Recover unsaved edits?");
                    let when = std::fs::metadata(&*autosave)
                        .and_then(|m| m.modified())
                        .ok()
                        .and_then(|t| t.elapsed().ok())
                        .map_or_else(String::new, |d| format!(" ({} ago)", human(d.as_secs())));
                    ui.label(format!(
                        "{} has edits that were never saved{when}, kept in {}.",
                        project.display(),
                        autosave.display()
                    ));
                    ui.horizontal(|ui| {
                        if ui.button("Recover").clicked() {
                            actions.push(Action::Recover(autosave.clone()));
                        }
                        if ui.button("Discard them").clicked() {
                            actions.push(Action::DiscardRecovery(autosave.clone()));
                        }
                    });
                }
            }
        });
        if modal.should_close() && !matches!(self, Dialog::Recover { .. }) {
            actions.push(Action::CloseDialog);
        }
    }
}

/// Asking for a file path, with a list of projects beside it to open.
fn path_form(
    ui: &mut egui::Ui,
    kind: PathKind,
    (text, template): (&mut String, &mut super::templates::Template),
    error: &mut Option<String>,
    actions: &mut Vec<Action>,
) {
    ui.heading(kind.title());
    let (what, hint) = kind.what();
    let label = ui.label(what);
    let r = ui
        .add(
            egui::TextEdit::singleline(text)
                .desired_width(f32::INFINITY)
                .hint_text(hint),
        )
        .labelled_by(label.id);
    // The field has the keyboard when the dialog opens (not when Enter
    // just left it: that is the answer).
    let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
    if !r.lost_focus() && ui.memory(|m| m.focused().is_none()) {
        r.request_focus();
    }
    if r.changed() {
        *error = None;
    }
    let chosen = match kind {
        PathKind::Open | PathKind::Compare => file_list(ui, text, ".hfsm.json", "Projects"),
        PathKind::Replay => file_list(ui, text, ".mcap", "Recordings"),
        _ => false,
    };
    if kind == PathKind::New {
        ui.label("Start from");
        for t in super::templates::Template::ALL {
            ui.radio_value(template, t, t.label());
        }
    }
    if let Some(e) = error {
        ui.colored_label(ui.visuals().error_fg_color, e.as_str());
    }
    ui.horizontal(|ui| {
        if ui.button(kind.confirm()).clicked() || enter || chosen {
            let p = PathBuf::from(text.trim());
            if text.trim().is_empty() {
                *error = Some("give a file name".into());
            } else {
                actions.push(match kind {
                    PathKind::Open => Action::OpenPath(p),
                    PathKind::New => Action::NewPath(p, *template),
                    PathKind::SaveAs => Action::SaveAsPath(p),
                    PathKind::Record => Action::StartRecording(p),
                    PathKind::Replay => Action::OpenRecording(p),
                    PathKind::Compare => Action::ComparePath(p),
                });
            }
        }
        if ui.button("Cancel").clicked() {
            actions.push(Action::CloseDialog);
        }
    });
}

fn human(secs: u64) -> String {
    match secs {
        0..60 => format!("{secs} s"),
        60..3600 => format!("{} min", secs / 60),
        _ => format!("{} h", secs / 3600),
    }
}

/// The files ending in `suffix` beside the typed path (or in the
/// `recordings` folder for recordings), to pick from (a double click picks
/// and confirms: true).
fn file_list(ui: &mut egui::Ui, text: &mut String, suffix: &str, what: &str) -> bool {
    let typed = PathBuf::from(text.trim());
    let dir = if typed.is_dir() {
        typed
    } else {
        typed
            .parent()
            .map(std::path::Path::to_path_buf)
            .filter(|p| p.is_dir())
            .unwrap_or_else(|| {
                let recordings = PathBuf::from("recordings");
                if suffix == ".mcap" && recordings.is_dir() {
                    recordings
                } else {
                    PathBuf::from(".")
                }
            })
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.to_string_lossy().ends_with(suffix))
        .collect();
    files.sort();
    if files.is_empty() {
        return false;
    }
    let mut chosen = false;
    ui.label(format!("{what} in {}:", dir.display()));
    egui::ScrollArea::vertical()
        .max_height(160.0)
        .show(ui, |ui| {
            for f in files {
                let shown = f.display().to_string();
                let r = ui.selectable_label(*text == shown, &shown);
                if r.clicked() || r.double_clicked() {
                    chosen |= r.double_clicked();
                    *text = shown;
                }
            }
        });
    chosen
}
