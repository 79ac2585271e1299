//! The UDP link between `ThinkingCap` Studio and robots (the envelope and messages are described below).
//!
//! A datagram is a small binary envelope ([`envelope`]: magic, version,
//! kind, sender id, session, counter, payload, optional HMAC-SHA256 tag) around a
//! payload that is either one whole message as JSON, or one chunk of a
//! larger message ([`chunk`]). Messages are defined per direction in
//! [`studio_to_robot`] and [`robot_to_studio`]; telemetry has a compact
//! wire form and a readable view ([`telemetry`]). Every conversation runs
//! in a session both sides drew at random ([`session`]), so a captured
//! datagram is refused by a robot that restarted or forgot the studio.
//!
//! No tokio, no Lua, no GUI here: both the robot's endpoint and the
//! studio's client build on this crate.

pub mod auth;
pub mod chunk;
pub mod debug;
pub mod envelope;
pub mod robot_to_studio;
pub mod session;
pub mod studio_to_robot;
pub mod tape;
pub mod telemetry;
pub mod transfer;

pub use auth::{ReplayGuard, ReplayWindow, TeamKey};
pub use envelope::{Kind, Opened, Opener, ProtocolError, Sealer};

/// The version of the message set, carried by the handshake: a robot
/// refuses the hello of a studio that speaks another one, in words the
/// older studio can read. 3 added the debugger, 4 its line breakpoints
/// and call stacks, 5 the tapes of cycles for re-runnable recordings.
pub const VERSION: u8 = 5;

/// The version of the datagram layout (the envelope), carried by every
/// datagram. It changes only when the layout does, so studios and robots
/// of different message versions still understand each other's hello
/// and refusal.
pub const ENVELOPE_VERSION: u8 = 2;

/// The largest datagram either side sends or accepts, bytes.
pub const MAX_DATAGRAM: usize = 1200;

/// The default UDP port of a robot's studio endpoint.
pub const DEFAULT_PORT: u16 = 7700;

/// A size for people: `1 MiB` for exact binary units, `1.1 MB` otherwise.
pub fn human_bytes(n: u64) -> String {
    if n >= 1 << 20 && n.is_multiple_of(1 << 20) {
        format!("{} MiB", n >> 20)
    } else if n >= 1_000_000 {
        format!("{:.1} MB", n as f64 / 1e6)
    } else if n >= 1 << 10 && n.is_multiple_of(1 << 10) {
        format!("{} KiB", n >> 10)
    } else if n >= 1000 {
        format!("{:.1} kB", n as f64 / 1e3)
    } else {
        format!("{n} B")
    }
}
