//! The ball: rolling friction, bounces off the carpet edge, the nets' walls
//! and posts.

use serde::{Deserialize, Serialize};

use tc_base::field::FieldConfig;
use tc_base::geometry::{Point, Vector, WorldFrame};

/// Ball dynamics parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BallConfig {
    /// Constant rolling-friction deceleration, mm/s².
    pub friction: f64,
    /// Velocity-proportional damping, 1/s.
    pub damping: f64,
    /// Restitution off the carpet edge and net walls.
    pub wall_restitution: f64,
    /// Restitution off a robot's body (low: pushing dribbles).
    pub robot_restitution: f64,
}

impl Default for BallConfig {
    fn default() -> Self {
        Self {
            friction: 400.0,
            damping: 0.15,
            wall_restitution: 0.5,
            robot_restitution: 0.25,
        }
    }
}

impl BallConfig {
    /// How far a ball rolling at `speed` (mm/s) goes before it stops,
    /// unhindered (mm): the integral of v / (friction + damping v) dv.
    pub fn rolling_distance(&self, speed: f64) -> f64 {
        let (a, k) = (self.friction, self.damping);
        let speed = speed.max(0.0);
        if k == 0.0 {
            if a <= 0.0 {
                return f64::INFINITY;
            }
            return speed * speed / (2.0 * a);
        }
        if a <= 0.0 {
            return speed / k;
        }
        speed / k - a / (k * k) * ((a + k * speed) / a).ln()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Ball {
    pub position: Point<WorldFrame>,
    pub velocity: Vector<WorldFrame>,
}

/// A wall piece the ball and robots collide with: a capsule around the
/// segment `a`–`b` (a post is a capsule of length zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    pub a: Point<WorldFrame>,
    pub b: Point<WorldFrame>,
    pub radius: f64,
}

impl Wall {
    /// Closest point of the segment to `p`.
    pub fn closest(&self, p: Point<WorldFrame>) -> Point<WorldFrame> {
        let ab = self.b - self.a;
        let len2 = ab.dot(ab);
        let t = if len2 > 0.0 {
            ((p - self.a).dot(ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.a + ab.scale(t)
    }

    /// If a disc at `p` of radius `r` overlaps, the outward unit normal
    /// and the penetration depth.
    pub fn contact(&self, p: Point<WorldFrame>, r: f64) -> Option<(Vector<WorldFrame>, f64)> {
        let c = self.closest(p);
        let d = p - c;
        let dist = d.norm();
        let reach = r + self.radius;
        if dist >= reach {
            return None;
        }
        let n = if dist > 1e-9 {
            d.scale(1.0 / dist)
        } else {
            // Centre exactly on the segment: push perpendicular to it.
            let ab = self.b - self.a;
            let l = ab.norm().max(1e-9);
            Vector::new(-ab.y / l, ab.x / l)
        };
        Some((n, reach - dist))
    }
}

/// The nets' side walls, backs and posts.
pub fn goal_walls(field: &FieldConfig) -> Vec<Wall> {
    let hx = field.half_length();
    let hw = field.goal_width / 2.0;
    let back = hx + field.goal_depth;
    let mut walls = Vec::new();
    for sx in [1.0, -1.0] {
        let x0 = sx * hx;
        let x1 = sx * back;
        for sy in [1.0, -1.0] {
            walls.push(Wall {
                a: Point::new(x0, sy * hw),
                b: Point::new(x1, sy * hw),
                radius: 0.0,
            });
            walls.push(Wall {
                a: Point::new(x0, sy * hw),
                b: Point::new(x0, sy * hw),
                radius: field.post_radius,
            });
        }
        walls.push(Wall {
            a: Point::new(x1, -hw),
            b: Point::new(x1, hw),
            radius: 0.0,
        });
    }
    walls
}

impl Ball {
    /// Advance by `dt`: friction, then bounces.
    pub fn step(&mut self, config: &BallConfig, field: &FieldConfig, walls: &[Wall], dt: f64) {
        let speed = self.velocity.norm();
        if speed > 0.0 {
            let decel = config.friction + config.damping * speed;
            let new_speed = (speed - decel * dt).max(0.0);
            self.velocity = self.velocity.scale(new_speed / speed);
        }
        self.position = self.position + self.velocity.scale(dt);
        self.bounce_off_walls(config, field, walls);
    }

    /// Keep the ball on the carpet and out of the net walls.
    pub fn bounce_off_walls(&mut self, config: &BallConfig, field: &FieldConfig, walls: &[Wall]) {
        let r = field.ball_radius;
        let e = config.wall_restitution;
        let (bx, by) = (field.boundary_x() - r, field.boundary_y() - r);
        if self.position.x > bx || self.position.x < -bx {
            self.position.x = self.position.x.clamp(-bx, bx);
            self.velocity.x *= -e;
        }
        if self.position.y > by || self.position.y < -by {
            self.position.y = self.position.y.clamp(-by, by);
            self.velocity.y *= -e;
        }
        for wall in walls {
            if let Some((n, depth)) = wall.contact(self.position, r) {
                self.position = self.position + n.scale(depth);
                let vn = self.velocity.dot(n);
                if vn < 0.0 {
                    self.velocity = self.velocity - n.scale((1.0 + e) * vn);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn roll(ball: &mut Ball, seconds: f64) {
        let (c, f) = (BallConfig::default(), FieldConfig::default());
        let walls = goal_walls(&f);
        for _ in 0..(seconds * 100.0) as usize {
            ball.step(&c, &f, &walls, 0.01);
        }
    }

    #[test]
    fn rolling_distance_is_where_the_stepped_ball_stops() {
        let config = BallConfig::default();
        // Room enough for the longest roll (no bounce off the carpet edge).
        let field = FieldConfig {
            border_x: 5000.0,
            ..FieldConfig::default()
        };
        for speed in [300.0, 1500.0, 2800.0] {
            let mut ball = Ball {
                position: Point::new(-2000.0, 0.0),
                velocity: Vector::new(speed, 0.0),
            };
            for _ in 0..20_000 {
                ball.step(&config, &field, &[], 0.001);
            }
            let rolled = ball.position.x + 2000.0;
            let want = config.rolling_distance(speed);
            assert!(
                (rolled - want).abs() < 0.01 * want,
                "{speed}: {rolled} against {want}"
            );
        }
    }

    #[test]
    fn rolling_friction_stops_the_ball() {
        let mut ball = Ball {
            position: Point::new(0.0, 0.0),
            velocity: Vector::new(1000.0, 0.0),
        };
        roll(&mut ball, 10.0);
        assert_eq!(ball.velocity.norm(), 0.0);
        // v²/(2a) without damping would be 1250 mm; damping shortens it.
        assert!(
            ball.position.x > 700.0 && ball.position.x < 1250.0,
            "{}",
            ball.position.x
        );
    }

    #[test]
    fn bounces_off_the_side_boundary() {
        let f = FieldConfig::default();
        let mut ball = Ball {
            position: Point::new(0.0, 1800.0),
            velocity: Vector::new(0.0, 2000.0),
        };
        roll(&mut ball, 0.3);
        assert!(ball.velocity.y < 0.0, "moving back after the bounce");
        assert!(ball.position.y <= f.boundary_y() - f.ball_radius);
    }

    #[test]
    fn net_back_wall_stops_the_ball_inside_the_net() {
        let f = FieldConfig::default();
        let mut ball = Ball {
            position: Point::new(2600.0, 0.0),
            velocity: Vector::new(2500.0, 0.0),
        };
        roll(&mut ball, 0.4);
        assert!(ball.position.x <= f.half_length() + f.goal_depth - f.ball_radius + 1e-9);
        assert!(ball.velocity.x <= 0.0);
    }

    #[test]
    fn post_deflects() {
        let f = FieldConfig::default();
        let post_y = f.goal_width / 2.0;
        let mut ball = Ball {
            position: Point::new(2400.0, post_y),
            velocity: Vector::new(2000.0, 0.0),
        };
        roll(&mut ball, 0.3);
        assert!(ball.velocity.x < 0.0, "bounced back from the post");
    }
}
