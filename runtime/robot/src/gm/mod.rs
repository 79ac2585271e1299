//! GM — the global map (control-cycle step 3, see ARCHITECTURE.md): the Global State of one robot:
//! self-localisation with uncertainty, the global ball and its velocity.

pub mod ball;
pub mod mcl;
pub mod team_ball;

use serde::{Deserialize, Serialize};

use crate::body::Detection;
use crate::field::FieldConfig;
use crate::geometry::{
    Field, Motion, Point, Pose, Robot, Vector, normalize_angle, to_degrees_normalized,
};
use crate::objects::ObjectId;
use crate::pam::Lps;

pub use ball::{BallVelocity, BallVelocityConfig};
pub use mcl::{Mcl, MclConfig, PoseEstimate};
pub use team_ball::{BallReport, FusedBall, TeamBallConfig};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GmConfig {
    pub mcl: MclConfig,
    pub ball_velocity: BallVelocityConfig,
    pub team_ball: TeamBallConfig,
    /// Below this pose quality the GM does not predict where static
    /// objects are.
    pub predict_min_quality: f64,
    /// The reported pose follows odometry and moves this share of the way
    /// to the filter's estimate each cycle, so that corrections arrive
    /// smoothly instead of as jumps (behaviors react to the pose).
    pub smoothing: f64,
    /// A correction larger than this (mm, degrees) is a jump: taken only
    /// once the filter has insisted on it for `jump_after_cycles` cycles in
    /// a row (the robot was moved); until then the reported pose follows
    /// odometry, so a belief that splits for a moment does not throw the
    /// behaviors across the field. A filter quality below
    /// `predict_min_quality` takes smaller corrections at once.
    pub smoothing_max_mm: f64,
    pub smoothing_max_deg: f64,
    pub jump_after_cycles: u32,
}

/// Where the global ball estimate comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BallSource {
    /// This robot's own LPS (possibly fused with agreeing teammates).
    Own,
    /// Teammates' reports only.
    Team,
    /// Nothing known.
    None,
}

impl BallSource {
    pub fn name(self) -> &'static str {
        match self {
            BallSource::Own => "own",
            BallSource::Team => "team",
            BallSource::None => "none",
        }
    }
}

/// The Global State (GS), field frame, API units (mm, mm/s) except angles in radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GlobalState {
    pub pose: PoseEstimate,
    pub ball: Point<Field>,
    pub ball_quality: f64,
    pub ball_source: BallSource,
    /// Ball velocity over ground, field frame, mm/s.
    pub ball_velocity: Vector<Field>,
    /// Standard deviation of the global ball, mm (infinite when unknown).
    pub ball_sd: f64,
    /// Teammates' reports fused into the global ball this cycle.
    pub ball_mates: usize,
    /// This robot's own sighting alone (what it tells its team: a robot
    /// passes on what it saw, never what it heard).
    pub own_ball: Option<OwnBall>,
}

/// The own sighting of the ball in the field frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OwnBall {
    pub position: Point<Field>,
    pub velocity: Vector<Field>,
    /// Anchoring × pose quality.
    pub quality: f64,
}

/// The GS in the units of the Lua API and the trace (mm, degrees).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GsView {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub quality: f64,
    pub sx: f64,
    pub sy: f64,
    pub stheta: f64,
}

impl GlobalState {
    pub fn pose_view(&self) -> GsView {
        let p = self.pose;
        GsView {
            x: p.pose.x,
            y: p.pose.y,
            theta: to_degrees_normalized(p.pose.theta),
            quality: p.quality,
            sx: p.sx,
            sy: p.sy,
            stheta: p.stheta.to_degrees(),
        }
    }
}

pub struct GlobalMap {
    pub config: GmConfig,
    field: FieldConfig,
    mcl: Mcl,
    ball_velocity: BallVelocity,
    state: GlobalState,
    /// The reported (smoothed) pose.
    smoothed: Option<Pose>,
    /// Cycles in a row the filter's estimate was a jump away.
    far_cycles: u32,
}

impl GlobalMap {
    pub fn new(config: GmConfig, field: FieldConfig, seed: u64) -> Self {
        let mcl = Mcl::new(config.mcl, field.clone(), seed);
        let state = GlobalState {
            pose: mcl.estimate(),
            ball: Point::default(),
            ball_quality: 0.0,
            ball_source: BallSource::None,
            ball_velocity: Vector::default(),
            ball_sd: f64::INFINITY,
            ball_mates: 0,
            own_ball: None,
        };
        Self {
            config,
            field,
            mcl,
            ball_velocity: BallVelocity::new(config.ball_velocity),
            state,
            smoothed: None,
            far_cycles: 0,
        }
    }

    pub fn state(&self) -> &GlobalState {
        &self.state
    }

    /// Start from a known pose estimate (x, y mm, theta rad, spreads).
    pub fn seed_pose(&mut self, pose: Pose, sx: f64, sy: f64, stheta: f64) {
        self.mcl.seed_around(pose, sx, sy, stheta);
        self.state.pose = self.mcl.estimate();
        self.smoothed = None;
        self.far_cycles = 0;
    }

    /// The robot is back from a penalty: the referee put it on the
    /// half-way line, inside its own half, at one of the touch lines,
    /// facing into the field. The filter starts again from those two
    /// spots (landmarks then tell which); what it believed while it waited
    /// off the field is forgotten.
    pub fn reenter(&mut self) {
        let y = self.field.half_width() - 50.0;
        let half_pi = std::f64::consts::FRAC_PI_2;
        let spots = [
            Pose::new(-150.0, y, -half_pi),
            Pose::new(-150.0, -y, half_pi),
        ];
        self.mcl.seed_among(&spots, 150.0, 150.0, 0.25);
        self.state.pose = self.mcl.estimate();
        self.smoothed = None;
        self.far_cycles = 0;
    }

    pub fn mcl(&self) -> &Mcl {
        &self.mcl
    }

    /// One GM step after PAM: localisation from odometry and landmark
    /// perceptions, then the global ball from the LPS and the teammates'
    /// reports (`mates`, field frame, aged to this cycle).
    pub fn update(
        &mut self,
        time_ms: u64,
        odometry: Motion,
        detections: &[Detection],
        lps: &Lps,
        mates: &[BallReport],
    ) {
        self.mcl.predict(odometry);
        self.mcl.observe(detections);
        let filter = self.mcl.estimate();
        let mut pose = filter;
        pose.pose = self.smooth(filter.pose, filter.quality, odometry);
        if self.far_cycles > 0 {
            // Riding out a jump: the reported pose and the filter disagree,
            // so the GM is unsure, whatever the filter's own confidence.
            let (dx, dy) = (filter.pose.x - pose.pose.x, filter.pose.y - pose.pose.y);
            pose.quality = pose.quality.min(self.config.predict_min_quality / 2.0);
            pose.sx = pose.sx.max(dx.abs());
            pose.sy = pose.sy.max(dy.abs());
            pose.stheta = pose
                .stheta
                .max(normalize_angle(filter.pose.theta - pose.pose.theta).abs());
        }
        let ball = lps.get(ObjectId::Ball);
        let seen = ball.seen.then_some(ball.position);
        self.ball_velocity.update(time_ms, odometry, seen);
        let own_ball = (ball.anchoring > 0.0).then(|| OwnBall {
            position: pose.pose.to_field(ball.position),
            velocity: pose.pose.vector_to_field(self.ball_velocity.velocity()),
            quality: ball.anchoring * pose.quality,
        });
        let own = own_ball.map(|o| BallReport {
            position: o.position,
            velocity: o.velocity,
            age_ms: 0,
            quality: o.quality,
        });
        let fused = team_ball::fuse(&self.config.team_ball, own, mates);
        let previous = self.state.ball;
        let (position, velocity, quality, source, sd, used) = match (fused, own_ball) {
            (Some(f), _) => (
                f.position,
                f.velocity,
                f.quality,
                if f.own_used {
                    BallSource::Own
                } else {
                    BallSource::Team
                },
                f.sd,
                f.mates_used,
            ),
            // Seen too faintly to fuse: still the own ball.
            (None, Some(o)) => (
                o.position,
                o.velocity,
                o.quality,
                BallSource::Own,
                f64::INFINITY,
                0,
            ),
            (None, None) => (
                previous,
                Vector::default(),
                0.0,
                BallSource::None,
                f64::INFINITY,
                0,
            ),
        };
        self.state = GlobalState {
            pose,
            ball: position,
            ball_quality: quality,
            ball_source: source,
            ball_velocity: velocity,
            ball_sd: sd,
            ball_mates: used,
            own_ball,
        };
    }

    fn smooth(&mut self, target: Pose, quality: f64, odometry: Motion) -> Pose {
        let c = &self.config;
        let next = match self.smoothed {
            Some(prev) => {
                let mut predicted = prev.compose(odometry);
                let (wx, wy) = self.mcl.reachable();
                predicted.x = predicted.x.clamp(-wx, wx);
                predicted.y = predicted.y.clamp(-wy, wy);
                let (dx, dy) = (target.x - predicted.x, target.y - predicted.y);
                let dt = normalize_angle(target.theta - predicted.theta);
                let jump = dx.hypot(dy) > c.smoothing_max_mm
                    || dt.abs() > c.smoothing_max_deg.to_radians();
                if jump {
                    self.far_cycles += 1;
                    if self.far_cycles >= c.jump_after_cycles {
                        self.far_cycles = 0;
                        target
                    } else {
                        predicted
                    }
                } else {
                    self.far_cycles = 0;
                    if quality >= c.predict_min_quality {
                        Pose::new(
                            predicted.x + c.smoothing * dx,
                            predicted.y + c.smoothing * dy,
                            normalize_angle(predicted.theta + c.smoothing * dt),
                        )
                    } else {
                        target
                    }
                }
            }
            None => target,
        };
        self.smoothed = Some(next);
        next
    }

    /// Where the GM expects `object` in the robot frame: static objects from
    /// the pose estimate and the field map; the ball only when teammates
    /// report it (the own ball is the LPS's).
    pub fn predict(&self, object: ObjectId) -> Option<Point<Robot>> {
        let pose: Pose = self.state.pose.pose;
        if let Some(at) = self.field.landmark_position(object) {
            return (self.state.pose.quality >= self.config.predict_min_quality)
                .then(|| pose.to_robot(at));
        }
        // A team ball is placed in the robot frame through the pose: not
        // when the robot does not know where it is.
        (self.state.ball_source == BallSource::Team
            && self.state.pose.quality >= self.config.predict_min_quality)
            .then(|| pose.to_robot(self.state.ball))
    }
}

impl Default for GmConfig {
    fn default() -> Self {
        Self {
            mcl: MclConfig::default(),
            ball_velocity: BallVelocityConfig::default(),
            team_ball: TeamBallConfig::default(),
            predict_min_quality: 0.3,
            smoothing: 0.3,
            smoothing_max_mm: 400.0,
            smoothing_max_deg: 25.0,
            jump_after_cycles: 4,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_momentary_jump_of_the_filter_is_ridden_out_and_a_lasting_one_taken() {
        let mut gm = GlobalMap::new(GmConfig::default(), FieldConfig::default(), 1);
        let here = Pose::new(-1000.0, 200.0, 0.5);
        let step = Motion::new(20.0, 0.0, 0.0);
        let first = gm.smooth(here, 0.9, Motion::ZERO);
        assert_eq!(first, here, "the first estimate is taken");
        // One cycle the belief splits and the filter's mean is 2 m away.
        let away = Pose::new(1000.0, -300.0, 2.0);
        let ridden = gm.smooth(away, 0.05, step);
        let expected = here.compose(step);
        assert!(ridden.position().distance(expected.position()) < 1e-9);
        // Back, then away for good: taken after `jump_after_cycles`.
        let back = gm.smooth(expected.compose(step), 0.9, step);
        assert!(back.position().distance(expected.compose(step).position()) < 1.0);
        let n = gm.config.jump_after_cycles;
        let mut taken_at = None;
        for k in 1..=10 {
            let p = gm.smooth(away, 0.4, Motion::ZERO);
            if taken_at.is_none() && p == away {
                taken_at = Some(k);
            }
        }
        assert_eq!(taken_at, Some(n));
    }
}
