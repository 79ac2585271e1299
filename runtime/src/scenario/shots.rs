//! `shots`: a scripted shooter rolls the ball from random points of the
//! keeper's half towards random points of the goal mouth (some wide); the
//! keeper runs `goalkeeper`. The same shots are also rolled at an empty net
//! (which tells whether a shot is on target) and at a baseline keeper that
//! stands still on the centre of the goal line.
//!
//! The shooter rolls the ball so that, unhindered, it would cross the goal
//! line at 400–900 mm/s: a firm shot that a four-legged keeper can react to.

use std::path::Path;

use serde::Serialize;

use crate::cycle::ControllerConfig;
use crate::game::Team;
use crate::geometry::{Point, Pose, TeamFrame, Vector, WorldFrame};
use crate::lua::LoadStrategy;
use crate::rng::Rng;
use crate::runner::{SimRunConfig, SimRunner};
use crate::scenario::{ScenarioError, ScenarioRun};
use crate::sim::ball::BallConfig;
use crate::sim::referee::Referee;
use crate::sim::{SimConfig, World};

/// Shots per run.
pub const SHOTS: usize = 100;
/// Time the keeper gets to settle before each shot, and the time a shot is
/// watched for, seconds. Shots are laid out in the world frame, whose
/// −x net the home keeper defends.
const SETTLE_S: f64 = 3.0;
const WATCH_S: f64 = 5.0;

#[derive(Debug, Clone, Copy, PartialEq)]
struct Shot {
    from: Point<WorldFrame>,
    velocity: Vector<WorldFrame>,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct KeeperFigures {
    pub saves: usize,
    pub goals: usize,
    pub save_rate: f64,
}

/// The initial speed that makes the ball arrive `distance` mm away at
/// `residual` mm/s (constant friction plus linear damping).
fn launch_speed(config: &BallConfig, distance: f64, residual: f64) -> f64 {
    // Distance rolled while slowing from v0 to the residual speed.
    let rolled = |v0: f64| config.rolling_distance(v0) - config.rolling_distance(residual);
    let (mut lo, mut hi) = (residual, 10_000.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rolled(mid) < distance {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn draw_shot(rng: &mut Rng, sim: &SimConfig) -> Shot {
    let f = &sim.field;
    let from = Point::new(rng.uniform(-1900.0, -300.0), rng.uniform(-1500.0, 1500.0));
    let aim = Point::new(-f.half_length() - 100.0, rng.uniform(-560.0, 560.0));
    let d = aim - from;
    let distance = d.norm();
    let speed = launch_speed(&sim.ball, distance, rng.uniform(400.0, 900.0)).min(3000.0);
    Shot {
        from,
        velocity: d.scale(speed / distance),
    }
}

/// Roll `shot` in `world` (after placing it), stepping `step` every 100 ms;
/// true when it ends in the own net (NET2: a goal for the away side).
fn roll(world: &mut World, shot: Shot) -> bool {
    world.referee = Referee::new(world.config.referee);
    world.ball.position = shot.from;
    world.ball.velocity = shot.velocity;
    world.advance(WATCH_S);
    world.referee.away_score > 0
}

/// Physics-only worlds: an empty field, or one robot standing still.
fn static_world(sim: &SimConfig, seed: u64, keeper: Option<Pose<WorldFrame>>) -> World {
    let mut w = World::new(sim.clone(), seed);
    if let Some(pose) = keeper {
        w.add_robot(Team::Home, 1, pose);
    }
    w
}

/// Where the keeper truly stands as a shot is struck, how far off its own
/// pose estimate is, and how long since it last saw the ball (it was placed
/// at the shooter's spot when the settling began).
fn keeper_when_struck(keeper: &SimRunner) -> serde_json::Value {
    let truth = keeper.world().robots[0].pose;
    let believed = keeper.controller().gm().state().pose;
    let error = believed
        .pose
        .position()
        .distance(Point::new(truth.x, truth.y));
    serde_json::json!({
        "x": truth.x.round(),
        "y": truth.y.round(),
        "theta_deg": truth.theta.to_degrees().round(),
        "pose_error_mm": error.round(),
        "pose_quality": (believed.quality * 100.0).round() / 100.0,
        "ball_unseen_ms": keeper.controller().lps().age_ms(crate::objects::ObjectId::Ball),
    })
}

pub fn shots(seed: u64, rng: &mut Rng, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    let sim = SimConfig::default();
    let shots: Vec<Shot> = (0..SHOTS).map(|_| draw_shot(rng, &sim)).collect();
    let goal_line = -sim.field.half_length();
    let mut empty = static_world(&sim, seed, None);
    let mut baseline = static_world(
        &sim,
        seed,
        Some(Pose::in_world(goal_line + sim.robot_radius, 0.0, 0.0)),
    );
    let mut keeper = SimRunner::new(SimRunConfig {
        seconds: 0.0,
        seed,
        behaviors_dir: dir.to_path_buf(),
        strategy: LoadStrategy::Bytecode,
        watch: false,
        controller: ControllerConfig {
            behavior: "goalkeeper".into(),
            player: 1,
            ..ControllerConfig::default()
        },
        sim: sim.clone(),
        robot_start: Pose::new(goal_line + 250.0, 300.0, 0.0),
        ball_start: TeamFrame::HOME.point(shots[0].from),
        ..SimRunConfig::default()
    })?;
    let cycles = |s: f64| (s * 10.0).round() as usize;
    // Time to localise before the first shot.
    for _ in 0..cycles(4.0) {
        keeper.step()?;
    }
    let (mut on_target, mut ours, mut base) =
        (0_usize, KeeperFigures::default(), KeeperFigures::default());
    let mut script_errors = 0;
    // The shots that beat our keeper, with where it stood when the ball
    // was struck and how far its own pose estimate was off.
    let mut conceded = Vec::new();
    for shot in &shots {
        let in_empty = roll(&mut empty, *shot);
        let in_base = roll(&mut baseline, *shot);
        // Our keeper: the ball waits at the shooter's spot, then rolls.
        keeper.world_mut().place_ball(shot.from);
        for _ in 0..cycles(SETTLE_S) {
            script_errors += keeper.step()?.0.errors.len();
        }
        let w = keeper.world_mut();
        w.referee = Referee::new(w.config.referee);
        w.ball.velocity = shot.velocity;
        let keeper_at = keeper_when_struck(&keeper);
        for _ in 0..cycles(WATCH_S) {
            script_errors += keeper.step()?.0.errors.len();
        }
        let in_ours = keeper.world().referee.away_score > 0;
        keeper.world_mut().referee = Referee::new(sim.referee);
        if in_empty {
            on_target += 1;
            if in_base {
                base.goals += 1;
            } else {
                base.saves += 1;
            }
            if in_ours {
                ours.goals += 1;
                conceded.push(serde_json::json!({
                    "from": [shot.from.x.round(), shot.from.y.round()],
                    "velocity": [shot.velocity.x.round(), shot.velocity.y.round()],
                    "keeper": keeper_at,
                }));
            } else {
                ours.saves += 1;
            }
        }
    }
    let rate = |f: &mut KeeperFigures| {
        f.save_rate = if on_target == 0 {
            0.0
        } else {
            f.saves as f64 / on_target as f64
        };
    };
    rate(&mut ours);
    rate(&mut base);
    let success = ours.save_rate >= 0.75 && ours.save_rate >= base.save_rate + 0.2;
    Ok(ScenarioRun {
        seed,
        success,
        details: serde_json::json!({
            "shots": SHOTS,
            "on_target": on_target,
            "saves": ours.saves,
            "goals": ours.goals,
            "save_rate": ours.save_rate,
            "baseline": base,
            "script_errors": script_errors,
            "conceded": conceded,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_goalkeeper_saves_three_quarters_of_the_shots_on_target_and_beats_the_baseline() {
        let dir = crate::scenario::default_behaviors_dir();
        let (mut saves, mut on_target) = (0, 0);
        for seed in 1..=5 {
            let r = crate::scenario::run("shots", seed, &dir).unwrap();
            let d = &r.details;
            let rate = d["save_rate"].as_f64().unwrap();
            let base = d["baseline"]["save_rate"].as_f64().unwrap();
            assert_eq!(d["script_errors"], 0, "seed {seed}: {d}");
            assert!(
                rate >= base + 0.2,
                "seed {seed}: keeper {rate} vs baseline {base}"
            );
            assert!(
                d["on_target"].as_u64().unwrap() < 100,
                "some shots are wide"
            );
            // Every goal is listed, with a shot that heads for the net
            // from the keeper's half and the keeper on the carpet.
            let conceded = d["conceded"].as_array().unwrap();
            assert_eq!(Some(conceded.len() as u64), d["goals"].as_u64(), "{d}");
            for g in conceded {
                let (from, v) = (&g["from"], &g["velocity"]);
                assert!(from[0].as_f64().unwrap() < 0.0, "{g}");
                assert!(v[0].as_f64().unwrap() < 0.0, "{g}");
                let k = &g["keeper"];
                assert!(k["x"].as_f64().unwrap() < -1000.0, "{g}");
                assert!(k["pose_error_mm"].as_f64().unwrap() >= 0.0, "{g}");
                let q = k["pose_quality"].as_f64().unwrap();
                assert!((0.0..=1.0).contains(&q), "{g}");
                let unseen = k["ball_unseen_ms"].as_u64().unwrap();
                assert!(unseen < 1_000_000, "{g}");
            }
            saves += d["saves"].as_u64().unwrap();
            on_target += d["on_target"].as_u64().unwrap();
            assert!(r.success, "seed {seed}: {d}");
        }
        assert!(
            saves as f64 >= 0.75 * on_target as f64,
            "{saves}/{on_target}"
        );
    }

    #[test]
    fn launch_speed_makes_the_ball_arrive_at_the_residual_speed() {
        let config = BallConfig::default();
        let field = crate::field::FieldConfig::default();
        let v0 = launch_speed(&config, 2000.0, 600.0);
        let mut ball = crate::sim::ball::Ball {
            position: Point::new(0.0, 0.0),
            velocity: Vector::new(v0, 0.0),
        };
        let mut t = 0.0;
        while ball.position.x < 2000.0 && t < 20.0 {
            ball.step(&config, &field, &[], 0.001);
            t += 0.001;
        }
        assert!(
            (ball.velocity.x - 600.0).abs() < 10.0,
            "{v0} → {}",
            ball.velocity.x
        );
    }
}
