//! What if: re-running the recorded scripts on a 10-minute recording of
//! the attacker (`replay_diff`, cycles per second), forking a recorded
//! 4v4 match (opening the recording, taking the moment, unpacking the
//! scripts and building both arms), and the size of recordings per
//! robot-minute (printed).

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use runtime::matchplay::{Match, MatchConfig};
use runtime::recording::read::TapeFile;
use runtime::runner::{SimRunConfig, SimRunner};
use runtime::whatif::fork::{ForkOptions, arms, recorded_scripts};
use runtime::whatif::moment::moment_at;
use runtime::whatif::replay::{ReplayOptions, replay_diff};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn record_attacker(path: &Path, seconds: f64) {
    let mut sim = SimRunner::new(SimRunConfig {
        seconds,
        behaviors_dir: root().join("behaviors"),
        watch: false,
        controller: runtime::cycle::ControllerConfig {
            behavior: String::new(),
            ..Default::default()
        },
        hfsm: Some(root().join("projects/attacker.hfsm.json")),
        ..SimRunConfig::default()
    })
    .expect("a simulated robot");
    sim.record_to(path).expect("a recording");
    sim.run(|_, _| {}).expect("a run");
}

fn record_match(path: &Path, minutes: f64) -> f64 {
    let projects = root().join("projects");
    let mut config = MatchConfig::new(
        projects.join("fieldplayer.hfsm.json"),
        projects.join("fieldplayer.hfsm.json"),
        projects.join("goalie.hfsm.json"),
        root().join("behaviors"),
    );
    config.minutes = minutes;
    let mut m = Match::new(config).expect("a match");
    m.record_to(path).expect("a recording");
    m.run();
    m.finish_recording().expect("a finished recording");
    m.world.time_s()
}

fn size_mb(path: &Path) -> f64 {
    std::fs::metadata(path).map_or(0.0, |m| m.len() as f64 / 1e6)
}

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("tc-bench-whatif-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a folder");
    let attacker = dir.join("attacker-10min.mcap");
    record_attacker(&attacker, 600.0);
    eprintln!(
        "recording: 10 min of one robot: {:.2} MB ({:.0} kB per robot-minute)",
        size_mb(&attacker),
        size_mb(&attacker) * 1000.0 / 10.0
    );
    let game = dir.join("match-4v4-10min.mcap");
    let sim_s = record_match(&game, 10.0);
    eprintln!(
        "recording: a 10-minute 4v4 match ({sim_s:.0} s simulated, 8 robots): {:.1} MB ({:.0} kB per robot-minute)",
        size_mb(&game),
        size_mb(&game) * 1000.0 / (8.0 * sim_s / 60.0)
    );
    let file = TapeFile::open(&attacker, |_| true).expect("the recording");
    let cycles = file.robots["0"].tapes.len() as u64;
    let options = ReplayOptions {
        hfsm: Some(root().join("projects/attacker.hfsm.json")),
        behaviors: root().join("behaviors"),
        ..ReplayOptions::default()
    };
    let mut g = c.benchmark_group("whatif");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(20))
        .throughput(Throughput::Elements(cycles));
    g.bench_function("replay_diff/attacker_10min", |b| {
        b.iter(|| {
            let r = replay_diff(&file, &options, |_| {}).expect("a replay");
            assert_eq!(r.diverged_cycles, 0);
            r.cycles
        });
    });
    g.throughput(Throughput::Elements(1));
    g.bench_function("fork_startup/match_4v4_at_300s", |b| {
        b.iter(|| {
            let file = runtime::whatif::moment::open_at(&game, 300.0).expect("the recording");
            let moment = moment_at(&file, 300.0, Some("1")).expect("a moment");
            let (scripts, _unpacked, _) = recorded_scripts(&file).expect("the scripts");
            let options = ForkOptions {
                at_s: 300.0,
                seconds: 10.0,
                seed: 1,
                ..ForkOptions::default()
            };
            arms(&moment, &options, &scripts).expect("two arms")
        });
    });
    g.finish();
    let _ = std::fs::remove_dir_all(dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
