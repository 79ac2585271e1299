//! The studio's services: the work behind the window that is not drawing
//! it — the connections to robots and their network threads
//! ([`connection`]), the embedded simulations ([`simulation`]), the
//! recorder ([`recording`]), and the fleet that ties them together
//! ([`fleet`]). Nothing here depends on egui; the window (`app`) owns a
//! [`fleet::Fleet`], calls it with the user's actions and drains what the
//! workers sent once per frame.
//!
//! The rule between the two layers: a worker never shares what the UI
//! draws. It sends frames, log lines and outcomes over channels; the UI
//! moves them into histories it owns ([`connection::Status`]) at the start
//! of a frame and draws from those without any lock.

pub mod connection;
pub mod fleet;
pub mod recording;
pub mod simulation;

use std::sync::Arc;

/// Called by a worker after it sent something, so the window draws it
/// (the app passes egui's `request_repaint`).
pub type Waker = Arc<dyn Fn() + Send + Sync>;

/// A waker that does nothing (headless use, tests).
pub fn no_waker() -> Waker {
    Arc::new(|| {})
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

/// A line of the message list (bottom right) and the status bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub level: Level,
    pub text: String,
}

impl Message {
    pub fn info(text: impl Into<String>) -> Self {
        Message {
            level: Level::Info,
            text: text.into(),
        }
    }

    pub fn error(text: impl Into<String>) -> Self {
        Message {
            level: Level::Error,
            text: text.into(),
        }
    }
}
