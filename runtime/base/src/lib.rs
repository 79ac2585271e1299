//! `ThinkingCap` core types, shared by the robot's control software, the
//! simulator, the harness and the studio: typed planar frames
//! ([`geometry`]), the field ([`field`]), the objects a robot perceives
//! ([`objects`]), game state and the referee's view ([`game`]), team roles
//! ([`role`]), seeded randomness ([`rng`]), the [`body::Body`] trait the
//! control cycle drives, the `GameController` wire formats
//! ([`gamecontroller`]) and atomic file writes ([`fsutil`]).
//!
//! Depends on `serde` and `thiserror` only.

pub mod body;
pub mod field;
pub mod fsutil;
pub mod game;
pub mod gamecontroller;
pub mod geometry;
pub mod objects;
pub mod rng;
pub mod role;
