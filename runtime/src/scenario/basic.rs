//! The single-behavior scenarios of the runtime-core issue: each places a
//! robot and the ball from the seed and checks what the behavior is for.

use std::path::Path;

use crate::geometry::{Field, Point, Pose, Vector, normalize_angle};
use crate::objects::ObjectId;
use crate::rng::Rng;
use crate::runner::SimRunner;
use crate::scenario::{ScenarioError, ScenarioRun, runner};

/// A robot somewhere in its own half, any heading.
fn random_robot(rng: &mut Rng) -> Pose {
    Pose::new(
        rng.uniform(-2000.0, -600.0),
        rng.uniform(-1200.0, 1200.0),
        rng.uniform(-3.1, 3.1),
    )
}

/// The ball placed behind the robot: success when it is anchored (seen)
/// within 8 s.
pub fn lookball(seed: u64, rng: &mut Rng, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    let robot = random_robot(rng);
    let behind = robot.theta + std::f64::consts::PI + rng.uniform(-0.6, 0.6);
    let ball = robot.position() + Vector::from_polar(rng.uniform(500.0, 1500.0), behind);
    let mut sim = runner("lookball", seed, dir, 8.0, robot, ball)?;
    let mut anchored_at = None;
    sim.run(|rec, _| {
        let b = rec.lps[ObjectId::Ball.index()];
        if anchored_at.is_none() && b.view.anchoring >= 1.0 {
            anchored_at = Some(rec.t_ms);
        }
    })?;
    Ok(ScenarioRun {
        seed,
        success: anchored_at.is_some(),
        details: serde_json::json!({ "anchored_ms": anchored_at, "limit_ms": 8000 }),
    })
}

/// The ball somewhere around the robot: success when it is within 10° of
/// straight ahead within 6 s.
pub fn faceball(seed: u64, rng: &mut Rng, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    let robot = random_robot(rng);
    let ball = robot.position()
        + Vector::from_polar(
            rng.uniform(600.0, 1800.0),
            robot.theta + rng.uniform(-2.5, 2.5),
        );
    let mut sim = runner("faceball", seed, dir, 6.0, robot, ball)?;
    let mut faced_at = None;
    sim.run(|rec, truth| {
        let r = Pose::new(truth.robot.x, truth.robot.y, truth.robot.theta.to_radians());
        let bearing = r
            .to_robot(Point::new(truth.ball.x, truth.ball.y))
            .bearing()
            .to_degrees();
        if faced_at.is_none() && bearing.abs() < 10.0 {
            faced_at = Some(rec.t_ms);
        }
    })?;
    Ok(ScenarioRun {
        seed,
        success: faced_at.is_some(),
        details: serde_json::json!({ "faced_ms": faced_at, "limit_ms": 6000 }),
    })
}

/// The robot near the ball but off the ball–NET1 line: success when robot,
/// ball and NET1 line up (within 12°, robot within 450 mm of the ball)
/// within 15 s.
pub fn alignbnet1(seed: u64, rng: &mut Rng, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    let ball = Point::<Field>::new(rng.uniform(-1500.0, 500.0), rng.uniform(-1000.0, 1000.0));
    let net = Point::<Field>::new(2700.0, 0.0);
    let behind = (ball - net).bearing();
    let side = if rng.chance(0.5) { 1.0 } else { -1.0 };
    let around = behind + side * rng.uniform(0.7, 1.6);
    let at = ball + Vector::from_polar(350.0, around);
    let robot = Pose::new(at.x, at.y, (ball - at).bearing());
    let mut sim = runner("alignbnet1", seed, dir, 15.0, robot, ball)?;
    let mut aligned_at = None;
    let mut best = f64::INFINITY;
    sim.run(|rec, truth| {
        let r = Point::<Field>::new(truth.robot.x, truth.robot.y);
        let b = Point::<Field>::new(truth.ball.x, truth.ball.y);
        let err = normalize_angle((b - r).bearing() - (net - b).bearing())
            .abs()
            .to_degrees();
        if r.distance(b) < 450.0 {
            best = best.min(err);
            if aligned_at.is_none() && err < 12.0 {
                aligned_at = Some(rec.t_ms);
            }
        }
    })?;
    Ok(ScenarioRun {
        seed,
        success: aligned_at.is_some(),
        details: serde_json::json!({ "aligned_ms": aligned_at, "best_error_deg": best.round() }),
    })
}

/// The gap between the robot's body and the ball, mm.
fn gap(sim: &SimRunner) -> f64 {
    let w = sim.world();
    let r = &w.robots[0];
    r.pose.position().distance(w.ball.position) - w.config.robot_radius - w.config.field.ball_radius
}

/// Reach within 150 mm of the ball (gap between body and ball).
pub fn go2ball(seed: u64, rng: &mut Rng, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    let robot = random_robot(rng);
    let ball = robot.position()
        + Vector::from_polar(
            rng.uniform(800.0, 2000.0),
            robot.theta + rng.uniform(-2.0, 2.0),
        );
    let ball = Point::new(ball.x.clamp(-2500.0, 2500.0), ball.y.clamp(-1700.0, 1700.0));
    let mut sim = runner("go2ball", seed, dir, 20.0, robot, ball)?;
    let mut reached_at = None;
    let mut min_gap = f64::INFINITY;
    let period = sim.config.controller.period_ms;
    for k in 0..200_u64 {
        sim.step()?;
        let g = gap(&sim);
        min_gap = min_gap.min(g);
        if g < 150.0 {
            reached_at = Some((k + 1) * period);
            break;
        }
    }
    Ok(ScenarioRun {
        seed,
        success: reached_at.is_some(),
        details: serde_json::json!({ "reached_ms": reached_at, "min_gap_mm": min_gap.round() }),
    })
}

/// The ball moves at least 1 m towards NET1.
pub fn dokick(seed: u64, rng: &mut Rng, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    let robot = Pose::new(
        rng.uniform(-1800.0, -600.0),
        rng.uniform(-900.0, 900.0),
        rng.uniform(-0.5, 0.5),
    );
    let ball = robot.position()
        + Vector::from_polar(
            rng.uniform(300.0, 700.0),
            robot.theta + rng.uniform(-0.5, 0.5),
        );
    let net = Point::<Field>::new(2700.0, 0.0);
    let towards = {
        let d = net - ball;
        d.scale(1.0 / d.norm())
    };
    let mut sim = runner("dokick", seed, dir, 20.0, robot, ball)?;
    let mut best = f64::NEG_INFINITY;
    let mut done_at = None;
    let period = sim.config.controller.period_ms;
    for k in 0..200_u64 {
        sim.step()?;
        let moved = (sim.ball() - ball).dot(towards);
        best = best.max(moved);
        if moved >= 1000.0 && done_at.is_none() {
            done_at = Some((k + 1) * period);
            break;
        }
    }
    let s = sim.summary();
    Ok(ScenarioRun {
        seed,
        success: done_at.is_some(),
        details: serde_json::json!({
            "towards_net1_mm": best.round(), "done_ms": done_at, "kicks": s.kicks, "kicks_hit": s.kicks_hit
        }),
    })
}

/// 30 s of `behavior` play; success when the median pose error over the
/// last 10 s is below 150 mm.
pub fn localise(
    behavior: &str,
    seed: u64,
    rng: &mut Rng,
    dir: &Path,
) -> Result<ScenarioRun, ScenarioError> {
    let robot = random_robot(rng);
    let ball = Point::new(rng.uniform(-1500.0, 1500.0), rng.uniform(-1200.0, 1200.0));
    let mut sim = runner(behavior, seed, dir, 30.0, robot, ball)?;
    let mut errors = Vec::new();
    let mut heading_errors = Vec::new();
    sim.run(|rec, truth| {
        if rec.t_ms >= 20_000 {
            let est = Point::<Field>::new(rec.gs.x, rec.gs.y);
            errors.push(est.distance(Point::new(truth.robot.x, truth.robot.y)));
            let dtheta = (rec.gs.theta - truth.robot.theta).to_radians();
            heading_errors.push(normalize_angle(dtheta).abs().to_degrees());
        }
    })?;
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::INFINITY)
    };
    let final_error = errors.last().copied().unwrap_or(f64::INFINITY);
    let med = median(&mut errors);
    let med_heading = median(&mut heading_errors);
    Ok(ScenarioRun {
        seed,
        success: med < 150.0,
        details: serde_json::json!({
            "behavior": behavior,
            "median_error_mm": med.round(),
            "final_error_mm": final_error.round(),
            "median_heading_error_deg": (med_heading * 10.0).round() / 10.0,
        }),
    })
}
