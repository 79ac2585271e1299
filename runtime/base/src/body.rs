//! The seam between the control software and a body: the simulator today, a
//! real robot tomorrow. One control cycle calls [`Body::sense`] once and
//! [`Body::actuate`] once.

use serde::{Deserialize, Serialize};

use crate::game::RefereeInfo;
use crate::geometry::{Motion, Point, Robot};
use crate::objects::ObjectId;

/// One object seen by the camera this cycle, in the robot frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    pub object: ObjectId,
    /// Distance from the body centre, mm.
    pub rho: f64,
    /// Bearing from the body's forward direction, radians.
    pub theta: f64,
}

impl Detection {
    pub fn position(&self) -> Point<Robot> {
        Point::from_polar(self.rho, self.theta)
    }
}

/// The kicks a body can perform. Discriminants are the Lua constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum Kick {
    Forward = 1,
    Head = 2,
    Arms = 3,
    Left = 4,
    Right = 5,
}

impl Kick {
    pub const ALL: [Kick; 5] = [
        Kick::Forward,
        Kick::Head,
        Kick::Arms,
        Kick::Left,
        Kick::Right,
    ];

    pub const fn lua_value(self) -> i64 {
        self as i64
    }

    pub fn from_lua(v: i64) -> Option<Kick> {
        Self::ALL.into_iter().find(|k| k.lua_value() == v)
    }

    /// The Lua constant's name.
    pub const fn name(self) -> &'static str {
        match self {
            Kick::Forward => "KICK_FORWARD",
            Kick::Head => "KICK_HEAD",
            Kick::Arms => "KICK_ARMS",
            Kick::Left => "KICK_LEFT",
            Kick::Right => "KICK_RIGHT",
        }
    }
}

/// Everything the body reports once per control cycle.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Sensation {
    /// Robot time, ms since the body started.
    pub time_ms: u64,
    pub detections: Vec<Detection>,
    /// Displacement since the previous `sense`, in the robot frame at that
    /// time (noisy).
    pub odometry: Motion,
    /// Current head pan, radians (0 = forward, positive = left).
    pub head_pan: f64,
    /// The kick in progress, if any (walking is suspended meanwhile).
    pub kicking: Option<Kick>,
    /// The body's referee: the simulator's own, or a real body's stand-in
    /// until the `GameController` is heard (which overrides it).
    pub referee: Option<RefereeInfo>,
    /// A body that reads its inputs from elsewhere (a real robot's
    /// topics) says here whether they can be trusted; the simulator's are
    /// always fresh and it reports `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub status: Option<BodyStatus>,
}

/// The condition of a body's inputs this cycle.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct BodyStatus {
    /// Why the robot must not walk now (its inputs are stale: no odometry,
    /// no perception), if so. The commander halts while this is set.
    pub halted: Option<String>,
    /// Input messages dropped since the body started (NaN, a wrong frame,
    /// an unknown object, out of order).
    pub dropped: u64,
    /// Why the newest of them was dropped.
    pub last_dropped: Option<String>,
}

/// Commands for one cycle, already clamped by the commander.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Actuation {
    /// Forward velocity, mm/s.
    pub vlin: f64,
    /// Lateral velocity (positive = left), mm/s.
    pub vlat: f64,
    /// Rotational velocity (positive = counter-clockwise), rad/s.
    pub vrot: f64,
    pub kick: Option<Kick>,
    /// Head pan target, radians; the head moves towards it at its own speed.
    pub head_pan: f64,
}

/// A robot body.
pub trait Body {
    /// Perception and odometry since the last call.
    fn sense(&mut self) -> Sensation;
    /// Apply this cycle's commands.
    fn actuate(&mut self, actuation: &Actuation);
}

/// Walking limits of a body (see the control cycle in ARCHITECTURE.md): the commander clamps to these and
/// the simulator enforces them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WalkLimits {
    /// Forward/backward speed, mm/s.
    pub max_forward: f64,
    /// Lateral speed, mm/s.
    pub max_lateral: f64,
    /// Rotational speed, deg/s.
    pub max_rotation_deg: f64,
    /// Forward acceleration, mm/s².
    pub acc_forward: f64,
    /// Lateral acceleration, mm/s².
    pub acc_lateral: f64,
    /// Rotational acceleration, deg/s².
    pub acc_rotation_deg: f64,
}

impl Default for WalkLimits {
    fn default() -> Self {
        Self {
            max_forward: 350.0,
            max_lateral: 250.0,
            max_rotation_deg: 120.0,
            acc_forward: 700.0,
            acc_lateral: 500.0,
            acc_rotation_deg: 360.0,
        }
    }
}
