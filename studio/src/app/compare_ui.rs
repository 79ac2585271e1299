//! Compare the project being edited with its saved file or another file:
//! the semantic diff of `tc_hfsm::diff` (the one `studio diff` prints),
//! listed in a window — each difference a link to the element, code
//! changes as line diffs — and marked on the graph (added, changed,
//! renamed states and transitions in their own colours).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use egui::{Color32, RichText};
use runtime::hfsm::Project;
use runtime::hfsm::diff::{Change, DiffOptions, diff};

use super::{Action, Document, Selection};

/// How an element differs from the file compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Added,
    Changed,
    Renamed,
}

impl Mark {
    pub fn color(self) -> Color32 {
        match self {
            Mark::Added => Color32::from_rgb(80, 200, 120),
            Mark::Changed => Color32::from_rgb(235, 170, 60),
            Mark::Renamed => Color32::from_rgb(110, 160, 240),
        }
    }

    fn of(kind: &str) -> Option<Mark> {
        match kind {
            "added" => Some(Mark::Added),
            "changed" => Some(Mark::Changed),
            "renamed" => Some(Mark::Renamed),
            _ => None,
        }
    }
}

/// The file compared with, and the differences as of a document version.
pub struct Comparison {
    /// "the saved file" or the other file's path, for the title.
    pub against: String,
    pub path: PathBuf,
    other: Project,
    version: u64,
    pub changes: Vec<Change>,
    /// (machine, state or transition name) → how it differs.
    pub marks: HashMap<(String, String), Mark>,
    pub open: bool,
}

impl Comparison {
    /// Compare with the project in `path`.
    pub fn with_file(path: &Path, saved: bool) -> Result<Self, String> {
        let other = Project::load(path).map_err(|e| e.to_string())?;
        Ok(Self {
            against: if saved {
                format!("the saved file {}", path.display())
            } else {
                path.display().to_string()
            },
            path: path.to_path_buf(),
            other,
            version: 0,
            changes: Vec::new(),
            marks: HashMap::new(),
            open: true,
        })
    }

    /// The differences from the file to the document, again when it changed.
    pub fn refresh(&mut self, doc: &Document) {
        if self.version == doc.version() {
            return;
        }
        self.version = doc.version();
        self.changes = diff(&self.other, doc.project(), DiffOptions::default());
        let mut marks: HashMap<(String, String), Mark> = self
            .changes
            .iter()
            .filter(|c| c.item == "state" || c.item == "transition")
            .filter_map(|c| {
                let mark = Mark::of(&c.kind)?;
                Some(((c.machine.clone()?, c.name.clone()), mark))
            })
            .collect();
        // A machine added: everything in it is new.
        for c in self
            .changes
            .iter()
            .filter(|c| c.item == "machine" && c.kind == "added")
        {
            if let Some(m) = doc.project().machine(&c.name) {
                let names = m
                    .states
                    .iter()
                    .map(|s| &s.name)
                    .chain(m.transitions.iter().map(|t| &t.name));
                for n in names {
                    marks.insert((m.name.clone(), n.clone()), Mark::Added);
                }
            }
        }
        self.marks = marks;
    }

    pub fn mark(&self, machine: &str, name: &str) -> Option<Mark> {
        self.marks
            .get(&(machine.to_owned(), name.to_owned()))
            .copied()
    }

    pub fn show(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        let mut open = self.open;
        egui::Window::new("Differences")
            .open(&mut open)
            .default_width(520.0)
            // Over the graph's lower left, clear of the inspector.
            .default_pos(ctx.content_rect().left_bottom() + egui::vec2(230.0, -520.0))
            .show(ctx, |ui| self.contents(ui, actions));
        self.open = open;
        if !open {
            actions.push(Action::StopComparing);
        }
    }

    fn contents(&self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label(format!("From {} to the project as edited:", self.against));
        if self.changes.is_empty() {
            ui.label("no differences (node positions aside)");
            return;
        }
        ui.horizontal(|ui| {
            for m in [Mark::Added, Mark::Changed, Mark::Renamed] {
                ui.colored_label(m.color(), format!("■ {m:?}").to_lowercase());
            }
        });
        egui::ScrollArea::vertical()
            .max_height(420.0)
            .show(ui, |ui| {
                for (i, c) in self.changes.iter().enumerate() {
                    change_row(ui, i, c, actions);
                }
            });
    }
}

/// One difference: its words as a link to the element, its fields below.
fn change_row(ui: &mut egui::Ui, i: usize, c: &Change, actions: &mut Vec<Action>) {
    let head = c.headline();
    let color = Mark::of(&c.kind).map_or(ui.visuals().error_fg_color, Mark::color);
    let target = match (c.item.as_str(), &c.machine) {
        _ if c.kind == "removed" => None,
        ("state", Some(m)) => Some(Selection::State {
            machine: m.clone(),
            state: c.name.clone(),
        }),
        ("transition", Some(m)) => Some(Selection::Transition {
            machine: m.clone(),
            name: c.name.clone(),
        }),
        ("machine", _) => Some(Selection::Machine(c.name.clone())),
        _ => None,
    };
    match target {
        Some(sel) => {
            if ui.link(RichText::new(&head).color(color)).clicked() {
                actions.push(Action::Select(sel));
            }
        }
        None => {
            ui.colored_label(color, &head);
        }
    }
    if c.fields.is_empty() {
        return;
    }
    egui::CollapsingHeader::new(format!("{} field(s)", c.fields.len()))
        .id_salt(("diff-fields", i))
        .show(ui, |ui| {
            for f in &c.fields {
                match (&f.old, &f.new) {
                    (Some(o), Some(n)) => ui.label(format!("{}: {o} → {n}", f.field)),
                    _ => ui.label(format!("{}:", f.field)),
                };
                for l in &f.diff {
                    let color = match l.chars().next() {
                        Some('+') => Mark::Added.color(),
                        Some('-') => ui.visuals().error_fg_color,
                        _ => ui.visuals().weak_text_color(),
                    };
                    ui.label(RichText::new(l).monospace().color(color));
                }
            }
        });
}
