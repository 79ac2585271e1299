//! Mamdani aggregation and centroid defuzzification.
//!
//! Each term is clipped at its activation (min implication), the clipped
//! terms are combined by max, and the centroid of the result is returned.
//! [`centroid_exact`] integrates the piecewise-linear aggregate exactly:
//! between consecutive breakpoints (term vertices, crossings of a term with
//! any clip level, crossings of two terms) the aggregate is linear, so its
//! area and first moment follow from its value at the interval's midpoint
//! and its slope. [`centroid_midpoint`] is fuzzylite's rule with N samples.

use crate::membership::Shape;

/// One clipped term of an aggregate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clipped {
    pub shape: Shape,
    pub level: f64,
}

fn aggregate(terms: &[Clipped], x: f64) -> f64 {
    terms
        .iter()
        .map(|t| t.shape.eval(x).min(t.level))
        .fold(0.0, f64::max)
}

/// The linear pieces of a shape inside [lo, hi]: (x0, y0, x1, y1).
fn pieces(shape: &Shape, lo: f64, hi: f64) -> Vec<(f64, f64, f64, f64)> {
    let mut xs: Vec<f64> = shape.vertices();
    xs.push(lo);
    xs.push(hi);
    xs.retain(|x| (lo..=hi).contains(x));
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| {
            // Values from inside the piece (vertical edges sit at its ends).
            let (x0, x1) = (w[0], w[1]);
            let h = (x1 - x0) * 1e-9;
            (x0, shape.eval(x0 + h), x1, shape.eval(x1 - h))
        })
        .collect()
}

/// Exact centroid over [lo, hi]; `None` when the aggregate is empty.
pub fn centroid_exact(terms: &[Clipped], lo: f64, hi: f64) -> Option<f64> {
    let active: Vec<Clipped> = terms.iter().copied().filter(|t| t.level > 0.0).collect();
    if active.is_empty() || hi <= lo {
        return None;
    }
    let mut breaks = vec![lo, hi];
    let levels: Vec<f64> = active.iter().map(|t| t.level).collect();
    let all_pieces: Vec<Vec<(f64, f64, f64, f64)>> =
        active.iter().map(|t| pieces(&t.shape, lo, hi)).collect();
    for ps in &all_pieces {
        for &(x0, y0, x1, y1) in ps {
            breaks.push(x0);
            breaks.push(x1);
            let slope = (y1 - y0) / (x1 - x0);
            if slope != 0.0 {
                for &l in &levels {
                    let x = x0 + (l - y0) / slope;
                    if x > x0 && x < x1 {
                        breaks.push(x);
                    }
                }
            }
        }
    }
    for (i, pa) in all_pieces.iter().enumerate() {
        for pb in &all_pieces[i + 1..] {
            for &(a0, ay0, a1, ay1) in pa {
                for &(b0, by0, b1, by1) in pb {
                    let (s0, s1) = (a0.max(b0), a1.min(b1));
                    if s1 <= s0 {
                        continue;
                    }
                    let sa = (ay1 - ay0) / (a1 - a0);
                    let sb = (by1 - by0) / (b1 - b0);
                    if sa == sb {
                        continue;
                    }
                    // ay0 + sa (x - a0) = by0 + sb (x - b0)
                    let x = (by0 - ay0 + sa * a0 - sb * b0) / (sa - sb);
                    if x > s0 && x < s1 {
                        breaks.push(x);
                    }
                }
            }
        }
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let (mut area, mut moment) = (0.0, 0.0);
    for w in breaks.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        let width = x1 - x0;
        if width <= 0.0 {
            continue;
        }
        let m = 0.5 * (x0 + x1);
        let (q1, q3) = (x0 + 0.25 * width, x0 + 0.75 * width);
        let ym = aggregate(&active, m);
        let slope = (aggregate(&active, q3) - aggregate(&active, q1)) / (q3 - q1);
        let half = 0.5 * width;
        area += width * ym;
        moment += width * m * ym + slope * 2.0 * half.powi(3) / 3.0;
    }
    (area > 0.0).then(|| moment / area)
}

/// fuzzylite's centroid: midpoint rule with `n` samples.
pub fn centroid_midpoint(terms: &[Clipped], lo: f64, hi: f64, n: usize) -> Option<f64> {
    let dx = (hi - lo) / n as f64;
    let (mut area, mut moment) = (0.0, 0.0);
    for i in 0..n {
        let x = lo + (i as f64 + 0.5) * dx;
        let y = aggregate(terms, x);
        area += y;
        moment += x * y;
    }
    (area > 0.0).then(|| moment / area)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: f64, b: f64, c: f64, level: f64) -> Clipped {
        Clipped {
            shape: Shape::Triangle { a, b, c },
            level,
        }
    }

    #[test]
    fn symmetric_triangle_has_its_peak_as_centroid() {
        let c = centroid_exact(&[tri(-1.0, 0.0, 1.0, 1.0)], -2.0, 2.0).unwrap();
        assert!(c.abs() < 1e-12);
        let c = centroid_exact(&[tri(0.0, 1.0, 4.0, 1.0)], -2.0, 5.0).unwrap();
        assert!((c - 5.0 / 3.0).abs() < 1e-12, "{c}");
    }

    #[test]
    fn clipping_and_overlap_agree_with_a_fine_midpoint_rule() {
        let terms = [
            tri(-1.0, -0.6, -0.1, 0.35),
            tri(-0.3, 0.0, 0.3, 0.8),
            tri(0.1, 0.6, 1.0, 0.2),
        ];
        let exact = centroid_exact(&terms, -1.0, 1.0).unwrap();
        let fine = centroid_midpoint(&terms, -1.0, 1.0, 2_000_000).unwrap();
        assert!((exact - fine).abs() < 1e-9, "{exact} vs {fine}");
    }

    #[test]
    fn shoulders_and_ramps_integrate_exactly() {
        let terms = [
            Clipped {
                shape: Shape::Trapezoid {
                    a: -1.0,
                    b: -1.0,
                    c: -0.3,
                    d: -0.05,
                },
                level: 0.6,
            },
            Clipped {
                shape: Shape::Ramp {
                    start: 0.2,
                    end: 0.7,
                },
                level: 0.9,
            },
        ];
        let exact = centroid_exact(&terms, -1.0, 1.0).unwrap();
        let fine = centroid_midpoint(&terms, -1.0, 1.0, 2_000_000).unwrap();
        assert!((exact - fine).abs() < 1e-9, "{exact} vs {fine}");
    }

    #[test]
    fn nothing_fired_is_none() {
        assert_eq!(centroid_exact(&[tri(-1.0, 0.0, 1.0, 0.0)], -1.0, 1.0), None);
        assert_eq!(centroid_exact(&[], -1.0, 1.0), None);
        assert_eq!(centroid_midpoint(&[], -1.0, 1.0, 100), None);
    }
}
