//! The global ball of a team: this robot's own observation fused with its
//! teammates' reports (after Cánovas et al. 2004, multi-robot ball
//! localisation), here as Gaussian fusion with a consistency gate, the
//! Gaussian equivalent of intersecting the robots' fuzzy position sets.
//!
//! Every source is a position with a standard deviation. A source's
//! deviation comes from its quality (anchoring × pose quality, the figure
//! every robot sends) and, for a teammate's report, grows with its age
//! (the ball may have rolled). The most certain source anchors the
//! estimate; the sources consistent with it (within `gate` deviations)
//! are averaged with inverse-variance weights; the others are outliers (a
//! teammate that is mislocalised, an old report). The fused quality is
//! `sd_floor / sd`: one source gives back its own quality, agreeing
//! sources raise it.

use serde::{Deserialize, Serialize};

use crate::geometry::{Field, Point, Vector};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TeamBallConfig {
    /// Deviation of a source of quality 1, mm.
    pub sd_floor: f64,
    /// A teammate's report grows this uncertain per second of age, mm/s.
    pub growth_mm_per_s: f64,
    /// Teammates' reports older than this are ignored, ms.
    pub max_age_ms: u64,
    /// Reports below this quality are ignored.
    pub min_quality: f64,
    /// A source farther than this many combined deviations from the
    /// anchor is an outlier.
    pub gate: f64,
    /// A reported velocity carries the ball forward over its age, slowed
    /// with this time constant (rolling friction), s.
    pub roll_tau_s: f64,
}

impl Default for TeamBallConfig {
    fn default() -> Self {
        Self {
            sd_floor: 100.0,
            growth_mm_per_s: 400.0,
            max_age_ms: 5000,
            min_quality: 0.05,
            gate: 3.0,
            roll_tau_s: 1.0,
        }
    }
}

/// One robot's sighting of the ball, field frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallReport {
    pub position: Point<Field>,
    /// mm/s, field frame (zero when unknown).
    pub velocity: Vector<Field>,
    /// How long ago the robot saw it, ms.
    pub age_ms: u64,
    /// Its anchoring × its pose quality, in [0, 1].
    pub quality: f64,
}

/// The fused ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusedBall {
    pub position: Point<Field>,
    pub velocity: Vector<Field>,
    /// Standard deviation, mm.
    pub sd: f64,
    pub quality: f64,
    /// The own sighting is among the fused sources.
    pub own_used: bool,
    /// Teammates' reports fused, and those rejected as outliers.
    pub mates_used: usize,
    pub mates_rejected: usize,
}

struct Source {
    position: Point<Field>,
    velocity: Vector<Field>,
    sd: f64,
    own: bool,
}

/// Fuse `own` (this cycle's own ball, its age already in its quality) with
/// teammates' reports; None when nothing usable is known.
pub fn fuse(
    config: &TeamBallConfig,
    own: Option<BallReport>,
    mates: &[BallReport],
) -> Option<FusedBall> {
    let sd_of = |q: f64| config.sd_floor / q.clamp(1e-3, 1.0);
    let mut sources: Vec<Source> = Vec::new();
    if let Some(o) = own.filter(|o| o.quality >= config.min_quality) {
        sources.push(Source {
            position: o.position,
            velocity: o.velocity,
            sd: sd_of(o.quality),
            own: true,
        });
    }
    for m in mates {
        if m.age_ms > config.max_age_ms || m.quality < config.min_quality {
            continue;
        }
        let t = m.age_ms as f64 / 1000.0;
        let tau = config.roll_tau_s.max(1e-3);
        let rolled = tau * (1.0 - (-t / tau).exp());
        let decay = (-t / tau).exp();
        sources.push(Source {
            position: m.position + m.velocity.scale(rolled),
            velocity: m.velocity.scale(decay),
            sd: sd_of(m.quality) + config.growth_mm_per_s * t,
            own: false,
        });
    }
    let anchor = sources.iter().min_by(|a, b| a.sd.total_cmp(&b.sd))?;
    let (mut w, mut x, mut y, mut vx, mut vy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut own_used, mut mates_used, mut mates_rejected) = (false, 0, 0);
    for s in &sources {
        let combined = anchor.sd.hypot(s.sd);
        if s.position.distance(anchor.position) > config.gate * combined {
            if !s.own {
                mates_rejected += 1;
            }
            continue;
        }
        let wi = 1.0 / (s.sd * s.sd);
        w += wi;
        x += wi * s.position.x;
        y += wi * s.position.y;
        vx += wi * s.velocity.x;
        vy += wi * s.velocity.y;
        if s.own {
            own_used = true;
        } else {
            mates_used += 1;
        }
    }
    let sd = 1.0 / w.sqrt();
    Some(FusedBall {
        position: Point::new(x / w, y / w),
        velocity: Vector::new(vx / w, vy / w),
        sd,
        quality: (config.sd_floor / sd).clamp(0.0, 1.0),
        own_used,
        mates_used,
        mates_rejected,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn report(x: f64, y: f64, age_ms: u64, quality: f64) -> BallReport {
        BallReport {
            position: Point::new(x, y),
            velocity: Vector::default(),
            age_ms,
            quality,
        }
    }

    #[test]
    fn one_source_gives_itself_back() {
        let c = TeamBallConfig::default();
        let f = fuse(&c, Some(report(500.0, -200.0, 0, 0.6)), &[]).unwrap();
        assert!(f.position.distance(Point::new(500.0, -200.0)) < 1e-9);
        assert!((f.quality - 0.6).abs() < 1e-9);
        assert!(f.own_used);
        assert!(fuse(&c, None, &[]).is_none());
        assert!(
            fuse(&c, None, &[report(0.0, 0.0, 9000, 1.0)]).is_none(),
            "too old"
        );
    }

    #[test]
    fn a_teammates_report_stands_in_for_an_unseen_ball_and_ages() {
        let c = TeamBallConfig::default();
        let fresh = fuse(&c, None, &[report(1000.0, 0.0, 0, 0.8)]).unwrap();
        let old = fuse(&c, None, &[report(1000.0, 0.0, 2000, 0.8)]).unwrap();
        assert!(fresh.position.distance(Point::new(1000.0, 0.0)) < 1e-9);
        assert!(!fresh.own_used && fresh.mates_used == 1);
        assert!(
            old.quality < fresh.quality / 3.0,
            "{} vs {}",
            old.quality,
            fresh.quality
        );
    }

    #[test]
    fn a_reported_velocity_carries_the_ball_forward() {
        let c = TeamBallConfig::default();
        let mut r = report(0.0, 0.0, 1000, 0.9);
        r.velocity = Vector::new(1000.0, 0.0);
        let f = fuse(&c, None, &[r]).unwrap();
        // 1 s at 1000 mm/s slowed with tau 1 s: 632 mm, at 368 mm/s.
        assert!((f.position.x - 632.1).abs() < 1.0, "{}", f.position.x);
        assert!((f.velocity.x - 367.9).abs() < 1.0, "{}", f.velocity.x);
    }

    #[test]
    fn an_inconsistent_report_is_rejected() {
        let c = TeamBallConfig::default();
        let f = fuse(
            &c,
            Some(report(0.0, 0.0, 0, 0.9)),
            &[report(40.0, 0.0, 0, 0.8), report(2500.0, 1000.0, 0, 0.7)],
        )
        .unwrap();
        assert_eq!((f.mates_used, f.mates_rejected), (1, 1));
        assert!(
            f.position.x > 0.0 && f.position.x < 40.0,
            "{:?}",
            f.position
        );
        assert!(
            f.quality > 0.9,
            "two agreeing sources beat one: {}",
            f.quality
        );
    }

    /// Against the truth: noisy robots whose deviations match their
    /// qualities; the fused ball is nearer the truth than the own sighting.
    #[test]
    fn fusion_beats_the_own_sighting_on_noisy_data() {
        let c = TeamBallConfig::default();
        let mut rng = Rng::new(7);
        let truth = Point::new(800.0, 300.0);
        let (mut own_err, mut fused_err) = (0.0, 0.0);
        let sight = |rng: &mut Rng, q: f64| {
            let sd = c.sd_floor / q;
            report(
                truth.x + rng.normal(0.0, sd),
                truth.y + rng.normal(0.0, sd),
                0,
                q,
            )
        };
        for _ in 0..2000 {
            let own = sight(&mut rng, 0.5);
            let mates = [sight(&mut rng, 0.7), sight(&mut rng, 0.4)];
            own_err += own.position.distance(truth);
            fused_err += fuse(&c, Some(own), &mates)
                .unwrap()
                .position
                .distance(truth);
        }
        assert!(
            fused_err < 0.7 * own_err,
            "fused {fused_err} vs own {own_err}"
        );
    }
}
