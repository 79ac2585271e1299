//! The HBM editor, the monitor and record/replay driven through the UI
//! with `egui_kittest` (no GPU), against the embedded simulated robot.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

mod common;

use common::workspace;
use std::path::Path;
use std::time::{Duration, Instant};

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable};
use protocol::telemetry::TelemetryView;
use studio::app::{Persisted, StartOptions, StudioApp};

fn harness(ws: &Path) -> Harness<'static, StudioApp> {
    let opts = StartOptions {
        project: Some(ws.join("projects/attacker.hfsm.json")),
        ..StartOptions::new(ws)
    };
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_step_dt(1.0 / 60.0)
        .with_max_steps(120)
        .build_eframe(move |cc| StudioApp::with_state(&cc.egui_ctx, opts, Persisted::default()))
}

fn click(h: &mut Harness<'_, StudioApp>, label: &str) {
    h.get_by_label(label).click();
    h.run();
}

/// Step the UI (in real time) until `done` holds, or fail with `what`.
fn wait_for(
    h: &mut Harness<'_, StudioApp>,
    secs: u64,
    what: &str,
    mut done: impl FnMut(&mut Harness<'_, StudioApp>) -> bool,
) {
    let deadline = Instant::now() + Duration::from_secs(secs);
    loop {
        h.step();
        if done(h) {
            return;
        }
        assert!(
            Instant::now() < deadline,
            "{what}; messages: {:?}",
            h.state().messages
        );
        std::thread::sleep(Duration::from_millis(30));
    }
}

fn latest(h: &Harness<'_, StudioApp>) -> Option<TelemetryView> {
    h.state()
        .robots
        .selected()
        .and_then(|c| c.status().telemetry().cloned())
}

/// The anchoring the LPS table shows for BALL (from its bar's label).
fn shown_ball_anchoring(h: &Harness<'_, StudioApp>) -> Option<String> {
    h.query_by_label_contains("BALL anchoring ").map(|n| {
        n.accesskit_node()
            .label()
            .unwrap_or_default()
            .trim_start_matches("BALL anchoring ")
            .to_owned()
    })
}

#[test]
fn the_monitor_shows_the_ball_anchoring_changing_over_time() {
    let ws = workspace("lps");
    let mut h = harness(&ws);
    h.run();
    click(&mut h, "Monitor");
    let mut seen = std::collections::BTreeSet::new();
    wait_for(&mut h, 40, "the BALL anchoring never changed", |h| {
        if let Some(a) = shown_ball_anchoring(h) {
            seen.insert(a);
        }
        seen.len() >= 3
    });
    // The table agrees with the robot's latest frame.
    h.run();
    let t = latest(&h).unwrap();
    let ball = t.lps.iter().find(|o| o.object == "BALL").unwrap();
    let shown = shown_ball_anchoring(&h).unwrap();
    let t2 = latest(&h).unwrap();
    let ball2 = t2.lps.iter().find(|o| o.object == "BALL").unwrap();
    assert!(
        [
            format!("{:.2}", ball.anchoring),
            format!("{:.2}", ball2.anchoring)
        ]
        .contains(&shown),
        "table shows {shown}, robot says {}",
        ball.anchoring
    );
    // The other panels are there, with units.
    for l in [
        "LPS (local perceptual space)",
        "Around the robot (mm, forward up)",
        "Field (mm)",
        "Set-points",
    ] {
        assert!(h.query_by_label(l).is_some(), "{l} missing");
    }
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn a_behavior_with_a_syntax_error_is_refused_and_run_alone_switches_the_robot() {
    let ws = workspace("hbm");
    let mut h = harness(&ws);
    h.run();
    click(&mut h, "Behaviors");
    click(&mut h, "lookball.lua");
    assert_eq!(h.state().behaviors.current().unwrap().name, "lookball");
    // Break it: the check marks the line as you type.
    let good = h.state().behaviors.current().unwrap().text.clone();
    let broken = format!("{good}\nif then\n");
    let broken_line = broken.lines().position(|l| l == "if then").unwrap() + 1;
    h.state_mut().behaviors.current_mut().unwrap().text = broken;
    h.state_mut().behaviors.current_mut().unwrap().recheck();
    h.run();
    // The unsaved tab is marked with a character every font has.
    assert!(
        h.query_by_label("* lookball.lua").is_some(),
        "the dirty tab's label"
    );
    let at = format!("line {broken_line}:");
    assert!(
        h.query_by_label_contains(&at).is_some(),
        "the error is shown at {at}"
    );
    wait_for(&mut h, 20, "the robot never connected", |h| {
        latest(h).is_some()
    });
    click(&mut h, "Push (Ctrl+Enter)");
    let refused = h.state().messages.iter().any(|m| {
        m.text.contains("lookball not pushed") && m.text.contains(&format!(":{broken_line}:"))
    });
    assert!(refused, "refused with the line: {:?}", h.state().messages);
    // Fixed, it goes through and the robot says so; Push saves first, so
    // the file holds what the robot runs.
    let tuned = format!("{good}-- tuned on the field\n");
    h.state_mut().behaviors.current_mut().unwrap().text = tuned.clone();
    h.state_mut().behaviors.current_mut().unwrap().recheck();
    h.run();
    assert!(h.query_by_label("compiles").is_some());
    click(&mut h, "Push (Ctrl+Enter)");
    assert_eq!(
        std::fs::read_to_string(ws.join("behaviors/lookball.lua")).unwrap(),
        tuned,
        "saved by the push"
    );
    assert!(!h.state().behaviors.current().unwrap().dirty());
    wait_for(&mut h, 20, "the push was never accepted", |h| {
        h.query_by_label_contains("push accepted:").is_some()
    });
    // The toolbar says the robot now holds the editor's version.
    wait_for(&mut h, 20, "the robot's version was never shown", |h| {
        h.query_by_label("the robot has this version").is_some()
    });
    // Run alone: the robot runs lookball without its HFSM...
    click(&mut h, "Run alone");
    wait_for(&mut h, 20, "the robot never ran lookball alone", |h| {
        latest(h).is_some_and(|t| t.behavior == "lookball" && t.hfsm_path.is_none())
    });
    // ...and the monitor shows it.
    click(&mut h, "Monitor");
    h.run();
    assert!(
        h.query_all_by_label("lookball").next().is_some(),
        "the monitor shows lookball"
    );
    assert!(h.query_by_label("(none: a behavior runs alone)").is_some());
    // Run HFSM returns to the attacker.
    click(&mut h, "Behaviors");
    click(&mut h, "Run HFSM");
    wait_for(&mut h, 20, "the robot never returned to its HFSM", |h| {
        latest(h).is_some_and(|t| {
            t.hfsm_path
                .as_deref()
                .is_some_and(|p| p.starts_with("Attacker/"))
        })
    });
    let _ = std::fs::remove_dir_all(&ws);
}

/// Let the recording run 10 s: a named live bookmark from the robot
/// bar at 3 s, a numbered one (B, nothing typed) at 6 s.
fn record_for_ten_seconds_with_two_bookmarks(h: &mut Harness<'_, StudioApp>) {
    let started = Instant::now();
    let mut named = false;
    let mut numbered = false;
    while started.elapsed() < Duration::from_secs(10) {
        h.step();
        std::thread::sleep(Duration::from_millis(30));
        if !named && started.elapsed() > Duration::from_secs(3) {
            // A named live bookmark from the robot bar.
            h.get_by_label("Bookmark").click();
            h.run();
            h.get_by_label("Bookmark").type_text("kick missed");
            h.run();
            click(h, "🔖");
            named = true;
        }
        if !numbered && started.elapsed() > Duration::from_secs(6) {
            // B with nothing typed: a numbered one.
            h.key_press(Key::B);
            h.run();
            numbered = true;
        }
    }
}

#[test]
fn a_recorded_moment_replays_exactly_as_recorded() {
    let ws = workspace("replay");
    let mut h = harness(&ws);
    h.run();
    click(&mut h, "Monitor");
    wait_for(&mut h, 20, "no telemetry", |h| latest(h).is_some());
    // Record 10 s through the File menu.
    let file = ws.join("rec").join("ten.mcap");
    click(&mut h, "File");
    click(&mut h, "Record telemetry…");
    h.get_by_label("Recording file (.mcap)").click();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label("Recording file (.mcap)")
        .type_text(&file.display().to_string());
    h.run();
    click(&mut h, "Record");
    assert!(h.state().robots.recording.is_recording(), "recording");
    record_for_ten_seconds_with_two_bookmarks(&mut h);
    click(&mut h, "File");
    click(&mut h, "Stop recording");
    assert!(!h.state().robots.recording.is_recording());
    // Open recording… offers the one just made, among the folder's.
    click(&mut h, "File");
    click(&mut h, "Open recording…");
    match &h.state().dialog {
        Some(studio::app::dialogs::Dialog::Path { text, .. }) => {
            assert_eq!(*text, file.display().to_string(), "prefilled");
        }
        other => panic!("{other:?}"),
    }
    assert!(h.query_by_label_contains("Recordings in").is_some());
    click(&mut h, "Cancel");
    // Read the file independently of the studio's reader.
    let bytes = std::fs::read(&file).unwrap();
    let recorded: Vec<(u64, TelemetryView)> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/robot/1/telemetry")
        .map(|m| {
            (
                m.log_time / 1_000_000,
                serde_json::from_slice(&m.data).unwrap(),
            )
        })
        .collect();
    assert!(recorded.len() >= 80, "{} frames in 10 s", recorded.len());
    // Open it and scrub to 6.25 s.
    h.state_mut().open_recording(&file);
    h.run();
    let names: Vec<String> = h
        .state()
        .replay
        .as_ref()
        .unwrap()
        .rec
        .bookmarks
        .iter()
        .map(|b| b.name.clone())
        .collect();
    assert_eq!(
        names,
        ["kick missed", "bookmark 2"],
        "the live bookmarks, named"
    );
    let start = h.state().replay.as_ref().unwrap().rec.start_ms;
    let t = start + 6250;
    h.state_mut().queue(studio::app::Action::Replay(
        studio::app::ReplayAction::Seek(t),
    ));
    h.run();
    let expected = &recorded.iter().rev().find(|(at, _)| *at <= t).unwrap().1;
    let shown = h
        .state()
        .replay
        .as_ref()
        .unwrap()
        .rec
        .frame_at(1, t)
        .unwrap()
        .frame
        .clone();
    assert_eq!(*shown, *expected, "the replayed frame is the recorded one");
    // The panels show it: its cycle in the header and the timeline, its
    // anchoring in the LPS table.
    let header = format!("{} ({} µs)", expected.cycle, expected.cycle_us);
    if h.query_by_label(&header).is_none() {
        let shown: Vec<String> = h
            .query_all_by_label_contains("µs)")
            .filter_map(|n| n.accesskit_node().label())
            .collect();
        let cursor = h.state().replay.as_ref().map(|r| r.cursor_ms);
        panic!("header shows {shown:?}, not {header}; cursor {cursor:?}, t {t}");
    }
    // Nothing moved the cursor by itself.
    assert_eq!(h.state().replay.as_ref().unwrap().cursor_ms, t);
    assert!(
        h.query_by_label(&format!("cycle {}", expected.cycle))
            .is_some()
    );
    let ball = expected.lps.iter().find(|o| o.object == "BALL").unwrap();
    assert_eq!(
        shown_ball_anchoring(&h),
        Some(format!("{:.2}", ball.anchoring))
    );
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn the_simulation_menu_starts_a_two_team_match_the_monitor_shows() {
    let ws = workspace("match");
    let mut h = harness(&ws);
    h.run();
    click(&mut h, "Simulation");
    click(&mut h, "Start a two-team match (2 v 2)");
    let labels: Vec<String> = h.state().robots.simulations.matches[0].labels.clone();
    assert_eq!(
        labels,
        [
            "match 1 home 1",
            "match 1 home 2",
            "match 1 away 1",
            "match 1 away 2"
        ]
    );
    // Every robot streams; the field players have found each other.
    wait_for(
        &mut h,
        40,
        "the match robots never streamed with their mates",
        |h| {
            labels.iter().all(|l| {
                h.state()
                    .robots
                    .connections
                    .iter()
                    .find(|c| c.label == *l)
                    .and_then(|c| c.status().telemetry().map(|t| !t.mates.is_empty()))
                    .unwrap_or(false)
            })
        },
    );
    let role_of = |h: &Harness<'_, StudioApp>, label: &str| {
        h.state()
            .robots
            .connections
            .iter()
            .find(|c| c.label == label)
            .and_then(|c| c.status().telemetry().map(|t| t.role.clone()))
            .unwrap()
    };
    assert_eq!(role_of(&h, "match 1 home 1"), "goalkeeper");
    assert_eq!(role_of(&h, "match 1 away 1"), "goalkeeper");
    // The monitor shows the selected match robot.
    click(&mut h, "Monitor");
    // (in the robot bar and in the monitor's list: the list's)
    h.query_all_by_label("🔴 match 1 home 2")
        .last()
        .unwrap()
        .click();
    h.run();
    assert_eq!(h.state().robots.selected.as_deref(), Some("match 1 home 2"));
    assert!(
        h.query_by_label("match 1 home 2").is_some(),
        "the monitor's heading"
    );
    // Named by team and player, not by its id in the process.
    assert!(
        h.query_by_label("home player 2").is_some(),
        "the header names the player"
    );
    assert!(
        h.query_by_label_contains("connected (home player 2)")
            .is_some(),
        "the robot bar too"
    );
    // The match view: every robot of the match by team, player and role;
    // a click selects one.
    click(&mut h, "Match 1 view");
    assert!(h.query_by_label("Match 1").is_some(), "its window");
    for who in ["home 1 · goalkeeper", "away 1 · goalkeeper"] {
        assert!(h.query_by_label(who).is_some(), "{who} listed");
    }
    h.query_all_by_label_contains("away 2 ·")
        .next()
        .expect("away 2 listed")
        .click();
    h.run();
    assert_eq!(h.state().robots.selected.as_deref(), Some("match 1 away 2"));
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn a_state_breakpoint_set_in_the_inspector_pauses_the_robot_and_the_keys_step_and_continue() {
    let ws = workspace("debugger");
    // Two simulated robots: the breakpoint goes to the first, then the
    // user looks at the second; the window comes back when the first pauses.
    let opts = StartOptions {
        project: Some(ws.join("projects/attacker.hfsm.json")),
        simulated: 2,
        ..StartOptions::new(&ws)
    };
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_step_dt(1.0 / 60.0)
        .with_max_steps(120)
        .build_eframe(move |cc| StudioApp::with_state(&cc.egui_ctx, opts, Persisted::default()));
    wait_for(&mut h, 30, "the robot's telemetry", |h| latest(h).is_some());
    let first = h.state().robots.selected.clone().unwrap();
    h.state_mut()
        .queue(studio::app::Action::Select(studio::app::Selection::State {
            machine: "Attacker".into(),
            state: "GoToBall".into(),
        }));
    h.run();
    click(&mut h, "🔴 Break on entering");
    assert_eq!(h.state().breakpoints.len(), 1);
    let second = h
        .state()
        .robots
        .connections
        .iter()
        .map(|c| c.label.clone())
        .find(|l| *l != first)
        .unwrap();
    h.state_mut()
        .queue(studio::app::Action::SelectRobot(second));
    h.run();
    wait_for(&mut h, 60, "the robot pauses on entering GoToBall", |h| {
        h.query_by_label_contains("paused at cycle").is_some()
    });
    assert_eq!(h.state().robots.selected.as_deref(), Some(first.as_str()));
    assert!(
        h.state().messages.iter().any(|m| m
            .text
            .starts_with(&format!("{first} paused: entered Attacker/GoToBall"))),
        "{:?}",
        h.state().messages
    );
    let paused = latest(&h).unwrap();
    assert_eq!(paused.hfsm_path.as_deref(), Some("Attacker/GoToBall"));
    let reason = paused.paused.clone().unwrap();
    assert!(reason.contains("entered Attacker/GoToBall"), "{reason}");
    // F10 steps one cycle exactly; the robot is paused again after it.
    h.key_press(Key::F10);
    wait_for(&mut h, 20, "one step", |h| {
        latest(h).is_some_and(|t| t.cycle == paused.cycle + 1 && t.paused.is_some())
    });
    // The monitor lists the breakpoint; a watch gets its value live.
    h.state_mut()
        .queue(studio::app::Action::View(studio::app::View::Monitor));
    h.run();
    assert!(
        h.query_by_label_contains("state Attacker/GoToBall")
            .is_some()
    );
    assert!(
        h.query_by_label_contains("PAUSED: commanding zero walk")
            .is_some()
    );
    h.state_mut().queue(studio::app::Action::AddWatch(
        "gsGetMyPos().quality > 0".into(),
    ));
    h.run();
    h.key_press(Key::F10);
    wait_for(&mut h, 20, "the watch's value", |h| {
        latest(h).is_some_and(|t| t.watch.iter().any(|w| w.value == true))
    });
    // F5: the robot runs on.
    h.key_press(Key::F5);
    wait_for(&mut h, 20, "the robot running again", |h| {
        latest(h).is_some_and(|t| t.paused.is_none() && t.cycle > paused.cycle + 2)
    });
    assert!(h.query_by_label_contains("paused at cycle").is_none());
    let _ = std::fs::remove_dir_all(ws);
}

/// Press and release the primary button at `pos`.
fn click_at(h: &mut Harness<'_, StudioApp>, pos: egui::Pos2) {
    h.hover_at(pos);
    h.drag_at(pos);
    h.drop_at(pos);
    h.run();
}

/// Click line `line` of the code editor's gutter (its line numbers).
fn click_gutter(h: &mut Harness<'_, StudioApp>, line: u32) {
    let rect = h.get_by_label_contains("  1\n").rect();
    let lines = h
        .state()
        .behaviors
        .current()
        .unwrap()
        .text
        .split('\n')
        .count() as f32;
    let row = rect.height() / lines;
    click_at(
        h,
        egui::pos2(rect.center().x, rect.top() + row * (line as f32 - 0.5)),
    );
}

/// The selected robot's last debugger answer.
fn debug_state(h: &Harness<'_, StudioApp>) -> Option<protocol::debug::DebugState> {
    h.state()
        .robots
        .selected()
        .and_then(|c| c.status().debug.clone())
}

#[test]
fn a_line_breakpoint_from_the_gutter_pauses_in_the_behavior_shows_the_stack_and_steps_over() {
    use studio::app::behaviors::BehaviorAction;
    use studio::app::{Action, View};
    let ws = workspace("line-debugger");
    let mut h = harness(&ws);
    wait_for(&mut h, 30, "the robot's telemetry", |h| latest(h).is_some());
    h.state_mut().queue(Action::View(View::Behaviors));
    h.state_mut()
        .queue(Action::Behavior(BehaviorAction::Open("go2ball".into())));
    h.run();
    // Line 6 of go2ball runs once the ball's bearing and distance are read.
    click_gutter(&mut h, 6);
    let set: Vec<_> = h
        .state()
        .breakpoints
        .iter()
        .map(|b| b.kind.clone())
        .collect();
    assert_eq!(
        set,
        vec![protocol::debug::BreakpointKind::Line {
            script: "go2ball".into(),
            line: 6
        }]
    );
    wait_for(&mut h, 60, "the robot pauses at go2ball.lua:6", |h| {
        debug_state(h)
            .is_some_and(|d| d.paused && d.stack.first().is_some_and(|f| f.line == Some(6)))
    });
    assert!(
        h.query_by_label_contains("paused at cycle").is_some(),
        "the paused bar"
    );
    assert!(
        h.query_by_label_contains("is paused before line 6")
            .is_some()
    );
    // The monitor shows the call stack with the frame's locals.
    h.state_mut().queue(Action::View(View::Monitor));
    h.run();
    assert!(h.query_by_label("Call stack").is_some());
    assert!(
        h.query_by_label_contains("#0 main chunk (go2ball.lua:6)")
            .is_some()
    );
    assert!(h.query_by_label_contains("rho = ").is_some());
    // F10 steps over the line: the robot is now before line 7.
    h.key_press(Key::F10);
    wait_for(&mut h, 20, "a step over line 6", |h| {
        debug_state(h).is_some_and(|d| d.stack.first().is_some_and(|f| f.line == Some(7)))
    });
    wait_for(&mut h, 5, "the local declared on line 6", |h| {
        h.query_by_label_contains("known = ").is_some()
    });
    // "show" opens the frame's code at the line, marked in the editor.
    h.get_by_label("show").click();
    h.run();
    assert_eq!(h.state().persisted.view, View::Behaviors);
    assert!(
        h.query_by_label_contains("is paused before line 7")
            .is_some()
    );
    // The gutter clears the breakpoint; F5 lets the robot run on.
    click_gutter(&mut h, 6);
    assert!(h.state().breakpoints.is_empty());
    h.key_press(Key::F5);
    wait_for(&mut h, 20, "the robot running again", |h| {
        latest(h).is_some_and(|t| t.paused.is_none())
    });
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn the_replay_timeline_jumps_on_a_click_and_to_marks_and_keeps_bookmarks_in_the_file() {
    use studio::app::{Action, ReplayAction, View};
    let ws = workspace("timeline");
    // A recording of 20 s: FaceBall, then from 12 s GoToBall.
    let file = ws.join("t.mcap");
    let mut rec = studio::record::Recorder::create(&file).unwrap();
    let start = 1_700_000_000_000u64;
    for c in 0..200u64 {
        let path = if c < 120 {
            "Attacker/FaceBall"
        } else {
            "Attacker/GoToBall"
        };
        let f = protocol::telemetry::TelemetryFrame {
            robot: 1,
            seq: c,
            cycle: c,
            t: c * 100,
            sent: start + c * 100,
            path: Some(path.into()),
            beh: "faceball".into(),
            role: "attacker".into(),
            state: "PLAYING".into(),
            ..protocol::telemetry::TelemetryFrame::default()
        };
        rec.telemetry("127.0.0.1:9", &TelemetryView::from(&f), start + c * 100)
            .unwrap();
    }
    rec.finish().unwrap();
    let mut h = harness(&ws);
    h.run();
    h.state_mut().open_recording(&file);
    h.state_mut().queue(Action::View(View::Monitor));
    h.run();
    // A click three quarters along the timeline moves the replay there.
    let rect = h.get_by_label("Timelines").rect();
    let left = rect.left() + 150.0;
    let x = left + (rect.right() - left) * 0.75;
    h.hover_at(egui::pos2(x, rect.center().y));
    h.drag_at(egui::pos2(x, rect.center().y));
    h.drop_at(egui::pos2(x, rect.center().y));
    h.run();
    let cursor = h.state().replay.as_ref().unwrap().cursor_ms - start;
    assert!((14_600..=15_200).contains(&cursor), "at {cursor} ms");
    // M goes to the next mark, Shift+M back: the transition at 12 s.
    h.key_press_modifiers(Modifiers::SHIFT, Key::M);
    h.run();
    assert_eq!(h.state().replay.as_ref().unwrap().cursor_ms - start, 12_000);
    // Name and bookmark the moment, save, and open the file again.
    h.get_by_label("Name").click();
    h.run();
    h.get_by_label("Name").type_text("turns to the ball");
    h.run();
    click(&mut h, "🔖 Bookmark (B)");
    click(&mut h, "Save bookmarks");
    assert!(
        h.state()
            .messages
            .iter()
            .any(|m| m.text.starts_with("1 bookmark(s) saved in")),
        "{:?}",
        h.state().messages
    );
    h.state_mut().queue(Action::CloseReplay);
    h.run();
    h.state_mut().open_recording(&file);
    h.run();
    let r = h.state().replay.as_ref().unwrap();
    assert_eq!(r.rec.bookmarks.len(), 1);
    assert_eq!(r.rec.bookmarks[0].name, "turns to the ball");
    assert_eq!(r.rec.bookmarks[0].t_ms - start, 12_000);
    assert_eq!(r.rec.frames(), 200);
    // The arrows stop at it when bookmarks are asked for.
    h.state_mut()
        .queue(Action::Replay(ReplayAction::Filter(Some(
            studio::marks::Mark::Bookmark,
        ))));
    h.state_mut().queue(Action::Replay(ReplayAction::Next(Some(
        studio::marks::Mark::Bookmark,
    ))));
    h.run();
    assert_eq!(h.state().replay.as_ref().unwrap().cursor_ms - start, 12_000);
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn the_graph_sets_state_and_transition_breakpoints_with_a_click_on_their_dots() {
    use protocol::debug::BreakpointKind;
    let ws = workspace("graph-dots");
    let mut h = harness(&ws);
    h.run();
    // The root machine: three states and five transitions, each with a ring.
    assert_eq!(h.query_all_by_label("○").count(), 8);
    // (The graph is drawn in a zoomed layer whose widgets' rects kittest
    // does not transform: the dots are clicked through accessibility.)
    // Every ring clicked: a breakpoint on each state and transition.
    for _ in 0..8 {
        h.query_all_by_label("○").next().unwrap().click_accesskit();
        h.run();
    }
    assert!(h.query_by_label("○").is_none());
    let mut states = Vec::new();
    let mut transitions = Vec::new();
    for b in &h.state().breakpoints {
        match &b.kind {
            BreakpointKind::State { path } => states.push(path.clone()),
            BreakpointKind::Transition { transition, when } => {
                assert_eq!(*when, protocol::debug::TransitionWhen::Fired);
                transitions.push(transition.clone());
            }
            other => panic!("{other:?}"),
        }
    }
    states.sort();
    transitions.sort();
    assert_eq!(
        states,
        ["Attacker/FaceBall", "Attacker/GoToBall", "Attacker/Score"]
    );
    assert_eq!(
        transitions,
        [
            "Attacker/BallAhead",
            "Attacker/BallClose",
            "Attacker/BallFar",
            "Attacker/BallLost",
            "Attacker/BallLostWhileScoring"
        ]
    );
    assert_eq!(h.query_all_by_label("🔴").count(), 8);
    // A red dot clears its breakpoint.
    for _ in 0..8 {
        h.query_all_by_label("🔴").next().unwrap().click_accesskit();
        h.run();
    }
    assert!(h.state().breakpoints.is_empty());
    let _ = std::fs::remove_dir_all(&ws);
}

/// A recording of the shipped attacker in the simulator.
fn record_attacker(file: &Path, seconds: f64, seed: u64) -> std::path::PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut sim = runtime::runner::SimRunner::new(runtime::runner::SimRunConfig {
        seconds,
        seed,
        behaviors_dir: root.join("behaviors"),
        watch: false,
        controller: runtime::cycle::ControllerConfig {
            behavior: String::new(),
            ..Default::default()
        },
        hfsm: Some(root.join("projects/attacker.hfsm.json")),
        ..runtime::runner::SimRunConfig::default()
    })
    .unwrap();
    sim.record_to(file).unwrap();
    sim.run(|_, _| {}).unwrap();
    file.to_path_buf()
}

#[test]
fn replay_with_my_edits_adds_a_lane_marks_divergences_and_fork_starts_two_arms() {
    use studio::app::{Action, View};
    let ws = workspace("whatif");
    let file = record_attacker(&ws.join("attacker.mcap"), 20.0, 5);
    // The open project is an edited copy: BallAhead takes a wider angle.
    let project = ws.join("projects/attacker.hfsm.json");
    let text = std::fs::read_to_string(&project).unwrap();
    std::fs::write(
        &project,
        text.replace("math.abs(ball.theta) < 20", "math.abs(ball.theta) < 35"),
    )
    .unwrap();
    let mut h = harness(&ws);
    h.run();
    h.state_mut().open_recording(&file);
    h.state_mut().queue(Action::View(View::Monitor));
    h.run();
    assert!(
        h.query_by_label_contains("open loop: the recorded world does not react")
            .is_some()
    );
    click(&mut h, "Replay with my edits");
    wait_for(&mut h, 30, "the replay with the edits", |h| {
        h.state().what_if.is_some()
    });
    h.run();
    let w = h.state().what_if.clone().unwrap();
    assert_eq!(w.report.cycles, 200);
    assert!(w.report.diverged_cycles > 0, "{:?}", w.report);
    assert!(!w.divergences.is_empty());
    let lanes: Vec<&str> = w.lanes.iter().map(|l| l.name.as_str()).collect();
    assert!(lanes.contains(&"edits: behavior"), "{lanes:?}");
    assert!(lanes.contains(&"edits: HFSM 1"), "{lanes:?}");
    // The bar says what it is and how much differs.
    let said = format!(
        "open loop (the recorded world does not react): {} of 200 cycles of robot 0 differ",
        w.report.diverged_cycles
    );
    assert!(h.query_by_label(&said).is_some(), "{said}");
    // To the first divergence: the monitor shows both sides there.
    click(&mut h, "divergence ▶");
    let cursor = h.state().replay.as_ref().unwrap().cursor_ms;
    assert_eq!(cursor, w.divergences[0]);
    let c = w.at(cursor).unwrap();
    assert!(!c.differs.is_empty());
    assert!(
        h.query_by_label(&format!("Cycle {}: recorded vs with your edits", c.cycle))
            .is_some()
    );
    assert!(h.query_by_label_contains("differs in").is_some());
    assert!(
        h.state()
            .replay
            .as_ref()
            .unwrap()
            .rec
            .marks
            .iter()
            .any(|m| m.2 == studio::marks::Mark::Divergence)
    );
    // Fork from here: the recorded arm and the edits' arm run as robots.
    click(&mut h, "Fork from here");
    assert!(h.state().replay.is_none(), "{:?}", h.state().messages);
    let pair = h.state().fork_pairs.first().cloned().unwrap();
    assert!(pair.0.starts_with("fork 1 recorded"), "{pair:?}");
    assert!(pair.1.starts_with("fork 1 my edits"), "{pair:?}");
    wait_for(&mut h, 30, "telemetry from both arms", |h| {
        [&pair.0, &pair.1].iter().all(|label| {
            h.state()
                .robots
                .connections
                .iter()
                .any(|c| c.label == **label && c.status().telemetry().is_some())
        })
    });
    // Both arms start where the recording was at that moment.
    let at = |label: &str, h: &Harness<'_, StudioApp>| {
        h.state()
            .robots
            .connections
            .iter()
            .find(|c| c.label == label)
            .and_then(|c| c.status().history.frames.iter().next().cloned())
            .unwrap()
    };
    let (a, b) = (at(&pair.0, &h), at(&pair.1, &h));
    let (ta, tb) = (
        a.frame.truth.clone().unwrap(),
        b.frame.truth.clone().unwrap(),
    );
    assert!((ta.x - tb.x).hypot(ta.y - tb.y) < 300.0, "{ta:?} {tb:?}");
    assert_eq!(
        h.state().robots.selected().map(|c| c.label.clone()),
        Some(pair.0.clone())
    );
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn a_paused_simulation_s_plots_stand_still_and_the_robot_bar_stays_one_line() {
    let ws = workspace("pause-plots");
    let mut h = harness(&ws);
    h.run();
    click(&mut h, "Monitor");
    wait_for(&mut h, 20, "no telemetry", |h| latest(h).is_some());
    let moving = h.state().monitor.plotted_until_ms;
    // Live, the plots follow the clock.
    wait_for(&mut h, 30, "the plots stood still while live", |h| {
        h.state().monitor.plotted_until_ms > moving
    });
    h.state_mut()
        .queue(studio::app::Action::PauseSimulation(true));
    h.run();
    std::thread::sleep(Duration::from_millis(300));
    h.run();
    let held = h.state().monitor.plotted_until_ms;
    std::thread::sleep(Duration::from_millis(400));
    h.run();
    assert_eq!(
        h.state().monitor.plotted_until_ms,
        held,
        "paused, they stand still"
    );
    h.state_mut()
        .queue(studio::app::Action::PauseSimulation(false));
    h.run();
    // Many robots with long names: the bar keeps one line, nothing below
    // moves (the editor's tree, under it).
    click(&mut h, "HFSM editor");
    let below = h
        .query_all_by_label("Project attacker")
        .next()
        .unwrap()
        .rect()
        .top();
    for port in 1..=12 {
        h.state_mut().queue(studio::app::Action::AddRobot(format!(
            "127.0.0.1:{}",
            40000 + port
        )));
    }
    h.run();
    assert_eq!(
        h.query_all_by_label("Project attacker")
            .next()
            .unwrap()
            .rect()
            .top(),
        below,
        "the layout did not shift"
    );
    let _ = std::fs::remove_dir_all(&ws);
}
