//! Simulator speed: simulated seconds per wall second for one robot playing
//! `go2ball` (control cycle and physics together). The throughput figure
//! criterion prints ("elem/s") is simulated seconds per wall second.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use runtime::cycle::ControllerConfig;
use runtime::lua::LoadStrategy;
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
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
