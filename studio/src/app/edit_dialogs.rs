//! The editing dialogs: grouping states into a meta-state, confirming an
//! auto-layout, and quick open (Ctrl+P). Each text field has the keyboard
//! when the dialog opens, and Enter confirms.

use runtime::hfsm::Project;

use super::{Action, Selection};

/// A labelled one-line field of a dialog, given the keyboard the first
/// time it is shown (`focused` remembers that); whether Enter left it.
pub fn dialog_field(
    ui: &mut egui::Ui,
    label: &str,
    text: &mut String,
    hint: &str,
    focused: &mut bool,
) -> (egui::Response, bool) {
    let l = ui.label(label);
    let r = ui
        .add(
            egui::TextEdit::singleline(text)
                .hint_text(hint)
                .desired_width(240.0),
        )
        .labelled_by(l.id);
    if !*focused {
        r.request_focus();
        *focused = true;
    }
    let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
    (r, enter)
}

/// The names a group gets, asked before grouping.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupForm {
    pub machine: String,
    pub states: Vec<String>,
    pub new_machine: String,
    pub meta: String,
    pub initial: String,
    pub error: Option<String>,
    focused: bool,
}

impl GroupForm {
    /// Suggested names: a free `Group`, `Group2`, … for both, the first
    /// selected state (or the machine's initial one, if selected) as the
    /// initial state.
    pub fn new(p: &Project, machine: &str, states: Vec<String>) -> Self {
        let taken_machine = |n: &str| p.machine(n).is_some();
        let taken_state = |n: &str| {
            p.machine(machine)
                .and_then(|m| m.state(n))
                .is_some_and(|_| !states.iter().any(|s| s == n))
        };
        let base = super::document::fresh_name(|n| taken_machine(n) || taken_state(n), "Group");
        let initial = p
            .machine(machine)
            .map(|m| m.initial.clone())
            .filter(|i| states.contains(i))
            .or_else(|| states.first().cloned())
            .unwrap_or_default();
        Self {
            machine: machine.to_owned(),
            new_machine: base.clone(),
            meta: base,
            initial,
            states,
            error: None,
            focused: false,
        }
    }

    pub fn show(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading(format!(
            "Group {} states of {} into a meta-state",
            self.states.len(),
            self.machine
        ));
        ui.label(
            "The states and the transitions among them move into a new machine; \
             transitions that entered them enter the meta-state, those that left \
             them leave it.",
        );
        let mut enter = false;
        egui::Grid::new("group-form").num_columns(2).show(ui, |ui| {
            enter |= dialog_field(ui, "Meta-state name", &mut self.meta, "", &mut self.focused).1;
            ui.end_row();
            let l = ui.label("New machine name");
            let r = ui
                .add(egui::TextEdit::singleline(&mut self.new_machine).desired_width(240.0))
                .labelled_by(l.id);
            enter |= r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            ui.end_row();
            ui.label("It starts in");
            egui::ComboBox::from_id_salt("group-initial")
                .selected_text(self.initial.as_str())
                .show_ui(ui, |ui| {
                    for s in &self.states {
                        ui.selectable_value(&mut self.initial, s.clone(), s);
                    }
                });
            ui.end_row();
        });
        if let Some(e) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
        ui.horizontal(|ui| {
            if ui.button("Group").clicked() || enter {
                let (meta, machine) = (self.meta.trim(), self.new_machine.trim());
                if meta.is_empty() || machine.is_empty() {
                    self.error = Some("give the meta-state and the machine a name".into());
                } else {
                    actions.push(Action::Group {
                        new_machine: machine.to_owned(),
                        meta: meta.to_owned(),
                        initial: self.initial.clone(),
                    });
                }
            }
            if ui.button("Cancel").clicked() {
                actions.push(Action::CloseDialog);
            }
        });
    }
}

/// Confirm an auto-layout (it moves every state; Undo brings them back).
pub fn layout(ui: &mut egui::Ui, machine: &str, moving: usize, actions: &mut Vec<Action>) {
    ui.heading(format!("Auto-layout of {machine}"));
    ui.label(format!(
        "Lay the machine out in layers, transitions flowing left to right? \
         {moving} state(s) move; Undo (Ctrl+Z) puts them back."
    ));
    ui.horizontal(|ui| {
        let r = ui.button("Lay out");
        r.request_focus();
        if r.clicked() {
            actions.push(Action::ApplyLayout);
        }
        if ui.button("Cancel").clicked() {
            actions.push(Action::CloseDialog);
        }
    });
}

/// Ctrl+P: a machine or a state by (part of) its name.
#[derive(Debug, Clone, PartialEq)]
pub struct QuickOpen {
    pub text: String,
    /// Everything that can be opened: its label and what it selects.
    items: Vec<(String, Selection)>,
    /// The highlighted line among the matches.
    chosen: usize,
    focused: bool,
}

/// How many matches are listed.
const QUICK_OPEN_ROWS: usize = 12;

impl QuickOpen {
    pub fn new(p: &Project) -> Self {
        let mut items = Vec::new();
        for m in &p.machines {
            items.push((
                format!("machine {}", m.name),
                Selection::Machine(m.name.clone()),
            ));
            for s in &m.states {
                items.push((
                    format!("{} / {}", m.name, s.name),
                    Selection::State {
                        machine: m.name.clone(),
                        state: s.name.clone(),
                    },
                ));
            }
        }
        Self {
            text: String::new(),
            items,
            chosen: 0,
            focused: false,
        }
    }

    /// The items matching the text: every word of it (any case) in the
    /// label, names that start with it first.
    pub fn matches(&self) -> Vec<&(String, Selection)> {
        let words: Vec<String> = self
            .text
            .split_whitespace()
            .map(str::to_lowercase)
            .collect();
        let mut hits: Vec<(bool, &(String, Selection))> = self
            .items
            .iter()
            .filter_map(|it| {
                let label = it.0.to_lowercase();
                words.iter().all(|w| label.contains(w)).then(|| {
                    let name = label.rsplit([' ', '/']).next().unwrap_or("");
                    (
                        !words.first().is_some_and(|w| name.starts_with(w.as_str())),
                        it,
                    )
                })
            })
            .collect();
        hits.sort_by_key(|(later, _)| *later);
        hits.into_iter().map(|(_, it)| it).collect()
    }

    pub fn show(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("Go to a machine or state");
        let l = ui.label("Go to");
        let r = ui
            .add(
                egui::TextEdit::singleline(&mut self.text)
                    .hint_text("type part of a name")
                    .desired_width(f32::INFINITY),
            )
            .labelled_by(l.id);
        if !self.focused {
            r.request_focus();
            self.focused = true;
        }
        if r.changed() {
            self.chosen = 0;
        }
        let matches: Vec<(String, Selection)> = self.matches().into_iter().cloned().collect();
        let (down, up, enter) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::ArrowDown),
                i.key_pressed(egui::Key::ArrowUp),
                i.key_pressed(egui::Key::Enter),
            )
        });
        if down {
            self.chosen = (self.chosen + 1).min(matches.len().saturating_sub(1));
        }
        if up {
            self.chosen = self.chosen.saturating_sub(1);
        }
        if matches.is_empty() {
            ui.weak("nothing by that name");
        }
        for (i, (label, sel)) in matches.iter().take(QUICK_OPEN_ROWS).enumerate() {
            if ui.selectable_label(i == self.chosen, label).clicked() {
                actions.push(Action::Select(sel.clone()));
                actions.push(Action::CloseDialog);
            }
        }
        if matches.len() > QUICK_OPEN_ROWS {
            ui.weak(format!("… and {} more", matches.len() - QUICK_OPEN_ROWS));
        }
        if enter && let Some((_, sel)) = matches.get(self.chosen) {
            actions.push(Action::Select(sel.clone()));
            actions.push(Action::CloseDialog);
        }
        if ui.button("Cancel").clicked() {
            actions.push(Action::CloseDialog);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_open_finds_machines_and_states_by_words_names_starting_first() {
        let p = Project::from_json(
            include_str!("../../../projects/attacker.hfsm.json"),
            "attacker.hfsm.json",
        )
        .expect("the shipped attacker");
        let mut q = QuickOpen::new(&p);
        q.text = "ball".into();
        let labels: Vec<&str> = q.matches().iter().map(|(l, _)| l.as_str()).collect();
        assert!(labels.contains(&"Attacker / FaceBall"), "{labels:?}");
        assert!(labels.contains(&"Attacker / GoToBall"));
        assert!(labels.contains(&"Score / ApproachBall"));
        q.text = "score kick".into();
        let labels: Vec<&str> = q.matches().iter().map(|(l, _)| l.as_str()).collect();
        assert_eq!(labels, ["Score / DoKick"]);
        q.text = "sco".into();
        let first = q.matches()[0].0.clone();
        assert!(
            first == "machine Score" || first == "Attacker / Score",
            "{first}"
        );
        q.text = "zzz".into();
        assert!(q.matches().is_empty());
    }

    #[test]
    fn a_group_s_suggested_names_are_free_and_its_initial_state_is_selected() {
        let p = Project::from_json(
            include_str!("../../../projects/attacker.hfsm.json"),
            "attacker.hfsm.json",
        )
        .expect("the shipped attacker");
        let f = GroupForm::new(&p, "Attacker", vec!["GoToBall".into(), "FaceBall".into()]);
        assert_eq!(
            f.initial, "FaceBall",
            "the machine's initial state, selected"
        );
        assert_eq!(f.meta, "Group");
        let f = GroupForm::new(&p, "Attacker", vec!["GoToBall".into(), "Score".into()]);
        assert_eq!(f.initial, "GoToBall");
    }
}
