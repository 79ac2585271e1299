//! CM — the commander (control-cycle step 7, see ARCHITECTURE.md): clamps the behaviors' set-points to
//! the walking limits and acceleration limits, holds still when the game
//! state forbids walking, and starts kicks.

use serde::{Deserialize, Serialize};

use crate::body::{Actuation, Kick, WalkLimits};
use crate::game::RefereeInfo;

/// Set-points as behaviors produce them, API units (mm/s, deg/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SetPoints {
    pub vlin: f64,
    pub vlat: f64,
    pub vrot: f64,
    pub kick: Option<Kick>,
}

/// What the commander applied, API units (mm, mm/s, deg/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Applied {
    pub vlin: f64,
    pub vlat: f64,
    pub vrot: f64,
    pub kick: Option<Kick>,
}

#[derive(Debug, Clone, Default)]
pub struct Commander {
    pub limits: WalkLimits,
    last: Applied,
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

impl Commander {
    pub fn new(limits: WalkLimits) -> Self {
        Self {
            limits,
            last: Applied::default(),
        }
    }

    pub fn last(&self) -> Applied {
        self.last
    }

    /// Clamp and rate-limit `sp` for a cycle of `period_s`; `head_pan` (rad)
    /// passes through. Walking and kicks only when the referee allows.
    pub fn command(
        &mut self,
        sp: &SetPoints,
        referee: &RefereeInfo,
        kicking: bool,
        period_s: f64,
        head_pan: f64,
    ) -> Actuation {
        let l = &self.limits;
        let (tx, ty, tw) = if referee.may_walk() {
            (
                finite_or_zero(sp.vlin).clamp(-l.max_forward, l.max_forward),
                finite_or_zero(sp.vlat).clamp(-l.max_lateral, l.max_lateral),
                finite_or_zero(sp.vrot).clamp(-l.max_rotation_deg, l.max_rotation_deg),
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        let ramp = |from: f64, to: f64, acc: f64| {
            from + (to - from).clamp(-acc * period_s, acc * period_s)
        };
        let applied = Applied {
            vlin: ramp(self.last.vlin, tx, l.acc_forward),
            vlat: ramp(self.last.vlat, ty, l.acc_lateral),
            vrot: ramp(self.last.vrot, tw, l.acc_rotation_deg),
            kick: sp.kick.filter(|_| referee.may_walk() && !kicking),
        };
        self.last = applied;
        Actuation {
            vlin: applied.vlin,
            vlat: applied.vlat,
            vrot: applied.vrot.to_radians(),
            kick: applied.kick,
            head_pan,
        }
    }

    /// Stop at once (a script error this cycle): zero set-points, no kick.
    pub fn halt(&mut self, head_pan: f64) -> Actuation {
        self.last = Applied::default();
        Actuation {
            head_pan,
            ..Actuation::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::GameState;

    fn playing() -> RefereeInfo {
        RefereeInfo {
            state: GameState::Playing,
            ..RefereeInfo::default()
        }
    }

    #[test]
    fn clamps_to_the_walking_limits_after_ramping_up() {
        let mut cm = Commander::new(WalkLimits::default());
        let sp = SetPoints {
            vlin: 1000.0,
            vlat: -1000.0,
            vrot: 500.0,
            kick: None,
        };
        let first = cm.command(&sp, &playing(), false, 0.1, 0.0);
        assert!(
            (first.vlin - 70.0).abs() < 1e-9,
            "acceleration limit: {}",
            first.vlin
        );
        let mut a = first;
        for _ in 0..20 {
            a = cm.command(&sp, &playing(), false, 0.1, 0.0);
        }
        assert_eq!(a.vlin, 350.0);
        assert_eq!(a.vlat, -250.0);
        assert!((a.vrot - 120f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn nan_is_zero_and_no_walking_outside_play() {
        let mut cm = Commander::new(WalkLimits::default());
        let sp = SetPoints {
            vlin: f64::NAN,
            vlat: 100.0,
            vrot: 0.0,
            kick: Some(Kick::Forward),
        };
        let a = cm.command(&sp, &playing(), false, 0.1, 0.0);
        assert_eq!(a.vlin, 0.0);
        assert_eq!(a.kick, Some(Kick::Forward));
        let set = RefereeInfo {
            state: GameState::Set,
            ..RefereeInfo::default()
        };
        let mut cm = Commander::new(WalkLimits::default());
        let a = cm.command(&sp, &set, false, 0.1, 0.0);
        assert_eq!((a.vlat, a.kick), (0.0, None));
    }

    #[test]
    fn no_new_kick_while_one_runs() {
        let mut cm = Commander::new(WalkLimits::default());
        let sp = SetPoints {
            kick: Some(Kick::Head),
            ..SetPoints::default()
        };
        assert_eq!(cm.command(&sp, &playing(), true, 0.1, 0.0).kick, None);
    }
}
