//! CPU time of one editor frame (layout, painting and tessellation, no GPU)
//! with a 200-state machine on screen, against the attacker project's
//! three-state machine: what the graph costs as machines grow.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use runtime::hfsm::Project;
use studio::app::{Action, Persisted, StartOptions, StudioApp, StudioCommand};

const WIDTH: f32 = 1600.0;
const HEIGHT: f32 = 950.0;

/// A project whose root machine has `n` states in a grid, each with a
/// transition to the next (and its code), so every node has pins and wires.
fn big_project(n: usize) -> Project {
    let mut p = Project::new("big");
    let name = |i: usize| {
        if i.is_multiple_of(n) {
            "Start".to_owned()
        } else {
            format!("S{}", i % n)
        }
    };
    let cmds = (1..n)
        .map(|i| StudioCommand::AddState {
            machine: "Main".into(),
            name: format!("S{i}"),
            pos: [(i % 20) as f64 * 240.0, (i / 20) as f64 * 170.0],
            meta: None,
        })
        .chain((0..n).map(|i| StudioCommand::AddTransition {
            machine: "Main".into(),
            name: format!("T{i}"),
            from: name(i),
            to: name(i + 1),
        }));
    for c in cmds {
        studio::app::document::apply(&mut p, &c).expect("a valid edit");
    }
    p
}

fn frame_bench(c: &mut Criterion, label: &str, project: &Path, select: Option<&str>) {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let options = StartOptions {
        project: Some(project.to_path_buf()),
        embedded_robot: false,
        ..StartOptions::new(&ws)
    };
    let ctx = egui::Context::default();
    let mut app = StudioApp::with_state(&ctx, options, Persisted::default());
    if let Some(s) = select {
        app.queue(Action::Select(studio::app::Selection::State {
            machine: "Main".into(),
            state: s.into(),
        }));
    }
    let input = || egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(WIDTH, HEIGHT),
        )),
        ..egui::RawInput::default()
    };
    let mut frame = || {
        let out = ctx.run_ui(input(), |ui| app.frame_ui(ui));
        ctx.tessellate(out.shapes, out.pixels_per_point).len()
    };
    // Settle: fonts, the graph's fit and node sizes.
    for _ in 0..10 {
        frame();
    }
    c.bench_function(label, |b| b.iter(&mut frame));
}

fn editor_frames(c: &mut Criterion) {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    frame_bench(
        c,
        "editor frame, attacker (3 states)",
        &ws.join("projects/attacker.hfsm.json"),
        None,
    );
    let dir = std::env::temp_dir().join(format!("studio-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let big = dir.join("big.hfsm.json");
    big_project(200).save(&big).expect("saved");
    frame_bench(c, "editor frame, 200 states on screen", &big, Some("S100"));
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, editor_frames);
criterion_main!(benches);
