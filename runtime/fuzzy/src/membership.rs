//! Membership functions and connectives (see behaviors/README.md), with the conventions
//! of the reference vectors: a triangle is 1 at its peak, a trapezoid with
//! `a == b` or `c == d` is a shoulder (1 at that edge), and everything is 0
//! outside its support. A NaN input has membership 0.

use serde::{Deserialize, Serialize};

/// `fuzzy.tri(x, a, b, c)`.
pub fn tri(x: f64, a: f64, b: f64, c: f64) -> f64 {
    if x.is_nan() || x < a || x > c {
        0.0
    } else if x < b {
        (x - a) / (b - a)
    } else if x == b {
        1.0
    } else {
        (c - x) / (c - b)
    }
}

/// `fuzzy.trap(x, a, b, c, d)`.
pub fn trap(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    if x.is_nan() || x < a || x > d {
        0.0
    } else if x < b {
        (x - a) / (b - a)
    } else if x <= c {
        1.0
    } else {
        (d - x) / (d - c)
    }
}

/// `fuzzy.up(x, a, b)`: 0 below `a`, 1 above `b`, linear between.
pub fn up(x: f64, a: f64, b: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else if x <= a {
        if x == a && a == b { 1.0 } else { 0.0 }
    } else if x >= b {
        1.0
    } else {
        (x - a) / (b - a)
    }
}

/// `fuzzy.down(x, a, b)`: 1 below `a`, 0 above `b`, linear between.
pub fn down(x: f64, a: f64, b: f64) -> f64 {
    if x.is_nan() { 0.0 } else { 1.0 - up(x, a, b) }
}

/// `fuzzy.AND` = min; no arguments is true.
pub fn and(truths: impl IntoIterator<Item = f64>) -> f64 {
    truths.into_iter().fold(1.0, f64::min)
}

/// `fuzzy.OR` = max; no arguments is false.
pub fn or(truths: impl IntoIterator<Item = f64>) -> f64 {
    truths.into_iter().fold(0.0, f64::max)
}

/// `fuzzy.NOT` = 1 − t.
pub fn not(t: f64) -> f64 {
    1.0 - t
}

/// A term's shape over a control or input variable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Shape {
    Triangle {
        a: f64,
        b: f64,
        c: f64,
    },
    Trapezoid {
        a: f64,
        b: f64,
        c: f64,
        d: f64,
    },
    /// fuzzylite's Ramp: rising when `start < end`, falling when `start > end`.
    Ramp {
        start: f64,
        end: f64,
    },
}

/// A shape whose parameters are out of order or not finite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ShapeError {
    #[error("triangle needs a <= b <= c, got {a} {b} {c}")]
    Triangle { a: f64, b: f64, c: f64 },
    #[error("trapezoid needs a <= b <= c <= d, got {a} {b} {c} {d}")]
    Trapezoid { a: f64, b: f64, c: f64, d: f64 },
    #[error("ramp needs finite ends, got {start} {end}")]
    Ramp { start: f64, end: f64 },
}

impl Shape {
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Shape::Triangle { a, b, c } => tri(x, a, b, c),
            Shape::Trapezoid { a, b, c, d } => trap(x, a, b, c, d),
            Shape::Ramp { start, end } => {
                if x.is_nan() || start == end {
                    0.0
                } else if start < end {
                    up(x, start, end)
                } else {
                    down(x, end, start)
                }
            }
        }
    }

    /// Check the parameters are finite and ordered.
    pub fn validate(&self) -> Result<(), ShapeError> {
        let ok = |v: &[f64]| v.iter().all(|x| x.is_finite()) && v.windows(2).all(|w| w[0] <= w[1]);
        match *self {
            Shape::Triangle { a, b, c } if !ok(&[a, b, c]) => Err(ShapeError::Triangle { a, b, c }),
            Shape::Trapezoid { a, b, c, d } if !ok(&[a, b, c, d]) => {
                Err(ShapeError::Trapezoid { a, b, c, d })
            }
            Shape::Ramp { start, end } if !(start.is_finite() && end.is_finite()) => {
                Err(ShapeError::Ramp { start, end })
            }
            _ => Ok(()),
        }
    }

    /// The points where the shape's slope changes (for exact integration).
    pub fn vertices(&self) -> Vec<f64> {
        match *self {
            Shape::Triangle { a, b, c } => vec![a, b, c],
            Shape::Trapezoid { a, b, c, d } => vec![a, b, c, d],
            Shape::Ramp { start, end } => vec![start, end],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_at_its_corners() {
        assert_eq!(tri(-1.0, 0.0, 1.0, 2.0), 0.0);
        assert_eq!(tri(0.0, 0.0, 1.0, 2.0), 0.0);
        assert_eq!(tri(0.5, 0.0, 1.0, 2.0), 0.5);
        assert_eq!(tri(1.0, 0.0, 1.0, 2.0), 1.0);
        assert_eq!(tri(1.5, 0.0, 1.0, 2.0), 0.5);
        assert_eq!(tri(2.0, 0.0, 1.0, 2.0), 0.0);
        assert_eq!(tri(3.0, 0.0, 1.0, 2.0), 0.0);
        // Degenerate sides are vertical.
        assert_eq!(tri(0.0, 0.0, 0.0, 1.0), 1.0);
        assert_eq!(tri(1.0, 0.0, 1.0, 1.0), 1.0);
        assert_eq!(tri(f64::NAN, 0.0, 1.0, 2.0), 0.0);
    }

    #[test]
    fn trapezoid_at_its_corners_and_shoulders() {
        assert_eq!(trap(0.0, 0.0, 1.0, 2.0, 3.0), 0.0);
        assert_eq!(trap(0.5, 0.0, 1.0, 2.0, 3.0), 0.5);
        assert_eq!(trap(1.0, 0.0, 1.0, 2.0, 3.0), 1.0);
        assert_eq!(trap(2.0, 0.0, 1.0, 2.0, 3.0), 1.0);
        assert_eq!(trap(2.5, 0.0, 1.0, 2.0, 3.0), 0.5);
        assert_eq!(trap(3.0, 0.0, 1.0, 2.0, 3.0), 0.0);
        assert_eq!(trap(-1.0, -1.0, -1.0, -0.3, -0.05), 1.0, "left shoulder");
        assert_eq!(trap(1.0, 0.05, 0.3, 1.0, 1.0), 1.0, "right shoulder");
        assert_eq!(trap(1.1, 0.05, 0.3, 1.0, 1.0), 0.0);
    }

    #[test]
    fn up_and_down_at_their_corners() {
        assert_eq!(up(-1.0, 0.0, 10.0), 0.0);
        assert_eq!(up(0.0, 0.0, 10.0), 0.0);
        assert_eq!(up(2.5, 0.0, 10.0), 0.25);
        assert_eq!(up(10.0, 0.0, 10.0), 1.0);
        assert_eq!(up(11.0, 0.0, 10.0), 1.0);
        assert_eq!(up(5.0, 5.0, 5.0), 1.0, "a step");
        assert_eq!(down(-1.0, 0.0, 10.0), 1.0);
        assert_eq!(down(2.5, 0.0, 10.0), 0.75);
        assert_eq!(down(10.0, 0.0, 10.0), 0.0);
    }

    #[test]
    fn connectives() {
        assert_eq!(and([0.3, 0.8, 0.5]), 0.3);
        assert_eq!(or([0.3, 0.8, 0.5]), 0.8);
        assert_eq!(and([]), 1.0);
        assert_eq!(or([]), 0.0);
        assert_eq!(not(0.25), 0.75);
        assert_eq!(and([0.0, 1.0]), 0.0);
        assert_eq!(or([0.0, 1.0]), 1.0);
    }

    #[test]
    fn ramps_in_both_directions() {
        let rise = Shape::Ramp {
            start: 0.0,
            end: 2.0,
        };
        let fall = Shape::Ramp {
            start: 2.0,
            end: 0.0,
        };
        assert_eq!(
            (rise.eval(-1.0), rise.eval(1.0), rise.eval(3.0)),
            (0.0, 0.5, 1.0)
        );
        assert_eq!(
            (fall.eval(-1.0), fall.eval(1.0), fall.eval(3.0)),
            (1.0, 0.5, 0.0)
        );
        assert!(
            Shape::Triangle {
                a: 1.0,
                b: 0.0,
                c: 2.0
            }
            .validate()
            .is_err()
        );
    }
}
