//! The HBM's costs, side by side in one run:
//! * one HBM step of `goalkeeper` with inputs chosen so that its whole
//!   hierarchy is active at some level;
//! * `gkcutb` run in Lua (chunk, rules, Mamdani inference) against the same
//!   rules written natively in Rust here (same memberships, same terms,
//!   same exact centroid): the ratio is the interpretive overhead.

use criterion::{Criterion, criterion_group, criterion_main};
use runtime::hbm::membership::{down, tri, up};
use runtime::hbm::step::{HbmConfig, own_outputs, run};
use runtime::hbm::terms::ControlVar;
use runtime::hbm::tree::VarValues;
use runtime::lua::chaos::{BallView, ChaosInputs};
use runtime::lua::{LoadStrategy, LuaHost, LuaLimits, ScriptStore};
use runtime::objects::ObjectId;
use runtime::pam::LpoView;
use runtime::scenario::default_behaviors_dir;

/// The keeper near its goal, the ball half-known in its penalty area and
/// creeping in, the pose doubtful: every meta-rule fires partly.
fn inputs() -> ChaosInputs {
    let mut i = ChaosInputs {
        now_ms: 10_000,
        ..ChaosInputs::default()
    };
    let lpo = |rho: f64, theta: f64, anchoring: f64, age: u64| {
        let (s, c) = theta.to_radians().sin_cos();
        LpoView {
            rho,
            theta,
            anchoring,
            seen: false,
            age,
            x: rho * c,
            y: rho * s,
        }
    };
    i.lps[ObjectId::Ball.index()] = lpo(480.0, 12.0, 0.12, 2800);
    i.lps[ObjectId::Net1.index()] = lpo(4900.0, 50.0, 0.5, 2500);
    i.lps[ObjectId::Net2.index()] = lpo(350.0, 170.0, 0.2, 6000);
    i.lps[ObjectId::Lm1.index()] = lpo(4200.0, 30.0, 0.3, 3000);
    i.lps[ObjectId::Lm2.index()] = lpo(4300.0, -20.0, 0.3, 4000);
    i.lps[ObjectId::Lm3.index()] = lpo(2300.0, 60.0, 0.6, 1800);
    i.lps[ObjectId::Lm4.index()] = lpo(2200.0, -60.0, 0.6, 2200);
    i.expected = [true; ObjectId::COUNT];
    i.gs.x = -2640.0;
    i.gs.y = 80.0;
    i.gs.theta = 10.0;
    i.gs.quality = 0.4;
    i.ball = BallView {
        x: -2180.0,
        y: 180.0,
        quality: 0.1,
        source: "own",
    };
    i.ball_vel = (-250.0, 20.0);
    i.head_reach_deg = 118.5;
    i
}

fn host() -> LuaHost {
    let store = ScriptStore::new(default_behaviors_dir(), LoadStrategy::Bytecode);
    LuaHost::new(store, LuaLimits::default()).expect("host")
}

/// gkcutb written natively, from the same inputs.
fn gkcutb_native(i: &ChaosInputs, terms: &runtime::hbm::TermSet) -> VarValues {
    let ball = &i.lps[ObjectId::Ball.index()];
    let pos = &i.gs;
    let h = pos.theta.to_radians();
    let (s, c) = h.sin_cos();
    let (gx, gy) = (-2700.0 - pos.x, -pos.y);
    let (nx, ny) = (c * gx + s * gy, -s * gx + c * gy);
    let (vx, vy) = (
        c * i.ball_vel.0 + s * i.ball_vel.1,
        -s * i.ball_vel.0 + c * i.ball_vel.1,
    );
    let speed = vx.hypot(vy);
    let (mut dx, mut dy) = (nx - ball.x, ny - ball.y);
    let dlen = dx.hypot(dy).max(1.0);
    dx /= dlen;
    dy /= dlen;
    let towards = if speed > 1.0 {
        (vx * dx + vy * dy) / speed
    } else {
        0.0
    };
    let rolling = up(speed, 100.0, 300.0).min(up(towards, 0.3, 0.7));
    let (ux, uy) = if speed > 1.0 {
        (vx / speed, vy / speed)
    } else {
        (dx, dy)
    };
    let (mut lx, mut ly) = (
        (1.0 - rolling) * dx + rolling * ux,
        (1.0 - rolling) * dy + rolling * uy,
    );
    let ll = lx.hypot(ly).max(1e-6);
    lx /= ll;
    ly /= ll;
    let t = -(ball.x * lx + ball.y * ly);
    let py = ball.y + t * ly;
    let th = ball.theta;
    let mut out = VarValues::default();
    let infer = |v: ControlVar, rules: &[(f64, &str)]| {
        let vt = terms.var(v);
        let mut act = vec![0.0; vt.terms.len()];
        for (truth, term) in rules {
            if let Some(k) = vt.find(term) {
                act[k] = f64::max(act[k], *truth);
            }
        }
        vt.defuzzify(&act)
    };
    out.strafe = infer(
        ControlVar::Strafe,
        &[
            (up(py, 0.0, 150.0), "left_fast"),
            (tri(py, -150.0, 0.0, 150.0), "none"),
            (down(py, -150.0, 0.0), "right_fast"),
        ],
    );
    out.turn = infer(
        ControlVar::Turn,
        &[
            (up(th, 0.0, 20.0), "left"),
            (tri(th, -20.0, 0.0, 20.0), "none"),
            (down(th, -20.0, 0.0), "right"),
        ],
    );
    out.go = infer(ControlVar::Go, &[(1.0, "stop")]);
    out
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("hbm");
    let inputs = inputs();

    let mut h = host();
    h.begin_cycle(inputs.clone());
    let mut events = Vec::new();
    let tree =
        run(&mut h, "goalkeeper", HbmConfig::default(), &mut events).expect("goalkeeper runs");
    let nodes = tree.walk();
    let ran = nodes.iter().filter(|n| n.ran).count();
    let idle: Vec<&str> = nodes
        .iter()
        .filter(|n| !n.ran)
        .map(|n| n.behavior.as_str())
        .collect();
    eprintln!(
        "goalkeeper step: {ran} of {} behaviors in the tree ran; idle: {idle:?}",
        nodes.len()
    );
    assert!(idle.is_empty(), "the whole hierarchy should be active");
    group.bench_function("goalkeeper_step", |b| {
        b.iter(|| {
            h.begin_cycle(inputs.clone());
            let tree = run(&mut h, "goalkeeper", HbmConfig::default(), &mut events).expect("runs");
            events.clear();
            h.take_outputs();
            tree
        });
    });

    let mut h = host();
    let terms = h.terms().clone();
    h.begin_cycle(inputs.clone());
    let (frame, _) = h.run_script("gkcutb", 1.0);
    let lua_out = own_outputs(&frame.expect("gkcutb runs"), &terms);
    let native_out = gkcutb_native(&inputs, &terms);
    assert_eq!(lua_out, native_out, "the native rules are the Lua ones");
    group.bench_function("gkcutb_lua", |b| {
        b.iter(|| {
            h.begin_cycle(inputs.clone());
            let (frame, _) = h.run_script("gkcutb", 1.0);
            let out = own_outputs(&frame.expect("runs"), &terms);
            h.take_outputs();
            out
        });
    });
    group.bench_function("gkcutb_native", |b| {
        b.iter(|| gkcutb_native(std::hint::black_box(&inputs), &terms));
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
