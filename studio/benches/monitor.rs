//! The monitor with four robots streaming: CPU time of one studio frame
//! (layout, plots, tessellation; no GPU), the latency from a robot's
//! cycle to the frame on screen, and what the histories hold.
//!
//! Four embedded simulated robots send every cycle (10 Hz); a
//! feeder thread adds 20 frames/s per robot (copies of the robot's own
//! latest frame, stamped now) so each history receives 30 frames/s, the
//! rate the monitor is specified for.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use studio::app::{Action, Persisted, StartOptions, StudioApp, View};
use studio::history::Sample;
use studio::link::now_ms;
use studio::services::connection::Datum;

const WIDTH: f32 = 1280.0;
const HEIGHT: f32 = 800.0;

fn input() -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(WIDTH, HEIGHT),
        )),
        ..egui::RawInput::default()
    }
}

fn frame(ctx: &egui::Context, app: &mut StudioApp) -> usize {
    let out = ctx.run_ui(input(), |ui| app.frame_ui(ui));
    ctx.tessellate(out.shapes, out.pixels_per_point).len()
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// Extra frames for every robot's history until `stop`: copies of the
/// robot's latest frame, stamped now, sent into its connection's queue
/// as its worker would.
fn feeder(app: &StudioApp, stop: Arc<AtomicBool>) -> std::thread::JoinHandle<()> {
    let feeds: Vec<_> = app
        .robots
        .connections
        .iter()
        .filter_map(|c| {
            let latest = c.status().history.latest()?;
            Some((c.feed(), (*latest.frame).clone()))
        })
        .collect();
    std::thread::spawn(move || {
        let period = Duration::from_millis(50); // 20 Hz per robot
        let start = Instant::now();
        let mut k = 1u32;
        while !stop.load(Ordering::Relaxed) {
            for (feed, frame) in &feeds {
                let mut f = frame.clone();
                let now = now_ms();
                f.sent_ms = now;
                feed.send(Datum::Frame(Sample {
                    received_ms: now,
                    frame: Arc::new(f),
                }));
            }
            std::thread::sleep((start + period * k).saturating_duration_since(Instant::now()));
            k += 1;
        }
    })
}

fn monitor_frames(c: &mut Criterion) {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let options = StartOptions {
        project: Some(ws.join("projects/attacker.hfsm.json")),
        simulated: 4,
        ..StartOptions::new(&ws)
    };
    let ctx = egui::Context::default();
    let mut app = StudioApp::with_state(&ctx, options, Persisted::default());
    app.queue(Action::View(View::Monitor));
    // Wait for the four robots' telemetry.
    let deadline = Instant::now() + Duration::from_secs(30);
    while app
        .robots
        .connections
        .iter()
        .any(|c| c.status().telemetry().is_none())
    {
        assert!(Instant::now() < deadline, "the robots never streamed");
        frame(&ctx, &mut app);
        std::thread::sleep(Duration::from_millis(20));
    }
    // Latency, robots at their own 10 Hz: frames drawn at 60 Hz for 10 s.
    app.screen_latency.clear();
    let t0 = Instant::now();
    let mut k = 1;
    while t0.elapsed() < Duration::from_secs(10) {
        frame(&ctx, &mut app);
        std::thread::sleep(
            (t0 + Duration::from_micros(16_667) * k).saturating_duration_since(Instant::now()),
        );
        k += 1;
    }
    let mut lat: Vec<f64> = app.screen_latency.iter().map(|l| l.0 as f64).collect();
    let mut drawn: Vec<f64> = app.screen_latency.iter().map(|l| l.1 as f64).collect();
    let arrival: Vec<f64> = app
        .robots
        .connections
        .iter()
        .filter_map(|c| c.status().history.latency_ms(100))
        .map(|l| l as f64)
        .collect();
    println!(
        "robot send -> frame on screen ({} frames of the selected robot): median {:.0} ms, p99 {:.0} ms; arrival -> screen median {:.0} ms, p99 {:.0} ms; send -> arrival median per robot {arrival:?} ms",
        lat.len(),
        percentile(&mut lat, 0.5),
        percentile(&mut lat, 0.99),
        percentile(&mut drawn, 0.5),
        percentile(&mut drawn, 0.99)
    );

    let stop = Arc::new(AtomicBool::new(false));
    let feed = feeder(&app, Arc::clone(&stop));
    // Warm the histories to a full minute? They fill as the bench runs;
    // start with at least 10 s of 30 Hz.
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(10) {
        frame(&ctx, &mut app);
        std::thread::sleep(Duration::from_millis(16));
    }
    let mut times = Vec::with_capacity(2000);
    for _ in 0..2000 {
        let t = Instant::now();
        frame(&ctx, &mut app);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        std::thread::sleep(Duration::from_millis(4));
    }
    let rates: Vec<String> = app
        .robots
        .connections
        .iter()
        .map(|c| format!("{:.1}", c.status().history.rate_hz(now_ms(), 2000)))
        .collect();
    println!(
        "monitor frame, 4 robots at {} frames/s: median {:.0} µs, p99 {:.0} µs",
        rates.join("/"),
        percentile(&mut times, 0.5),
        percentile(&mut times, 0.99)
    );
    c.bench_function("monitor frame, 4 robots streaming at 30 Hz", |b| {
        b.iter(|| frame(&ctx, &mut app));
    });
    let held: usize = app
        .robots
        .connections
        .iter()
        .map(|c| c.status().history.samples())
        .sum();
    println!("samples held by the 4 histories: {held}");
    stop.store(true, Ordering::Relaxed);
    let _ = feed.join();
}

fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .nth(1)
                .and_then(|p| p.parse::<u64>().ok())
        })
        .map_or(0, |pages| pages * 4)
}

/// Ten minutes of 4 robots at 30 Hz into the histories at once (each
/// frame its own allocation, as off the wire): samples held and the
/// resident memory they add.
fn ten_minutes_of_history(c: &mut Criterion) {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let frame = {
        // A real frame: the attacker's goalkeeper-sized tree comes from a
        // robot, so take one from a short embedded run.
        let robot = runtime::embedded::EmbeddedRobot::start(runtime::embedded::EmbeddedConfig {
            hfsm: Some(ws.join("projects/attacker.hfsm.json")),
            ..runtime::embedded::EmbeddedConfig::loopback("bench-history", &ws.join("behaviors"))
        })
        .expect("robot");
        let mut client = studio::link::Client::new(robot.addr, None).expect("client");
        client
            .subscribe(10.0, protocol::studio_to_robot::Include::default())
            .expect("subscribe");
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            assert!(Instant::now() < deadline, "no telemetry");
            if let Ok(Some(studio::link::Event::Telemetry { frame, .. })) =
                client.next_event(Duration::from_millis(200))
            {
                break protocol::telemetry::TelemetryView::from(frame.as_ref());
            }
        }
    };
    let before = rss_kib();
    let mut histories: Vec<studio::history::History> = (0..4)
        .map(|_| studio::history::History::default())
        .collect();
    let start = 1_000_000u64;
    for k in 0..(10 * 60 * 30u64) {
        let t = start + k * 1000 / 30;
        for h in &mut histories {
            let mut f = frame.clone();
            f.seq = k;
            h.push_frame(Sample {
                received_ms: t,
                frame: Arc::new(f),
            });
        }
    }
    let after = rss_kib();
    let held: usize = histories
        .iter()
        .map(studio::history::History::samples)
        .sum();
    println!(
        "10 min at 4 robots x 30 Hz: {} frames pushed, {held} samples held, resident memory +{} KiB",
        histories.iter().map(|h| h.frames.pushed).sum::<u64>(),
        after.saturating_sub(before)
    );
    let json = serde_json::to_vec(&frame).map_or(0, |v| v.len());
    println!("one frame as JSON: {json} bytes");
    c.bench_function("history push, one frame", |b| {
        let mut h = studio::history::History::default();
        let f = Arc::new(frame.clone());
        let mut t = start;
        b.iter(|| {
            t += 33;
            h.push_frame(Sample {
                received_ms: t,
                frame: Arc::clone(&f),
            });
        });
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).measurement_time(Duration::from_secs(8));
    targets = ten_minutes_of_history, monitor_frames
}
criterion_main!(benches);
