//! HBM — the hierarchical behavior module (paper §4; behaviors/README.md): fuzzy
//! membership and connectives, Mamdani inference with exact centroid
//! defuzzification, context-dependent blending of sub-behaviors, the
//! activation tree for introspection, and an FLL reader for controllers
//! designed with fuzzylite.

pub use tc_fuzzy::{blend, defuzz, fll, membership, terms, tree};

pub mod step;
#[cfg(test)]
mod tests;

pub use blend::BlendMode;
pub use step::HbmConfig;
pub use terms::{ControlVar, TermSet};
pub use tree::HbmNode;
