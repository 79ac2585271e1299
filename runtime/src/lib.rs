//! `ThinkingCap` robot runtime: the harness that runs the robot's control
//! software ([`tc_robot`]) on the simulated field ([`tc_sim`]) — the single
//! robot runner, simulated matches, the robots embedded in the studio,
//! the scenarios (the `robot` binary's command line is in `src/cli.rs`,
//! part of the binary).
//!
//! The modules of the crates below are re-exported under their old paths
//! (`runtime::cycle`, `runtime::sim`, …). Never depends on egui.

pub use tc_base::{body, field, fsutil, game, geometry, objects, rng, role};
pub use tc_robot::{
    cm, cycle, gamecontroller, gm, hbm, hfsm, link, lua, pam, robot, tape, tcm, think, watchdog,
};
pub use tc_sim as sim;

pub mod embedded;
pub mod interrupt;
pub mod matchplay;
pub mod recording;
pub mod runner;
pub mod scenario;
pub mod whatif;
