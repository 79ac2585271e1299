//! Planar geometry with typed frames.
//!
//! Distances are millimetres, angles radians inside Rust (degrees only at the
//! Lua and wire boundary). A [`Point`] carries its frame as a type parameter
//! so a robot-frame point cannot be used where a field-frame point is meant
//! (the habit of HULKs' `linear_algebra::framed`).

use std::f64::consts::{PI, TAU};
use std::marker::PhantomData;
use std::ops::{Add, Sub};

use serde::{Deserialize, Serialize};

/// Marker of the robot frame: x forward, y left, origin at the body centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Robot;

/// Marker of the field frame: origin at the centre spot, x towards NET1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Field;

/// A point (or displacement) in frame `F`, millimetres.
#[derive(Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Point<F> {
    pub x: f64,
    pub y: f64,
    #[serde(skip)]
    frame: PhantomData<F>,
}

impl<F> Clone for Point<F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F> Copy for Point<F> {}
impl<F> PartialEq for Point<F> {
    fn eq(&self, other: &Self) -> bool {
        self.x == other.x && self.y == other.y
    }
}
impl<F> Default for Point<F> {
    fn default() -> Self {
        Self::new(0.0, 0.0)
    }
}

impl<F> Point<F> {
    pub const fn new(x: f64, y: f64) -> Self {
        Self {
            x,
            y,
            frame: PhantomData,
        }
    }

    /// From polar coordinates: distance and bearing (radians).
    pub fn from_polar(rho: f64, theta: f64) -> Self {
        let (s, c) = theta.sin_cos();
        Self::new(rho * c, rho * s)
    }

    /// Distance from the frame's origin.
    pub fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }

    /// Bearing from the frame's origin, radians in (-π, π].
    pub fn bearing(self) -> f64 {
        if self.x == 0.0 && self.y == 0.0 {
            0.0
        } else {
            self.y.atan2(self.x)
        }
    }

    pub fn distance(self, other: Self) -> f64 {
        (self - other).norm()
    }

    pub fn scale(self, k: f64) -> Self {
        Self::new(self.x * k, self.y * k)
    }

    pub fn dot(self, other: Self) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// Rotated counter-clockwise by `angle` radians about the origin.
    pub fn rotate(self, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }

    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl<F> Add for Point<F> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y)
    }
}

impl<F> Sub for Point<F> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y)
    }
}

/// A robot pose in the field frame: position (mm) and heading (radians).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

impl Pose {
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    pub fn position(self) -> Point<Field> {
        Point::new(self.x, self.y)
    }

    /// A robot-frame point expressed in the field frame.
    pub fn to_field(self, p: Point<Robot>) -> Point<Field> {
        let (s, c) = self.theta.sin_cos();
        Point::new(self.x + c * p.x - s * p.y, self.y + s * p.x + c * p.y)
    }

    /// A field-frame point expressed in this robot's frame.
    pub fn to_robot(self, p: Point<Field>) -> Point<Robot> {
        let (s, c) = self.theta.sin_cos();
        let dx = p.x - self.x;
        let dy = p.y - self.y;
        Point::new(c * dx + s * dy, -s * dx + c * dy)
    }

    /// A robot-frame vector (a velocity, say) expressed in the field frame.
    pub fn vector_to_field(self, v: Point<Robot>) -> Point<Field> {
        let r = v.rotate(self.theta);
        Point::new(r.x, r.y)
    }

    /// This pose moved by a displacement given in its own robot frame.
    pub fn compose(self, m: Motion) -> Pose {
        let (s, c) = self.theta.sin_cos();
        Pose::new(
            self.x + c * m.dx - s * m.dy,
            self.y + s * m.dx + c * m.dy,
            normalize_angle(self.theta + m.dtheta),
        )
    }
}

/// A rigid displacement expressed in the robot frame at its start (odometry).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Motion {
    pub dx: f64,
    pub dy: f64,
    pub dtheta: f64,
}

impl Motion {
    pub const ZERO: Motion = Motion {
        dx: 0.0,
        dy: 0.0,
        dtheta: 0.0,
    };

    pub const fn new(dx: f64, dy: f64, dtheta: f64) -> Self {
        Self { dx, dy, dtheta }
    }

    /// `self` followed by `next` (where `next` is expressed in the frame
    /// reached after `self`).
    pub fn then(self, next: Motion) -> Motion {
        let (s, c) = self.dtheta.sin_cos();
        Motion::new(
            self.dx + c * next.dx - s * next.dy,
            self.dy + s * next.dx + c * next.dy,
            self.dtheta + next.dtheta,
        )
    }

    /// The displacement between two field poses, in the frame of `from`.
    pub fn between(from: Pose, to: Pose) -> Motion {
        let d = from.to_robot(to.position());
        Motion::new(d.x, d.y, normalize_angle(to.theta - from.theta))
    }

    /// Where a point that was at `p` in the old robot frame appears in the
    /// robot frame after this motion: the inverse transform `R(-dθ)(p - d)`.
    pub fn transform_into_new_frame(self, p: Point<Robot>) -> Point<Robot> {
        Point::new(p.x - self.dx, p.y - self.dy).rotate(-self.dtheta)
    }
}

/// An angle normalised to (-π, π].
pub fn normalize_angle(a: f64) -> f64 {
    let mut r = a % TAU;
    if r <= -PI {
        r += TAU;
    } else if r > PI {
        r -= TAU;
    }
    r
}

/// Radians to degrees normalised to (-180, 180].
pub fn to_degrees_normalized(a: f64) -> f64 {
    let d = normalize_angle(a).to_degrees();
    if d <= -180.0 { d + 360.0 } else { d }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn normalize_angle_range() {
        assert!(close(normalize_angle(3.0 * PI), PI));
        assert!(close(normalize_angle(-PI), PI));
        assert!(close(normalize_angle(-3.0 * PI / 2.0), PI / 2.0));
        assert!(close(to_degrees_normalized(-PI), 180.0));
    }

    #[test]
    fn to_field_and_back() {
        let pose = Pose::new(1000.0, -500.0, 0.7);
        let p = Point::<Robot>::new(300.0, 120.0);
        let back = pose.to_robot(pose.to_field(p));
        assert!(close(back.x, p.x) && close(back.y, p.y));
    }

    #[test]
    fn motion_between_and_compose_agree() {
        let a = Pose::new(100.0, 200.0, 0.3);
        let b = Pose::new(-400.0, 50.0, -2.9);
        let m = Motion::between(a, b);
        let c = a.compose(m);
        assert!(close(c.x, b.x) && close(c.y, b.y) && close(c.theta, b.theta));
    }

    #[test]
    fn chained_motions_compose() {
        let start = Pose::new(0.0, 0.0, 0.0);
        let m1 = Motion::new(100.0, 0.0, PI / 2.0);
        let m2 = Motion::new(100.0, 0.0, 0.0);
        let direct = start.compose(m1).compose(m2);
        let chained = start.compose(m1.then(m2));
        assert!(close(direct.x, chained.x) && close(direct.y, chained.y));
        assert!(close(direct.x, 100.0) && close(direct.y, 100.0));
    }

    #[test]
    fn static_point_seen_after_motion() {
        // A point 1 m ahead; the robot turns left by 90°: the point is now to its right.
        let m = Motion::new(0.0, 0.0, PI / 2.0);
        let p = m.transform_into_new_frame(Point::new(1000.0, 0.0));
        assert!(close(p.x, 0.0) && close(p.y, -1000.0));
    }
}
