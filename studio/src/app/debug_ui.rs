//! The debugger in the window: the bar of a paused robot (Step, Step N,
//! Continue; inside a script Over, Into, Out; F10, F11, Shift+F11, F5,
//! Shift+F5 anywhere), and the monitor's debugger panel — the breakpoints
//! with on/off (and the robot's own, when set from elsewhere), "pause
//! when…", the call stack of a script paused at a line with its locals,
//! the watch expressions with their live values and plots, and the
//! robot's persistent globals.

use std::collections::BTreeMap;

use protocol::debug::{Breakpoint, DebugCommand, DebugState, LineStep, StackFrame};
use protocol::telemetry::WatchView;

use super::{Action, DebugUi};
use crate::history::History;

/// The keys of a debugger: F10 step (over a line when paused inside a
/// script, else one cycle), F11 into, Shift+F11 out, F5 continue,
/// Shift+F5 pause.
pub fn shortcuts(ctx: &egui::Context, in_script: bool) -> Option<DebugCommand> {
    let line = |step| DebugCommand::StepLine { step };
    ctx.input_mut(|i| {
        if i.consume_key(egui::Modifiers::SHIFT, egui::Key::F5) {
            Some(DebugCommand::Pause)
        } else if i.consume_key(egui::Modifiers::NONE, egui::Key::F5) {
            Some(DebugCommand::Continue)
        } else if i.consume_key(egui::Modifiers::NONE, egui::Key::F10) {
            Some(if in_script {
                line(LineStep::Over)
            } else {
                DebugCommand::Step { cycles: 1 }
            })
        } else if in_script && i.consume_key(egui::Modifiers::SHIFT, egui::Key::F11) {
            Some(line(LineStep::Out))
        } else if in_script && i.consume_key(egui::Modifiers::NONE, egui::Key::F11) {
            Some(line(LineStep::Into))
        } else {
            None
        }
    })
}

/// Above every view while the selected robot is paused (`in_script`:
/// inside a script, at a line).
pub fn paused_bar(
    ui: &mut egui::Ui,
    label: &str,
    reason: &str,
    cycle: u64,
    in_script: bool,
    dbg: &mut DebugUi,
    actions: &mut Vec<Action>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.label(
            egui::RichText::new(format!("⏸ {label} paused at cycle {cycle}: {reason}"))
                .strong()
                .color(super::robots::AMBER),
        );
        if in_script {
            for (text, step, hover) in [
                ("Over (F10)", LineStep::Over, "run this line, calls and all"),
                (
                    "Into (F11)",
                    LineStep::Into,
                    "to the next line that runs, inside calls too",
                ),
                (
                    "Out (Shift+F11)",
                    LineStep::Out,
                    "until this function returns",
                ),
            ] {
                if ui.button(text).on_hover_text(hover).clicked() {
                    actions.push(Action::Debug(DebugCommand::StepLine { step }));
                }
            }
            ui.separator();
        } else if ui.button("Step (F10)").clicked() {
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

/// What the debugger panel shows of the selected robot.
pub struct RobotDebug<'a> {
    /// The robot debugger's last answer (its own breakpoints, the stack).
    pub state: Option<&'a DebugState>,
    /// The latest watch values.
    pub values: &'a [WatchView],
    /// Recent frames, for the plots of numeric watches.
    pub history: Option<&'a History>,
    /// The persistent globals as last seen.
    pub globals: &'a BTreeMap<String, serde_json::Value>,
}

/// The monitor's debugger panel for the selected robot.
pub fn panel(
    ui: &mut egui::Ui,
    breakpoints: &[Breakpoint],
    watches: &[String],
    robot: &RobotDebug<'_>,
    dbg: &mut DebugUi,
    actions: &mut Vec<Action>,
) {
    ui.strong("Debugger");
    if ui.button("Pause (Shift+F5)").clicked() {
        actions.push(Action::Debug(DebugCommand::Pause));
    }
    if let Some(state) = robot.state.filter(|s| s.paused && !s.stack.is_empty()) {
        ui.separator();
        stack_view(ui, &state.stack, actions);
    }
    ui.separator();
    ui.label("Breakpoints");
    if breakpoints.is_empty() {
        ui.weak("none: tick \"Break on entering\" on a state, click a line number in a code editor, or pause when…");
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
    robot_breakpoints(ui, breakpoints, robot.state, actions);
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
        let value = robot.values.iter().find(|v| v.expr == *w).map(|v| &v.value);
        ui.horizontal(|ui| {
            ui.monospace(format!(
                "{w} = {}",
                value.map_or_else(|| "…".to_owned(), |v| short(v, 60))
            ));
            if ui
                .small_button("✖")
                .on_hover_text("stop watching")
                .clicked()
            {
                actions.push(Action::RemoveWatch(i));
            }
        });
        if value.is_some_and(serde_json::Value::is_number)
            && let Some(h) = robot.history
        {
            plot(ui, w, h);
        }
    }
    if let Some(expr) = entry(ui, "Watch", "gsGetMyPos().quality", &mut dbg.watch_text) {
        actions.push(Action::AddWatch(expr));
    }
    if !robot.globals.is_empty() {
        ui.separator();
        ui.label("Persistent globals (chaos.setGlobal)");
        for (name, value) in robot.globals {
            ui.monospace(format!("{name} = {}", short(value, 60)));
        }
    }
}

/// A value as short text.
fn short(v: &serde_json::Value, max: usize) -> String {
    let s = match v {
        // A float reads better at three decimals (233.649, not
        // 233.64882244717023); whole numbers and the rest as JSON.
        serde_json::Value::Number(n) if n.is_f64() => {
            let f = n.as_f64().unwrap_or_default();
            let fixed = format!("{f:.3}");
            fixed.trim_end_matches('0').trim_end_matches('.').to_owned()
        }
        _ => v.to_string(),
    };
    if s.chars().count() <= max {
        return s;
    }
    let cut: String = s.chars().take(max).collect();
    format!("{cut}…")
}

/// How far back a watch's plot goes, ms.
const PLOT_MS: u64 = 30_000;

/// A numeric watch over the last half minute of frames.
fn plot(ui: &mut egui::Ui, expr: &str, history: &History) {
    let Some(last) = history.latest() else { return };
    let since = last.frame.t_ms.saturating_sub(PLOT_MS);
    let points: Vec<[f64; 2]> = history
        .frames
        .iter()
        .filter(|s| s.frame.t_ms >= since && s.frame.t_ms <= last.frame.t_ms)
        .filter_map(|s| {
            let v = s
                .frame
                .watch
                .iter()
                .find(|w| w.expr == expr)?
                .value
                .as_f64()?;
            Some([(s.frame.t_ms as f64 - last.frame.t_ms as f64) / 1000.0, v])
        })
        .collect();
    if points.len() < 2 {
        return;
    }
    egui_plot::Plot::new(("watch-plot", expr))
        .height(60.0)
        .show_axes([false, true])
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |p| {
            p.line(egui_plot::Line::new(
                expr,
                egui_plot::PlotPoints::from(points),
            ));
        });
}

/// The robot's own breakpoints when they are not the window's (set from
/// a terminal, or by another studio), with a button to take them.
fn robot_breakpoints(
    ui: &mut egui::Ui,
    mine: &[Breakpoint],
    state: Option<&DebugState>,
    actions: &mut Vec<Action>,
) {
    let Some(state) = state else { return };
    let theirs: Vec<&Breakpoint> = state.breakpoints.iter().map(|b| &b.breakpoint).collect();
    if theirs.len() == mine.len() && theirs.iter().zip(mine).all(|(a, b)| *a == b) {
        return;
    }
    ui.label(
        egui::RichText::new(format!(
            "The robot has {} breakpoint(s) of its own:",
            theirs.len()
        ))
        .color(super::robots::AMBER),
    );
    for (b, s) in theirs.iter().zip(&state.breakpoints) {
        ui.weak(format!("{} ({} hit(s))", b.describe(), s.hits));
    }
    if ui
        .button("Use the robot's breakpoints")
        .on_hover_text(
            "the list above becomes the window's (a change here then replaces the robot's list)",
        )
        .clicked()
    {
        actions.push(Action::AdoptRobotBreakpoints);
    }
}

/// The call stack of a script paused at a line: each frame with its
/// locals and upvalues; "show" opens the frame's code at its line.
fn stack_view(ui: &mut egui::Ui, stack: &[StackFrame], actions: &mut Vec<Action>) {
    ui.label("Call stack");
    for (i, f) in stack.iter().enumerate() {
        let at = f.line.map(|l| format!(":{l}")).unwrap_or_default();
        let title = format!("#{i} {} ({}{at})", f.function, f.source);
        egui::CollapsingHeader::new(egui::RichText::new(title).monospace())
            .id_salt(("stack-frame", i))
            .default_open(i == 0)
            .show(ui, |ui| {
                if let Some(line) = f.line
                    && ui
                        .small_button("show")
                        .on_hover_text("open this code at the line")
                        .clicked()
                {
                    actions.push(Action::ShowScriptLine(
                        protocol::debug::script_name(&f.source).to_owned(),
                        line,
                    ));
                }
                if f.locals.is_empty() && f.upvalues.is_empty() {
                    ui.weak("no locals");
                }
                for (name, value) in &f.locals {
                    ui.monospace(format!("{name} = {}", short(value, 80)));
                }
                for (name, value) in &f.upvalues {
                    ui.monospace(format!("↑{name} = {}", short(value, 80)))
                        .on_hover_text("an upvalue (a local of an enclosing function)");
                }
            });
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

#[cfg(test)]
mod tests {
    use super::short;
    use serde_json::json;

    #[test]
    fn values_are_shown_short() {
        assert_eq!(short(&json!(233.648_822_447_170_23), 60), "233.649");
        assert_eq!(short(&json!(0.5), 60), "0.5");
        assert_eq!(short(&json!(-2.0), 60), "-2");
        assert_eq!(short(&json!(1400), 60), "1400");
        assert_eq!(short(&json!("abcdef"), 4), "\"abc…");
        assert_eq!(short(&json!({"a": 1}), 60), "{\"a\":1}");
    }
}
