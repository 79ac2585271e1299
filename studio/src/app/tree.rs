//! The project tree: every machine with its states and their outgoing
//! transitions. Rows carry a glyph (▣ machine, ▶ initial state, ○ state,
//! ⊞ meta-state, ↪ transition) so that they read apart from the graph's
//! node titles.

use runtime::hfsm::{Finding, Project, Severity};

use super::findings::{severity_color, worst};
use super::{Action, Selection, StudioCommand, document::fresh_name};

pub fn state_row(initial: bool, name: &str, machine: Option<&str>) -> String {
    let glyph = if initial {
        "▶"
    } else if machine.is_some() {
        "⊞"
    } else {
        "○"
    };
    match machine {
        Some(m) if initial => format!("{glyph} ⊞ {name} ➡ {m}"),
        Some(m) => format!("{glyph} {name} ➡ {m}"),
        None => format!("{glyph} {name}"),
    }
}

pub fn transition_row(name: &str, priority: i64, to: &str) -> String {
    format!("↪ {name} [{priority}] ➡ {to}")
}

pub fn machine_row(name: &str, root: bool) -> String {
    if root {
        format!("▣ {name} (root)")
    } else {
        format!("▣ {name}")
    }
}

fn row(
    ui: &mut egui::Ui,
    text: String,
    this: Selection,
    selection: &Selection,
    findings: &[Finding],
    actions: &mut Vec<Action>,
) -> Option<egui::Response> {
    // A row out of sight only takes its room: a project of hundreds of
    // states would otherwise lay every row out every frame.
    let height = (ui.text_style_height(&egui::TextStyle::Button)
        + 2.0 * ui.spacing().button_padding.y)
        .max(ui.spacing().interact_size.y);
    let room = egui::Rect::from_min_size(ui.cursor().min, egui::vec2(ui.available_width(), height));
    if !ui.is_rect_visible(room) && *selection != this {
        ui.allocate_space(egui::vec2(0.0, height));
        return None;
    }
    let mut rich = egui::RichText::new(text);
    if let Some(s) = worst(findings, &this) {
        rich = rich.color(severity_color(ui, s));
        if s == Severity::Error {
            rich = rich.strong();
        }
    }
    let shown = match &this {
        Selection::State { machine, state } => selection.has_state(machine, state),
        _ => *selection == this,
    };
    let r = ui.selectable_label(shown, rich);
    if *selection == this && r.changed() {
        r.scroll_to_me(None);
    }
    if r.clicked() {
        let mods = ui.input(|i| i.modifiers);
        // Shift- or Ctrl-click adds a state to the selection or takes it out.
        actions.push(Action::Select(match &this {
            Selection::State { machine, state } if mods.shift || mods.command => {
                selection.toggled(machine, state)
            }
            _ => this,
        }));
    }
    Some(r)
}

pub fn show(
    ui: &mut egui::Ui,
    project: &Project,
    selection: &Selection,
    path: &[String],
    findings: &[Finding],
    actions: &mut Vec<Action>,
) {
    ui.horizontal(|ui| {
        ui.strong(format!("Project {}", project.name));
        if ui
            .button("+ Machine")
            .on_hover_text("add a machine to the project")
            .clicked()
        {
            let name = fresh_name(|n| project.machine(n).is_some(), "Machine");
            actions.push(Action::Edit(StudioCommand::AddMachine { name }));
        }
    });
    ui.separator();
    egui::ScrollArea::vertical()
        .id_salt("tree")
        .auto_shrink([false, false])
        .show(ui, |ui| {
            for m in &project.machines {
                let id = ui.make_persistent_id(("tree-machine", &m.name));
                let mut header = egui::collapsing_header::CollapsingState::load_with_default_open(
                    ui.ctx(),
                    id,
                    true,
                );
                // The machine being selected opens (once, not every frame).
                if path.last() == Some(&m.name) && *selection == Selection::Machine(m.name.clone())
                {
                    header.set_open(true);
                }
                header
                    .show_header(ui, |ui| {
                        let r = row(
                            ui,
                            machine_row(&m.name, m.name == project.root),
                            Selection::Machine(m.name.clone()),
                            selection,
                            findings,
                            actions,
                        );
                        if r.is_some_and(|r| r.double_clicked()) {
                            actions.push(Action::ShowMachine(m.name.clone()));
                        }
                    })
                    .body(|ui| {
                        for s in &m.states {
                            row(
                                ui,
                                state_row(s.name == m.initial, &s.name, s.machine.as_deref()),
                                Selection::State {
                                    machine: m.name.clone(),
                                    state: s.name.clone(),
                                },
                                selection,
                                findings,
                                actions,
                            );
                            ui.indent(("tree-out", &m.name, &s.name), |ui| {
                                for t in m.transitions_from(&s.name) {
                                    row(
                                        ui,
                                        transition_row(&t.name, t.priority, &t.to),
                                        Selection::Transition {
                                            machine: m.name.clone(),
                                            name: t.name.clone(),
                                        },
                                        selection,
                                        findings,
                                        actions,
                                    );
                                }
                            });
                        }
                    });
            }
        });
}
