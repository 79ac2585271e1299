//! The link's figures, in one run:
//! * push-to-acknowledge latency of a 32 KiB script to a robot on loopback
//!   (100 ms control cycle; the push is applied at the next cycle
//!   boundary), with 0 % and 20 % loss — p50 and p99 are printed;
//! * telemetry: encoding a frame on the robot (frame from the cycle
//!   record, fit, JSON, seal) and decoding it in the studio (open, JSON,
//!   readable view) — frames per second are 1 / time; the typical frame's
//!   size is printed;
//! * the debugger's round trip: a step of one cycle of a paused robot,
//!   from the studio's command to its answer with the new snapshot — on a
//!   simulated robot stepped as fast as it goes, and on a robot running in
//!   real time (100 ms cycles: the step waits for the next cycle); p50 and
//!   p99 are printed.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use e2e::proxy::{Faults, Proxy};
use e2e::robot::RobotThread;
use protocol::envelope::{Kind, MAX_PAYLOAD, Opener, Sealer};
use protocol::robot_to_studio as r2s;
use protocol::studio_to_robot::ScriptKind;
use protocol::telemetry::TelemetryView;
use runtime::cycle::ControllerConfig;
use runtime::runner::{SimRunConfig, SimRunner};
use studio::link::Client;

/// A studio client that has said hello to the robot at `addr`.
fn connected(addr: std::net::SocketAddr) -> Client {
    let mut client = Client::new(addr, None).expect("client");
    client.hello(Duration::from_secs(5)).expect("hello");
    client
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

/// "label: N what, p50 …, p99 …" of the samples (nothing when a filter
/// skipped the bench).
fn report(label: &str, what: &str, samples: &mut [Duration], unit_ms_decimals: usize) {
    if samples.is_empty() {
        return;
    }
    samples.sort();
    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    eprintln!(
        "{label}: {} {what}, p50 {:.*} ms, p99 {:.*} ms",
        samples.len(),
        unit_ms_decimals,
        ms(percentile(samples, 0.5)),
        unit_ms_decimals,
        ms(percentile(samples, 0.99))
    );
}

fn push_latency(c: &mut Criterion) {
    let robot = RobotThread::start("bench", "lookball", None);
    let mut source = String::new();
    for i in 0..1000 {
        let _ = writeln!(source, "-- line {i:04} of a 32 KiB behavior");
    }
    source.push_str("chaos.setNeeded(BALL, 1)\nchaos.setVrot(30)\n");
    assert!(source.len() >= 32 * 1024 - 2048);
    let mut group = c.benchmark_group("link");
    group.sample_size(20);
    for (label, loss) in [("push_32k_loss0", 0.0), ("push_32k_loss20", 0.2)] {
        let proxy = Proxy::start(
            robot.addr,
            Faults {
                drop: loss,
                ..Faults::none()
            },
        )
        .expect("proxy");
        let mut client = connected(proxy.addr());
        let mut samples = Vec::new();
        group.bench_function(label, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let start = Instant::now();
                    client
                        .push(
                            ScriptKind::Behavior,
                            "bigpush",
                            &source,
                            Duration::from_secs(30),
                        )
                        .expect("pushed");
                    let d = start.elapsed();
                    samples.push(d);
                    total += d;
                }
                total
            });
        });
        report(label, "pushes", &mut samples, 1);
    }
    group.finish();
}

fn telemetry(c: &mut Criterion) {
    let mut runner = SimRunner::new(SimRunConfig {
        seconds: 5.0,
        behaviors_dir: runtime::scenario::default_behaviors_dir(),
        watch: false,
        controller: ControllerConfig {
            behavior: "goalkeeper".into(),
            player: 1,
            ..ControllerConfig::default()
        },
        ..SimRunConfig::default()
    })
    .expect("runner");
    let mut record = None;
    for _ in 0..30 {
        record = Some(runner.step().expect("cycle").0);
    }
    let record = record.expect("a record");
    let mut sealer = Sealer::new(Some(protocol::TeamKey::from_text(
        "a key for the telemetry bench",
    )));
    let mut frame = runtime::link::frame::frame(&record, 0, 0, false);
    frame.fit(MAX_PAYLOAD - 20);
    let sample = sealer
        .seal(
            Kind::Message,
            1,
            &r2s::encode(&r2s::Message::Telemetry(Box::new(frame))).expect("a message encodes"),
        )
        .expect("fits");
    eprintln!(
        "telemetry: a goalkeeper frame is {} bytes on the wire",
        sample.len()
    );
    let mut group = c.benchmark_group("telemetry");
    group.bench_function("encode_frame", |b| {
        b.iter(|| {
            let mut f = runtime::link::frame::frame(&record, 0, 0, false);
            f.fit(MAX_PAYLOAD - 20);
            sealer
                .seal(
                    Kind::Message,
                    1,
                    &r2s::encode(&r2s::Message::Telemetry(Box::new(f))).expect("a message encodes"),
                )
                .expect("fits")
        });
    });
    let opener = Opener::new(Some(protocol::TeamKey::from_text(
        "a key for the telemetry bench",
    )));
    let mut resealer = Sealer::new(Some(protocol::TeamKey::from_text(
        "a key for the telemetry bench",
    )));
    let payload = Opener::parse(&sample).expect("parses").payload.to_vec();
    let mut guard = protocol::ReplayGuard::default();
    group.bench_function("decode_frame", |b| {
        b.iter_custom(|iters| {
            // Fresh counters: each datagram must pass the replay window.
            let datagrams: Vec<Vec<u8>> = (0..iters)
                .map(|_| resealer.seal(Kind::Message, 1, &payload).expect("seal"))
                .collect();
            let start = Instant::now();
            for d in &datagrams {
                let opened = opener.open(d).expect("opens");
                assert!(guard.admit(opened.sender, opened.counter), "fresh");
                if let r2s::Message::Telemetry(f) = r2s::decode(&opened.payload).expect("decodes") {
                    std::hint::black_box(TelemetryView::from(f.as_ref()));
                }
            }
            start.elapsed()
        });
    });
    group.finish();
}

fn debug_step(c: &mut Criterion) {
    use protocol::debug::DebugCommand;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let mut group = c.benchmark_group("debug");
    group.sample_size(30);
    // A simulated robot stepped as fast as it goes, held while paused.
    let mut runner = SimRunner::new(SimRunConfig {
        seconds: f64::INFINITY,
        behaviors_dir: runtime::scenario::default_behaviors_dir(),
        watch: false,
        controller: ControllerConfig {
            behavior: "go2ball".into(),
            ..ControllerConfig::default()
        },
        listen: Some(std::net::SocketAddr::from(([127, 0, 0, 1], 0))),
        ..SimRunConfig::default()
    })
    .expect("runner");
    let addr = runner.link_addr().expect("listening");
    let stop = Arc::new(AtomicBool::new(false));
    let s = Arc::clone(&stop);
    let sim = std::thread::spawn(move || {
        while !s.load(Ordering::Relaxed) {
            runner.try_step().expect("a step");
            std::thread::sleep(Duration::from_micros(200));
        }
    });
    let realtime = RobotThread::start("bench-debug", "go2ball", None);
    let t = Duration::from_secs(10);
    for (label, addr) in [("step_sim", addr), ("step_realtime", realtime.addr)] {
        let mut client = connected(addr);
        client.debug(DebugCommand::Pause, t).expect("paused");
        let mut samples = Vec::new();
        group.bench_function(label, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let start = Instant::now();
                    let state = client
                        .debug(DebugCommand::Step { cycles: 1 }, t)
                        .expect("stepped");
                    let d = start.elapsed();
                    assert!(state.paused);
                    samples.push(d);
                    total += d;
                }
                total
            });
        });
        client.debug(DebugCommand::Continue, t).expect("continue");
        report(label, "steps", &mut samples, 2);
    }
    group.finish();
    stop.store(true, Ordering::Relaxed);
    sim.join().expect("the simulation thread");
}

criterion_group!(benches, push_latency, telemetry, debug_step);
criterion_main!(benches);
