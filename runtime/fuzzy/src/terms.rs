//! The HBM control variables `GO`, `STRAFE`, `TURN` and their named output
//! terms, read from the editable `behaviors/fuzzy_terms.lua`.

use serde::{Deserialize, Serialize};

use crate::defuzz::{Clipped, centroid_exact};
use crate::membership::Shape;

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
}
