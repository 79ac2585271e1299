//! CPU time of one editor frame (layout, painting and tessellation, no GPU)
//! with a 200-state machine of a 500-state, 10-level project on screen,
//! against the attacker project's three-state machine: what the graph
//! costs as machines grow. The median and the 99th percentile are printed.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use studio::app::{Action, Persisted, StartOptions, StudioApp};

const WIDTH: f32 = 1600.0;
const HEIGHT: f32 = 950.0;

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
            machine: "M0".into(),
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
    for _ in 0..100 {
        frame();
    }
    // The tail matters for a frame: 300 of them timed one by one.
    let mut ms: Vec<f64> = (0..300)
        .map(|_| {
            let t = std::time::Instant::now();
            frame();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    let at = |q: f64| ms[((ms.len() - 1) as f64 * q).round() as usize];
    println!(
        "{label}: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms (300 frames)",
        at(0.5),
        at(0.99),
        at(1.0)
    );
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
    // A project of 500 states in 10 levels whose root machine has 200,
    // all on screen (the view fits the machine).
    let big = dir.join("big.hfsm.json");
    let sizes = [200, 36, 33, 33, 33, 33, 33, 33, 33, 33];
    let project = runtime::hfsm::synthetic::project(&sizes);
    assert_eq!(
        project
            .machines
            .iter()
            .map(|m| m.states.len())
            .sum::<usize>(),
        500
    );
    project.save(&big).expect("saved");
    frame_bench(
        c,
        "editor frame, 500-state project, 200 states on screen",
        &big,
        Some("S100"),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, editor_frames);
criterion_main!(benches);
