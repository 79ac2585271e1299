//! The monitor: what one robot perceives, believes and does, live or at a
//! replayed moment. Every panel is a function of the frames of a time
//! window ending at "now" (the wall clock live, the cursor in a replay),
//! so a replayed moment looks exactly as it looked live.

use egui::{Color32, RichText};
use egui_plot::{Arrows, Legend, Line, MarkerShape, Plot, PlotPoints, Points, Polygon, VLine};
use protocol::telemetry::{TelemetryView, TreeView};
use runtime::field::FieldConfig;

use crate::history::{LogEntry, Sample};
use protocol::robot_to_studio::LogLevel;

/// The camera's horizontal field of view (see the control cycle in ARCHITECTURE.md), degrees.
const FOV_DEG: f64 = 57.0;
/// How far the robot-centric plot and its FOV rays reach (mm).
const VIEW_RANGE: f64 = 3500.0;
const BALL_COLOR: Color32 = Color32::from_rgb(255, 140, 40);
const POSE_COLOR: Color32 = Color32::from_rgb(90, 160, 255);
const TRUTH_COLOR: Color32 = Color32::from_rgb(170, 170, 170);
/// The other arm of a fork, drawn faintly on the field.
const GHOST_COLOR: Color32 = Color32::from_rgb(230, 80, 200);
const MATE_COLOR: Color32 = Color32::from_rgb(120, 220, 140);

/// What the monitor shows for one robot.
pub struct RobotView<'a> {
    pub label: &'a str,
    /// The frames of the history window, oldest first.
    pub frames: &'a [Sample],
    /// The time the view is at (ms since the epoch).
    pub now_ms: u64,
    pub rate_hz: f64,
    pub latency_ms: Option<i64>,
    /// Another robot drawn faintly on this one's field: the other arm of
    /// a fork (name, its latest frame).
    pub ghost: Option<(&'a str, &'a TelemetryView)>,
}

impl RobotView<'_> {
    pub fn latest(&self) -> Option<&TelemetryView> {
        self.frames.last().map(|s| s.frame.as_ref())
    }
}

/// The monitor's own settings (transient).
#[derive(Debug, Clone)]
pub struct MonitorState {
    pub show_truth: bool,
    /// Seconds of set-points shown.
    pub window_s: f64,
    pub log_filter: String,
    pub errors_only: bool,
    /// Show only this robot's log lines (its label).
    pub log_robot: Option<String>,
    /// The "now" the plots ended at last frame (ms; it stands still while
    /// the robot is paused).
    pub plotted_until_ms: u64,
}

impl Default for MonitorState {
    fn default() -> Self {
        Self {
            show_truth: true,
            window_s: 20.0,
            log_filter: String::new(),
            errors_only: false,
            log_robot: None,
            plotted_until_ms: 0,
        }
    }
}

/// The whole monitor of one robot, in the space `ui` offers.
pub fn show(ui: &mut egui::Ui, view: &RobotView<'_>, state: &mut MonitorState) {
    let Some(f) = view.latest() else {
        ui.heading(view.label);
        ui.label("No telemetry yet: waiting for the robot's first frame.");
        return;
    };
    header(ui, view, f);
    ui.separator();
    let w = ui.available_width();
    let h = ui.available_height();
    let top = (h * 0.5).max(220.0);
    let col = ((w - 24.0) / 3.0).max(220.0);
    ui.horizontal_top(|ui| {
        ui.vertical(|ui| {
            ui.set_width(col);
            ui.set_height(top);
            lps_table(ui, f);
        });
        ui.vertical(|ui| {
            ui.set_width(col);
            robot_plot(ui, f, top - 24.0);
        });
        ui.vertical(|ui| {
            ui.set_width(col);
            field_plot(ui, view.frames, f, view.ghost, state, top - 24.0);
        });
    });
    ui.separator();
    let bottom = (ui.available_height() - 8.0).max(180.0);
    ui.horizontal_top(|ui| {
        ui.vertical(|ui| {
            ui.set_width(col * 1.5);
            setpoints(ui, view, f, state, bottom - 24.0);
        });
        ui.vertical(|ui| {
            ui.set_width(col * 1.5 - 8.0);
            egui::ScrollArea::vertical()
                .id_salt("behavior-scroll")
                .max_height(bottom)
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    behavior_and_hfsm(ui, f);
                });
        });
    });
}

fn header(ui: &mut egui::Ui, view: &RobotView<'_>, f: &TelemetryView) {
    ui.horizontal_wrapped(|ui| {
        ui.heading(view.label);
        ui.label(
            super::robots::team_and_player(f).unwrap_or_else(|| format!("robot {}", f.robot)),
        );
        chip(ui, "game", &f.game_state);
        chip(ui, "role", &f.role);
        let booking = match (f.ball_booked, f.ball_owner) {
            (true, Some(o)) => format!("booked by {o}"),
            (true, None) => "booked".to_owned(),
            (false, _) => "free".to_owned(),
        };
        chip(ui, "ball", &booking);
        chip(ui, "cycle", &format!("{} ({} µs)", f.cycle, f.cycle_us));
        chip(ui, "t", &format!("{:.1} s", f.t_ms as f64 / 1000.0));
        // The robot counts Lua instructions with its budget hook, so the
        // figure is in whole hook intervals (1000 by default).
        chip(ui, "Lua", &lua_instructions(f.lua_instructions))
            .on_hover_text("VM instructions this cycle, counted by the budget hook in steps of its interval (1000 by default)");
        let errs = format!("{}", f.script_errors);
        ui.label("script errors");
        if f.script_errors > 0 {
            ui.colored_label(ui.visuals().error_fg_color, errs);
        } else {
            ui.strong(errs);
        }
        chip(ui, "link drops", &f.link_drops.to_string());
        chip(ui, "rate", &format!("{:.1} /s", view.rate_hz));
        if let Some(l) = view.latency_ms {
            chip(ui, "latency", &format!("{l} ms"));
        }
        if f.stopped {
            ui.colored_label(super::robots::AMBER, "STOPPED");
        }
        if let Some(b) = &f.body {
            body_report(ui, b);
        }
        if f.paused.is_some() {
            ui.colored_label(super::robots::AMBER, "PAUSED: commanding zero walk, no kick")
                .on_hover_text("the set-points below are the last cycle's; the body is held still");
        }
    });
}

/// A real body's inputs: halted on stale input, messages dropped.
fn body_report(ui: &mut egui::Ui, b: &protocol::telemetry::BodyReport) {
    if let Some(why) = &b.halted {
        ui.colored_label(ui.visuals().error_fg_color, format!("BODY HALTED: {why}"))
            .on_hover_text(
                "the robot's inputs are stale: it commands zero walk until they come back",
            );
    }
    let dropped = chip(ui, "inputs dropped", &b.dropped.to_string());
    if let Some(last) = &b.last_dropped {
        dropped.on_hover_text(format!("the newest: {last}"));
    }
}

fn chip(ui: &mut egui::Ui, name: &str, value: &str) -> egui::Response {
    ui.label(RichText::new(name).weak());
    ui.strong(value)
}

/// The cycle's Lua instruction count as the hook sees it: under one
/// interval it reads 0, so say "< 1k" rather than a misleading 0.
pub fn lua_instructions(n: u64) -> String {
    match n {
        0 => "< 1k instr.".to_owned(),
        n if n < 1_000_000 => format!("~{}k instr.", n.div_ceil(1000)),
        n => format!("~{:.1}M instr.", n as f64 / 1e6),
    }
}

/// LPS: object, anchoring (bar), ρ, θ, seen or age, need.
pub fn lps_table(ui: &mut egui::Ui, f: &TelemetryView) {
    ui.strong("LPS (local perceptual space)");
    egui::Grid::new("lps")
        .striped(true)
        .num_columns(6)
        .spacing([10.0, 4.0])
        .show(ui, |ui| {
            for h in ["object", "anchoring", "ρ mm", "θ °", "seen", "need"] {
                ui.label(RichText::new(h).weak());
            }
            ui.end_row();
            for o in &f.lps {
                let fixed = f.fixation.as_deref() == Some(o.object.as_str());
                let name = RichText::new(&o.object).monospace();
                ui.label(if fixed { name.strong() } else { name })
                    .on_hover_text(if fixed { "the camera's fixation" } else { "" });
                let bar = ui.add(
                    egui::ProgressBar::new(o.anchoring as f32)
                        .desired_width(80.0)
                        .text(format!("{:.2}", o.anchoring)),
                );
                // Screen readers (and the UI tests) hear which object.
                let spoken = format!("{} anchoring {:.2}", o.object, o.anchoring);
                bar.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::WidgetType::ProgressIndicator, true, &spoken)
                });
                bar.on_hover_text(format!("{} anchoring {:.2}", o.object, o.anchoring));
                ui.label(format!("{:.0}", o.rho));
                ui.label(format!("{:.0}", o.theta));
                ui.label(if o.seen {
                    "now".to_owned()
                } else {
                    format!("{:.1} s ago", o.age as f64 / 1000.0)
                });
                ui.label(if o.need > 0.0 {
                    format!("{:.2}", o.need)
                } else {
                    "-".to_owned()
                });
                ui.end_row();
            }
        });
    ui.label(
        RichText::new(match (&f.fixation, f.scanning) {
            (_, true) => format!("camera scanning, pan {:.0}°", f.head_pan),
            (Some(o), false) => format!("camera fixed on {o}, pan {:.0}°", f.head_pan),
            (None, false) => format!("pan {:.0}°", f.head_pan),
        })
        .weak(),
    );
}

/// Robot frame (x forward, y left, mm) to plot coordinates (right, up).
fn robot_xy(rho: f64, theta_deg: f64) -> [f64; 2] {
    let t = theta_deg.to_radians();
    let (x, y) = (rho * t.cos(), rho * t.sin());
    [-y, x]
}

fn faded(c: Color32, a: f64) -> Color32 {
    let a = a.clamp(0.08, 1.0);
    Color32::from_rgba_unmultiplied(c.r(), c.g(), c.b(), (a * 255.0) as u8)
}

/// The LPS around the robot (forward up), faded by anchoring, with the
/// camera's field of view.
pub fn robot_plot(ui: &mut egui::Ui, f: &TelemetryView, height: f32) {
    ui.strong("Around the robot (mm, forward up)");
    Plot::new("robot-centric")
        .data_aspect(1.0)
        .height(height)
        .include_x(-VIEW_RANGE * 0.7)
        .include_x(VIEW_RANGE * 0.7)
        .include_y(-500.0)
        .include_y(VIEW_RANGE)
        .x_axis_label("right (mm)")
        .y_axis_label("forward (mm)")
        .allow_scroll(false)
        .show(ui, |p| {
            for side in [-1.0, 1.0] {
                let a = f.head_pan + side * FOV_DEG / 2.0;
                p.line(
                    Line::new("field of view", vec![[0.0, 0.0], robot_xy(VIEW_RANGE, a)])
                        .color(Color32::from_gray(120)),
                );
            }
            p.points(
                Points::new("robot", vec![[0.0, 0.0]])
                    .shape(MarkerShape::Up)
                    .radius(7.0)
                    .color(POSE_COLOR),
            );
            for o in &f.lps {
                if o.anchoring <= 0.0 {
                    continue;
                }
                let (color, shape) = if o.object == "BALL" {
                    (BALL_COLOR, MarkerShape::Circle)
                } else if o.object.starts_with("NET") {
                    (Color32::from_rgb(250, 230, 80), MarkerShape::Square)
                } else {
                    (Color32::from_rgb(230, 110, 230), MarkerShape::Diamond)
                };
                let at = robot_xy(o.rho, o.theta);
                p.points(
                    Points::new(o.object.clone(), vec![at])
                        .shape(shape)
                        .radius(6.0)
                        .filled(o.seen)
                        .color(faded(color, o.anchoring)),
                );
                p.text(egui_plot::Text::new(
                    format!("{}-label", o.object),
                    egui_plot::PlotPoint::new(at[0], at[1] + 180.0),
                    RichText::new(&o.object)
                        .small()
                        .color(faded(Color32::WHITE, o.anchoring)),
                ));
            }
        });
}

fn field_header(ui: &mut egui::Ui, f: &TelemetryView, state: &mut MonitorState) {
    ui.horizontal(|ui| {
        ui.strong("Field (mm)");
        ui.label(
            RichText::new(format!(
                "pose quality {:.2}, ball {} q {:.2}",
                f.pose.quality, f.global_ball_source, f.global_ball_quality
            ))
            .weak(),
        );
        if f.truth.is_some() {
            ui.checkbox(&mut state.show_truth, "truth");
        }
    });
    ui.horizontal(|ui| {
        key(ui, POSE_COLOR, "pose, 2σ, track");
        key(ui, BALL_COLOR, "ball, velocity");
        if !f.mates.is_empty() {
            key(ui, MATE_COLOR, "mates");
        }
        if f.truth.is_some() && state.show_truth {
            key(ui, TRUTH_COLOR, "truth (sim)");
        }
    });
}

/// A colour key entry (the plots keep their area for the field).
fn key(ui: &mut egui::Ui, color: Color32, what: &str) {
    ui.label(RichText::new("🔴").color(color).small());
    ui.label(RichText::new(what).small());
}

fn ellipse(cx: f64, cy: f64, rx: f64, ry: f64) -> Vec<[f64; 2]> {
    (0..36)
        .map(|i| {
            let a = f64::from(i) * std::f64::consts::TAU / 36.0;
            [cx + rx * a.cos(), cy + ry * a.sin()]
        })
        .collect()
}

/// The field: global pose with its 2σ ellipse, global ball and its
/// velocity, mates, the pose track, and the simulator's truth.
pub fn field_plot(
    ui: &mut egui::Ui,
    frames: &[Sample],
    f: &TelemetryView,
    ghost: Option<(&str, &TelemetryView)>,
    state: &mut MonitorState,
    height: f32,
) {
    field_header(ui, f, state);
    let field = FieldConfig::default();
    Plot::new("field")
        .data_aspect(1.0)
        .height(height - 4.0)
        .include_x(-field.boundary_x())
        .include_x(field.boundary_x())
        .include_y(-field.boundary_y())
        .include_y(field.boundary_y())
        .x_axis_label("x (mm)")
        .y_axis_label("y (mm)")
        .allow_scroll(false)
        .show(ui, |p| {
            field_lines(p, &field);
            let track: Vec<[f64; 2]> = frames
                .iter()
                .map(|s| [s.frame.pose.x, s.frame.pose.y])
                .collect();
            p.line(Line::new("pose track", track).color(faded(POSE_COLOR, 0.4)));
            let pose = &f.pose;
            p.polygon(
                Polygon::new(
                    "pose 2σ",
                    ellipse(
                        pose.x,
                        pose.y,
                        2.0 * pose.sx.max(10.0),
                        2.0 * pose.sy.max(10.0),
                    ),
                )
                .fill_color(faded(POSE_COLOR, 0.15))
                .stroke(egui::Stroke::new(1.0, POSE_COLOR)),
            );
            let heading = pose.theta.to_radians();
            p.arrows(
                Arrows::new(
                    "pose",
                    vec![[pose.x, pose.y]],
                    vec![[
                        pose.x + 350.0 * heading.cos(),
                        pose.y + 350.0 * heading.sin(),
                    ]],
                )
                .color(POSE_COLOR),
            );
            let [bx, by] = f.global_ball;
            p.points(
                Points::new("ball", vec![[bx, by]])
                    .radius(5.0)
                    .filled(true)
                    .color(faded(BALL_COLOR, f.global_ball_quality.max(0.3))),
            );
            let [vx, vy] = f.ball_velocity;
            if vx.hypot(vy) > 20.0 {
                p.arrows(
                    Arrows::new(
                        "ball velocity (1 s)",
                        vec![[bx, by]],
                        vec![[bx + vx, by + vy]],
                    )
                    .color(BALL_COLOR),
                );
            }
            if !f.mates.is_empty() {
                p.points(
                    Points::new(
                        "mates",
                        f.mates.iter().map(|m| [m.x, m.y]).collect::<Vec<_>>(),
                    )
                    .shape(MarkerShape::Up)
                    .radius(6.0)
                    .color(MATE_COLOR),
                );
            }
            if state.show_truth {
                truth_layer(p, f);
            }
            if let Some((name, g)) = ghost {
                ghost_layer(p, name, g);
            }
        });
}

/// The field's lines (grey), in millimetres.
pub fn field_lines(p: &mut egui_plot::PlotUi<'_>, field: &FieldConfig) {
    for l in field.lines() {
        p.line(
            Line::new("", vec![[l.from.x, l.from.y], [l.to.x, l.to.y]])
                .color(Color32::from_gray(150))
                .width(1.0),
        );
    }
}

/// Another robot, faint: where it really is (its estimate when there is
/// no truth) and its ball.
fn ghost_layer(p: &mut egui_plot::PlotUi<'_>, name: &str, g: &TelemetryView) {
    let color = faded(GHOST_COLOR, 0.6);
    let (x, y, theta, bx, by) = match &g.truth {
        Some(t) => (t.x, t.y, t.theta, t.ball_x, t.ball_y),
        None => (
            g.pose.x,
            g.pose.y,
            g.pose.theta,
            g.global_ball[0],
            g.global_ball[1],
        ),
    };
    let a = theta.to_radians();
    p.arrows(
        Arrows::new(
            name,
            vec![[x, y]],
            vec![[x + 350.0 * a.cos(), y + 350.0 * a.sin()]],
        )
        .color(color),
    );
    p.points(
        Points::new(format!("{name}: ball"), vec![[bx, by]])
            .radius(5.0)
            .filled(false)
            .color(color),
    );
}

/// The simulator's ground truth: the robot (grey arrow), the ball (ring).
fn truth_layer(p: &mut egui_plot::PlotUi<'_>, f: &TelemetryView) {
    let Some(t) = &f.truth else { return };
    let a = t.theta.to_radians();
    p.arrows(
        Arrows::new(
            "truth",
            vec![[t.x, t.y]],
            vec![[t.x + 350.0 * a.cos(), t.y + 350.0 * a.sin()]],
        )
        .color(TRUTH_COLOR),
    );
    p.points(
        Points::new("truth", vec![[t.ball_x, t.ball_y]])
            .radius(5.0)
            .filled(false)
            .color(TRUTH_COLOR),
    );
}

/// Set-points (asked for, dashed: applied after the commander's limits)
/// over the last seconds, the current values, and kicks.
pub fn setpoints(
    ui: &mut egui::Ui,
    view: &RobotView<'_>,
    f: &TelemetryView,
    state: &mut MonitorState,
    height: f32,
) {
    ui.horizontal(|ui| {
        ui.strong("Set-points");
        let s = &f.setpoints;
        ui.label(format!(
            "vlin {:.0} mm/s · vlat {:.0} mm/s · vrot {:.0} °/s · kick {}",
            s.vlin,
            s.vlat,
            s.vrot,
            f.kick.as_deref().unwrap_or("-")
        ));
        ui.add(
            egui::Slider::new(&mut state.window_s, 5.0..=60.0)
                .suffix(" s")
                .text("shown"),
        );
    });
    let from = view.now_ms.saturating_sub((state.window_s * 1000.0) as u64);
    let shown: Vec<&Sample> = view
        .frames
        .iter()
        .filter(|s| s.received_ms >= from)
        .collect();
    let t = |s: &Sample| (s.received_ms as f64 - view.now_ms as f64) / 1000.0;
    let series = |get: fn(&TelemetryView) -> f64| -> PlotPoints<'static> {
        shown
            .iter()
            .map(|s| [t(s), get(&s.frame)])
            .collect::<Vec<_>>()
            .into()
    };
    Plot::new("setpoints")
        .height(height)
        .legend(Legend::default().position(egui_plot::Corner::LeftTop))
        .include_x(-state.window_s)
        .include_x(0.0)
        .include_y(-150.0)
        .include_y(350.0)
        .x_axis_label("time (s)")
        .y_axis_label("mm/s · °/s")
        .allow_scroll(false)
        .show(ui, |p| {
            p.line(Line::new("vlin mm/s", series(|f| f.setpoints.vlin)));
            p.line(Line::new("vlat mm/s", series(|f| f.setpoints.vlat)));
            p.line(Line::new("vrot °/s", series(|f| f.setpoints.vrot)));
            p.line(
                Line::new("vlin applied", series(|f| f.applied.vlin))
                    .style(egui_plot::LineStyle::dashed_loose()),
            );
            let mut last_kick: Option<&str> = None;
            for s in &shown {
                let k = s.frame.kick.as_deref();
                if k.is_some() && k != last_kick {
                    p.vline(
                        VLine::new(format!("kick {}", k.unwrap_or("")), t(s)).color(BALL_COLOR),
                    );
                }
                last_kick = k;
            }
        });
}

fn tree_rows(ui: &mut egui::Ui, t: &TreeView, depth: usize) {
    ui.horizontal(|ui| {
        ui.add_space(depth as f32 * 16.0);
        ui.add(
            egui::ProgressBar::new(t.activation as f32)
                .desired_width(90.0)
                .text(format!("{:.2}", t.activation)),
        );
        let name = RichText::new(&t.behavior).monospace();
        ui.label(if t.activation > 0.0 {
            name
        } else {
            name.weak()
        });
    });
    for c in &t.children {
        tree_rows(ui, c, depth + 1);
    }
}

/// The active behavior with its blending activations, the HFSM path and
/// the guard explainer: the transitions tested this cycle in checking
/// order with their results, the one that fired marked.
pub fn behavior_and_hfsm(ui: &mut egui::Ui, f: &TelemetryView) {
    ui.horizontal(|ui| {
        ui.strong("HFSM");
        ui.monospace(
            f.hfsm_path
                .as_deref()
                .unwrap_or("(none: a behavior runs alone)"),
        );
    });
    if f.hfsm_path.is_some() {
        ui.label(
            RichText::new("Transitions tested this cycle, in order (outer level first)").weak(),
        );
        if f.hfsm_tested.is_empty() {
            ui.weak("none tested");
        }
        egui::Grid::new("tested")
            .striped(true)
            .num_columns(4)
            .show(ui, |ui| {
                for h in ["#", "level", "transition", "result"] {
                    ui.label(RichText::new(h).weak());
                }
                ui.end_row();
                for (i, t) in f.hfsm_tested.iter().enumerate() {
                    ui.label(format!("{}", i + 1));
                    ui.label(format!("{}", t.level));
                    ui.monospace(&t.transition);
                    if t.fired {
                        ui.colored_label(super::robots::GREEN, "fired ➡");
                    } else {
                        ui.weak("false");
                    }
                    ui.end_row();
                }
            });
    }
    ui.separator();
    ui.horizontal(|ui| {
        ui.strong("Behavior");
        ui.monospace(if f.behavior.is_empty() {
            "-"
        } else {
            &f.behavior
        });
    });
    match &f.activation_tree {
        Some(t) => tree_rows(ui, t, 0),
        None => {
            ui.weak("no activation tree in this frame");
        }
    }
}

/// The log console: every robot's prints and script errors, newest last.
pub fn log_console(
    ui: &mut egui::Ui,
    entries: &[(&str, &LogEntry)],
    state: &mut MonitorState,
    robots: &[String],
) {
    ui.horizontal(|ui| {
        ui.strong("Log");
        let label = ui.label("filter");
        ui.add(
            egui::TextEdit::singleline(&mut state.log_filter)
                .hint_text("text")
                .desired_width(160.0),
        )
        .labelled_by(label.id);
        ui.checkbox(&mut state.errors_only, "errors only");
        egui::ComboBox::from_id_salt("log-robot")
            .selected_text(
                state
                    .log_robot
                    .clone()
                    .unwrap_or_else(|| "all robots".into()),
            )
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut state.log_robot, None, "all robots");
                for r in robots {
                    ui.selectable_value(&mut state.log_robot, Some(r.clone()), r);
                }
            });
    });
    let needle = state.log_filter.to_lowercase();
    let rows: Vec<&(&str, &LogEntry)> = entries
        .iter()
        .filter(|(label, e)| {
            (!state.errors_only || e.line.level == LogLevel::Error)
                && state.log_robot.as_deref().is_none_or(|r| r == *label)
                && (needle.is_empty() || e.line.text.to_lowercase().contains(&needle))
        })
        .collect();
    if rows.is_empty() {
        ui.weak(if entries.is_empty() {
            "No log lines yet: Lua print()s and script errors of every robot appear here."
        } else {
            "No log line matches the filter."
        });
    }
    let row_h = ui.text_style_height(&egui::TextStyle::Monospace);
    egui::ScrollArea::vertical()
        .id_salt("log-scroll")
        .stick_to_bottom(true)
        .auto_shrink([false, false])
        .show_rows(ui, row_h, rows.len(), |ui, range| {
            for (label, e) in &rows[range] {
                let color = match e.line.level {
                    LogLevel::Error => ui.visuals().error_fg_color,
                    _ => ui.visuals().text_color(),
                };
                ui.horizontal(|ui| {
                    ui.monospace(
                        RichText::new(format!("{:>8.1}", e.line.t_ms as f64 / 1000.0)).weak(),
                    );
                    ui.monospace(RichText::new(*label).weak());
                    if let Some(b) = &e.line.behavior {
                        ui.monospace(RichText::new(b).weak());
                    }
                    ui.label(RichText::new(&e.line.text).monospace().color(color));
                });
            }
        });
}

#[cfg(test)]
mod tests {
    use super::lua_instructions;
    use egui_kittest::kittest::Queryable;

    #[test]
    fn a_halted_body_and_its_dropped_inputs_show_in_the_robot_bar() {
        let report = protocol::telemetry::BodyReport {
            halted: Some("no odometry on odom for more than 0.3 s".into()),
            dropped: 4,
            last_dropped: Some("detections: unknown class id \"goalpost\"".into()),
        };
        let h = egui_kittest::Harness::new_ui(|ui| {
            ui.horizontal(|ui| super::body_report(ui, &report));
        });
        assert!(
            h.query_by_label("BODY HALTED: no odometry on odom for more than 0.3 s")
                .is_some()
        );
        assert!(h.query_by_label("inputs dropped").is_some());
        assert!(h.query_by_label("4").is_some());
        let fresh = protocol::telemetry::BodyReport::default();
        let h = egui_kittest::Harness::new_ui(|ui| {
            ui.horizontal(|ui| super::body_report(ui, &fresh));
        });
        assert!(h.query_by_label_contains("BODY HALTED").is_none());
        assert!(h.query_by_label("0").is_some());
    }

    #[test]
    fn the_hook_counted_instructions_read_as_what_they_are() {
        assert_eq!(lua_instructions(0), "< 1k instr.");
        assert_eq!(lua_instructions(1000), "~1k instr.");
        assert_eq!(lua_instructions(23_000), "~23k instr.");
        assert_eq!(lua_instructions(4_500_000), "~4.5M instr.");
    }
}
