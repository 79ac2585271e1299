//! Field geometry of the 2007 four-legged league (units and frames: behaviors/README.md), in one config
//! struct with those defaults.

use serde::{Deserialize, Serialize};

use crate::geometry::{Field, Point};
use crate::objects::ObjectId;

/// All geometry of the field. Millimetres, field frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FieldConfig {
    /// Length between the goal lines.
    pub length: f64,
    /// Width between the side lines.
    pub width: f64,
    /// Carpet beyond the goal lines (the ball bounces off its edge).
    pub border_x: f64,
    /// Carpet beyond the side lines.
    pub border_y: f64,
    /// Inner width of a net, between the posts.
    pub goal_width: f64,
    /// Depth of a net behind the goal line.
    pub goal_depth: f64,
    /// Radius of a goal post.
    pub post_radius: f64,
    /// Beacon x position (±).
    pub beacon_x: f64,
    /// Beacon y position (±), just outside the side lines.
    pub beacon_y: f64,
    pub beacon_radius: f64,
    pub ball_radius: f64,
    pub center_circle_radius: f64,
    /// Penalty area size (depth from the goal line, width across).
    pub penalty_depth: f64,
    pub penalty_width: f64,
    pub line_width: f64,
}

impl Default for FieldConfig {
    fn default() -> Self {
        Self {
            length: 5400.0,
            width: 3600.0,
            border_x: 300.0,
            border_y: 200.0,
            goal_width: 800.0,
            goal_depth: 300.0,
            post_radius: 25.0,
            beacon_x: 1350.0,
            beacon_y: 1950.0,
            beacon_radius: 50.0,
            ball_radius: 42.5,
            center_circle_radius: 450.0,
            penalty_depth: 650.0,
            penalty_width: 1300.0,
            line_width: 25.0,
        }
    }
}

/// A straight field line, for drawing and (later) line perception.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LineSegment {
    pub from: Point<Field>,
    pub to: Point<Field>,
}

impl FieldConfig {
    pub fn half_length(&self) -> f64 {
        self.length / 2.0
    }

    pub fn half_width(&self) -> f64 {
        self.width / 2.0
    }

    /// The x of the carpet's edge (the bounce boundary).
    pub fn boundary_x(&self) -> f64 {
        self.half_length() + self.border_x
    }

    pub fn boundary_y(&self) -> f64 {
        self.half_width() + self.border_y
    }

    /// The field position of a static object: a net's centre on the goal
    /// line, or a beacon. `None` for the ball.
    pub fn landmark_position(&self, object: ObjectId) -> Option<Point<Field>> {
        let (hx, bx, by) = (self.half_length(), self.beacon_x, self.beacon_y);
        match object {
            ObjectId::Ball => None,
            ObjectId::Net1 => Some(Point::new(hx, 0.0)),
            ObjectId::Net2 => Some(Point::new(-hx, 0.0)),
            ObjectId::Lm1 => Some(Point::new(bx, by)),
            ObjectId::Lm2 => Some(Point::new(bx, -by)),
            ObjectId::Lm3 => Some(Point::new(-bx, by)),
            ObjectId::Lm4 => Some(Point::new(-bx, -by)),
        }
    }

    /// The posts of a net (NET1 or NET2), left then right seen from the field.
    pub fn goal_posts(&self, net: ObjectId) -> Option<[Point<Field>; 2]> {
        let hx = self.half_length();
        let hw = self.goal_width / 2.0;
        match net {
            ObjectId::Net1 => Some([Point::new(hx, hw), Point::new(hx, -hw)]),
            ObjectId::Net2 => Some([Point::new(-hx, -hw), Point::new(-hx, hw)]),
            _ => None,
        }
    }

    /// Is a field point inside the field lines?
    pub fn inside_lines(&self, p: Point<Field>) -> bool {
        p.x.abs() <= self.half_length() && p.y.abs() <= self.half_width()
    }

    /// The straight lines of the field: boundary, halfway line, penalty areas.
    pub fn lines(&self) -> Vec<LineSegment> {
        let (hx, hy) = (self.half_length(), self.half_width());
        let seg = |x0, y0, x1, y1| LineSegment {
            from: Point::new(x0, y0),
            to: Point::new(x1, y1),
        };
        let (pd, pw) = (self.penalty_depth, self.penalty_width / 2.0);
        vec![
            seg(-hx, -hy, hx, -hy),
            seg(hx, -hy, hx, hy),
            seg(hx, hy, -hx, hy),
            seg(-hx, hy, -hx, -hy),
            seg(0.0, -hy, 0.0, hy),
            seg(hx, -pw, hx - pd, -pw),
            seg(hx - pd, -pw, hx - pd, pw),
            seg(hx - pd, pw, hx, pw),
            seg(-hx, -pw, -hx + pd, -pw),
            seg(-hx + pd, -pw, -hx + pd, pw),
            seg(-hx + pd, pw, -hx, pw),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_2007_field() {
        let f = FieldConfig::default();
        assert_eq!((f.length, f.width, f.goal_width), (5400.0, 3600.0, 800.0));
        let lm1 = f.landmark_position(ObjectId::Lm1).unwrap();
        assert_eq!(lm1.x, 1350.0);
        assert!(
            lm1.y > f.half_width(),
            "beacons stand outside the side lines"
        );
        assert_eq!(f.landmark_position(ObjectId::Net1).unwrap().x, 2700.0);
        assert!(f.landmark_position(ObjectId::Ball).is_none());
        assert_eq!(f.lines().len(), 11);
    }
}
