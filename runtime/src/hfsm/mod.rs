//! HFSM — hierarchical finite state machines on top of the HBM (paper §5,
//! projects/README.md): the project model shared by the robot, the studio and its
//! CLI; validation; generation of one self-contained Lua file that steps
//! the machine once per run.

pub mod codegen;
pub mod explain;
pub mod locate;
pub mod model;
pub mod validate;

#[cfg(test)]
mod robot_tests;
#[cfg(test)]
mod stock_lua_tests;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod validate_tests;

pub use model::{Machine, Project, ProjectError, State, Transition};
pub use validate::{Context, Finding, Location, Severity, validate};
