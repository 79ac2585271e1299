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

/// A linear piece of a shape: (x0, y0, x1, y1).
type Piece = (f64, f64, f64, f64);

/// The linear pieces of a shape inside [lo, hi], appended to `out`.
fn pieces(shape: &Shape, lo: f64, hi: f64, out: &mut Vec<Piece>) {
    // At most four vertices and the two ends: no allocation.
    let mut xs = [0.0; 6];
    let mut n = 0;
    let vertices = match *shape {
        Shape::Triangle { a, b, c } => [a, b, c, f64::NAN],
        Shape::Trapezoid { a, b, c, d } => [a, b, c, d],
        Shape::Ramp { start, end } => [start, end, f64::NAN, f64::NAN],
    };
    for x in vertices.into_iter().chain([lo, hi]) {
        // (NaN, the unused slots, is never in range.)
        if (lo..=hi).contains(&x) {
            xs[n] = x;
            n += 1;
        }
    }
    let xs = &mut xs[..n];
    // Equal under total_cmp means the same bits: any sort gives one order.
    xs.sort_unstable_by(f64::total_cmp);
    let mut last: Option<f64> = None;
    for &x1 in xs.iter() {
        if let Some(x0) = last {
            if x1 == x0 {
                continue;
            }
            if x1 > x0 {
                // Values from inside the piece (vertical edges sit at its ends).
                let h = (x1 - x0) * 1e-9;
                out.push((x0, shape.eval(x0 + h), x1, shape.eval(x1 - h)));
            }
        }
        last = Some(x1);
    }
}

/// Buffers [`centroid_exact`] reuses from call to call (the HBM
/// defuzzifies three variables for every behavior it runs).
#[derive(Default)]
struct Scratch {
    active: Vec<Clipped>,
    pieces: Vec<Piece>,
    /// `pieces[ranges[k].0..ranges[k].1]` are active term `k`'s.
    ranges: Vec<(usize, usize)>,
    breaks: Vec<f64>,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::default();
}

/// Exact centroid over [lo, hi]; `None` when the aggregate is empty.
pub fn centroid_exact(terms: &[Clipped], lo: f64, hi: f64) -> Option<f64> {
    SCRATCH.with(|s| match s.try_borrow_mut() {
        Ok(mut s) => centroid_exact_in(&mut s, terms, lo, hi),
        // Only a re-entrant call (none today) would find it borrowed.
        Err(_) => centroid_exact_in(&mut Scratch::default(), terms, lo, hi),
    })
}

fn centroid_exact_in(s: &mut Scratch, terms: &[Clipped], lo: f64, hi: f64) -> Option<f64> {
    let Scratch {
        active,
        pieces: all,
        ranges,
        breaks,
    } = s;
    active.clear();
    active.extend(terms.iter().copied().filter(|t| t.level > 0.0));
    if active.is_empty() || hi <= lo {
        return None;
    }
    breaks.clear();
    breaks.extend([lo, hi]);
    all.clear();
    ranges.clear();
    for t in active.iter() {
        let from = all.len();
        pieces(&t.shape, lo, hi, all);
        ranges.push((from, all.len()));
    }
    for &(x0, y0, x1, y1) in all.iter() {
        breaks.push(x0);
        breaks.push(x1);
        let slope = (y1 - y0) / (x1 - x0);
        if slope != 0.0 {
            for t in active.iter() {
                let x = x0 + (t.level - y0) / slope;
                if x > x0 && x < x1 {
                    breaks.push(x);
                }
            }
        }
    }
    for (i, &(a_from, a_to)) in ranges.iter().enumerate() {
        for &(b_from, b_to) in &ranges[i + 1..] {
            for &a in &all[a_from..a_to] {
                for &b in &all[b_from..b_to] {
                    breaks.extend(crossing(a, b));
                }
            }
        }
    }
    breaks.sort_unstable_by(f64::total_cmp);
    breaks.dedup();
    integrate(active, breaks)
}

/// Where two pieces cross strictly inside the span they share, if they do.
fn crossing(a: Piece, b: Piece) -> Option<f64> {
    let ((a0, ay0, a1, ay1), (b0, by0, b1, by1)) = (a, b);
    let (s0, s1) = (a0.max(b0), a1.min(b1));
    if s1 <= s0 {
        return None;
    }
    let sa = (ay1 - ay0) / (a1 - a0);
    let sb = (by1 - by0) / (b1 - b0);
    if sa == sb {
        return None;
    }
    // ay0 + sa (x - a0) = by0 + sb (x - b0)
    let x = (by0 - ay0 + sa * a0 - sb * b0) / (sa - sb);
    (x > s0 && x < s1).then_some(x)
}

/// Centroid of the aggregate of `active` from its sorted, distinct
/// breakpoints: between two of them it is linear, so each interval's area
/// and first moment follow from its midpoint value and slope.
fn integrate(active: &[Clipped], breaks: &[f64]) -> Option<f64> {
    let (mut area, mut moment) = (0.0, 0.0);
    for w in breaks.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        let width = x1 - x0;
        if width <= 0.0 {
            continue;
        }
        let m = 0.5 * (x0 + x1);
        let (q1, q3) = (x0 + 0.25 * width, x0 + 0.75 * width);
        let ym = aggregate(active, m);
        let slope = (aggregate(active, q3) - aggregate(active, q1)) / (q3 - q1);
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

    /// The first, allocating version of [`centroid_exact`], kept as the
    /// reference the buffered one must equal bit for bit: how it collects
    /// the pieces and breakpoints (a vector each, a stable sort) is what
    /// differs; the crossings and the integration are shared.
    fn reference(terms: &[Clipped], lo: f64, hi: f64) -> Option<f64> {
        let pieces = |shape: &Shape| -> Vec<Piece> {
            let mut xs: Vec<f64> = shape.vertices();
            xs.push(lo);
            xs.push(hi);
            xs.retain(|x| (lo..=hi).contains(x));
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            xs.windows(2)
                .filter(|w| w[1] > w[0])
                .map(|w| {
                    let (x0, x1) = (w[0], w[1]);
                    let h = (x1 - x0) * 1e-9;
                    (x0, shape.eval(x0 + h), x1, shape.eval(x1 - h))
                })
                .collect()
        };
        let active: Vec<Clipped> = terms.iter().copied().filter(|t| t.level > 0.0).collect();
        if active.is_empty() || hi <= lo {
            return None;
        }
        let mut breaks = vec![lo, hi];
        let all: Vec<Vec<Piece>> = active.iter().map(|t| pieces(&t.shape)).collect();
        for ps in &all {
            for &(x0, y0, x1, y1) in ps {
                breaks.push(x0);
                breaks.push(x1);
                let slope = (y1 - y0) / (x1 - x0);
                if slope != 0.0 {
                    for t in &active {
                        let x = x0 + (t.level - y0) / slope;
                        if x > x0 && x < x1 {
                            breaks.push(x);
                        }
                    }
                }
            }
        }
        for (i, pa) in all.iter().enumerate() {
            for pb in &all[i + 1..] {
                for &a in pa {
                    breaks.extend(pb.iter().filter_map(|&b| crossing(a, b)));
                }
            }
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        integrate(&active, &breaks)
    }

    #[test]
    fn the_buffered_centroid_equals_the_reference_bit_for_bit() {
        // Random terms of every shape, some degenerate (vertical sides,
        // a point), some partly or wholly outside the range, at random
        // levels (zero and negative ones are inactive).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1_u64 << 53) as f64
        };
        let sorted = |k: usize, unit: &mut dyn FnMut() -> f64| {
            let mut v: Vec<f64> = (0..k)
                .map(|_| {
                    let x = (unit() * 8.0 - 4.0).round() / 2.0;
                    if unit() < 0.7 { x + unit() } else { x }
                })
                .collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let mut centroids = 0;
        for case in 0..3000 {
            let n = 1 + case % 6;
            let terms: Vec<Clipped> = (0..n)
                .map(|_| {
                    let shape = match (unit() * 3.0) as u32 {
                        0 => {
                            let v = sorted(3, &mut unit);
                            Shape::Triangle {
                                a: v[0],
                                b: v[1],
                                c: v[2],
                            }
                        }
                        1 => {
                            let v = sorted(4, &mut unit);
                            Shape::Trapezoid {
                                a: v[0],
                                b: v[1],
                                c: v[2],
                                d: v[3],
                            }
                        }
                        _ => {
                            let v = sorted(2, &mut unit);
                            if unit() < 0.5 {
                                Shape::Ramp {
                                    start: v[0],
                                    end: v[1],
                                }
                            } else {
                                Shape::Ramp {
                                    start: v[1],
                                    end: v[0],
                                }
                            }
                        }
                    };
                    let level = if unit() < 0.1 {
                        0.0
                    } else {
                        unit() * 1.2 - 0.1
                    };
                    Clipped { shape, level }
                })
                .collect();
            let (lo, hi) = (-3.0 + unit(), 2.0 + unit());
            let (got, want) = (centroid_exact(&terms, lo, hi), reference(&terms, lo, hi));
            assert_eq!(
                got.map(f64::to_bits),
                want.map(f64::to_bits),
                "case {case}: {terms:?}"
            );
            centroids += usize::from(got.is_some());
        }
        assert!(centroids > 2000, "only {centroids} cases had a centroid");
    }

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
