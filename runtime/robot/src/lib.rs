//! The robot's control software — what would run on a real robot — after
//! the `ThinkingCap` architecture (Herrero Pérez & Martínez Barberá, 2007):
//! one control cycle ([`cycle::Controller`]) runs sense → [`pam`] (the
//! LPS) → [`gm`] (global state) → high-level step → HBM step → camera
//! control → [`cm`] against a [`body::Body`]. Behaviors are Lua, run by
//! the sandboxed [`lua`] host behind the [`watchdog`]; [`tcm`] is team
//! communication, [`link`] the studio link endpoint, [`gamecontroller`]
//! the `GameController` receiver, and [`robot::Robot`] the one robot
//! process every harness ticks.
//!
//! Never depends on the simulator (`.ci/run` checks it): a body is
//! anything that implements [`body::Body`].

pub use tc_base::{body, field, fsutil, game, geometry, names, objects, rng, role};

pub mod cm;
pub mod cycle;
pub mod debug;
pub mod echo;
pub mod gamecontroller;
pub mod gm;
pub mod hbm;
pub mod hfsm;
pub mod link;
pub mod lua;
pub mod pam;
pub mod robot;
pub mod tape;
pub mod tcm;
pub mod think;
pub mod watchdog;

/// The simulated field, for the tests (a dev-dependency only).
#[cfg(test)]
pub(crate) use tc_sim as sim;
#[cfg(test)]
pub(crate) mod testutil;
