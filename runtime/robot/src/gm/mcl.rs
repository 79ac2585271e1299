//! Self-localisation with a Monte Carlo filter over the field: odometry
//! prediction, landmark and net observations (range and bearing), augmented
//! resampling with sensor resetting for kidnapping.

use serde::{Deserialize, Serialize};

use crate::body::Detection;
use crate::field::FieldConfig;
use crate::geometry::{Motion, Point, Pose, normalize_angle};
use crate::objects::ObjectId;
use crate::rng::Rng;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MclConfig {
    /// Particles while the robot is unsure where it is, and while it is
    /// well localised (quality above `confident`): adaptive sample size,
    /// as in KLD sampling, with the cost of the filter halved most of the
    /// time and the full cloud back as soon as the belief weakens.
    pub particles: usize,
    pub particles_confident: usize,
    pub confident: f64,
    /// Motion noise: relative sd of translation and rotation, plus absolute
    /// sd per cycle (mm, degrees).
    pub trans_sd_rel: f64,
    pub rot_sd_rel: f64,
    pub trans_sd_abs: f64,
    pub rot_sd_abs_deg: f64,
    /// Observation model: range sd = base + rel * rho + quad * rho²; bearing sd.
    pub rho_sd_base: f64,
    pub rho_sd_rel: f64,
    pub rho_sd_quad: f64,
    pub bearing_sd_deg: f64,
    /// Floor of an observation's likelihood (robustness to outliers).
    pub likelihood_floor: f64,
    /// Averaging rates of the long- and short-term observation likelihood
    /// (augmented MCL): random particles are injected when the short-term
    /// one falls below the long-term one.
    pub alpha_slow: f64,
    pub alpha_fast: f64,
    /// Particles within this distance (mm) of the estimate form the cluster.
    pub cluster_radius: f64,
    /// Share of resampled particles moved onto an observation's ring.
    pub local_reset: f64,
    /// The robot's body radius, mm: its centre stays this far inside the
    /// wall around the carpet.
    pub body_radius: f64,
}

impl Default for MclConfig {
    fn default() -> Self {
        Self {
            particles: 600,
            particles_confident: 300,
            confident: 0.6,
            trans_sd_rel: 0.12,
            rot_sd_rel: 0.12,
            trans_sd_abs: 6.0,
            rot_sd_abs_deg: 0.8,
            rho_sd_base: 30.0,
            rho_sd_rel: 0.06,
            rho_sd_quad: 2.0e-5,
            bearing_sd_deg: 4.0,
            likelihood_floor: 0.02,
            alpha_slow: 0.01,
            alpha_fast: 0.2,
            cluster_radius: 500.0,
            local_reset: 0.05,
            body_radius: 110.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Particle {
    pose: Pose,
    weight: f64,
    /// `pose.theta.sin_cos()`, kept with the pose: the motion, the
    /// observation and the estimate all need it every cycle.
    heading: (f64, f64),
}

impl Particle {
    fn new(pose: Pose, weight: f64) -> Self {
        Self {
            pose,
            weight,
            heading: pose.theta.sin_cos(),
        }
    }
}

/// The filter's summary: estimate, standard deviations, quality.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseEstimate {
    pub pose: Pose,
    /// Standard deviations: mm, mm, radians.
    pub sx: f64,
    pub sy: f64,
    pub stheta: f64,
    /// In [0, 1]: share of the belief in the estimate's cluster, lowered by
    /// its spread.
    pub quality: f64,
}

pub struct Mcl {
    pub config: MclConfig,
    field: FieldConfig,
    particles: Vec<Particle>,
    rng: Rng,
    w_slow: f64,
    w_fast: f64,
    estimate: PoseEstimate,
}

impl Mcl {
    pub fn new(config: MclConfig, field: FieldConfig, seed: u64) -> Self {
        let mut mcl = Self {
            config,
            field,
            particles: Vec::new(),
            rng: Rng::fork(seed, "mcl"),
            w_slow: 0.0,
            w_fast: 0.0,
            estimate: PoseEstimate {
                pose: Pose::default(),
                sx: 0.0,
                sy: 0.0,
                stheta: 0.0,
                quality: 0.0,
            },
        };
        mcl.spread_uniformly();
        mcl
    }

    pub fn estimate(&self) -> PoseEstimate {
        self.estimate
    }

    /// Forget everything: particles uniformly over the field.
    pub fn spread_uniformly(&mut self) {
        let n = self.config.particles.max(1);
        self.particles = (0..n)
            .map(|_| Particle::new(self.random_pose(), 1.0 / n as f64))
            .collect();
        self.refresh_estimate();
    }

    /// Believe the robot is about `pose`, with these spreads (mm, mm,
    /// rad): particles drawn around it (a robot started at a recorded
    /// moment keeps what it knew of its pose then).
    pub fn seed_around(&mut self, pose: Pose, sx: f64, sy: f64, stheta: f64) {
        self.seed_among(&[pose], sx, sy, stheta);
    }

    /// Believe the robot is about one of `poses`, each as likely (a
    /// penalised robot comes back at one of two spots): particles drawn
    /// around them in turn. Nothing changes when `poses` is empty.
    pub fn seed_among(&mut self, poses: &[Pose], sx: f64, sy: f64, stheta: f64) {
        if poses.is_empty() {
            return;
        }
        let n = self.config.particles.max(1);
        let clamp = |sd: f64, lo: f64| if sd.is_finite() { sd.max(lo) } else { lo };
        let (sx, sy, st) = (clamp(sx, 20.0), clamp(sy, 20.0), clamp(stheta, 0.05));
        self.particles = (0..n)
            .map(|i| {
                let pose = poses[i % poses.len()];
                Particle::new(
                    Pose::new(
                        self.rng.normal(pose.x, sx),
                        self.rng.normal(pose.y, sy),
                        self.rng.normal(pose.theta, st),
                    ),
                    1.0 / n as f64,
                )
            })
            .collect();
        // The likelihood averages belong to the belief just replaced: kept,
        // a drop against them would scatter the new cloud at once.
        self.w_slow = 0.0;
        self.w_fast = 0.0;
        self.refresh_estimate();
    }

    fn random_pose(&mut self) -> Pose {
        let (hx, hy) = (self.field.half_length(), self.field.half_width());
        Pose::new(
            self.rng.uniform(-hx, hx),
            self.rng.uniform(-hy, hy),
            self.rng
                .uniform(-std::f64::consts::PI, std::f64::consts::PI),
        )
    }

    /// How far from the centre the robot's centre can be: the wall around
    /// the carpet less the body's radius.
    pub fn reachable(&self) -> (f64, f64) {
        let r = self.config.body_radius;
        (self.field.boundary_x() - r, self.field.boundary_y() - r)
    }

    fn rho_sd(&self, rho: f64) -> f64 {
        let c = &self.config;
        c.rho_sd_base + c.rho_sd_rel * rho + c.rho_sd_quad * rho * rho
    }

    /// Move every particle by the odometry, with noise.
    pub fn predict(&mut self, odometry: Motion) {
        let c = self.config;
        let (wx, wy) = self.reachable();
        let dist = odometry.dx.hypot(odometry.dy);
        let moving = dist > 1e-6 || odometry.dtheta.abs() > 1e-9;
        for p in &mut self.particles {
            let noisy = if moving {
                Motion::new(
                    odometry.dx
                        + self
                            .rng
                            .normal(0.0, c.trans_sd_rel * odometry.dx.abs() + c.trans_sd_abs),
                    odometry.dy
                        + self
                            .rng
                            .normal(0.0, c.trans_sd_rel * odometry.dy.abs() + c.trans_sd_abs),
                    odometry.dtheta
                        + self.rng.normal(
                            0.0,
                            c.rot_sd_rel * odometry.dtheta.abs()
                                + c.rot_sd_abs_deg.to_radians()
                                + 0.02 * dist / 1000.0,
                        ),
                )
            } else {
                // Standing still: a little jitter keeps the cloud alive.
                Motion::new(
                    self.rng.normal(0.0, c.trans_sd_abs / 2.0),
                    self.rng.normal(0.0, c.trans_sd_abs / 2.0),
                    self.rng.normal(0.0, c.rot_sd_abs_deg.to_radians() / 4.0),
                )
            };
            p.pose = p.pose.compose_turned(noisy, p.heading);
            p.heading = p.pose.theta.sin_cos();
            // The carpet ends at a wall: a robot pushing against it stays
            // there whatever its legs report.
            p.pose.x = p.pose.x.clamp(-wx, wx);
            p.pose.y = p.pose.y.clamp(-wy, wy);
        }
    }

    /// Weight the particles by the landmark observations of this cycle,
    /// resample, and refresh the estimate.
    pub fn observe(&mut self, detections: &[Detection]) {
        let marks: Vec<(Detection, Point<crate::geometry::Field>)> = detections
            .iter()
            .filter_map(|d| self.field.landmark_position(d.object).map(|at| (*d, at)))
            .collect();
        if marks.is_empty() {
            self.refresh_estimate();
            return;
        }
        let bearing_sd = self.config.bearing_sd_deg.to_radians();
        let floor = self.config.likelihood_floor;
        let (bx, by) = (self.field.boundary_x(), self.field.boundary_y());
        let sds: Vec<f64> = marks.iter().map(|(d, _)| self.rho_sd(d.rho)).collect();
        let mut weighted_likelihood = 0.0;
        let mut total = 0.0;
        // The observed bearings as unit vectors, once.
        let seen_dirs: Vec<(f64, f64)> = marks.iter().map(|(d, _)| d.theta.sin_cos()).collect();
        let inv_var_b = 1.0 / (bearing_sd * bearing_sd);
        for p in &mut self.particles {
            let mut l = 1.0;
            // The hot loop: one sin/cos per particle, no atan2: the bearing
            // error enters as the chord 2(1 − cos Δ), which is Δ² for the
            // small errors that matter and grows monotonically to 4.
            let (s, c) = p.heading;
            for (((det, at), sd), (ds, dc)) in marks.iter().zip(&sds).zip(&seen_dirs) {
                let (dx, dy) = (at.x - p.pose.x, at.y - p.pose.y);
                let (rx, ry) = (c * dx + s * dy, -s * dx + c * dy);
                let r = (rx * rx + ry * ry).sqrt().max(1e-9);
                let dr = (r - det.rho) / sd;
                let cos_delta = (rx * dc + ry * ds) / r;
                let db2 = 2.0 * (1.0 - cos_delta) * inv_var_b;
                l *= floor + (1.0 - floor) * (-0.5 * (dr * dr + db2)).exp();
            }
            if p.pose.x.abs() > bx || p.pose.y.abs() > by {
                l *= 1e-3;
            }
            weighted_likelihood += p.weight * l;
            p.weight *= l;
            total += p.weight;
        }
        // Average likelihood per observation, for the augmented-MCL rates.
        let w_avg = weighted_likelihood.powf(1.0 / marks.len() as f64);
        if self.w_slow == 0.0 {
            self.w_slow = w_avg;
            self.w_fast = w_avg;
        } else {
            self.w_slow += self.config.alpha_slow * (w_avg - self.w_slow);
            self.w_fast += self.config.alpha_fast * (w_avg - self.w_fast);
        }
        if total <= 0.0 || !total.is_finite() {
            self.spread_uniformly();
            return;
        }
        for p in &mut self.particles {
            p.weight /= total;
        }
        let n_eff = 1.0
            / self
                .particles
                .iter()
                .map(|p| p.weight * p.weight)
                .sum::<f64>();
        if n_eff < 0.5 * self.particles.len() as f64 || self.w_fast < self.w_slow * 0.9 {
            self.resample(&marks);
        }
        self.refresh_estimate();
    }

    /// Low-variance resampling; a share of the particles (when the recent
    /// likelihood dropped) is replaced by poses consistent with one of this
    /// cycle's observations (sensor resetting).
    fn resample(&mut self, marks: &[(Detection, Point<crate::geometry::Field>)]) {
        let n_old = self.particles.len();
        let n = if self.estimate.quality > self.config.confident {
            self.config
                .particles_confident
                .clamp(1, self.config.particles.max(1))
        } else {
            self.config.particles.max(1)
        };
        let inject = if self.w_slow > 0.0 {
            (1.0 - self.w_fast / self.w_slow).clamp(0.0, 0.5)
        } else {
            0.0
        };
        let step = 1.0 / n as f64;
        let mut u = self.rng.uniform(0.0, step);
        let mut c = self.particles[0].weight;
        let mut i = 0;
        let mut next = Vec::with_capacity(n);
        for _ in 0..n {
            if self.rng.chance(inject) {
                let (det, at) = marks[self.rng.index(marks.len())];
                next.push(Particle::new(self.pose_from_observation(det, at), step));
                continue;
            }
            while u > c && i + 1 < n_old {
                i += 1;
                c += self.particles[i].weight;
            }
            u += step;
            let mut p = self.particles[i];
            p.weight = step;
            if self.rng.chance(self.config.local_reset) {
                let (det, at) = marks[self.rng.index(marks.len())];
                p = Particle::new(self.pose_corrected_by(p.pose, det, at), step);
            }
            next.push(p);
        }
        self.particles = next;
    }

    /// `pose` moved onto the ring of poses from which `det` sees the
    /// landmark at `at` (the nearest such pose, with observation noise):
    /// a local proposal that keeps the cloud from settling next to the truth.
    fn pose_corrected_by(
        &mut self,
        pose: Pose,
        det: Detection,
        at: Point<crate::geometry::Field>,
    ) -> Pose {
        let away = pose.position() - at;
        let d = away.norm();
        if d < 1.0 {
            return pose;
        }
        let rho = self.rng.normal(det.rho, self.rho_sd(det.rho)).max(50.0);
        let pos = at + away.scale(rho / d);
        let towards = (at - pos).bearing();
        let theta = towards - det.theta
            + self
                .rng
                .normal(0.0, self.config.bearing_sd_deg.to_radians());
        Pose::new(pos.x, pos.y, normalize_angle(theta))
    }

    /// A random pose from which `det` would see the landmark at `at`.
    fn pose_from_observation(&mut self, det: Detection, at: Point<crate::geometry::Field>) -> Pose {
        let rho = self.rng.normal(det.rho, self.rho_sd(det.rho)).max(50.0);
        let alpha = self
            .rng
            .uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let pos = at + crate::geometry::Vector::from_polar(rho, alpha);
        let towards = (at - pos).bearing();
        let theta = towards - det.theta
            + self
                .rng
                .normal(0.0, self.config.bearing_sd_deg.to_radians());
        Pose::new(pos.x, pos.y, normalize_angle(theta))
    }

    fn refresh_estimate(&mut self) {
        // The means below are circular: headings as unit vectors.
        let mean_of = |near: &mut dyn FnMut(usize) -> bool| {
            let (mut w, mut x, mut y, mut s, mut c) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for (i, p) in self.particles.iter().enumerate() {
                if !near(i) {
                    continue;
                }
                w += p.weight;
                x += p.weight * p.pose.x;
                y += p.weight * p.pose.y;
                s += p.weight * p.heading.0;
                c += p.weight * p.heading.1;
            }
            if w <= 0.0 {
                return None;
            }
            Some(Pose::new(x / w, y / w, s.atan2(c)))
        };
        let Some(mut mean) = mean_of(&mut |_| true) else {
            return;
        };
        let r2 = self.config.cluster_radius * self.config.cluster_radius;
        let close = |p: &Particle, m: Pose| {
            let (dx, dy) = (p.pose.x - m.x, p.pose.y - m.y);
            dx * dx + dy * dy < r2
        };
        // Mean shift towards the densest cluster.
        let mut centre: Option<Pose> = None;
        for _ in 0..4 {
            let m = mean;
            let any = self.particles.iter().any(|p| close(p, m));
            if !any {
                // The mean fell between clusters: restart at the heaviest particle.
                let best = self
                    .particles
                    .iter()
                    .max_by(|a, b| a.weight.total_cmp(&b.weight));
                if let Some(b) = best {
                    mean = b.pose;
                }
                continue;
            }
            let particles = &self.particles;
            if let Some(next) = mean_of(&mut |i| close(&particles[i], m)) {
                mean = next;
            }
            centre = Some(m);
        }
        let in_cluster = |p: &Particle| centre.is_none_or(|m| close(p, m));
        // One pass: the spread of the cluster, and (reported below) that of
        // the whole belief around the estimate, so a split belief shows as
        // large uncertainty.
        let (mut w, mut vx, mut vy, mut vt) = (0.0, 0.0, 0.0, 0.0);
        let (mut total, mut ax, mut ay, mut at) = (-0.0, 0.0, 0.0, 0.0);
        for p in &self.particles {
            let ex = p.weight * (p.pose.x - mean.x).powi(2);
            let ey = p.weight * (p.pose.y - mean.y).powi(2);
            let et = p.weight * normalize_angle(p.pose.theta - mean.theta).powi(2);
            if in_cluster(p) {
                w += p.weight;
                vx += ex;
                vy += ey;
                vt += et;
            }
            total += p.weight;
            ax += ex;
            ay += ey;
            at += et;
        }
        let cluster_spread = if w > 0.0 {
            ((vx + vy) / w).sqrt()
        } else {
            f64::INFINITY
        };
        let cluster_st = if w > 0.0 {
            (vt / w).sqrt()
        } else {
            std::f64::consts::PI
        };
        let (sx, sy, st) = if total > 0.0 {
            (
                (ax / total).sqrt(),
                (ay / total).sqrt(),
                (at / total).sqrt(),
            )
        } else {
            (
                f64::from(u16::MAX),
                f64::from(u16::MAX),
                std::f64::consts::PI,
            )
        };
        let share = if total > 0.0 { w / total } else { 0.0 };
        let quality = share
            / (1.0 + (cluster_spread / 250.0).powi(2))
            / (1.0 + (cluster_st.to_degrees() / 15.0).powi(2));
        self.estimate = PoseEstimate {
            pose: mean,
            sx,
            sy,
            stheta: st,
            quality: quality.clamp(0.0, 1.0),
        };
    }

    /// Particle poses, for drawing.
    pub fn particle_poses(&self) -> impl Iterator<Item = Pose> + '_ {
        self.particles.iter().map(|p| p.pose)
    }
}

/// Is `object` one the filter uses?
pub fn is_landmark(object: ObjectId) -> bool {
    object.is_static()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::camera::CameraConfig;

    /// A default field, camera and filter, and the camera's noise, for `seed`.
    fn rig(seed: u64) -> (FieldConfig, CameraConfig, Rng, Mcl) {
        let field = FieldConfig::default();
        let mcl = Mcl::new(MclConfig::default(), field.clone(), seed);
        (field, CameraConfig::default(), Rng::new(seed), mcl)
    }

    /// The landmarks and where they stand, for the camera.
    fn landmarks(field: &FieldConfig) -> Vec<(ObjectId, Point<crate::geometry::Field>)> {
        ObjectId::LANDMARKS
            .iter()
            .map(|&o| (o, field.landmark_position(o).unwrap()))
            .collect()
    }

    type Landmarks = Vec<(ObjectId, Point<crate::geometry::Field>)>;

    /// A filter that has watched 100 cycles of a robot turning on the spot
    /// at (1000, −500), 12° a cycle: the camera, its noise, the filter,
    /// the landmarks and the robot's pose now.
    fn settled(seed: u64) -> (CameraConfig, Rng, Mcl, Landmarks, Pose) {
        let (field, cam, mut rng, mut mcl) = rig(seed);
        let objects = landmarks(&field);
        let turn = Motion::new(0.0, 0.0, 12f64.to_radians());
        let mut pose = Pose::new(1000.0, -500.0, 0.0);
        for _ in 0..100 {
            pose = pose.compose(turn);
            mcl.predict(turn);
            mcl.observe(&cam.detect(&mut rng, pose, 0.0, &objects));
        }
        (cam, rng, mcl, objects, pose)
    }

    /// Feed the filter perfect odometry and simulated observations from a
    /// robot turning on the spot at `truth`.
    fn localise(truth: Pose, cycles: usize, seed: u64) -> PoseEstimate {
        let (field, cam, mut rng, mut mcl) = rig(seed);
        let mut pose = truth;
        let turn = Motion::new(0.0, 0.0, 12f64.to_radians());
        for _ in 0..cycles {
            pose = pose.compose(turn);
            mcl.predict(turn);
            let objects = landmarks(&field);
            let dets = cam.detect(&mut rng, pose, 0.0, &objects);
            mcl.observe(&dets);
        }
        let mut e = mcl.estimate();
        e.pose = Pose::new(
            e.pose.x - pose.x,
            e.pose.y - pose.y,
            normalize_angle(e.pose.theta - pose.theta),
        );
        e
    }

    #[test]
    fn converges_from_a_uniform_start() {
        for seed in 1..=10 {
            let err = localise(Pose::new(-1200.0, 600.0, 0.4), 120, seed);
            let dist = err.pose.x.hypot(err.pose.y);
            assert!(dist < 150.0, "seed {seed}: error {dist} mm");
            assert!(
                err.pose.theta.abs() < 8f64.to_radians(),
                "seed {seed}: {}",
                err.pose.theta
            );
            assert!(err.quality > 0.5, "seed {seed}: quality {}", err.quality);
        }
    }

    /// Every particle's kept heading is the sine and cosine of its pose's
    /// heading, through motion, observation, resampling (with sensor
    /// resetting), a uniform spread and a re-seed.
    #[test]
    fn every_particle_keeps_the_sine_and_cosine_of_its_heading() {
        let (field, cam, mut rng, mut mcl) = rig(3);
        let check = |mcl: &Mcl, when: &str| {
            for p in &mcl.particles {
                assert_eq!(p.heading, p.pose.theta.sin_cos(), "{when}: {p:?}");
            }
        };
        check(&mcl, "spread");
        let mut pose = Pose::new(800.0, -400.0, 2.0);
        let step = Motion::new(30.0, 5.0, 7f64.to_radians());
        let objects = landmarks(&field);
        for k in 0..60 {
            pose = pose.compose(step);
            mcl.predict(step);
            check(&mcl, "after the motion");
            // A kidnap halfway: the observations disagree, and resampling
            // puts particles on the observations' rings.
            let seen = if k < 30 {
                pose
            } else {
                Pose::new(-pose.x, pose.y, 0.3)
            };
            mcl.observe(&cam.detect(&mut rng, seen, 0.0, &objects));
            check(&mcl, "after the observation");
        }
        mcl.seed_among(&[pose, Pose::new(0.0, 0.0, -1.0)], 100.0, 100.0, 0.2);
        check(&mcl, "re-seeded");
    }

    /// A robot put back by hand (`seed_among`) starts a new belief: the
    /// likelihoods its old belief earned (falling, while it was carried
    /// off) must not make the first sightings look like a kidnap and
    /// scatter the new cloud on the landmarks' rings.
    #[test]
    fn a_re_seeded_cloud_is_not_scattered_by_the_old_belief() {
        for seed in 1..=10 {
            let (cam, mut rng, mut mcl, objects, _) = settled(seed);
            // Carried off the field: what it sees there fits its belief
            // badly, so the recent likelihood falls well below the long one.
            let off = Pose::new(-150.0, -2300.0, std::f64::consts::FRAC_PI_2);
            for _ in 0..10 {
                mcl.predict(Motion::ZERO);
                mcl.observe(&cam.detect(&mut rng, off, 0.0, &objects));
            }
            let half_pi = std::f64::consts::FRAC_PI_2;
            let spots = [
                Pose::new(-150.0, -1750.0, half_pi),
                Pose::new(-150.0, 1750.0, -half_pi),
            ];
            mcl.seed_among(&spots, 150.0, 150.0, 0.25);
            for _ in 0..3 {
                mcl.predict(Motion::ZERO);
                mcl.observe(&cam.detect(&mut rng, spots[0], 0.0, &objects));
            }
            let far = mcl
                .particles
                .iter()
                .filter(|p| {
                    spots
                        .iter()
                        .all(|s| p.pose.position().distance(s.position()) > 1000.0)
                })
                .count();
            // Local resets on a far landmark's wide ring leave a few; a
            // reset against the old likelihoods moves up to half the cloud.
            let n = mcl.particles.len();
            assert!(
                far * 100 <= 3 * n,
                "seed {seed}: {far} of {n} particles scattered"
            );
        }
    }

    #[test]
    fn quality_is_low_before_any_observation() {
        let mcl = Mcl::new(MclConfig::default(), FieldConfig::default(), 1);
        assert!(mcl.estimate().quality < 0.05, "{}", mcl.estimate().quality);
        assert!(mcl.estimate().sx > 1000.0);
    }

    #[test]
    fn recovers_after_being_kidnapped() {
        let (cam, mut rng, mut mcl, objects, _) = settled(4);
        let turn = Motion::new(0.0, 0.0, 12f64.to_radians());
        // Carried to the other half without odometry.
        let mut pose = Pose::new(-1500.0, 800.0, 2.0);
        for _ in 0..250 {
            pose = pose.compose(turn);
            mcl.predict(turn);
            mcl.observe(&cam.detect(&mut rng, pose, 0.0, &objects));
        }
        let e = mcl.estimate();
        let dist = (e.pose.x - pose.x).hypot(e.pose.y - pose.y);
        assert!(dist < 300.0, "error after kidnap {dist} mm");
    }
}
