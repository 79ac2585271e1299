//! HBM — the hierarchical behavior module (paper §4; behaviors/README.md): fuzzy
//! membership and connectives, Mamdani inference with exact centroid
//! defuzzification, context-dependent blending of sub-behaviors, the
//! activation tree for introspection, and an FLL reader for controllers
//! designed with fuzzylite.

pub mod blend;
pub mod defuzz;
pub mod fll;
pub mod membership;
#[cfg(test)]
mod reference_tests;
pub mod step;
pub mod terms;
#[cfg(test)]
mod tests;
pub mod tree;

pub use blend::BlendMode;
pub use step::HbmConfig;
pub use terms::{ControlVar, TermSet};
pub use tree::HbmNode;
