//! The debugger in the window: the bar of a paused robot (Step, Step N,
//! Continue; F10, F5, Shift+F5 anywhere), and the monitor's debugger
//! panel — the breakpoints with on/off, "pause when…", the watch
//! expressions with their live values.

use protocol::debug::{Breakpoint, DebugCommand};
use protocol::telemetry::WatchView;

use super::{Action, DebugUi};

/// The keys of a debugger: F10 step, F5 continue, Shift+F5 pause.
pub fn shortcuts(ctx: &egui::Context) -> Option<DebugCommand> {
    ctx.input_mut(|i| {
        if i.consume_key(egui::Modifiers::SHIFT, egui::Key::F5) {
            Some(DebugCommand::Pause)
        } else if i.consume_key(egui::Modifiers::NONE, egui::Key::F5) {
            Some(DebugCommand::Continue)
        } else if i.consume_key(egui::Modifiers::NONE, egui::Key::F10) {
            Some(DebugCommand::Step { cycles: 1 })
        } else {
            None
        }
    })
}

/// Above every view while the selected robot is paused.
pub fn paused_bar(
    ui: &mut egui::Ui,
    label: &str,
    reason: &str,
    cycle: u64,
    dbg: &mut DebugUi,
    actions: &mut Vec<Action>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.label(
            egui::RichText::new(format!("⏸ {label} paused at cycle {cycle}: {reason}"))
                .strong()
                .color(super::robots::AMBER),
        );
        if ui.button("Step (F10)").clicked() {
            actions.push(Action::Debug(DebugCommand::Step { cycles: 1 }));
        }
        ui.add(
            egui::DragValue::new(&mut dbg.step_n)
                .range(1..=protocol::debug::MAX_STEP)
                .suffix(" cycles"),
        );
        if ui.button(format!("Step {}", dbg.step_n)).clicked() {
            actions.push(Action::Debug(DebugCommand::Step { cycles: dbg.step_n }));
        }
        if ui.button("Continue (F5)").clicked() {
            actions.push(Action::Debug(DebugCommand::Continue));
        }
    });
}

/// The monitor's debugger panel for the selected robot.
pub fn panel(
    ui: &mut egui::Ui,
    breakpoints: &[Breakpoint],
    watches: &[String],
    values: &[WatchView],
    dbg: &mut DebugUi,
    actions: &mut Vec<Action>,
) {
    ui.strong("Debugger");
    if ui.button("Pause (Shift+F5)").clicked() {
        actions.push(Action::Debug(DebugCommand::Pause));
    }
    ui.label("Breakpoints");
    if breakpoints.is_empty() {
        ui.weak("none: tick \"Break on entering\" on a state, or pause when…");
    }
    for (i, b) in breakpoints.iter().enumerate() {
        ui.horizontal(|ui| {
            let mut on = b.enabled;
            if ui.checkbox(&mut on, b.describe()).changed() {
                actions.push(Action::EnableBreakpoint(i, on));
            }
            if ui.small_button("✖").on_hover_text("remove").clicked() {
                actions.push(Action::RemoveBreakpoint(i));
            }
        });
    }
    if let Some(expr) = entry(
        ui,
        "Pause when",
        "chaos.lps_getLpo(BALL).rho < 300",
        &mut dbg.when_text,
    ) {
        actions.push(Action::AddConditionalBreakpoint(expr));
    }
    ui.separator();
    ui.label("Watch");
    for (i, w) in watches.iter().enumerate() {
        let value = values
            .iter()
            .find(|v| v.expr == *w)
            .map_or_else(|| "…".to_owned(), |v| v.value.to_string());
        ui.horizontal(|ui| {
            ui.monospace(format!("{w} = {value}"));
            if ui
                .small_button("✖")
                .on_hover_text("stop watching")
                .clicked()
            {
                actions.push(Action::RemoveWatch(i));
            }
        });
    }
    if let Some(expr) = entry(ui, "Watch", "gsGetMyPos().quality", &mut dbg.watch_text) {
        actions.push(Action::AddWatch(expr));
    }
}

/// A labelled text field with an Add button; the text when added.
fn entry(ui: &mut egui::Ui, label: &str, hint: &str, text: &mut String) -> Option<String> {
    let mut added = None;
    ui.horizontal(|ui| {
        let l = ui.label(label);
        let r = ui
            .add(
                egui::TextEdit::singleline(text)
                    .hint_text(hint)
                    .desired_width(170.0),
            )
            .labelled_by(l.id);
        let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if (ui.button("Add").clicked() || enter) && !text.trim().is_empty() {
            added = Some(std::mem::take(text).trim().to_owned());
        }
    });
    added
}
