//! HFSM projects ([`tc_hfsm`]), and the tests of HFSMs running on a robot.

pub use tc_hfsm::{
    Context, Finding, Location, Machine, Project, ProjectError, Severity, State, Transition,
    canonical, codegen, diff, edit, explain, layout, locate, model, search, synthetic, validate,
};

#[cfg(test)]
mod robot_tests;
