//! Kick motions of the simulated body: where the ball must be, when the
//! foot (or head, or arms) meets it, and where it goes.

use serde::{Deserialize, Serialize};

use tc_base::body::Kick;

/// One kick's geometry and strength, robot frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KickSpec {
    /// Length of the whole motion, s; the body does not walk meanwhile.
    pub duration: f64,
    /// Time after the start when the ball is struck, s.
    pub contact: f64,
    /// Zone the ball centre must be in at contact (robot frame, mm).
    pub x_min: f64,
    pub x_max: f64,
    pub y_min: f64,
    pub y_max: f64,
    /// Ball direction relative to the robot's heading, degrees.
    pub direction_deg: f64,
    /// Ball speed right after the kick, mm/s.
    pub speed: f64,
    /// Direction noise (sd, degrees) and relative speed noise (sd).
    pub direction_sd_deg: f64,
    pub speed_sd: f64,
}

/// The table of kicks; distinct directions and strengths.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KickTable {
    pub forward: KickSpec,
    pub head: KickSpec,
    pub arms: KickSpec,
    pub left: KickSpec,
    pub right: KickSpec,
}

impl KickTable {
    pub fn spec(&self, kick: Kick) -> &KickSpec {
        match kick {
            Kick::Forward => &self.forward,
            Kick::Head => &self.head,
            Kick::Arms => &self.arms,
            Kick::Left => &self.left,
            Kick::Right => &self.right,
        }
    }
}

impl Default for KickTable {
    fn default() -> Self {
        // Zones start a little inside the body circle (radius 110 mm) so a
        // ball pressed against the chest is in reach.
        let base = KickSpec {
            duration: 1.0,
            contact: 0.4,
            x_min: 100.0,
            x_max: 260.0,
            y_min: -70.0,
            y_max: 70.0,
            direction_deg: 0.0,
            speed: 2800.0,
            direction_sd_deg: 4.0,
            speed_sd: 0.08,
        };
        Self {
            // Strong straight kick with a front paw; narrow zone.
            forward: base,
            // Head butt: quick, medium, a bit wider.
            head: KickSpec {
                duration: 0.7,
                contact: 0.25,
                x_max: 230.0,
                y_min: -90.0,
                y_max: 90.0,
                speed: 1900.0,
                direction_sd_deg: 7.0,
                ..base
            },
            // Both arms (the goalkeeper's clear): wide reach, slower ball.
            arms: KickSpec {
                duration: 1.2,
                contact: 0.5,
                x_max: 280.0,
                y_min: -160.0,
                y_max: 160.0,
                speed: 1500.0,
                direction_sd_deg: 10.0,
                ..base
            },
            // Sideways head swings.
            left: KickSpec {
                duration: 0.9,
                contact: 0.35,
                x_max: 240.0,
                y_min: -40.0,
                y_max: 130.0,
                direction_deg: 75.0,
                speed: 1600.0,
                direction_sd_deg: 8.0,
                ..base
            },
            right: KickSpec {
                duration: 0.9,
                contact: 0.35,
                x_max: 240.0,
                y_min: -130.0,
                y_max: 40.0,
                direction_deg: -75.0,
                speed: 1600.0,
                direction_sd_deg: 8.0,
                ..base
            },
        }
    }
}

impl KickSpec {
    pub fn in_zone(&self, x: f64, y: f64) -> bool {
        (self.x_min..=self.x_max).contains(&x) && (self.y_min..=self.y_max).contains(&y)
    }
}
