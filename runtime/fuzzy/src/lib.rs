//! The fuzzy maths of the HBM, the hierarchical behavior module (paper
//! §4; `behaviors/README.md`): membership shapes and connectives
//! ([`membership`]), Mamdani inference with exact centroid
//! defuzzification ([`defuzz`]), context-dependent blending of
//! sub-behaviors ([`blend`]), the control variables and their terms
//! ([`terms`]), the activation tree for introspection ([`tree`]) and a
//! reader for controllers designed with fuzzylite ([`fll`]).
//!
//! Pure Rust, no Lua: the Lua side (`fuzzy.*`, the HBM step that runs
//! behaviors) lives with the robot's control software.

pub mod blend;
pub mod defuzz;
pub mod fll;
pub mod membership;
#[cfg(test)]
mod reference_tests;
pub mod terms;
pub mod tree;

pub use blend::BlendMode;
pub use terms::{ControlVar, TermSet};
pub use tree::HbmNode;
