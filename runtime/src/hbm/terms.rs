//! The HBM control variables `GO`, `STRAFE`, `TURN` and their named output
//! terms, read from the editable `behaviors/fuzzy_terms.lua`.

use serde::{Deserialize, Serialize};

use crate::hbm::defuzz::{Clipped, centroid_exact};
use crate::hbm::membership::Shape;

/// The behaviors-directory file that defines the output terms.
pub const TERMS_FILE: &str = "fuzzy_terms";

/// The shipped terms, used when the directory has no terms file.
pub const DEFAULT_TERMS_SOURCE: &str = include_str!("../../../behaviors/fuzzy_terms.lua");

/// A control variable. Discriminants are the Lua constants (`GO` = 1 …).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum ControlVar {
    /// Forward velocity, mm/s.
    Go = 1,
    /// Lateral velocity, mm/s (positive = left).
    Strafe = 2,
    /// Rotational velocity, deg/s (positive = counter-clockwise).
    Turn = 3,
}

impl ControlVar {
    pub const ALL: [ControlVar; 3] = [ControlVar::Go, ControlVar::Strafe, ControlVar::Turn];

    pub const fn index(self) -> usize {
        self as usize - 1
    }

    pub const fn name(self) -> &'static str {
        match self {
            ControlVar::Go => "GO",
            ControlVar::Strafe => "STRAFE",
            ControlVar::Turn => "TURN",
        }
    }

    pub fn from_lua(v: i64) -> Option<Self> {
        Self::ALL.into_iter().find(|c| *c as i64 == v)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Term {
    pub name: String,
    pub shape: Shape,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariableTerms {
    pub lo: f64,
    pub hi: f64,
    /// Sorted by name.
    pub terms: Vec<Term>,
}

impl VariableTerms {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }

    /// Defuzzify given each term's activation (max over the rules that
    /// concluded it).
    pub fn defuzzify(&self, activations: &[f64]) -> Option<f64> {
        let clipped: Vec<Clipped> = self
            .terms
            .iter()
            .zip(activations)
            .filter(|(_, a)| **a > 0.0)
            .map(|(t, a)| Clipped {
                shape: t.shape,
                level: a.min(1.0),
            })
            .collect();
        centroid_exact(&clipped, self.lo, self.hi)
    }

    pub fn names(&self) -> Vec<&str> {
        self.terms.iter().map(|t| t.name.as_str()).collect()
    }
}

/// The terms of all three control variables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TermSet {
    pub vars: [VariableTerms; 3],
}

impl TermSet {
    pub fn var(&self, v: ControlVar) -> &VariableTerms {
        &self.vars[v.index()]
    }

    /// Read the table a terms file returns:
    /// `{ GO = { range = {lo, hi}, terms = { name = {"tri", a, b, c}, ... } }, ... }`
    /// with shapes `tri`, `trap`, `up`, `down`.
    pub fn from_lua_table(t: &mlua::Table) -> Result<TermSet, String> {
        let mut vars = Vec::new();
        for v in ControlVar::ALL {
            let vt: mlua::Table = t
                .get(v.name())
                .map_err(|_| format!("{} is missing (a table with range and terms)", v.name()))?;
            let range: Vec<f64> = vt
                .get("range")
                .map_err(|_| format!("{}.range must be {{lo, hi}}", v.name()))?;
            let [lo, hi] = range[..] else {
                return Err(format!("{}.range must be {{lo, hi}}", v.name()));
            };
            if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
                return Err(format!("{}.range needs lo < hi, got {lo} {hi}", v.name()));
            }
            let terms_t: mlua::Table = vt
                .get("terms")
                .map_err(|_| format!("{}.terms must be a table of named shapes", v.name()))?;
            let mut terms = Vec::new();
            for pair in terms_t.pairs::<String, mlua::Table>() {
                let (name, spec) = pair.map_err(|e| format!("{}.terms: {e}", v.name()))?;
                let kind: String = spec
                    .get(1)
                    .map_err(|_| format!("{}.{name}: the first entry names the shape", v.name()))?;
                let p: Vec<f64> = (2..=spec.raw_len() as i64)
                    .map(|i| spec.get::<f64>(i))
                    .collect::<Result<_, _>>()
                    .map_err(|_| format!("{}.{name}: parameters must be numbers", v.name()))?;
                let shape = match (kind.as_str(), &p[..]) {
                    ("tri", &[a, b, c]) => Shape::Triangle { a, b, c },
                    ("trap", &[a, b, c, d]) => Shape::Trapezoid { a, b, c, d },
                    ("up", &[a, b]) => Shape::Ramp { start: a, end: b },
                    ("down", &[a, b]) => Shape::Ramp { start: b, end: a },
                    _ => {
                        return Err(format!(
                            "{}.{name}: unknown shape {kind} with {} parameters (use {{\"tri\", a, b, c}}, {{\"trap\", a, b, c, d}}, {{\"up\", a, b}} or {{\"down\", a, b}})",
                            v.name(),
                            p.len()
                        ));
                    }
                };
                shape
                    .validate()
                    .map_err(|e| format!("{}.{name}: {e}", v.name()))?;
                terms.push(Term { name, shape });
            }
            if terms.is_empty() {
                return Err(format!("{}.terms is empty", v.name()));
            }
            terms.sort_by(|a, b| a.name.cmp(&b.name));
            vars.push(VariableTerms { lo, hi, terms });
        }
        let vars: [VariableTerms; 3] = vars
            .try_into()
            .map_err(|_| "three variables expected".to_owned())?;
        Ok(TermSet { vars })
    }
}
