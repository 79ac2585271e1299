//! Camera control (control-cycle step 6, see ARCHITECTURE.md): the needs pick the fixation object
//! (highest need; on a tie the one seen least recently) and the head turns
//! to where it is expected, or scans when it is lost or nothing is needed.

use serde::{Deserialize, Serialize};

use crate::objects::ObjectId;
use crate::pam::lps::Lps;
use crate::pam::needs::Needs;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CameraControlConfig {
    /// Head pan limit, degrees.
    pub pan_limit_deg: f64,
    /// An object perceived before counts as lost below this anchoring.
    pub lost_below: f64,
    /// Needs closer than this count as a tie.
    pub tie_epsilon: f64,
}

impl Default for CameraControlConfig {
    fn default() -> Self {
        Self {
            pan_limit_deg: 90.0,
            lost_below: 0.05,
            tie_epsilon: 1e-6,
        }
    }
}

/// Where the head goes this cycle and why.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HeadDecision {
    pub fixation: Option<ObjectId>,
    /// Pan target, radians.
    pub pan_target: f64,
    pub scanning: bool,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CameraControl {
    pub config: CameraControlConfig,
    /// Direction of the current scan sweep: +1 left, −1 right.
    scan_direction: f64,
}

impl CameraControl {
    pub fn new(config: CameraControlConfig) -> Self {
        Self {
            config,
            scan_direction: 1.0,
        }
    }

    /// The fixation object: highest need above zero; a tie goes to the one
    /// seen least recently.
    pub fn choose(&self, needs: &Needs, lps: &Lps) -> Option<ObjectId> {
        let mut best: Option<(ObjectId, f64, u64)> = None;
        for object in ObjectId::ALL {
            let need = needs.get(object);
            if need <= 0.0 {
                continue;
            }
            let age = lps.age_ms(object);
            let better = match best {
                None => true,
                Some((_, bn, ba)) => {
                    need > bn + self.config.tie_epsilon
                        || ((need - bn).abs() <= self.config.tie_epsilon && age > ba)
                }
            };
            if better {
                best = Some((object, need, age));
            }
        }
        best.map(|(o, _, _)| o)
    }

    /// Decide the head target for this cycle.
    pub fn decide(&mut self, needs: &Needs, lps: &Lps, head_pan: f64) -> HeadDecision {
        let limit = self.config.pan_limit_deg.to_radians();
        let fixation = self.choose(needs, lps);
        if let Some(object) = fixation {
            let lpo = lps.get(object);
            if lpo.is_expected(self.config.lost_below) {
                return HeadDecision {
                    fixation,
                    pan_target: lpo.theta().clamp(-limit, limit),
                    scanning: false,
                };
            }
        }
        // Scan: sweep from one limit to the other.
        if self.scan_direction == 0.0 {
            self.scan_direction = 1.0;
        }
        if (head_pan - self.scan_direction * limit).abs() < 5f64.to_radians() {
            self.scan_direction = -self.scan_direction;
        }
        HeadDecision {
            fixation,
            pan_target: self.scan_direction * limit,
            scanning: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Detection;
    use crate::geometry::Motion;
    use crate::pam::lps::LpsConfig;

    fn lps_with(seen: &[(ObjectId, u64)], now: u64) -> Lps {
        let mut lps = Lps::new(LpsConfig::default());
        lps.update(0, Motion::ZERO, &[], None);
        let mut order: Vec<_> = seen.to_vec();
        order.sort_by_key(|&(_, t)| t);
        for (o, t) in order {
            lps.update(
                t,
                Motion::ZERO,
                &[Detection {
                    object: o,
                    rho: 1000.0,
                    theta: 0.3,
                }],
                None,
            );
        }
        lps.update(now, Motion::ZERO, &[], None);
        lps
    }

    #[test]
    fn highest_need_wins() {
        let lps = lps_with(&[(ObjectId::Ball, 100), (ObjectId::Net1, 100)], 200);
        let cc = CameraControl::new(CameraControlConfig::default());
        let mut needs = Needs::default();
        needs.assert(ObjectId::Ball, 0.6);
        needs.assert(ObjectId::Net1, 0.8);
        assert_eq!(cc.choose(&needs, &lps), Some(ObjectId::Net1));
    }

    #[test]
    fn tie_goes_to_the_least_recently_seen() {
        let lps = lps_with(
            &[
                (ObjectId::Lm1, 500),
                (ObjectId::Lm2, 100),
                (ObjectId::Lm3, 300),
            ],
            600,
        );
        let cc = CameraControl::new(CameraControlConfig::default());
        let mut needs = Needs::default();
        for o in [ObjectId::Lm1, ObjectId::Lm2, ObjectId::Lm3] {
            needs.assert(o, 0.7);
        }
        assert_eq!(cc.choose(&needs, &lps), Some(ObjectId::Lm2));
        // A never-seen object is the least recently seen of all.
        needs.assert(ObjectId::Lm4, 0.7);
        assert_eq!(cc.choose(&needs, &lps), Some(ObjectId::Lm4));
    }

    #[test]
    fn no_need_means_no_fixation_and_a_scan() {
        let lps = lps_with(&[(ObjectId::Ball, 100)], 200);
        let mut cc = CameraControl::new(CameraControlConfig::default());
        let d = cc.decide(&Needs::default(), &lps, 0.0);
        assert_eq!(d.fixation, None);
        assert!(d.scanning);
    }

    #[test]
    fn head_turns_to_an_anchored_object_and_scans_for_a_lost_one() {
        let lps = lps_with(&[(ObjectId::Ball, 100)], 200);
        let mut cc = CameraControl::new(CameraControlConfig::default());
        let mut needs = Needs::default();
        needs.assert(ObjectId::Ball, 1.0);
        let d = cc.decide(&needs, &lps, 0.0);
        assert!(!d.scanning);
        assert!((d.pan_target - 0.3).abs() < 1e-9);
        let mut needs = Needs::default();
        needs.assert(ObjectId::Net2, 1.0); // never seen, nothing predicts it
        let d = cc.decide(&needs, &lps, 0.0);
        assert!(d.scanning);
        assert_eq!(d.fixation, Some(ObjectId::Net2));
    }
}
