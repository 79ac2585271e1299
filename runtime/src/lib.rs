//! `ThinkingCap` robot runtime: the harness that runs the robot's control
//! software ([`tc_robot`]) on the simulated field ([`tc_sim`]) — the single
//! robot runner, simulated matches, the robots embedded in the studio,
//! the scenarios, and the `robot` command line itself ([`cli`]: the
//! binary is one call to it, and tests run it in a child process).
//!
//! The modules of the crates below are re-exported under their old paths
//! (`runtime::cycle`, `runtime::sim`, …). Never depends on egui.

pub use tc_base::{body, field, fsutil, game, geometry, names, objects, rng, role};
pub use tc_robot::{
    cm, cycle, gamecontroller, gm, hbm, hfsm, link, lua, pam, robot, tape, tcm, think, watchdog,
};
pub use tc_sim as sim;

pub mod cli;
pub mod embedded;
pub mod interrupt;
pub mod matchplay;
pub mod recording;
pub mod runner;
pub mod scenario;
pub mod tournament;
pub mod whatif;

/// An error with its causes, each said once: a cause whose words the
/// message already holds is not repeated (typed errors here name their
/// cause in their own message).
pub fn error_chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let words = c.to_string();
        if !text.contains(&words) {
            text.push_str(": ");
            text.push_str(&words);
        }
        cause = c.source();
    }
    text
}
