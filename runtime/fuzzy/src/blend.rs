//! Context-dependent blending (see behaviors/README.md): per control variable, the crisp
//! weighted mean `Σ αᵢ·uᵢ / Σ αᵢ` of the contributions of the sub-behaviors
//! that set the variable (αᵢ = the meta-rule's truth), plus the behavior's
//! own rules or direct set-point as one more contribution of weight 1.

use serde::{Deserialize, Serialize};

/// How meta-rule truths weigh sub-behaviors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BlendMode {
    /// Context-dependent blending: weights are the truths.
    #[default]
    Cdb,
    /// Comparison mode: truths rounded to 0 or 1 (crisp switching).
    Crisp,
}

impl BlendMode {
    /// The weight a meta-rule of truth `t` gives its sub-behavior.
    pub fn weight(self, t: f64) -> f64 {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        match self {
            BlendMode::Cdb => t,
            BlendMode::Crisp => {
                if t >= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }
}

/// The weighted mean of `(weight, value)` contributions; `None` when the
/// weights sum to zero (nobody set the variable).
pub fn weighted_mean(contributions: impl IntoIterator<Item = (f64, f64)>) -> Option<f64> {
    let (mut w, mut s) = (0.0, 0.0);
    for (a, u) in contributions {
        if a > 0.0 && u.is_finite() {
            w += a;
            s += a * u;
        }
    }
    (w > 0.0).then(|| s / w)
}

/// One variable of a behavior: its own value (weight 1) and those of its
/// sub-behaviors `(activation, value)`; a sub-behavior that did not set the
/// variable does not count.
pub fn blend(own: Option<f64>, subs: impl IntoIterator<Item = (f64, Option<f64>)>) -> Option<f64> {
    let subs = subs.into_iter().filter_map(|(a, u)| u.map(|u| (a, u)));
    weighted_mean(own.map(|u| (1.0, u)).into_iter().chain(subs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_cases() {
        // 0.9 * 34.6 + 0.1 * (-95.5), normalised.
        let u = blend(
            None,
            [
                (0.9, Some(34.615_384_615_384_61)),
                (0.1, Some(-95.454_545_454_545_45)),
            ],
        )
        .unwrap();
        assert!((u - 21.608_391_608_391_607).abs() < 1e-9, "{u}");
        // Own contribution counts with weight 1: (1*10 + 0.5*40) / 1.5 = 20.
        assert_eq!(blend(Some(10.0), [(0.5, Some(40.0))]), Some(20.0));
        // A variable set by only one sub-behavior takes its value whatever the weight.
        assert_eq!(blend(None, [(0.2, Some(-60.0)), (0.8, None)]), Some(-60.0));
        // Nobody sets it: the behavior does not set it either.
        assert_eq!(blend(None, [(0.7, None)]), None);
        assert_eq!(
            blend(None, [(0.0, Some(5.0))]),
            None,
            "zero activation does not count"
        );
    }

    #[test]
    fn crisp_mode_rounds_truths() {
        assert_eq!(BlendMode::Crisp.weight(0.49), 0.0);
        assert_eq!(BlendMode::Crisp.weight(0.5), 1.0);
        assert_eq!(BlendMode::Cdb.weight(0.49), 0.49);
        assert_eq!(BlendMode::Cdb.weight(f64::NAN), 0.0);
        assert_eq!(BlendMode::Cdb.weight(3.0), 1.0);
    }
}
