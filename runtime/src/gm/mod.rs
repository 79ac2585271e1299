//! GM — the global map (SPEC §3 step 3): the Global State of one robot:
//! self-localisation with uncertainty, the global ball and its velocity.

pub mod ball;
pub mod mcl;

use serde::{Deserialize, Serialize};

use crate::body::Detection;
use crate::field::FieldConfig;
use crate::geometry::{Field, Motion, Point, Pose, Robot, normalize_angle, to_degrees_normalized};
use crate::objects::ObjectId;
use crate::pam::Lps;

pub use ball::{BallVelocity, BallVelocityConfig};
pub use mcl::{Mcl, MclConfig, PoseEstimate};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GmConfig {
    pub mcl: MclConfig,
    pub ball_velocity: BallVelocityConfig,
    /// Below this pose quality the GM does not predict where static
    /// objects are.
    pub predict_min_quality: f64,
    /// The reported pose follows odometry and moves this share of the way
    /// to the filter's estimate each cycle, so that corrections arrive
    /// smoothly instead of as jumps (behaviors react to the pose).
    pub smoothing: f64,
    /// A correction larger than this (mm, degrees), or a filter quality
    /// below `predict_min_quality`, is taken at once (the robot was moved).
    pub smoothing_max_mm: f64,
    pub smoothing_max_deg: f64,
}

/// Where the global ball estimate comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BallSource {
    /// This robot's own LPS.
    Own,
    /// Teammates' reports.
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

/// The Global State (GS), field frame, SPEC units except angles in radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GlobalState {
    pub pose: PoseEstimate,
    pub ball: Point<Field>,
    pub ball_quality: f64,
    pub ball_source: BallSource,
    /// Ball velocity over ground, field frame, mm/s.
    pub ball_velocity: Point<Field>,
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
}

impl GlobalMap {
    pub fn new(config: GmConfig, field: FieldConfig, seed: u64) -> Self {
        let mcl = Mcl::new(config.mcl, field.clone(), seed);
        let state = GlobalState {
            pose: mcl.estimate(),
            ball: Point::default(),
            ball_quality: 0.0,
            ball_source: BallSource::None,
            ball_velocity: Point::default(),
        };
        Self {
            config,
            field,
            mcl,
            ball_velocity: BallVelocity::new(config.ball_velocity),
            state,
            smoothed: None,
        }
    }

    pub fn state(&self) -> &GlobalState {
        &self.state
    }

    pub fn mcl(&self) -> &Mcl {
        &self.mcl
    }

    /// One GM step after PAM: localisation from odometry and landmark
    /// perceptions, then the global ball from the LPS.
    pub fn update(&mut self, time_ms: u64, odometry: Motion, detections: &[Detection], lps: &Lps) {
        self.mcl.predict(odometry);
        self.mcl.observe(detections);
        let mut pose = self.mcl.estimate();
        pose.pose = self.smooth(pose.pose, pose.quality, odometry);
        let ball = lps.get(ObjectId::Ball);
        let seen = ball.seen.then_some(ball.position);
        self.ball_velocity.update(time_ms, odometry, seen);
        let (position, quality, source) = if ball.anchoring > 0.0 {
            (
                pose.pose.to_field(ball.position),
                ball.anchoring * pose.quality,
                BallSource::Own,
            )
        } else {
            (self.state.ball, 0.0, BallSource::None)
        };
        self.state = GlobalState {
            pose,
            ball: position,
            ball_quality: quality,
            ball_source: source,
            ball_velocity: pose.pose.vector_to_field(self.ball_velocity.velocity()),
        };
    }

    fn smooth(&mut self, target: Pose, quality: f64, odometry: Motion) -> Pose {
        let c = &self.config;
        let next = match self.smoothed {
            Some(prev) if quality >= c.predict_min_quality => {
                let predicted = prev.compose(odometry);
                let (dx, dy) = (target.x - predicted.x, target.y - predicted.y);
                let dt = normalize_angle(target.theta - predicted.theta);
                if dx.hypot(dy) > c.smoothing_max_mm || dt.abs() > c.smoothing_max_deg.to_radians()
                {
                    target
                } else {
                    Pose::new(
                        predicted.x + c.smoothing * dx,
                        predicted.y + c.smoothing * dy,
                        normalize_angle(predicted.theta + c.smoothing * dt),
                    )
                }
            }
            _ => target,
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
        (self.state.ball_source == BallSource::Team).then(|| pose.to_robot(self.state.ball))
    }
}

impl Default for GmConfig {
    fn default() -> Self {
        Self {
            mcl: MclConfig::default(),
            ball_velocity: BallVelocityConfig::default(),
            predict_min_quality: 0.3,
            smoothing: 0.3,
            smoothing_max_mm: 400.0,
            smoothing_max_deg: 25.0,
        }
    }
}
