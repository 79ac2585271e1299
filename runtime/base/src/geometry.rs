//! Planar geometry with typed frames.
//!
//! Distances are millimetres, angles radians inside Rust (degrees only at the
//! Lua and wire boundary). Points, vectors and poses carry their frame as a
//! type parameter, so a robot-frame point cannot be used where a
//! field-frame point is meant (the habit of HULKs' `linear_algebra::framed`):
//!
//! * [`Robot`]: x forward, y left, origin at the body centre;
//! * [`Field`]: a team's own field frame — origin at the centre spot, x
//!   towards the net the team attacks. Everything a robot knows is here;
//! * [`WorldFrame`]: the simulator's frame — the home team's field frame. The
//!   away team's field frame is the world turned by 180°; [`TeamFrame`]
//!   converts, and is the only place that sign flip is written.
//!
//! A [`Point`] is a position, a [`Vector`] a displacement or a velocity:
//! point − point is a vector, point + vector a point, and two points do not
//! add.

use std::f64::consts::{PI, TAU};
use std::marker::PhantomData;
use std::ops::{Add, Mul, Neg, Sub};

use serde::{Deserialize, Serialize};

/// Marker of the robot frame: x forward, y left, origin at the body centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Robot;

/// Marker of a team's field frame: origin at the centre spot, x towards
/// the net the team attacks (NET1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Field;

/// Marker of the simulator's world frame (the home team's field frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WorldFrame;

/// The boilerplate of a two-coordinate type tagged with a frame.
macro_rules! framed_xy {
    ($name:ident) => {
        impl<F> Clone for $name<F> {
            fn clone(&self) -> Self {
                *self
            }
        }
        impl<F> Copy for $name<F> {}
        impl<F> PartialEq for $name<F> {
            fn eq(&self, other: &Self) -> bool {
                self.x == other.x && self.y == other.y
            }
        }
        impl<F> Default for $name<F> {
            fn default() -> Self {
                Self::new(0.0, 0.0)
            }
        }
        impl<F> $name<F> {
            pub const fn new(x: f64, y: f64) -> Self {
                Self {
                    x,
                    y,
                    frame: PhantomData,
                }
            }

            pub fn is_finite(self) -> bool {
                self.x.is_finite() && self.y.is_finite()
            }
        }
    };
}

/// A position in frame `F`, millimetres.
#[derive(Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Point<F> {
    pub x: f64,
    pub y: f64,
    #[serde(skip)]
    frame: PhantomData<F>,
}

/// A displacement or a velocity in frame `F` (mm, or mm/s).
#[derive(Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Vector<F> {
    pub x: f64,
    pub y: f64,
    #[serde(skip)]
    frame: PhantomData<F>,
}

framed_xy!(Point);
framed_xy!(Vector);

impl<F> Point<F> {
    /// The point at distance `rho` and bearing `theta` (radians) from the
    /// frame's origin.
    pub fn from_polar(rho: f64, theta: f64) -> Self {
        Self::origin() + Vector::from_polar(rho, theta)
    }

    pub const fn origin() -> Self {
        Self::new(0.0, 0.0)
    }

    /// The vector from the frame's origin to this point.
    pub fn coords(self) -> Vector<F> {
        Vector::new(self.x, self.y)
    }

    /// Distance from the frame's origin (from the robot, in its frame).
    pub fn norm(self) -> f64 {
        self.coords().norm()
    }

    /// Bearing from the frame's origin, radians in (-π, π].
    pub fn bearing(self) -> f64 {
        self.coords().bearing()
    }

    pub fn distance(self, other: Self) -> f64 {
        (self - other).norm()
    }

    /// Rotated counter-clockwise by `angle` radians about the origin.
    pub fn rotate(self, angle: f64) -> Self {
        Self::origin() + self.coords().rotate(angle)
    }

    /// The point a share `t` of the way from `self` to `to`.
    pub fn lerp(self, to: Self, t: f64) -> Self {
        self + (to - self) * t
    }
}

impl<F> Vector<F> {
    /// The vector of length `rho` at angle `theta` (radians).
    pub fn from_polar(rho: f64, theta: f64) -> Self {
        let (s, c) = theta.sin_cos();
        Self::new(rho * c, rho * s)
    }

    pub fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }

    /// Its direction, radians in (-π, π] (0 for the zero vector).
    pub fn bearing(self) -> f64 {
        if self.x == 0.0 && self.y == 0.0 {
            0.0
        } else {
            self.y.atan2(self.x)
        }
    }

    pub fn scale(self, k: f64) -> Self {
        Self::new(self.x * k, self.y * k)
    }

    pub fn dot(self, other: Self) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// Rotated counter-clockwise by `angle` radians.
    pub fn rotate(self, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
}

impl<F> Sub for Point<F> {
    type Output = Vector<F>;
    fn sub(self, o: Self) -> Vector<F> {
        Vector::new(self.x - o.x, self.y - o.y)
    }
}

impl<F> Add<Vector<F>> for Point<F> {
    type Output = Self;
    fn add(self, v: Vector<F>) -> Self {
        Self::new(self.x + v.x, self.y + v.y)
    }
}

impl<F> Sub<Vector<F>> for Point<F> {
    type Output = Self;
    fn sub(self, v: Vector<F>) -> Self {
        Self::new(self.x - v.x, self.y - v.y)
    }
}

impl<F> Add for Vector<F> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y)
    }
}

impl<F> Sub for Vector<F> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y)
    }
}

impl<F> Neg for Vector<F> {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y)
    }
}

impl<F> Mul<f64> for Vector<F> {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        self.scale(k)
    }
}

/// A robot pose in frame `F` (a team's field frame unless said otherwise):
/// position (mm) and heading (radians).
#[derive(Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Pose<F = Field> {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    #[serde(skip)]
    frame: PhantomData<F>,
}

impl<F> Clone for Pose<F> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F> Copy for Pose<F> {}
impl<F> PartialEq for Pose<F> {
    fn eq(&self, other: &Self) -> bool {
        self.x == other.x && self.y == other.y && self.theta == other.theta
    }
}
impl<F> Default for Pose<F> {
    fn default() -> Self {
        Self::framed(0.0, 0.0, 0.0)
    }
}

impl Pose<Field> {
    /// A pose in a team's field frame.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self::framed(x, y, theta)
    }
}

impl Pose<WorldFrame> {
    /// A pose in the simulator's world frame.
    pub const fn in_world(x: f64, y: f64, theta: f64) -> Self {
        Self::framed(x, y, theta)
    }
}

impl<F> Pose<F> {
    /// A pose in frame `F` (named by the context).
    pub const fn framed(x: f64, y: f64, theta: f64) -> Self {
        Self {
            x,
            y,
            theta,
            frame: PhantomData,
        }
    }

    /// A pose at `at` facing `theta`.
    pub const fn at(at: Point<F>, theta: f64) -> Self {
        Self::framed(at.x, at.y, theta)
    }

    pub fn position(self) -> Point<F> {
        Point::new(self.x, self.y)
    }

    /// A robot-frame point expressed in the pose's frame `F`.
    pub fn to_field(self, p: Point<Robot>) -> Point<F> {
        let (s, c) = self.theta.sin_cos();
        Point::new(self.x + c * p.x - s * p.y, self.y + s * p.x + c * p.y)
    }

    /// A point of frame `F` expressed in this robot's frame.
    pub fn to_robot(self, p: Point<F>) -> Point<Robot> {
        let (s, c) = self.theta.sin_cos();
        let dx = p.x - self.x;
        let dy = p.y - self.y;
        Point::new(c * dx + s * dy, -s * dx + c * dy)
    }

    /// A robot-frame vector (a velocity, say) expressed in frame `F`.
    pub fn vector_to_field(self, v: Vector<Robot>) -> Vector<F> {
        let r = v.rotate(self.theta);
        Vector::new(r.x, r.y)
    }

    /// A vector of frame `F` expressed in this robot's frame.
    pub fn vector_to_robot(self, v: Vector<F>) -> Vector<Robot> {
        let r = v.rotate(-self.theta);
        Vector::new(r.x, r.y)
    }

    /// This pose moved by a displacement given in its own robot frame.
    pub fn compose(self, m: Motion) -> Self {
        self.compose_turned(m, self.theta.sin_cos())
    }

    /// [`Pose::compose`] given the sine and cosine of this pose's heading
    /// (a caller that keeps them spares computing them again).
    pub fn compose_turned(self, m: Motion, (s, c): (f64, f64)) -> Self {
        Self::framed(
            self.x + c * m.dx - s * m.dy,
            self.y + s * m.dx + c * m.dy,
            normalize_angle(self.theta + m.dtheta),
        )
    }
}

/// How a team's field frame sits in the world frame: the home team's is
/// the world frame itself, the away team's the world turned by 180° about
/// the centre spot. The one place the sign flip between them is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TeamFrame {
    turned: bool,
}

impl TeamFrame {
    /// The home team's field frame: the world frame.
    pub const HOME: TeamFrame = TeamFrame { turned: false };
    /// The away team's field frame: the world turned by 180°.
    pub const AWAY: TeamFrame = TeamFrame { turned: true };

    fn sign(self) -> f64 {
        if self.turned { -1.0 } else { 1.0 }
    }

    /// The turn is its own inverse: one function each way for each type.
    fn turn_pose<A, B>(self, p: Pose<A>) -> Pose<B> {
        if self.turned {
            Pose::framed(-p.x, -p.y, normalize_angle(p.theta + PI))
        } else {
            Pose::framed(p.x, p.y, p.theta)
        }
    }

    /// A world point in this team's field frame.
    pub fn point(self, p: Point<WorldFrame>) -> Point<Field> {
        Point::new(self.sign() * p.x, self.sign() * p.y)
    }

    /// A world vector in this team's field frame.
    pub fn vector(self, v: Vector<WorldFrame>) -> Vector<Field> {
        Vector::new(self.sign() * v.x, self.sign() * v.y)
    }

    /// A world pose in this team's field frame.
    pub fn pose(self, p: Pose<WorldFrame>) -> Pose<Field> {
        self.turn_pose(p)
    }

    /// A point of this team's field frame in the world.
    pub fn point_to_world(self, p: Point<Field>) -> Point<WorldFrame> {
        Point::new(self.sign() * p.x, self.sign() * p.y)
    }

    /// A vector of this team's field frame in the world.
    pub fn vector_to_world(self, v: Vector<Field>) -> Vector<WorldFrame> {
        Vector::new(self.sign() * v.x, self.sign() * v.y)
    }

    /// A pose of this team's field frame in the world.
    pub fn pose_to_world(self, p: Pose<Field>) -> Pose<WorldFrame> {
        self.turn_pose(p)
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

    /// The displacement between two poses of one frame, in the frame of `from`.
    pub fn between<F>(from: Pose<F>, to: Pose<F>) -> Motion {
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
    // The remainder is `a` itself when |a| < 2π (it is exact), and it is a
    // slow software routine: the common case goes without it, to the bit.
    let mut r = if a.abs() < TAU { a } else { a % TAU };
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

    /// The shortcut for |a| < 2π gives what the plain remainder gives, to
    /// the bit: at the edges, for tiny, huge and odd values, and for a
    /// sweep of angles.
    #[test]
    fn normalize_angle_equals_the_plain_remainder_to_the_bit() {
        let plain = |a: f64| {
            let mut r = a % TAU;
            if r <= -PI {
                r += TAU;
            } else if r > PI {
                r -= TAU;
            }
            r
        };
        let below = |x: f64| f64::from_bits(x.to_bits() - 1);
        let mut values = vec![
            0.0,
            -0.0,
            PI,
            -PI,
            TAU,
            -TAU,
            below(TAU),
            -below(TAU),
            below(PI),
            -below(PI),
            3.0 * PI,
            -3.0 * PI,
            1e-300,
            -1e-300,
            f64::MIN_POSITIVE,
            5e-324,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        values.extend((-20_000..=20_000).map(|k| f64::from(k) * 0.001_7));
        for a in values {
            let (got, want) = (normalize_angle(a), plain(a));
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "{a}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn to_field_and_back() {
        let pose = Pose::new(1000.0, -500.0, 0.7);
        let p = Point::<Robot>::new(300.0, 120.0);
        let back = pose.to_robot(pose.to_field(p));
        assert!(close(back.x, p.x) && close(back.y, p.y));
        let v = Vector::<Robot>::new(-40.0, 7.0);
        let back = pose.vector_to_robot(pose.vector_to_field(v));
        assert!(close(back.x, v.x) && close(back.y, v.y));
    }

    #[test]
    fn points_and_vectors_combine_as_positions_and_displacements() {
        let a = Point::<Field>::new(100.0, 200.0);
        let b = Point::<Field>::new(400.0, -200.0);
        let d = b - a;
        assert_eq!(d, Vector::new(300.0, -400.0));
        assert!(close(d.norm(), 500.0));
        assert_eq!(a + d, b);
        assert_eq!(b - d, a);
        assert_eq!(a.lerp(b, 0.5), Point::new(250.0, 0.0));
        assert_eq!(-d * 2.0, Vector::new(-600.0, 800.0));
    }

    #[test]
    fn the_away_frame_is_the_world_turned_and_back() {
        let ball = Point::<WorldFrame>::new(1200.0, -300.0);
        let robot = Pose::in_world(-2000.0, 500.0, 0.25);
        // The home team's field frame is the world frame.
        assert_eq!(TeamFrame::HOME.point(ball), Point::new(1200.0, -300.0));
        assert_eq!(TeamFrame::HOME.pose(robot), Pose::new(-2000.0, 500.0, 0.25));
        // The away team sees everything turned by 180°.
        assert_eq!(TeamFrame::AWAY.point(ball), Point::new(-1200.0, 300.0));
        let away = TeamFrame::AWAY.pose(robot);
        assert!(close(away.x, 2000.0) && close(away.y, -500.0));
        assert!(close(away.theta, 0.25 - PI));
        let back = TeamFrame::AWAY.pose_to_world(away);
        assert!(close(back.x, robot.x) && close(back.y, robot.y) && close(back.theta, robot.theta));
        assert_eq!(
            TeamFrame::AWAY.point_to_world(TeamFrame::AWAY.point(ball)),
            ball
        );
        // A point the robot sees is the same place in either frame.
        let seen = Point::<Robot>::new(800.0, 100.0);
        let in_world = robot.to_field(seen);
        let in_team = away.to_field(seen);
        let w = TeamFrame::AWAY.point(in_world);
        assert!(close(w.x, in_team.x) && close(w.y, in_team.y));
        assert_eq!(
            TeamFrame::AWAY.vector(Vector::<WorldFrame>::new(10.0, -5.0)),
            Vector::new(-10.0, 5.0)
        );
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
