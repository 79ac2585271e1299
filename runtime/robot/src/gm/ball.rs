//! Ball velocity from the recent perceptions of the ball, compensated for
//! the robot's own motion: every stored perception is carried into the
//! current robot frame by odometry, and a least-squares line through them
//! gives the ball's velocity over ground.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::geometry::{Motion, Point, Robot, Vector};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BallVelocityConfig {
    /// Perceptions older than this are forgotten, ms.
    pub window_ms: u64,
    /// At least this many perceptions spanning at least `min_span_ms`.
    pub min_samples: usize,
    pub min_span_ms: u64,
    /// A perception this far (mm) from the fitted track restarts the track
    /// (a kick, a collision).
    pub jump: f64,
}

impl Default for BallVelocityConfig {
    fn default() -> Self {
        Self {
            window_ms: 800,
            min_samples: 4,
            min_span_ms: 300,
            jump: 600.0,
        }
    }
}

#[derive(Debug, Clone, Default)]
pub struct BallVelocity {
    pub config: BallVelocityConfig,
    samples: VecDeque<(u64, Point<Robot>)>,
    velocity: Vector<Robot>,
}

impl BallVelocity {
    pub fn new(config: BallVelocityConfig) -> Self {
        Self {
            config,
            samples: VecDeque::new(),
            velocity: Vector::default(),
        }
    }

    /// Velocity over ground in the current robot frame, mm/s.
    pub fn velocity(&self) -> Vector<Robot> {
        self.velocity
    }

    /// One cycle: carry stored perceptions by the odometry, add the new one.
    pub fn update(&mut self, time_ms: u64, odometry: Motion, seen: Option<Point<Robot>>) {
        for (_, p) in &mut self.samples {
            *p = odometry.transform_into_new_frame(*p);
        }
        while let Some(&(t, _)) = self.samples.front() {
            if time_ms.saturating_sub(t) > self.config.window_ms {
                self.samples.pop_front();
            } else {
                break;
            }
        }
        if let Some(p) = seen {
            if let Some(predicted) = self.predict(time_ms)
                && predicted.distance(p) > self.config.jump
            {
                self.samples.clear();
            }
            self.samples.push_back((time_ms, p));
        }
        self.velocity = self.fit().unwrap_or_default();
    }

    fn predict(&self, time_ms: u64) -> Option<Point<Robot>> {
        let &(t, p) = self.samples.back()?;
        let dt = time_ms.saturating_sub(t) as f64 / 1000.0;
        Some(p + self.velocity.scale(dt))
    }

    fn fit(&self) -> Option<Vector<Robot>> {
        let n = self.samples.len();
        let (first, last) = (self.samples.front()?.0, self.samples.back()?.0);
        if n < self.config.min_samples || last - first < self.config.min_span_ms {
            return None;
        }
        let t_mean = self.samples.iter().map(|&(t, _)| t as f64).sum::<f64>() / n as f64;
        let (mut stt, mut stx, mut sty) = (0.0, 0.0, 0.0);
        let x_mean = self.samples.iter().map(|(_, p)| p.x).sum::<f64>() / n as f64;
        let y_mean = self.samples.iter().map(|(_, p)| p.y).sum::<f64>() / n as f64;
        for &(t, p) in &self.samples {
            let dt = (t as f64 - t_mean) / 1000.0;
            stt += dt * dt;
            stx += dt * (p.x - x_mean);
            sty += dt * (p.y - y_mean);
        }
        (stt > 0.0).then(|| Vector::new(stx / stt, sty / stt))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rolling_ball_seen_by_a_turning_robot() {
        // Ball rolling at 500 mm/s along the robot's initial x axis, while
        // the robot turns 5° per cycle: the estimate must be the ground
        // velocity expressed in the current robot frame.
        let mut bv = BallVelocity::new(BallVelocityConfig::default());
        let turn = 5f64.to_radians();
        let mut heading: f64 = 0.0;
        for k in 0..10 {
            let t = k * 100;
            let ball_world = Point::<Robot>::new(1000.0 + 0.5 * t as f64, 0.0);
            let odo = if k == 0 {
                Motion::ZERO
            } else {
                Motion::new(0.0, 0.0, turn)
            };
            if k > 0 {
                heading += turn;
            }
            let seen = ball_world.rotate(-heading);
            bv.update(t, odo, Some(seen));
        }
        let v = bv.velocity().rotate(heading);
        assert!((v.x - 500.0).abs() < 1.0 && v.y.abs() < 1.0, "{v:?}");
    }

    #[test]
    fn a_still_ball_has_no_velocity_and_too_few_samples_give_zero() {
        let mut bv = BallVelocity::new(BallVelocityConfig::default());
        bv.update(0, Motion::ZERO, Some(Point::new(800.0, 100.0)));
        assert_eq!(bv.velocity(), crate::geometry::Vector::default());
        for k in 1..6 {
            bv.update(
                k * 100,
                Motion::new(50.0, 0.0, 0.0),
                Some(Point::new(800.0 - 50.0 * k as f64, 100.0)),
            );
        }
        assert!(bv.velocity().norm() < 1e-6, "{:?}", bv.velocity());
    }
}
