//! Simulator speed: simulated seconds per wall second for one robot playing
//! `go2ball` (control cycle and physics together), and for a 4 v 4 match
//! of eight robot runtimes (`robot match`: `projects/fieldplayer` both
//! sides, the built-in referee, team messages over loopback). The
//! throughput figure criterion prints ("elem/s") is simulated seconds per
//! wall second; a 10-minute match is 600 of them plus kick-offs.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use runtime::cycle::ControllerConfig;
use runtime::lua::LoadStrategy;
use runtime::matchplay::{Match, MatchConfig};
use runtime::runner::{SimRunConfig, SimRunner};
use runtime::scenario::default_behaviors_dir;

const SIM_SECONDS: u64 = 10;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim_speed");
    group.throughput(Throughput::Elements(SIM_SECONDS));
    group.sample_size(20);
    group.bench_function("one_robot_go2ball_10s", |b| {
        b.iter(|| {
            let mut runner = SimRunner::new(SimRunConfig {
                seconds: SIM_SECONDS as f64,
                behaviors_dir: default_behaviors_dir(),
                strategy: LoadStrategy::Bytecode,
                watch: false,
                controller: ControllerConfig {
                    behavior: "go2ball".into(),
                    ..ControllerConfig::default()
                },
                ..SimRunConfig::default()
            })
            .expect("runner");
            runner.run(|_, _| {}).expect("run")
        });
    });
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let project = root.join("projects/fieldplayer.hfsm.json");
    let match_minutes = 2.0;
    group.throughput(Throughput::Elements((match_minutes * 60.0) as u64));
    group.sample_size(10);
    group.bench_function("match_4v4_2min", |b| {
        b.iter(|| {
            let mut config = MatchConfig::new(
                project.clone(),
                project.clone(),
                root.join("projects/goalie.hfsm.json"),
                default_behaviors_dir(),
            );
            config.minutes = match_minutes;
            Match::new(config).expect("match").run()
        });
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
