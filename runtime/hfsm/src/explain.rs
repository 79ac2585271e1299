//! What one HFSM step tested: every transition in checking order with its
//! result, so the monitor can explain why the machine is where it is.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TransitionTest {
    /// Depth of the machine in the active path (1 = root).
    pub level: u32,
    pub machine: String,
    pub name: String,
    pub from: String,
    pub to: String,
    /// True for the one that fired (the last one tested, if any).
    pub result: bool,
}
