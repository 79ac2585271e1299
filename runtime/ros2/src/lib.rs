//! The ROS 2 body: the robot's control software ([`tc_robot`]) on any
//! robot that speaks ROS 2, over DDS with `ros2-client` (pure Rust, on
//! `RustDDS`), so nothing of ROS needs to be installed.
//!
//! - [`msg`]: the standard messages, field by field (CDR via serde);
//! - [`config`]: namespace, domain, topic names, frames, class ids,
//!   timeouts, interfaces (`ros2.toml`);
//! - [`inputs`]: the body's rules, DDS-free: messages checked, dropped and
//!   counted; odometry into displacement; detections into ρ/θ; stale
//!   inputs halt the walk;
//! - [`body`]: the DDS participant and node, a [`tc_base::body::Body`];
//! - [`state`]: what ROS's viewers show (pose, LPS markers, HFSM path);
//! - [`runner`]: `robot ros2`, the real-time loop around `Robot::tick`.
//!
//! Like the robot crate, never depends on the simulator.

pub mod body;
pub mod config;
pub mod inputs;
pub mod msg;
pub mod runner;
pub mod state;

pub use body::{Ros2Body, Ros2Error};
pub use config::Ros2Config;
pub use runner::{Ros2RunConfig, Ros2RunError, Ros2Runner, Ros2Summary};
