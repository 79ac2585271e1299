//! Ctrl+C (SIGINT) and SIGTERM as a request to stop: the control loop ends
//! at the next cycle boundary (the robot commands nothing more), the run's
//! summary and trace are written, and the process exits with 130. A second
//! signal exits at once. A cycle's scripts are bounded by their budgets, so
//! the loop sees the request within a cycle; should it still not have
//! ended a second after the signal ([`loop_ended`] not called), the
//! process exits then, without its summary, and says so.
//!
//! Only binaries install the handler ([`install`]); library users (tests,
//! the studio's embedded robots) are never interrupted by it.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);
static LOOP_ENDED: AtomicBool = AtomicBool::new(false);

/// How long after a signal the run's loop may take to end.
pub const GRACE: std::time::Duration = std::time::Duration::from_secs(1);

/// The run's loop has ended: what is left is writing its summary and
/// files, which the grace after a signal no longer cuts short.
pub fn loop_ended() {
    LOOP_ENDED.store(true, Ordering::Relaxed);
}

/// Whether a stop was requested.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Ask the loops to stop (what the signal handler does).
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// The exit code after an interrupted run (128 + SIGINT).
pub const EXIT_CODE: u8 = 130;

/// Install the handler on a thread of its own; the first signal sets
/// [`requested`], a second one exits the process.
pub fn install() -> std::io::Result<()> {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        .build()?;
    // The listeners are registered here, before a signal can be missed.
    let mut signals = rt.block_on(async { Signals::new() })?;
    std::thread::Builder::new()
        .name("interrupt".into())
        .spawn(move || {
            rt.block_on(async move {
                signals.next().await;
                request();
                eprintln!("interrupted: finishing cleanly (press Ctrl+C again to quit at once)");
                let _ = std::thread::Builder::new()
                    .name("interrupt-grace".into())
                    .spawn(|| {
                        std::thread::sleep(GRACE);
                        if !LOOP_ENDED.load(Ordering::Relaxed) {
                            eprintln!(
                                "interrupted: the run did not stop within {} s; quitting without its summary",
                                GRACE.as_secs()
                            );
                            std::process::exit(i32::from(EXIT_CODE));
                        }
                    });
                signals.next().await;
                std::process::exit(i32::from(EXIT_CODE));
            });
        })?;
    Ok(())
}

#[cfg(unix)]
struct Signals {
    int: tokio::signal::unix::Signal,
    term: tokio::signal::unix::Signal,
}

#[cfg(unix)]
impl Signals {
    fn new() -> std::io::Result<Self> {
        use tokio::signal::unix::{SignalKind, signal};
        Ok(Self {
            int: signal(SignalKind::interrupt())?,
            term: signal(SignalKind::terminate())?,
        })
    }

    async fn next(&mut self) {
        tokio::select! {
            _ = self.int.recv() => {}
            _ = self.term.recv() => {}
        }
    }
}

#[cfg(not(unix))]
struct Signals;

#[cfg(not(unix))]
impl Signals {
    fn new() -> std::io::Result<Self> {
        Ok(Self)
    }

    async fn next(&mut self) {
        let _ = tokio::signal::ctrl_c().await;
    }
}
