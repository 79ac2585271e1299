//! `ThinkingCap` robot runtime: the control architecture of a four-legged
//! soccer robot (Herrero Pérez & Martínez Barberá, 2007) with behaviors in
//! Lua, replaced while the robot runs.
//!
//! One control cycle ([`cycle::Controller`]) runs sense → [`pam`] (LPS) →
//! [`gm`] (global state) → high-level step → HBM step → camera control →
//! [`cm`] against a [`body::Body`]; the default body is the 2D simulated
//! field of [`sim`]. The [`lua`] host gives behaviors the `chaos` library.
//!
//! Depends on `mlua` (vendored Lua 5.4), `notify`, `serde`; never on egui.

pub use tc_base::{body, field, fsutil, game, geometry, objects, rng, role};
pub use tc_sim as sim;

pub mod cli;
pub mod cm;
pub mod cycle;
pub mod embedded;
pub mod gamecontroller;
pub mod gm;
pub mod hbm;
pub mod hfsm;
pub mod interrupt;
pub mod link;
pub mod lua;
pub mod matchplay;
pub mod pam;
pub mod runner;
pub mod scenario;
pub mod tcm;
pub mod think;
pub mod watchdog;

#[cfg(test)]
pub(crate) mod testutil;
