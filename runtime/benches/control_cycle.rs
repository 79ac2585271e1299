//! One full control cycle (sense, PAM, GM, behavior, camera control, CM)
//! of a robot running `go2ball` on the simulated field. The physics between
//! cycles is not timed.

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use runtime::cycle::{Controller, ControllerConfig};
use runtime::game::Team;
use runtime::geometry::{Point, Pose};
use runtime::lua::{LoadStrategy, ScriptStore};
use runtime::scenario::default_behaviors_dir;
use runtime::sim::{SimConfig, World};

fn bench(c: &mut Criterion) {
    let mut world = World::new(SimConfig::default(), 1);
    world.add_robot(Team::Home, 2, Pose::in_world(-1500.0, -600.0, 0.0));
    world.place_ball(Point::new(0.0, 0.0));
    let store = ScriptStore::new(default_behaviors_dir(), LoadStrategy::Bytecode);
    let config = ControllerConfig {
        behavior: "go2ball".into(),
        ..ControllerConfig::default()
    };
    let mut ctl = Controller::new(config, store).expect("controller");
    c.bench_function("control_cycle/go2ball", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let start = Instant::now();
                let rec = {
                    let mut body = world.body(0);
                    ctl.cycle(&mut body)
                };
                total += start.elapsed();
                assert!(rec.errors.is_empty(), "{:?}", rec.errors);
                world.advance(0.1);
                if world.time_s() > 60.0 {
                    // Keep the situation varied: put the ball somewhere else.
                    let t = world.time_s();
                    world.place_ball(Point::new(1500.0 * t.sin(), 1000.0 * t.cos()));
                }
            }
            total
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
