//! Self-localisation under kidnapping: a robot playing the field player's
//! HFSM alone is carried (no odometry) to another part of the field and
//! must find itself again; while it is wrong its pose quality says so.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::path::{Path, PathBuf};

use runtime::cycle::ControllerConfig;
use runtime::geometry::{Point, Pose};
use runtime::rng::Rng;
use runtime::runner::{SimRunConfig, SimRunner};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A relocalised robot: within this distance of the truth, for 1 s.
const FOUND_MM: f64 = 300.0;

struct Kidnap {
    /// Seconds from the kidnap until the error stayed under `FOUND_MM` for
    /// a second (None: never).
    found_after_s: Option<f64>,
    /// While the estimate was more than 1 m off (from 1 s after the
    /// kidnap): the share of cycles with a quality under 0.3.
    low_quality_share_when_lost: f64,
    lost_cycles: usize,
    /// After the kidnap, cycle by cycle: pose quality, HFSM state path,
    /// and the forward and sideways set-points.
    cycles: Vec<(f64, String, f64, f64)>,
}

fn kidnap(seed: u64) -> Kidnap {
    carried(seed, 0)
}

/// A kidnap, after which the robot is carried on to a new random spot
/// every cycle for `carry` more cycles (it cannot know where it is).
fn carried(seed: u64, carry: u32) -> Kidnap {
    let ws = workspace();
    let mut rng = Rng::new(seed);
    let start = Pose::new(
        rng.uniform(-2000.0, -800.0),
        rng.uniform(-1000.0, 1000.0),
        rng.uniform(-3.0, 3.0),
    );
    let mut runner = SimRunner::new(SimRunConfig {
        seconds: 60.0,
        seed,
        behaviors_dir: ws.join("behaviors"),
        watch: false,
        hfsm: Some(ws.join("projects/fieldplayer.hfsm.json")),
        controller: ControllerConfig {
            behavior: String::new(),
            player: 2,
            ..ControllerConfig::default()
        },
        robot_start: start,
        ball_start: Point::new(rng.uniform(-1500.0, 1500.0), rng.uniform(-1000.0, 1000.0)),
        ..SimRunConfig::default()
    })
    .unwrap();
    // Settle for 20 s (and, for a robot to be carried about, into play:
    // only a playing robot relocalises), then carry the robot at least 2 m
    // away.
    let mut settled = 0;
    loop {
        let (rec, _) = runner.step().unwrap();
        settled += 1;
        let playing = rec.game_state == runtime::game::RobotState::Playing;
        if settled >= 200 && (carry == 0 || playing) {
            break;
        }
        assert!(settled < 600, "seed {seed}: not playing after 60 s");
    }
    let here = runner.world().robots[0].pose;
    let to = loop {
        let p = Pose::in_world(
            rng.uniform(-2200.0, 2200.0),
            rng.uniform(-1400.0, 1400.0),
            rng.uniform(-3.1, 3.1),
        );
        if p.position().distance(here.position()) > 2000.0 {
            break p;
        }
    };
    runner.world_mut().robots[0].pose = to;
    let (mut found_for, mut found_after_s) = (0, None);
    let (mut lost, mut lost_low) = (0usize, 0usize);
    let mut cycles = Vec::new();
    for k in 1..=300 {
        if k <= carry {
            runner.world_mut().robots[0].pose = Pose::in_world(
                rng.uniform(-2200.0, 2200.0),
                rng.uniform(-1400.0, 1400.0),
                rng.uniform(-3.1, 3.1),
            );
        }
        let (rec, truth) = runner.step().unwrap();
        let err = (rec.gs.x - truth.robot.x).hypot(rec.gs.y - truth.robot.y);
        cycles.push((
            rec.gs.quality,
            rec.hfsm_path.clone().unwrap_or_default(),
            rec.setpoints.vlin,
            rec.setpoints.vlat,
        ));
        if err < FOUND_MM {
            found_for += 1;
            if found_for == 10 && found_after_s.is_none() {
                found_after_s = Some(f64::from(k - 9) / 10.0);
            }
        } else {
            found_for = 0;
        }
        if k > 10 && err > 1000.0 {
            lost += 1;
            if rec.gs.quality < 0.3 {
                lost_low += 1;
            }
        }
    }
    Kidnap {
        found_after_s,
        low_quality_share_when_lost: if lost == 0 {
            1.0
        } else {
            lost_low as f64 / lost as f64
        },
        lost_cycles: lost,
        cycles,
    }
}

/// A field player whose pose quality stays under 0.2 for 3 s stops and
/// looks for landmarks (`relocalise`) instead of playing blind, and goes
/// back to its role once it knows where it is (quality over 0.4) or after
/// 4 s of looking.
#[test]
fn a_robot_whose_pose_stays_poor_stops_to_relocalise_then_plays_on() {
    for seed in 1..=8 {
        // Carried about for 4 s: its pose stays poor.
        let k = carried(seed, 40);
        let mut entries = 0;
        let mut poor_run = 0;
        let mut inside: Option<usize> = None;
        for (i, (quality, path, vlin, vlat)) in k.cycles.iter().enumerate() {
            // The GM's quality of a cycle is what its HFSM step sees.
            poor_run = if *quality < 0.2 { poor_run + 1 } else { 0 };
            let relocalising = path == "FieldPlayer/Relocalise";
            if relocalising {
                if inside.is_none() {
                    entries += 1;
                    assert!(
                        poor_run >= 30,
                        "seed {seed}, cycle {i}: relocalising after only {poor_run} poor cycles"
                    );
                    inside = Some(i);
                }
                assert!(
                    vlin.abs() < 1.0 && vlat.abs() < 1.0,
                    "seed {seed}, cycle {i}: walks ({vlin}, {vlat}) while relocalising"
                );
            } else if let Some(from) = inside.take() {
                assert!(
                    *quality > 0.4 || i - from >= 40,
                    "seed {seed}, cycle {i}: left relocalise after {} cycles at quality {quality}",
                    i - from
                );
            }
            if let Some(from) = inside {
                assert!(i - from <= 42, "seed {seed}: relocalising for over 4 s");
            }
        }
        eprintln!("seed {seed}: relocalised {entries} times");
        assert!(
            entries > 0,
            "seed {seed}: never relocalised while carried about"
        );
        assert!(
            inside.is_none(),
            "seed {seed}: still relocalising at the end"
        );
    }
}

#[test]
fn a_kidnapped_robot_finds_itself_within_ten_seconds_and_knows_when_it_is_lost() {
    let mut slowest: f64 = 0.0;
    let (mut lost, mut lost_low) = (0.0, 0.0);
    for seed in 1..=16 {
        let k = kidnap(seed);
        eprintln!(
            "seed {seed}: found after {:?} s; lost cycles {}, {:.0}% of them with low quality",
            k.found_after_s,
            k.lost_cycles,
            100.0 * k.low_quality_share_when_lost
        );
        let Some(t) = k.found_after_s else {
            panic!("seed {seed}: never relocalised in 30 s");
        };
        slowest = slowest.max(t);
        lost += k.lost_cycles as f64;
        lost_low += k.low_quality_share_when_lost * k.lost_cycles as f64;
    }
    assert!(slowest <= 10.0, "slowest relocalisation {slowest} s");
    if lost > 0.0 {
        assert!(
            lost_low / lost > 0.8,
            "quality under 0.3 in only {:.0}% of the cycles more than 1 m off",
            100.0 * lost_low / lost
        );
    }
}
