//! The simulated pan-only camera: field of view around the head pan,
//! range per object class, distance-dependent noise and missed detections.

use serde::{Deserialize, Serialize};

use tc_base::body::Detection;
use tc_base::geometry::{Point, Pose, normalize_angle};
use tc_base::objects::{ObjectClass, ObjectId};
use tc_base::rng::Rng;

/// Camera and head parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CameraConfig {
    /// Horizontal field of view, degrees.
    pub fov_deg: f64,
    /// The head pans within ±this, degrees.
    pub pan_limit_deg: f64,
    /// Maximum pan speed, deg/s.
    pub pan_speed_deg: f64,
    /// Detection range per class, mm.
    pub range_ball: f64,
    pub range_net: f64,
    pub range_beacon: f64,
    /// Distance noise sd = `rho_sd_base + rho_sd_rel * d + rho_sd_quad * d²` (mm).
    pub rho_sd_base: f64,
    pub rho_sd_rel: f64,
    pub rho_sd_quad: f64,
    /// Bearing noise sd = `theta_sd_base + theta_sd_per_m * d/1000`, degrees.
    pub theta_sd_base_deg: f64,
    pub theta_sd_per_m_deg: f64,
    /// Miss probability = `miss_base + miss_far * (d / range)²`.
    pub miss_base: f64,
    pub miss_far: f64,
}

impl Default for CameraConfig {
    fn default() -> Self {
        Self {
            fov_deg: 57.0,
            pan_limit_deg: 90.0,
            pan_speed_deg: 300.0,
            range_ball: 3500.0,
            range_net: 6500.0,
            range_beacon: 6500.0,
            rho_sd_base: 10.0,
            rho_sd_rel: 0.04,
            rho_sd_quad: 1.5e-5,
            theta_sd_base_deg: 1.0,
            theta_sd_per_m_deg: 0.5,
            miss_base: 0.05,
            miss_far: 0.25,
        }
    }
}

impl CameraConfig {
    pub fn range(&self, class: ObjectClass) -> f64 {
        match class {
            ObjectClass::Ball => self.range_ball,
            ObjectClass::Net => self.range_net,
            ObjectClass::Beacon => self.range_beacon,
        }
    }

    pub fn pan_limit(&self) -> f64 {
        self.pan_limit_deg.to_radians()
    }

    /// Is a bearing (robot frame, radians) inside the image at this pan?
    pub fn in_view(&self, bearing: f64, pan: f64) -> bool {
        normalize_angle(bearing - pan).abs() <= self.fov_deg.to_radians() / 2.0
    }

    /// One camera frame: what the robot at `pose` with head at `pan` sees
    /// of the objects at the given field positions.
    pub fn detect<F>(
        &self,
        rng: &mut Rng,
        pose: Pose<F>,
        pan: f64,
        objects: &[(ObjectId, Point<F>)],
    ) -> Vec<Detection> {
        let mut out = Vec::new();
        for &(object, at) in objects {
            let rel = pose.to_robot(at);
            let d = rel.norm();
            let bearing = rel.bearing();
            let range = self.range(object.class());
            if d > range || !self.in_view(bearing, pan) {
                continue;
            }
            let p_miss = self.miss_base + self.miss_far * (d / range).powi(2);
            if rng.chance(p_miss) {
                continue;
            }
            let rho_sd = self.rho_sd_base + self.rho_sd_rel * d + self.rho_sd_quad * d * d;
            let theta_sd =
                (self.theta_sd_base_deg + self.theta_sd_per_m_deg * d / 1000.0).to_radians();
            out.push(Detection {
                object,
                rho: rng.normal(d, rho_sd).max(1.0),
                theta: normalize_angle(rng.normal(bearing, theta_sd)),
            });
        }
        out
    }
}

/// The pan joint: moves towards its target at a limited speed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Head {
    pub pan: f64,
    pub target: f64,
}

impl Head {
    pub fn step(&mut self, config: &CameraConfig, dt: f64) {
        let limit = config.pan_limit();
        let target = self.target.clamp(-limit, limit);
        let max_step = config.pan_speed_deg.to_radians() * dt;
        self.pan += (target - self.pan).clamp(-max_step, max_step);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sees_only_inside_the_field_of_view_and_range() {
        let cam = CameraConfig {
            miss_base: 0.0,
            miss_far: 0.0,
            ..CameraConfig::default()
        };
        let mut rng = Rng::new(3);
        let pose = Pose::new(0.0, 0.0, 0.0);
        let objects = [
            (ObjectId::Ball, Point::new(1000.0, 0.0)), // ahead
            (ObjectId::Net1, Point::new(0.0, 2000.0)), // 90° left
            (ObjectId::Lm1, Point::new(9000.0, 0.0)),  // out of range
        ];
        let ahead = cam.detect(&mut rng, pose, 0.0, &objects);
        assert_eq!(ahead.len(), 1);
        assert_eq!(ahead[0].object, ObjectId::Ball);
        let left = cam.detect(&mut rng, pose, 90f64.to_radians(), &objects);
        assert_eq!(
            left.iter().map(|d| d.object).collect::<Vec<_>>(),
            vec![ObjectId::Net1]
        );
    }

    #[test]
    fn noise_grows_with_distance_and_far_objects_are_missed_more() {
        let cam = CameraConfig::default();
        let mut rng = Rng::new(11);
        let pose = Pose::new(0.0, 0.0, 0.0);
        let spread = |d: f64, rng: &mut Rng| {
            let mut errs = Vec::new();
            let mut seen = 0;
            for _ in 0..2000 {
                let det = cam.detect(rng, pose, 0.0, &[(ObjectId::Net1, Point::new(d, 0.0))]);
                if let Some(x) = det.first() {
                    seen += 1;
                    errs.push((x.rho - d).abs());
                }
            }
            (errs.iter().sum::<f64>() / errs.len() as f64, seen)
        };
        let (near_err, near_seen) = spread(500.0, &mut rng);
        let (far_err, far_seen) = spread(5000.0, &mut rng);
        assert!(far_err > 5.0 * near_err, "near {near_err} far {far_err}");
        assert!(far_seen < near_seen, "near {near_seen} far {far_seen}");
        assert!(near_seen > 1800);
    }

    #[test]
    fn head_pans_at_limited_speed_within_limits() {
        let cam = CameraConfig::default();
        let mut head = Head {
            pan: 0.0,
            target: 3.0,
        };
        head.step(&cam, 0.1);
        assert!((head.pan - 30f64.to_radians()).abs() < 1e-9);
        for _ in 0..100 {
            head.step(&cam, 0.1);
        }
        assert!((head.pan - cam.pan_limit()).abs() < 1e-9);
    }
}
