//! HFSM — hierarchical finite state machines on top of the HBM (paper §5,
//! `projects/README.md`): the project model shared by the robot, the
//! studio and its CLI ([`model`]); validation ([`validate`]); where in the
//! project file each part is ([`locate`]); generation of one
//! self-contained Lua file that steps the machine once per run
//! ([`codegen`]); and Lua syntax checking by compiling with Lua's own
//! parser ([`syntax`], used for state code and behavior files alike).
//!
//! Needs `mlua` to compile Lua (never to run it); no Lua host, no
//! simulator: this is what the studio's editor stands on.

pub mod canonical;
pub mod codegen;
pub mod diff;
pub mod edit;
pub mod explain;
pub mod layout;
pub mod locate;
pub mod model;
pub mod search;
pub mod syntax;
pub mod synthetic;
pub mod validate;

#[cfg(test)]
mod stock_lua_tests;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod validate_tests;

pub use model::{Machine, Project, ProjectError, State, Transition};
pub use validate::{Context, Finding, Location, Severity, validate};
