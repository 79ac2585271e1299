//! The commands of the menus and keyboard: one enum gives each its label
//! and shortcut (rerun's `ui_command.rs`).

use egui::{Key, KeyboardShortcut, Modifiers};

use super::{Action, Document, View};
use crate::services::simulation::SimKind;

/// What the menus need to know beyond the document (flags of the window's
/// state, read once a frame).
#[derive(Debug, Clone, Copy)]
#[allow(clippy::struct_excessive_bools)]
pub struct MenuState {
    pub theme: super::Theme,
    pub view: View,
    pub recording: bool,
    pub replaying: bool,
    pub paused: bool,
    pub simulated: usize,
    /// A comparison with a file is open.
    pub comparing: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UiCommand {
    New,
    Open,
    Save,
    SaveAs,
    Undo,
    Redo,
    Generate,
    Push,
    Quit,
    /// Every state of the machine shown.
    SelectAll,
    /// The selected states to the clipboard, as a fragment of the format.
    Copy,
    Cut,
    /// The clipboard's fragment into the machine shown.
    Paste,
    Duplicate,
    /// The selection (states, or the transition) deleted.
    Delete,
    /// The selected states into a new meta-state (asks for the names).
    Group,
    /// The selected meta-state replaced by its machine's states.
    Inline,
    /// Put the cursor in the selection's name field.
    Rename,
    /// Search names and code of every machine.
    Find,
    /// Go to a machine or state by name.
    QuickOpen,
    /// Lay the machine shown out anew (asks first).
    Layout,
}

impl UiCommand {
    /// In the order shortcuts are matched: the more specific first
    /// (Ctrl+Shift+Z before Ctrl+Z, Ctrl+Shift+S before Ctrl+S).
    pub const ALL: [UiCommand; 21] = [
        UiCommand::Redo,
        UiCommand::Undo,
        UiCommand::SaveAs,
        UiCommand::Save,
        UiCommand::New,
        UiCommand::Open,
        UiCommand::Generate,
        UiCommand::Push,
        UiCommand::Quit,
        UiCommand::SelectAll,
        UiCommand::Copy,
        UiCommand::Cut,
        UiCommand::Paste,
        UiCommand::Duplicate,
        UiCommand::Delete,
        UiCommand::Group,
        UiCommand::Inline,
        UiCommand::Rename,
        UiCommand::Find,
        UiCommand::QuickOpen,
        UiCommand::Layout,
    ];

    /// Commands on the graph's selection: not while a text field has
    /// the keyboard (Delete, Ctrl+A and the clipboard are the field's
    /// there).
    pub fn on_selection(self) -> bool {
        matches!(
            self,
            UiCommand::SelectAll
                | UiCommand::Copy
                | UiCommand::Cut
                | UiCommand::Paste
                | UiCommand::Duplicate
                | UiCommand::Delete
                | UiCommand::Group
                | UiCommand::Inline
                | UiCommand::Rename
                | UiCommand::Layout
        )
    }

    pub fn label(self) -> &'static str {
        match self {
            UiCommand::New => "New project…",
            UiCommand::Open => "Open…",
            UiCommand::Save => "Save",
            UiCommand::SaveAs => "Save as…",
            UiCommand::Undo => "Undo",
            UiCommand::Redo => "Redo",
            UiCommand::Generate => "Generate Lua",
            UiCommand::Push => "Push to robot",
            UiCommand::Quit => "Quit",
            UiCommand::SelectAll => "Select all states",
            UiCommand::Copy => "Copy",
            UiCommand::Cut => "Cut",
            UiCommand::Paste => "Paste",
            UiCommand::Duplicate => "Duplicate",
            UiCommand::Delete => "Delete",
            UiCommand::Group => "Group into a meta-state…",
            UiCommand::Inline => "Inline the meta-state",
            UiCommand::Rename => "Rename",
            UiCommand::Find => "Find…",
            UiCommand::QuickOpen => "Go to machine or state…",
            UiCommand::Layout => "Auto-layout this machine…",
        }
    }

    pub fn shortcut(self) -> Option<KeyboardShortcut> {
        let cmd = Modifiers::COMMAND;
        let cmd_shift = Modifiers::COMMAND | Modifiers::SHIFT;
        Some(match self {
            UiCommand::New => KeyboardShortcut::new(cmd, Key::N),
            UiCommand::Open => KeyboardShortcut::new(cmd, Key::O),
            UiCommand::Save => KeyboardShortcut::new(cmd, Key::S),
            UiCommand::SaveAs => KeyboardShortcut::new(cmd_shift, Key::S),
            UiCommand::Undo => KeyboardShortcut::new(cmd, Key::Z),
            UiCommand::Redo => KeyboardShortcut::new(cmd_shift, Key::Z),
            UiCommand::Generate => KeyboardShortcut::new(cmd_shift, Key::G),
            UiCommand::Push => KeyboardShortcut::new(cmd, Key::Enter),
            UiCommand::Quit => KeyboardShortcut::new(cmd, Key::Q),
            UiCommand::SelectAll => KeyboardShortcut::new(cmd, Key::A),
            UiCommand::Copy => KeyboardShortcut::new(cmd, Key::C),
            UiCommand::Cut => KeyboardShortcut::new(cmd, Key::X),
            UiCommand::Paste => KeyboardShortcut::new(cmd, Key::V),
            UiCommand::Duplicate => KeyboardShortcut::new(cmd, Key::D),
            UiCommand::Delete => KeyboardShortcut::new(Modifiers::NONE, Key::Delete),
            UiCommand::Group => KeyboardShortcut::new(cmd, Key::G),
            UiCommand::Inline => return None,
            UiCommand::Rename => KeyboardShortcut::new(Modifiers::NONE, Key::F2),
            UiCommand::Find => KeyboardShortcut::new(cmd, Key::F),
            UiCommand::QuickOpen => KeyboardShortcut::new(cmd, Key::P),
            UiCommand::Layout => KeyboardShortcut::new(cmd, Key::L),
        })
    }

    fn button(self, ui: &mut egui::Ui, enabled: bool, text: String, actions: &mut Vec<Action>) {
        let mut b = egui::Button::new(text);
        if let Some(s) = self.shortcut() {
            b = b.shortcut_text(ui.ctx().format_shortcut(&s));
        }
        if ui.add_enabled(enabled, b).clicked() {
            actions.push(Action::Command(self));
            ui.close();
        }
    }
}

/// The Simulation menu: add robots, a match, pause, restart.
fn simulation_menu(ui: &mut egui::Ui, state: MenuState, actions: &mut Vec<Action>) {
    for k in SimKind::ALL {
        if ui.button(format!("Add a simulated {}", k.name())).clicked() {
            actions.push(Action::AddSimulated(k));
            ui.close();
        }
    }
    if ui
            .button("Start a two-team match (2 v 2)")
            .on_hover_text("goalkeepers run projects/goalie, field players projects/fieldplayer, in one world refereed through GameController packets")
            .clicked()
        {
            actions.push(Action::StartMatch(2));
            ui.close();
        }
    ui.separator();
    let enabled = state.simulated > 0;
    let pause = if state.paused {
        "Resume simulation"
    } else {
        "Pause simulation"
    };
    if ui.add_enabled(enabled, egui::Button::new(pause)).clicked() {
        actions.push(Action::PauseSimulation(!state.paused));
        ui.close();
    }
    if ui
        .add_enabled(enabled, egui::Button::new("Restart simulation"))
        .clicked()
    {
        actions.push(Action::RestartSimulation);
        ui.close();
    }
}

/// The Edit menu: undo, redo and, in the HFSM view, the selection's commands.
fn edit_menu(ui: &mut egui::Ui, doc: &Document, state: MenuState, actions: &mut Vec<Action>) {
    let undo = doc
        .undo_label()
        .map_or_else(|| "Undo".to_owned(), |l| format!("Undo {l}"));
    UiCommand::Undo.button(ui, doc.can_undo(), undo, actions);
    let redo = doc
        .redo_label()
        .map_or_else(|| "Redo".to_owned(), |l| format!("Redo {l}"));
    UiCommand::Redo.button(ui, doc.can_redo(), redo, actions);
    if state.view == View::Hfsm {
        ui.separator();
        for c in [
            UiCommand::SelectAll,
            UiCommand::Copy,
            UiCommand::Cut,
            UiCommand::Paste,
            UiCommand::Duplicate,
            UiCommand::Delete,
            UiCommand::Rename,
        ] {
            c.button(ui, true, c.label().to_owned(), actions);
        }
        ui.separator();
        for c in [UiCommand::Group, UiCommand::Inline, UiCommand::Layout] {
            c.button(ui, true, c.label().to_owned(), actions);
        }
        ui.separator();
        for c in [UiCommand::Find, UiCommand::QuickOpen] {
            c.button(ui, true, c.label().to_owned(), actions);
        }
    }
}

/// The Project menu: generate, push, compare.
fn project_menu(ui: &mut egui::Ui, state: MenuState, actions: &mut Vec<Action>) {
    for c in [UiCommand::Generate, UiCommand::Push] {
        c.button(ui, true, c.label().to_owned(), actions);
    }
    ui.separator();
    for (text, action) in [
        ("Compare with saved file", Action::CompareSaved),
        ("Compare with another file…", Action::AskCompare),
    ] {
        if ui.button(text).clicked() {
            actions.push(action);
            ui.close();
        }
    }
    if state.comparing && ui.button("Stop comparing").clicked() {
        actions.push(Action::StopComparing);
        ui.close();
    }
}

pub fn menu_bar(ui: &mut egui::Ui, doc: &Document, state: MenuState, actions: &mut Vec<Action>) {
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            for c in [
                UiCommand::New,
                UiCommand::Open,
                UiCommand::Save,
                UiCommand::SaveAs,
            ] {
                c.button(ui, true, c.label().to_owned(), actions);
            }
            ui.separator();
            if state.recording {
                if ui.button("Stop recording").clicked() {
                    actions.push(Action::StopRecording);
                    ui.close();
                }
            } else if ui.button("Record telemetry…").clicked() {
                actions.push(Action::AskRecord);
                ui.close();
            }
            if ui.button("Open recording…").clicked() {
                actions.push(Action::AskReplay);
                ui.close();
            }
            if state.replaying && ui.button("Close replay (back to live)").clicked() {
                actions.push(Action::CloseReplay);
                ui.close();
            }
            ui.separator();
            UiCommand::Quit.button(ui, true, UiCommand::Quit.label().to_owned(), actions);
        });
        ui.menu_button("Edit", |ui| edit_menu(ui, doc, state, actions));
        ui.menu_button("Project", |ui| project_menu(ui, state, actions));
        ui.menu_button("View", |ui| {
            for (t, label) in [
                (super::Theme::Dark, "Dark theme"),
                (super::Theme::Light, "Light theme"),
            ] {
                if ui.radio(state.theme == t, label).clicked() {
                    actions.push(Action::Theme(t));
                    ui.close();
                }
            }
        });
        ui.menu_button("Simulation", |ui| simulation_menu(ui, state, actions));
        ui.separator();
        for v in View::ALL {
            if ui.selectable_label(state.view == v, v.label()).clicked() {
                actions.push(Action::View(v));
            }
        }
        ui.separator();
        if state.view == View::Hfsm {
            for c in [UiCommand::Save, UiCommand::Generate, UiCommand::Push] {
                let text = match c.shortcut() {
                    Some(s) => format!("{} ({})", c.label(), ui.ctx().format_shortcut(&s)),
                    None => c.label().to_owned(),
                };
                if ui.button(text).clicked() {
                    actions.push(Action::Command(c));
                }
            }
        }
    });
}
