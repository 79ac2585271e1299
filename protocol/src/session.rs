//! Sessions: why a captured datagram is refused however long ago it was
//! sent.
//!
//! Every datagram carries a session number inside its tag. A studio opens a
//! conversation with a hello that carries session 0 and a random nonce of
//! its own, `C`. The robot answers with a random number `R` it draws for
//! that studio (the sender id) and remembers in a bounded table. From then
//! on:
//!
//! * the studio's datagrams carry `R`, and the robot admits a datagram only
//!   if its sender's entry holds that `R` and its counter is fresh in the
//!   entry's replay window;
//! * the robot's datagrams to that studio carry `C`, and the studio admits
//!   only those (plus a bare "unknown session" notice, which only makes it
//!   say hello again).
//!
//! A robot that restarted has an empty table, and one that met many other
//! studios has forgotten the oldest: either way a captured datagram carries
//! an `R` the robot does not hold, and is refused. A replayed hello gets a
//! fresh `R` that the replayer cannot use (it cannot seal datagrams), and a
//! hello replayed within the same boot fails the sender's window, so it
//! cannot even disturb the real studio's session. Without a team key
//! (loopback only) the same checks keep stale or stray traffic out, but
//! nothing is authenticated.

use std::collections::HashMap;

use crate::auth::{ReplayWindow, random_u64};
use crate::envelope::ProtocolError;

/// Studios a robot keeps sessions for; the least recently heard is
/// forgotten first (it only has to say hello again).
pub const MAX_SESSIONS: usize = 256;

#[derive(Debug, Clone, Copy)]
struct Entry {
    robot_nonce: u64,
    studio_nonce: u64,
    window: ReplayWindow,
    heard: u64,
}

/// The robot's table of sessions, by studio sender id.
#[derive(Debug)]
pub struct Sessions {
    entries: HashMap<u64, Entry>,
    max: usize,
    clock: u64,
}

impl Default for Sessions {
    fn default() -> Self {
        Self::new(MAX_SESSIONS)
    }
}

/// A random number that is never 0 (0 means "no session yet").
pub fn nonce() -> u64 {
    loop {
        let n = random_u64();
        if n != 0 {
            return n;
        }
    }
}

impl Sessions {
    pub fn new(max: usize) -> Self {
        Self {
            entries: HashMap::new(),
            max: max.max(1),
            clock: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    fn tick(&mut self) -> u64 {
        self.clock += 1;
        self.clock
    }

    /// A hello from `sender` (its datagram's `counter`) with the studio's
    /// nonce: the robot's number for the session. A sender already known
    /// keeps its number, and its hello must be fresh in its window.
    pub fn hello(
        &mut self,
        sender: u64,
        counter: u64,
        studio_nonce: u64,
    ) -> Result<u64, ProtocolError> {
        if studio_nonce == 0 {
            return Err(ProtocolError::Malformed("a hello needs a nonce".into()));
        }
        let heard = self.tick();
        if let Some(e) = self.entries.get_mut(&sender) {
            if !e.window.check(counter) {
                return Err(ProtocolError::Replayed(counter));
            }
            e.window.accept(counter);
            e.studio_nonce = studio_nonce;
            e.heard = heard;
            return Ok(e.robot_nonce);
        }
        if self.entries.len() >= self.max {
            let oldest = self
                .entries
                .iter()
                .min_by_key(|(_, e)| e.heard)
                .map(|(s, _)| *s);
            if let Some(s) = oldest {
                self.entries.remove(&s);
            }
        }
        let mut window = ReplayWindow::default();
        window.accept(counter);
        let robot_nonce = nonce();
        self.entries.insert(
            sender,
            Entry {
                robot_nonce,
                studio_nonce,
                window,
                heard,
            },
        );
        Ok(robot_nonce)
    }

    /// Admit a datagram of an established session (not a hello).
    pub fn admit(&mut self, sender: u64, session: u64, counter: u64) -> Result<(), ProtocolError> {
        if session == 0 {
            return Err(ProtocolError::SessionRequired);
        }
        let heard = self.tick();
        let Some(e) = self.entries.get_mut(&sender) else {
            return Err(ProtocolError::UnknownSession);
        };
        if e.robot_nonce != session {
            return Err(ProtocolError::UnknownSession);
        }
        if !e.window.check(counter) {
            return Err(ProtocolError::Replayed(counter));
        }
        e.window.accept(counter);
        e.heard = heard;
        Ok(())
    }

    /// The nonce the robot's datagrams to `sender` carry.
    pub fn studio_nonce(&self, sender: u64) -> Option<u64> {
        self.entries.get(&sender).map(|e| e.studio_nonce)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_session_admits_fresh_counters_with_its_number_only() {
        let mut t = Sessions::default();
        let r = t.hello(1, 1, 77).unwrap();
        assert_ne!(r, 0);
        assert_eq!(t.studio_nonce(1), Some(77));
        assert!(t.admit(1, r, 2).is_ok());
        assert_eq!(t.admit(1, r, 2), Err(ProtocolError::Replayed(2)));
        assert_eq!(t.admit(1, r ^ 1, 3), Err(ProtocolError::UnknownSession));
        assert_eq!(t.admit(2, r, 3), Err(ProtocolError::UnknownSession));
        assert_eq!(t.admit(1, 0, 3), Err(ProtocolError::SessionRequired));
        // A fresh hello from the same studio keeps its number; a replayed
        // one is refused and changes nothing.
        assert_eq!(t.hello(1, 4, 77), Ok(r));
        assert_eq!(t.hello(1, 4, 99), Err(ProtocolError::Replayed(4)));
        assert_eq!(t.studio_nonce(1), Some(77));
    }

    #[test]
    fn a_restarted_robot_refuses_everything_of_the_old_sessions() {
        let mut before = Sessions::default();
        let r = before.hello(1, 1, 77).unwrap();
        let mut after = Sessions::default();
        assert_eq!(after.admit(1, r, 2), Err(ProtocolError::UnknownSession));
        // Replaying the old hello opens a session with a new number, which
        // the old datagrams do not carry.
        let r2 = after.hello(1, 1, 77).unwrap();
        assert_ne!(r2, r);
        assert_eq!(after.admit(1, r, 2), Err(ProtocolError::UnknownSession));
    }

    #[test]
    fn many_studios_evict_the_oldest_and_its_datagrams_stay_refused() {
        let mut t = Sessions::new(8);
        let r = t.hello(1, 1, 77).unwrap();
        for s in 100..1100 {
            t.hello(s, 1, s).unwrap();
        }
        assert_eq!(t.len(), 8, "bounded");
        assert_eq!(t.admit(1, r, 2), Err(ProtocolError::UnknownSession));
        let r2 = t.hello(1, 1, 77).unwrap();
        assert_ne!(
            r2, r,
            "a replayed hello gets a number the replayer cannot use"
        );
        assert_eq!(t.admit(1, r, 3), Err(ProtocolError::UnknownSession));
        // The most recently heard studios are the ones kept.
        assert!(t.studio_nonce(1099).is_some());
        assert!(t.studio_nonce(100).is_none());
    }
}
