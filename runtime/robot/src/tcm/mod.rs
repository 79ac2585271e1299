//! TCM — team communication (the coordination calls of behaviors/README.md, and the SPL message budget): the team
//! message (`message`, at most 128 bytes), and each robot's view of its
//! team (`team`: teammates aged, dynamic roles, ball booking, a send
//! schedule that respects the message budget). The transport between
//! robot runtimes is UDP; the logic here has no I/O, so it is tested over
//! simulated lossy channels.

pub mod message;
pub mod team;
pub mod udp;

pub use message::{BookingState, TeamMessage};
pub use team::{OwnState, TcmConfig, TeamState};
