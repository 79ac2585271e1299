//! A Local Perception Object: the anchored estimate of one object.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point, Robot, to_degrees_normalized};
use crate::objects::ObjectId;

/// Where an LPO's position comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LpoSource {
    /// Perceived, and carried along by odometry since.
    Perceived,
    /// Never (or too long ago) perceived: predicted from the global map
    /// (static objects) or the global ball.
    Predicted,
    /// Nothing known: placed straight behind the robot.
    Unknown,
}

/// One LPO (control-cycle step 2, see ARCHITECTURE.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lpo {
    pub object: ObjectId,
    /// Estimated position, robot frame, mm.
    pub position: Point<Robot>,
    /// Reliability in [0, 1]: 1.0 on perception, decaying with time.
    pub anchoring: f64,
    /// Perceived in the current cycle.
    pub seen: bool,
    /// Robot time of the last perception, ms.
    pub last_seen_ms: Option<u64>,
    pub source: LpoSource,
}

/// Distance at which an unknown object is placed behind the robot, mm.
pub const UNKNOWN_DISTANCE: f64 = 1000.0;

impl Lpo {
    pub fn unknown(object: ObjectId) -> Self {
        Self {
            object,
            position: Point::from_polar(UNKNOWN_DISTANCE, std::f64::consts::PI),
            anchoring: 0.0,
            seen: false,
            last_seen_ms: None,
            source: LpoSource::Unknown,
        }
    }

    pub fn rho(&self) -> f64 {
        self.position.norm()
    }

    /// Bearing, radians.
    pub fn theta(&self) -> f64 {
        self.position.bearing()
    }

    /// ms since the last perception; since the LPS started if never seen.
    pub fn age_ms(&self, now_ms: u64, started_ms: u64) -> u64 {
        now_ms.saturating_sub(self.last_seen_ms.unwrap_or(started_ms))
    }

    /// Does the LPS have a usable idea of where the object is?
    pub fn is_expected(&self, lost_below: f64) -> bool {
        match self.source {
            LpoSource::Predicted => true,
            LpoSource::Perceived => self.anchoring >= lost_below,
            LpoSource::Unknown => false,
        }
    }

    /// The values exposed to Lua and to the trace, in API units (mm, mm/s, deg/s).
    pub fn view(&self, now_ms: u64, started_ms: u64) -> LpoView {
        LpoView {
            rho: self.rho(),
            theta: to_degrees_normalized(self.theta()),
            anchoring: self.anchoring,
            seen: self.seen,
            age: self.age_ms(now_ms, started_ms),
            x: self.position.x,
            y: self.position.y,
        }
    }
}

/// An LPO in the units of the Lua API: mm, degrees, ms.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LpoView {
    pub rho: f64,
    pub theta: f64,
    pub anchoring: f64,
    pub seen: bool,
    pub age: u64,
    pub x: f64,
    pub y: f64,
}
