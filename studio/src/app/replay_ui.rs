//! Replay of a recording in the monitor: opening it, the timeline
//! (play/pause, speed, scrub, jumps to the next script error or HFSM
//! transition) and the list of its robots.

use std::path::Path;

use super::dialogs::{self, Dialog};
use super::{Action, Level, ReplayAction, StudioApp, View};
use crate::history::Sample;
use crate::replay::{Mark, Recording, Replay};

impl StudioApp {
    /// Open a recording for replay in the monitor.
    pub fn open_recording(&mut self, p: &Path) {
        match Recording::open(p) {
            Ok(rec) => {
                self.dialog = None;
                self.say(
                    Level::Info,
                    format!(
                        "replaying {} ({} frame(s) of {} robot(s), {:.0} s)",
                        p.display(),
                        rec.frames(),
                        rec.robots.len(),
                        (rec.end_ms - rec.start_ms) as f64 / 1000.0
                    ),
                );
                if let Some(why) = &rec.damaged {
                    self.say(Level::Error, format!("{}: {why}", p.display()));
                }
                self.replay_robot = rec.robots.keys().next().copied();
                self.replay = Some(Replay::new(rec));
                self.persisted.view = View::Monitor;
            }
            Err(e) => {
                self.dialog = Some(Dialog::path_with_error(
                    dialogs::PathKind::Replay,
                    p.display().to_string(),
                    format!("{e:#}"),
                ));
            }
        }
    }

    pub(super) fn replay_action(&mut self, a: ReplayAction) {
        let Some(r) = self.replay.as_mut() else {
            return;
        };
        match a {
            ReplayAction::Play(on) => r.play(on),
            ReplayAction::Seek(t) => r.seek(t),
            ReplayAction::Speed(x) => r.speed = x,
            ReplayAction::Robot(id) => self.replay_robot = Some(id),
            ReplayAction::Next(mark) => match r.rec.next_mark(r.cursor_ms, mark) {
                Some(t) => r.seek(t),
                None => {
                    let what = match mark {
                        Mark::ScriptError => "script error",
                        Mark::Transition => "HFSM transition",
                    };
                    self.say(Level::Info, format!("no {what} after this moment"));
                }
            },
        }
    }
}

/// Frames per second over the two seconds before `now_ms`.
pub(super) fn rate(frames: &[Sample], now_ms: u64) -> f64 {
    let from = now_ms.saturating_sub(2000);
    frames
        .iter()
        .rev()
        .take_while(|s| s.received_ms >= from)
        .count() as f64
        / 2.0
}

pub(super) fn replay_robots(
    ui: &mut egui::Ui,
    r: &Replay,
    selected: Option<u32>,
    actions: &mut Vec<Action>,
) {
    ui.strong("Robots in the recording");
    for (id, frames) in &r.rec.robots {
        // A second robot with the same id is named with its address.
        let name = r
            .rec
            .labels
            .get(id)
            .map_or_else(|| id.to_string(), Clone::clone);
        let label = format!("robot {name} ({} frames)", frames.len());
        if ui.selectable_label(selected == Some(*id), label).clicked() {
            actions.push(Action::Replay(ReplayAction::Robot(*id)));
        }
    }
}

/// The replay timeline: play/pause, speed, scrub, jumps.
pub(super) fn timeline(
    ui: &mut egui::Ui,
    r: &Replay,
    robot: Option<u32>,
    actions: &mut Vec<Action>,
) {
    ui.horizontal(|ui| {
        ui.strong("Replay");
        ui.label(
            r.rec
                .path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
        );
        let play = if r.playing { "Pause" } else { "⏵ Play" };
        if ui.button(play).clicked() {
            actions.push(Action::Replay(ReplayAction::Play(!r.playing)));
        }
        let mut speed = r.speed;
        egui::ComboBox::from_id_salt("replay-speed")
            .selected_text(format!("{speed}×"))
            .show_ui(ui, |ui| {
                for x in [0.25, 0.5, 1.0, 2.0, 4.0, 8.0] {
                    ui.selectable_value(&mut speed, x, format!("{x}×"));
                }
            });
        if (speed - r.speed).abs() > f64::EPSILON {
            actions.push(Action::Replay(ReplayAction::Speed(speed)));
        }
        let mut pos = r.position_s();
        ui.spacing_mut().slider_width = 320.0;
        // No rounding of the value (a rounding slider moves the cursor by
        // itself): the position is shown beside it.
        let slider =
            ui.add(egui::Slider::new(&mut pos, 0.0..=r.duration_s().max(0.001)).show_value(false));
        ui.label(format!(
            "{:.1} s of {:.1} s",
            r.position_s(),
            r.duration_s()
        ));
        if slider.changed() {
            actions.push(Action::Replay(ReplayAction::Seek(
                r.rec.start_ms + (pos * 1000.0).round() as u64,
            )));
        }
        if ui.button("Next script error").clicked() {
            actions.push(Action::Replay(ReplayAction::Next(Mark::ScriptError)));
        }
        if ui.button("Next HFSM transition").clicked() {
            actions.push(Action::Replay(ReplayAction::Next(Mark::Transition)));
        }
        if let Some(s) = robot.and_then(|id| r.rec.frame_at(id, r.cursor_ms)) {
            ui.weak(format!("cycle {}", s.frame.cycle));
        }
        if ui.button("Back to live").clicked() {
            actions.push(Action::CloseReplay);
        }
    });
}
