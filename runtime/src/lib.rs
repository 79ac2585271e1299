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

pub mod body;
pub mod cli;
pub mod cm;
pub mod cycle;
pub mod embedded;
pub mod field;
pub mod fsutil;
pub mod game;
pub mod gamecontroller;
pub mod geometry;
pub mod gm;
pub mod hbm;
pub mod hfsm;
pub mod interrupt;
pub mod link;
pub mod lua;
pub mod matchplay;
pub mod objects;
pub mod pam;
pub mod rng;
pub mod role;
pub mod runner;
pub mod scenario;
pub mod sim;
pub mod tcm;
pub mod think;
pub mod watchdog;

#[cfg(test)]
pub(crate) mod testutil;
