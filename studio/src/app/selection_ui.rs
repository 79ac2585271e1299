//! The editing commands on the selection — select all, copy, cut, paste,
//! duplicate, delete, group, inline, rename, auto-layout, find and quick
//! open — turned into [`StudioCommand`]s (one undo step each) and dialogs.

use std::path::Path;

use runtime::hfsm::edit::{self, Fragment};

use super::commands::UiCommand;
use super::dialogs::Dialog;
use super::edit_dialogs::{GroupForm, QuickOpen};
use super::{Action, Level, Selection, StudioApp, StudioCommand, dialogs};

/// How far a duplicate lands from its original, and a paste from the
/// copied states when it goes into the machine they came from.
const NUDGE: [f64; 2] = [40.0, 40.0];

impl StudioApp {
    /// The selection commands of [`UiCommand`].
    pub(super) fn selection_command(&mut self, ctx: &egui::Context, c: UiCommand) {
        match c {
            UiCommand::SelectAll => {
                if let Some(m) = self.current_machine().and_then(|m| self.doc.project().machine(m)) {
                    let all = m.states.iter().map(|s| s.name.clone()).collect();
                    self.selection = Selection::of_states(&m.name.clone(), all);
                }
            }
            UiCommand::Copy => {
                self.copy_selection(ctx);
            }
            UiCommand::Cut => {
                if self.copy_selection(ctx) {
                    self.delete_selection();
                }
            }
            UiCommand::Paste => match self.clipboard.clone() {
                Some(text) => self.paste_text(&text),
                None => self.say(
                    Level::Error,
                    "nothing copied in this window yet: copy states first, or press Ctrl+V to paste from the system clipboard",
                ),
            },
            UiCommand::Duplicate => self.duplicate(),
            UiCommand::Delete => self.delete_selection(),
            UiCommand::Group => self.ask_group(),
            UiCommand::Inline => self.inline_selected(),
            UiCommand::Rename => {
                if matches!(
                    self.selection,
                    Selection::State { .. } | Selection::Transition { .. } | Selection::Machine(_)
                ) {
                    self.editor.focus_name = true;
                } else {
                    self.say(Level::Error, "select one state, transition or machine to rename");
                }
            }
            UiCommand::Layout => self.ask_layout(),
            UiCommand::Find => self.search.open(),
            UiCommand::QuickOpen => {
                self.dialog = Some(Dialog::QuickOpen(QuickOpen::new(self.doc.project())));
            }
            _ => unreachable!("run_command sends only selection commands here"),
        }
    }

    /// The editing actions of the selection, the dialogs and the
    /// comparison.
    pub(super) fn editing_action(&mut self, action: Action) {
        match action {
            Action::PasteText(text) => self.paste_text(&text),
            Action::Group {
                new_machine,
                meta,
                initial,
            } => self.group(new_machine, meta, initial),
            Action::ApplyLayout => self.apply_layout(),
            Action::CompareSaved => match self.doc.path().map(Path::to_path_buf) {
                Some(p) => self.compare_with(&p, true),
                None => self.say(
                    Level::Error,
                    "the project has no file yet: save it first, or compare with another file",
                ),
            },
            Action::AskCompare => {
                self.dialog = Some(Dialog::path(
                    dialogs::PathKind::Compare,
                    self.doc
                        .path()
                        .and_then(Path::parent)
                        .map_or_else(String::new, |d| format!("{}/", d.display())),
                ));
            }
            Action::ComparePath(p) => self.compare_with(&p, false),
            Action::StopComparing => self.compare = None,
            _ => unreachable!("apply_one sends only editing actions here"),
        }
    }

    /// The selected states as a fragment on the clipboard (the system's
    /// and the window's own, for the menu's Paste). False when nothing
    /// was copied.
    fn copy_selection(&mut self, ctx: &egui::Context) -> bool {
        let Some((machine, states)) = self.selection.states() else {
            self.say(
                Level::Error,
                "select one or more states to copy (Shift-click or Shift-drag for several)",
            );
            return false;
        };
        let states: Vec<String> = states.into_iter().map(str::to_owned).collect();
        let machine = machine.to_owned();
        match edit::copy(self.doc.project(), &machine, &states) {
            Ok((fragment, report)) => {
                let text = fragment.to_text();
                ctx.copy_text(text.clone());
                self.clipboard = Some(text);
                self.say(
                    Level::Info,
                    format!("copied {} state(s) of {machine}", fragment.states.len()),
                );
                for n in super::edits::notes(&report) {
                    self.say(Level::Info, n);
                }
                true
            }
            Err(e) => {
                self.say(Level::Error, e.to_string());
                false
            }
        }
    }

    /// Paste a fragment's text into the machine shown; the pasted states
    /// become the selection.
    pub(super) fn paste_text(&mut self, text: &str) {
        let Some(machine) = self.current_machine().map(str::to_owned) else {
            self.say(Level::Error, "open a machine to paste into");
            return;
        };
        let fragment = match Fragment::from_text(text) {
            Ok(f) => f,
            Err(e) => {
                self.say(Level::Error, format!("cannot paste: {e}"));
                return;
            }
        };
        let offset = if fragment.from_machine == machine {
            NUDGE
        } else {
            [0.0, 0.0]
        };
        self.paste(&machine, fragment, offset, "paste");
    }

    fn paste(&mut self, machine: &str, fragment: Fragment, offset: [f64; 2], label: &str) {
        let before: Vec<String> = self
            .doc
            .project()
            .machine(machine)
            .map(|m| m.states.iter().map(|s| s.name.clone()).collect())
            .unwrap_or_default();
        self.edit(StudioCommand::Paste {
            machine: machine.to_owned(),
            fragment,
            offset,
            label: label.to_owned(),
        });
        let pasted: Vec<String> = self
            .doc
            .project()
            .machine(machine)
            .map(|m| {
                m.states
                    .iter()
                    .filter(|s| !before.contains(&s.name))
                    .map(|s| s.name.clone())
                    .collect()
            })
            .unwrap_or_default();
        if !pasted.is_empty() {
            self.selection = Selection::of_states(machine, pasted);
        }
    }

    fn duplicate(&mut self) {
        let Some((machine, states)) = self.selection.states() else {
            self.say(Level::Error, "select one or more states to duplicate");
            return;
        };
        let states: Vec<String> = states.into_iter().map(str::to_owned).collect();
        let machine = machine.to_owned();
        match edit::copy(self.doc.project(), &machine, &states) {
            Ok((fragment, _)) => self.paste(&machine, fragment, NUDGE, "duplicate"),
            Err(e) => self.say(Level::Error, e.to_string()),
        }
    }

    fn delete_selection(&mut self) {
        match self.selection.clone() {
            Selection::State { machine, state } => self.edit(StudioCommand::DeleteStates {
                machine,
                names: vec![state],
            }),
            Selection::States { machine, states } => self.edit(StudioCommand::DeleteStates {
                machine,
                names: states,
            }),
            Selection::Transition { machine, name } => {
                self.edit(StudioCommand::DeleteTransition { machine, name });
            }
            Selection::Machine(_) | Selection::None => {
                self.say(Level::Error, "select states or a transition to delete (a machine is deleted from its inspector)");
            }
        }
    }

    fn ask_group(&mut self) {
        let Some((machine, states)) = self.selection.states() else {
            self.say(
                Level::Error,
                "select the states to group (Shift-click or Shift-drag for several)",
            );
            return;
        };
        let states = states.into_iter().map(str::to_owned).collect();
        let form = GroupForm::new(self.doc.project(), machine, states);
        self.dialog = Some(Dialog::Group(form));
    }

    /// The group dialog's answer.
    pub(super) fn group(&mut self, new_machine: String, meta: String, initial: String) {
        let Some(Dialog::Group(form)) = &self.dialog else {
            return;
        };
        let cmd = StudioCommand::Group {
            machine: form.machine.clone(),
            states: form.states.clone(),
            new_machine,
            meta: meta.clone(),
            initial,
        };
        let machine = form.machine.clone();
        match self.doc.apply(cmd.clone()) {
            Ok(notes) => {
                self.dialog = None;
                self.changed_at = std::time::Instant::now();
                self.say(Level::Info, cmd.label());
                for n in notes {
                    self.say(Level::Info, n);
                }
                self.selection = Selection::State {
                    machine,
                    state: meta,
                };
            }
            Err(e) => {
                if let Some(Dialog::Group(form)) = &mut self.dialog {
                    form.error = Some(e.to_string());
                }
            }
        }
    }

    fn inline_selected(&mut self) {
        let Selection::State { machine, state } = self.selection.clone() else {
            self.say(Level::Error, "select the meta-state to inline");
            return;
        };
        self.edit(StudioCommand::Inline {
            machine: machine.clone(),
            meta: state,
        });
        self.selection = Selection::Machine(machine);
    }

    fn ask_layout(&mut self) {
        let Some(m) = self
            .current_machine()
            .and_then(|m| self.doc.project().machine(m))
        else {
            return;
        };
        let moving = runtime::hfsm::layout::layered(m)
            .iter()
            .filter(|(s, p)| m.state(s).and_then(|s| s.pos) != Some(*p))
            .count();
        if moving == 0 {
            self.say(Level::Info, format!("{} is laid out already", m.name));
            return;
        }
        self.dialog = Some(Dialog::Layout {
            machine: m.name.clone(),
            moving,
        });
    }

    /// The layout dialog's answer: one undo step, and the view fits the
    /// machine again.
    pub(super) fn apply_layout(&mut self) {
        let Some(Dialog::Layout { machine, .. }) = self.dialog.take() else {
            return;
        };
        let Some(m) = self.doc.project().machine(&machine) else {
            return;
        };
        let moves = runtime::hfsm::layout::layered(m);
        self.edit(StudioCommand::Layout {
            machine: machine.clone(),
            moves,
        });
        self.graph.refit(&machine);
    }
}
