//! The Lua host (the README's section on scripts): a sandboxed Lua 5.4 state per robot with the
//! `chaos` library, per-cycle instruction/wall-time budgets and a memory
//! limit, the three loading strategies with hot replacement, and typed
//! persistent globals.

mod cfn;
pub mod chaos;
pub mod error;
pub mod eval;
pub mod frames;
pub mod fuzzy_api;
pub mod globals;
pub mod host;
pub mod limits;
pub mod line_debug;
pub mod pattern;
pub mod sandbox;
pub mod scripts;
pub mod stdlib;
pub use tc_hfsm::syntax;
pub mod terms_table;
pub mod watch;
pub mod work;

#[cfg(test)]
mod tests;

pub use chaos::{BehaviorInfo, ChaosInputs, ChaosOutputs};
pub use error::{ScriptError, ScriptErrorKind};
pub use host::{HostError, LuaHost};
pub use limits::LuaLimits;
pub use scripts::{LoadStrategy, ScriptEvent, ScriptStore};
/// The terms file's script name (`fuzzy_terms.lua` in a behaviors folder).
pub use tc_fuzzy::terms::TERMS_FILE as TERMS_FILE_NAME;
