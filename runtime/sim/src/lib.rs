//! The 2D simulated field that plays the robot's body (no AIBO at hand):
//! field geometry, ball physics, omnidirectional walkers with kicks, a
//! pan-only camera, noisy odometry and a referee. Seeded; runs as fast as
//! the CPU allows or in real time (the harness's runner paces it); and the
//! built-in referee's `GameController` sender ([`gc_sender`]).
//!
//! Depends on the core types only: the robot's control software never
//! depends on this crate.

pub mod ball;
pub mod camera;
pub mod gc_sender;
pub mod kick;
pub mod referee;
pub mod snapshot;
pub mod walker;
pub mod world;

pub use world::{SimBody, SimConfig, World, WorldEvent};
