//! `ThinkingCap` core types, shared by the robot's control software, the
//! simulator, the harness and the studio: typed planar frames
//! ([`geometry`]), the field ([`field`]), the objects a robot perceives
//! ([`objects`]), game state and the referee's view ([`game`]), team roles
//! ([`role`]), seeded randomness ([`rng`]), the [`body::Body`] trait the
//! control cycle drives, datagram ports on UDP or inside the process
//! ([`datagram`]), the `GameController` wire formats
//! ([`gamecontroller`]), atomic file writes ([`fsutil`]) and threads'
//! CPU clocks ([`thread_cpu`]).
//!
//! Depends on `serde` and `thiserror` only.

pub mod body;
pub mod datagram;
pub mod field;
pub mod fsutil;
pub mod game;
pub mod gamecontroller;
pub mod geometry;
pub mod names;
pub mod objects;
pub mod rng;
pub mod role;
pub mod thread_cpu;
