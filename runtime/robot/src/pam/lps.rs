//! The Local Perceptual Space: one LPO per object, anchoring with a time
//! decay per object class, and the odometry transform of what is not
//! re-perceived.

use serde::{Deserialize, Serialize};

use crate::body::Detection;
use crate::geometry::{Motion, Point, Robot};
use crate::objects::{ObjectClass, ObjectId};
use crate::pam::lpo::{Lpo, LpoSource};

/// Anchoring decay: half-life per object class, ms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LpsConfig {
    pub half_life_ball_ms: f64,
    pub half_life_net_ms: f64,
    pub half_life_beacon_ms: f64,
    /// Below this anchoring a static object's odometry-carried estimate is
    /// replaced by the global map's prediction (when one is offered).
    pub predict_below: f64,
    /// Negative evidence: an object expected well inside the image (and in
    /// range) but not detected has its anchoring multiplied by this.
    pub miss_factor: f64,
    /// Ranges within which a missing detection counts, mm.
    pub view_range_ball: f64,
    pub view_range_static: f64,
    /// How far inside the image's edges an object must be expected, degrees.
    pub view_margin_deg: f64,
}

/// Where the camera looked this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraView {
    /// Head pan, radians.
    pub pan: f64,
    /// Half the horizontal field of view, radians.
    pub half_fov: f64,
}

impl Default for LpsConfig {
    fn default() -> Self {
        Self {
            half_life_ball_ms: 1000.0,
            half_life_net_ms: 4000.0,
            half_life_beacon_ms: 4000.0,
            predict_below: 0.2,
            miss_factor: 0.5,
            view_range_ball: 3000.0,
            view_range_static: 6000.0,
            view_margin_deg: 5.0,
        }
    }
}

impl LpsConfig {
    pub fn half_life_ms(&self, class: ObjectClass) -> f64 {
        match class {
            ObjectClass::Ball => self.half_life_ball_ms,
            ObjectClass::Net => self.half_life_net_ms,
            ObjectClass::Beacon => self.half_life_beacon_ms,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lps {
    pub config: LpsConfig,
    lpos: [Lpo; ObjectId::COUNT],
    /// Robot time of the last update, ms.
    now_ms: u64,
    started_ms: Option<u64>,
}

impl Lps {
    pub fn new(config: LpsConfig) -> Self {
        Self {
            config,
            lpos: ObjectId::ALL.map(Lpo::unknown),
            now_ms: 0,
            started_ms: None,
        }
    }

    pub fn get(&self, object: ObjectId) -> &Lpo {
        &self.lpos[object.index()]
    }

    pub fn iter(&self) -> impl Iterator<Item = &Lpo> {
        self.lpos.iter()
    }

    pub fn now_ms(&self) -> u64 {
        self.now_ms
    }

    pub fn started_ms(&self) -> u64 {
        self.started_ms.unwrap_or(self.now_ms)
    }

    pub fn age_ms(&self, object: ObjectId) -> u64 {
        self.get(object).age_ms(self.now_ms, self.started_ms())
    }

    /// One PAM step: anchor what was detected, carry the rest along by the
    /// inverse of this cycle's odometry and decay its anchoring — faster
    /// when the camera looked where it should have been (`view`) and did not
    /// see it.
    pub fn update(
        &mut self,
        time_ms: u64,
        odometry: Motion,
        detections: &[Detection],
        view: Option<CameraView>,
    ) {
        let started = *self.started_ms.get_or_insert(time_ms);
        let dt_ms = time_ms.saturating_sub(self.now_ms.max(started)) as f64;
        self.now_ms = time_ms;
        for lpo in &mut self.lpos {
            lpo.seen = false;
            if lpo.source == LpoSource::Unknown {
                continue;
            }
            lpo.position = odometry.transform_into_new_frame(lpo.position);
            let half_life = self.config.half_life_ms(lpo.object.class());
            lpo.anchoring *= 0.5_f64.powf(dt_ms / half_life);
            let detected = detections.iter().any(|d| d.object == lpo.object);
            if let Some(v) = view
                && lpo.source == LpoSource::Perceived
                && !detected
            {
                let range = if lpo.object.is_static() {
                    self.config.view_range_static
                } else {
                    self.config.view_range_ball
                };
                let inside = crate::geometry::normalize_angle(lpo.theta() - v.pan).abs()
                    < v.half_fov - self.config.view_margin_deg.to_radians();
                if inside && lpo.rho() < range {
                    lpo.anchoring *= self.config.miss_factor;
                }
            }
        }
        for det in detections {
            let lpo = &mut self.lpos[det.object.index()];
            lpo.position = det.position();
            lpo.anchoring = 1.0;
            lpo.seen = true;
            lpo.last_seen_ms = Some(time_ms);
            lpo.source = LpoSource::Perceived;
        }
    }

    /// Offer predictions (from the global map) for objects the LPS knows
    /// nothing or too little about. `predict` returns a robot-frame position.
    pub fn fill_predictions(&mut self, mut predict: impl FnMut(ObjectId) -> Option<Point<Robot>>) {
        let below = self.config.predict_below;
        for lpo in &mut self.lpos {
            let replace = match lpo.source {
                LpoSource::Unknown | LpoSource::Predicted => true,
                LpoSource::Perceived => lpo.object.is_static() && lpo.anchoring < below,
            };
            if !replace {
                continue;
            }
            match predict(lpo.object) {
                Some(p) if p.is_finite() => {
                    lpo.position = p;
                    lpo.source = LpoSource::Predicted;
                }
                _ if lpo.source == LpoSource::Predicted => {
                    // The prediction went away: nothing known any more.
                    let last_seen = lpo.last_seen_ms;
                    let anchoring = lpo.anchoring;
                    *lpo = Lpo::unknown(lpo.object);
                    lpo.last_seen_ms = last_seen;
                    lpo.anchoring = anchoring;
                }
                _ => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn det(object: ObjectId, x: f64, y: f64) -> Detection {
        let p = Point::<Robot>::new(x, y);
        Detection {
            object,
            rho: p.norm(),
            theta: p.bearing(),
        }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-6
    }

    #[test]
    fn anchoring_is_one_on_perception_and_decays_per_class() {
        let mut lps = Lps::new(LpsConfig::default());
        lps.update(
            0,
            Motion::ZERO,
            &[
                det(ObjectId::Ball, 1000.0, 0.0),
                det(ObjectId::Lm1, 0.0, 2000.0),
            ],
            None,
        );
        assert_eq!(lps.get(ObjectId::Ball).anchoring, 1.0);
        assert!(lps.get(ObjectId::Ball).seen);
        lps.update(1000, Motion::ZERO, &[], None);
        assert!(
            close(lps.get(ObjectId::Ball).anchoring, 0.5),
            "ball half-life 1 s"
        );
        assert!(
            close(lps.get(ObjectId::Lm1).anchoring, 0.5_f64.powf(0.25)),
            "beacon half-life 4 s"
        );
        assert!(!lps.get(ObjectId::Ball).seen);
        lps.update(2000, Motion::ZERO, &[], None);
        assert!(close(lps.get(ObjectId::Ball).anchoring, 0.25));
        assert_eq!(lps.age_ms(ObjectId::Ball), 2000);
        lps.update(2100, Motion::ZERO, &[det(ObjectId::Ball, 500.0, 0.0)], None);
        assert_eq!(lps.get(ObjectId::Ball).anchoring, 1.0);
        assert_eq!(lps.age_ms(ObjectId::Ball), 0);
    }

    #[test]
    fn pure_rotation_moves_an_unseen_object() {
        let mut lps = Lps::new(LpsConfig::default());
        lps.update(0, Motion::ZERO, &[det(ObjectId::Ball, 1000.0, 0.0)], None);
        // Turning left by 90°: the ball ends up on the right.
        lps.update(100, Motion::new(0.0, 0.0, FRAC_PI_2), &[], None);
        let p = lps.get(ObjectId::Ball).position;
        assert!(close(p.x, 0.0) && close(p.y, -1000.0), "{p:?}");
        assert!(close(lps.get(ObjectId::Ball).theta(), -FRAC_PI_2));
    }

    #[test]
    fn pure_translation_moves_an_unseen_object() {
        let mut lps = Lps::new(LpsConfig::default());
        lps.update(0, Motion::ZERO, &[det(ObjectId::Net1, 2000.0, 500.0)], None);
        lps.update(100, Motion::new(300.0, 100.0, 0.0), &[], None);
        let p = lps.get(ObjectId::Net1).position;
        assert!(close(p.x, 1700.0) && close(p.y, 400.0), "{p:?}");
    }

    #[test]
    fn rotation_and_translation_together() {
        let mut lps = Lps::new(LpsConfig::default());
        lps.update(
            0,
            Motion::ZERO,
            &[det(ObjectId::Ball, 1000.0, 1000.0)],
            None,
        );
        // Walk 1 m forward while turning left 90°: the ball (at (1000, 1000)
        // before) is now 1 m straight ahead... of where? The new origin is
        // (1000, 0) in the old frame facing +y, so the ball is 1 m ahead.
        lps.update(100, Motion::new(1000.0, 0.0, FRAC_PI_2), &[], None);
        let p = lps.get(ObjectId::Ball).position;
        assert!(close(p.x, 1000.0) && close(p.y, 0.0), "{p:?}");
    }

    #[test]
    fn never_seen_objects_are_behind_the_robot_and_never_nan() {
        let lps = Lps::new(LpsConfig::default());
        for lpo in lps.iter() {
            let v = lpo.view(0, 0);
            assert_eq!(v.anchoring, 0.0);
            assert!(close(v.theta, 180.0));
            assert!(v.rho.is_finite() && v.x.is_finite() && v.y.is_finite());
        }
    }

    #[test]
    fn an_object_not_seen_where_the_camera_looked_fades_fast() {
        let mut lps = Lps::new(LpsConfig::default());
        lps.update(0, Motion::ZERO, &[det(ObjectId::Ball, 1000.0, 0.0)], None);
        let looking = CameraView {
            pan: 0.0,
            half_fov: 28.5f64.to_radians(),
        };
        let away = CameraView {
            pan: 1.2,
            ..looking
        };
        let mut other = lps.clone();
        lps.update(100, Motion::ZERO, &[], Some(looking));
        other.update(100, Motion::ZERO, &[], Some(away));
        let decay = 0.5_f64.powf(0.1);
        assert!(
            close(lps.get(ObjectId::Ball).anchoring, 0.5 * decay),
            "missed where expected"
        );
        assert!(
            close(other.get(ObjectId::Ball).anchoring, decay),
            "out of view: normal decay"
        );
    }

    #[test]
    fn predictions_fill_unknown_and_faded_static_objects_but_not_the_seen_ball() {
        let mut lps = Lps::new(LpsConfig::default());
        lps.update(
            0,
            Motion::ZERO,
            &[
                det(ObjectId::Ball, 800.0, 0.0),
                det(ObjectId::Lm2, 100.0, 100.0),
            ],
            None,
        );
        lps.update(20_000, Motion::ZERO, &[], None);
        lps.fill_predictions(|_| Some(Point::new(5.0, 5.0)));
        assert_eq!(lps.get(ObjectId::Net1).source, LpoSource::Predicted);
        assert_eq!(
            lps.get(ObjectId::Lm2).source,
            LpoSource::Predicted,
            "faded beacon"
        );
        assert_eq!(lps.get(ObjectId::Ball).source, LpoSource::Perceived);
        assert_eq!(lps.get(ObjectId::Ball).position, Point::new(800.0, 0.0));
    }
}
