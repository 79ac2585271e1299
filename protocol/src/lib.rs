//! The UDP link between `ThinkingCap` Studio and robots (the envelope and messages are described below).
//!
//! A datagram is a small binary envelope ([`envelope`]: magic, version,
//! kind, sender id and counter, payload, optional HMAC-SHA256 tag) around a
//! payload that is either one whole message as JSON, or one chunk of a
//! larger message ([`chunk`]). Messages are defined per direction in
//! [`studio_to_robot`] and [`robot_to_studio`]; telemetry has a compact
//! wire form and a readable view ([`telemetry`]).
//!
//! No tokio, no Lua, no GUI here: both the robot's endpoint and the
//! studio's client build on this crate.

pub mod auth;
pub mod chunk;
pub mod envelope;
pub mod robot_to_studio;
pub mod studio_to_robot;
pub mod telemetry;
pub mod transfer;

pub use auth::{ReplayWindow, TeamKey};
pub use envelope::{Kind, Opened, Opener, ProtocolError, Sealer};

/// The protocol version carried by every datagram and the handshake.
pub const VERSION: u8 = 1;

/// The largest datagram either side sends or accepts, bytes.
pub const MAX_DATAGRAM: usize = 1200;

/// The default UDP port of a robot's studio endpoint.
pub const DEFAULT_PORT: u16 = 7700;
