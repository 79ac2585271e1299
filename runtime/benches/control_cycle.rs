//! One full control cycle (sense, PAM, GM, behavior, camera control, CM)
//! of a robot running `go2ball` on the simulated field: the controller's
//! cycle alone, the goalkeeper's whole cycle under its HFSM
//! (`projects/goalie.hfsm.json`) with its scripts on their own thread (a
//! robot) and on the calling thread (a match's robots), and the robot's whole tick without and with the debugger
//! at work (one conditional breakpoint, whose expression runs after every
//! cycle and never holds). The physics between cycles is not timed.

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use protocol::debug::{Breakpoint, BreakpointKind, DebugCommand};
use runtime::cycle::{Controller, ControllerConfig};
use runtime::game::Team;
use runtime::geometry::{Point, Pose};
use runtime::lua::{LoadStrategy, ScriptStore};
use runtime::robot::Robot;
use runtime::scenario::default_behaviors_dir;
use runtime::sim::{SimConfig, World};
use runtime::watchdog::ThinkOn;

fn world() -> World {
    let mut world = World::new(SimConfig::default(), 1);
    world.add_robot(Team::Home, 2, Pose::in_world(-1500.0, -600.0, 0.0));
    world.place_ball(Point::new(0.0, 0.0));
    world
}

fn controller() -> Controller {
    let store = ScriptStore::new(default_behaviors_dir(), LoadStrategy::Bytecode);
    let config = ControllerConfig {
        behavior: "go2ball".into(),
        ..ControllerConfig::default()
    };
    Controller::new(config, store).expect("controller")
}

/// Time `cycle` over `iters` cycles, moving the ball now and then so the
/// situation stays varied.
fn timed(world: &mut World, iters: u64, mut cycle: impl FnMut(&mut World)) -> Duration {
    let mut total = Duration::ZERO;
    for _ in 0..iters {
        let start = Instant::now();
        cycle(world);
        total += start.elapsed();
        world.advance(0.1);
        if world.time_s() > 60.0 {
            let t = world.time_s();
            world.place_ball(Point::new(1500.0 * t.sin(), 1000.0 * t.cos()));
        }
    }
    total
}

fn bench(c: &mut Criterion) {
    // One robot at a time: an idle robot's script thread would take a
    // core from the measured one.
    {
        let mut w = world();
        let mut ctl = controller();
        c.bench_function("control_cycle/go2ball", |b| {
            b.iter_custom(|iters| {
                timed(&mut w, iters, |w| {
                    let rec = ctl.cycle(&mut w.body(0));
                    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
                })
            });
        });
    }
    // The goalkeeper's whole cycle: its HFSM (projects/goalie.hfsm.json)
    // choosing among the keeper's behaviors, the HBM below it.
    for (bench_name, think_on) in [
        ("control_cycle/goalie_hfsm", ThinkOn::ScriptThread),
        (
            "control_cycle/goalie_hfsm_calling_thread",
            ThinkOn::CallingThread,
        ),
    ] {
        let mut w = World::new(SimConfig::default(), 1);
        w.add_robot(Team::Home, 1, Pose::in_world(-2600.0, 0.0, 0.0));
        w.place_ball(Point::new(-1200.0, 300.0));
        let mut store = ScriptStore::new(default_behaviors_dir(), LoadStrategy::Bytecode);
        let project = runtime::scenario::default_projects_dir().join("goalie.hfsm.json");
        let name = runtime::runner::hfsm_script_name(&project);
        store.register_external(&name, project);
        let config = ControllerConfig {
            behavior: String::new(),
            high_level: Some(name),
            player: 1,
            think_on,
            ..ControllerConfig::default()
        };
        let mut ctl = Controller::new(config, store).expect("controller");
        // The same situations over and over, whatever the sample's length:
        // every 4 s a ball comes from the half-way line towards the goal
        // (its start moving across the field from one attack to the next),
        // so the keeper tracks, cuts off and clears it.
        let mut k = 0u64;
        c.bench_function(bench_name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let (attack, step) = (k / 40, (k % 40) as f64 / 40.0);
                    let y0 = [-900.0, -300.0, 300.0, 900.0][(attack % 4) as usize];
                    w.place_ball(Point::new(-2200.0 * step, y0 * (1.0 - step)));
                    k += 1;
                    let start = Instant::now();
                    let rec = ctl.cycle(&mut w.body(0));
                    total += start.elapsed();
                    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
                    w.advance(0.1);
                }
                total
            });
        });
    }
    for (name, breakpoints) in [
        ("control_cycle/go2ball_tick", Vec::new()),
        (
            "control_cycle/go2ball_tick_conditional_breakpoint",
            vec![Breakpoint::new(BreakpointKind::When {
                expr: "chaos.lps_getLpo(BALL).rho < 0".into(),
                state: None,
            })],
        ),
        (
            // Set, never hit: every line go2ball runs is checked.
            "control_cycle/go2ball_tick_line_breakpoint",
            vec![Breakpoint::new(BreakpointKind::Line {
                script: "searchball".into(),
                line: 5,
            })],
        ),
    ] {
        let mut w = world();
        let mut robot = Robot::new(controller());
        robot
            .debug(DebugCommand::SetBreakpoints { breakpoints })
            .expect("breakpoints");
        c.bench_function(name, |b| {
            b.iter_custom(|iters| {
                timed(&mut w, iters, |w| {
                    let rec = robot.tick(&mut w.body(0), None).expect("not paused");
                    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
                })
            });
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
