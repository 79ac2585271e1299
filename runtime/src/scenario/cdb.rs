//! `cdb`: smooth switching. The keeper runs `gkclearb` while a scripted
//! ball creeps (100 mm/s) from about a metre in front of the keeper,
//! standing at its depth, to a quarter of a metre in front, so the
//! meta-rules hand over from cutting the ball off
//! (`gkcutb`, `gkkeepbarea`) to attacking it (`go2ball`, `alignbnet1`,
//! `dokick`). During the hand-over the largest change of the requested
//! set-points between consecutive cycles is measured, once with
//! context-dependent blending and once with crisp switching (meta-rule
//! truths rounded to 0/1). Perception is noiseless here so that what is
//! measured is the switching, not the camera.

use std::path::Path;

use crate::body::WalkLimits;
use crate::cycle::{ControllerConfig, CycleRecord};
use crate::geometry::{Point, Pose};
use crate::hbm::{BlendMode, HbmConfig};
use crate::lua::LoadStrategy;
use crate::rng::Rng;
use crate::runner::{SimRunConfig, SimRunner};
use crate::scenario::{ScenarioError, ScenarioRun};
use crate::sim::SimConfig;

/// Largest change per cycle of (vlin, vlat, vrot) while switching, and
/// the number of cycles measured.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Jumps {
    pub vlin: f64,
    pub vlat: f64,
    pub vrot: f64,
    pub cycles: usize,
}

/// Where the ball creeps from and to: (mm ahead of the keeper, y), each.
type Creep = ((f64, f64), (f64, f64));

fn run_mode(seed: u64, creep: Creep, dir: &Path, blend: BlendMode) -> Result<Jumps, ScenarioError> {
    let mut sim = SimConfig::default();
    sim.camera.rho_sd_base = 0.0;
    sim.camera.rho_sd_rel = 0.0;
    sim.camera.rho_sd_quad = 0.0;
    sim.camera.theta_sd_base_deg = 0.0;
    sim.camera.theta_sd_per_m_deg = 0.0;
    sim.camera.miss_base = 0.0;
    sim.camera.miss_far = 0.0;
    sim.odometry.translation_sd = 0.0;
    sim.odometry.rotation_sd = 0.0;
    sim.odometry.drift_deg_per_m = 0.0;
    sim.odometry.max_bias = 0.0;
    let ((from_ahead, from_y), (to_ahead, to_y)) = creep;
    let mut runner = SimRunner::new(SimRunConfig {
        seconds: 0.0,
        seed,
        behaviors_dir: dir.to_path_buf(),
        strategy: LoadStrategy::Bytecode,
        watch: false,
        controller: ControllerConfig {
            behavior: "gkclearb".into(),
            player: 1,
            hbm: HbmConfig { blend },
            ..ControllerConfig::default()
        },
        sim,
        robot_start: Pose::new(-2450.0, 0.0, 0.0),
        ball_start: Point::new(-2050.0 + from_ahead, from_y),
        ..SimRunConfig::default()
    })?;
    // Settle: localise first, then take position against the still ball.
    runner.controller_mut().set_behavior("gklocalize");
    for _ in 0..80 {
        runner.step()?;
    }
    runner.controller_mut().set_behavior("gkclearb");
    for _ in 0..60 {
        runner.step()?;
    }
    // The creep starts from where the keeper stands now, after it has cut
    // the ball off there for a while.
    let keeper_x = runner.world().robots[runner.robot_index()].pose.x;
    let from = Point::new(keeper_x + from_ahead, from_y);
    let to = Point::new(keeper_x + to_ahead, to_y);
    runner.place_ball(from);
    for _ in 0..30 {
        runner.step()?;
    }
    let steps = (from.distance(to) / 10.0).ceil() as usize; // 100 mm/s
    let mut previous: Option<CycleRecord> = None;
    let mut jumps = Jumps {
        vlin: 0.0,
        vlat: 0.0,
        vrot: 0.0,
        cycles: 0,
    };
    for k in 0..steps + 20 {
        let t = (k as f64 / steps as f64).min(1.0);
        runner.place_ball(from.lerp(to, t));
        let (rec, _) = runner.step()?;
        if let Some(prev) = &previous
            && prev.errors.is_empty()
            && rec.errors.is_empty()
        {
            jumps.vlin = jumps
                .vlin
                .max((rec.setpoints.vlin - prev.setpoints.vlin).abs());
            jumps.vlat = jumps
                .vlat
                .max((rec.setpoints.vlat - prev.setpoints.vlat).abs());
            jumps.vrot = jumps
                .vrot
                .max((rec.setpoints.vrot - prev.setpoints.vrot).abs());
            jumps.cycles += 1;
        }
        previous = Some(rec);
    }
    Ok(jumps)
}

pub fn cdb(seed: u64, rng: &mut Rng, dir: &Path) -> Result<ScenarioRun, ScenarioError> {
    let from = (rng.uniform(950.0, 1150.0), rng.uniform(-400.0, 400.0));
    let to = (rng.uniform(200.0, 300.0), rng.uniform(-150.0, 150.0));
    let smooth = run_mode(seed, (from, to), dir, BlendMode::Cdb)?;
    let crisp = run_mode(seed, (from, to), dir, BlendMode::Crisp)?;
    // What the walking engine can follow in one 100 ms cycle.
    let l = WalkLimits::default();
    let limit = Jumps {
        vlin: l.acc_forward * 0.1,
        vlat: l.acc_lateral * 0.1,
        vrot: l.acc_rotation_deg * 0.1,
        cycles: 0,
    };
    let within = |j: &Jumps| j.vlin <= limit.vlin && j.vlat <= limit.vlat && j.vrot <= limit.vrot;
    let success = smooth.cycles > 5 && within(&smooth) && !within(&crisp);
    Ok(ScenarioRun {
        seed,
        success,
        details: serde_json::json!({ "cdb": smooth, "crisp": crisp, "limit": limit }),
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn blending_stays_within_the_acceleration_limits_where_crisp_switching_does_not() {
        let dir = crate::scenario::default_behaviors_dir();
        let mut smooth_ok = 0;
        for seed in 1..=10 {
            let r = crate::scenario::run("cdb", seed, &dir).unwrap();
            let d = &r.details;
            let over = |mode: &str| {
                ["vlin", "vlat", "vrot"]
                    .iter()
                    .any(|k| d[mode][k].as_f64().unwrap() > d["limit"][k].as_f64().unwrap())
            };
            assert!(
                over("crisp"),
                "seed {seed}: crisp switching stayed smooth: {d}"
            );
            assert!(
                d["cdb"]["cycles"].as_u64().unwrap() > 50,
                "seed {seed}: {d}"
            );
            if !over("cdb") {
                smooth_ok += 1;
            }
        }
        assert!(
            smooth_ok >= 9,
            "blending within the limits in {smooth_ok}/10 seeds"
        );
    }
}
