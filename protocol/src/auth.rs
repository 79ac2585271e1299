//! Team keys and replay protection.

use std::fmt;

/// A shared secret of the team. Never printed.
#[derive(Clone, PartialEq, Eq)]
pub struct TeamKey(Vec<u8>);

impl fmt::Debug for TeamKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("TeamKey(..)")
    }
}

/// Why a key could not be read.
#[derive(Debug, thiserror::Error)]
pub enum KeyError {
    #[error("cannot read the key file {file}: {source}")]
    Read {
        file: String,
        source: std::io::Error,
    },
    #[error("the key in {0} is shorter than 16 bytes")]
    TooShort(String),
}

impl TeamKey {
    /// A key from bytes; a hex string (64 hex digits, say) is decoded.
    pub fn from_text(text: &str) -> TeamKey {
        let t = text.trim();
        if t.len() >= 32 && t.len().is_multiple_of(2) && t.bytes().all(|b| b.is_ascii_hexdigit()) {
            let bytes = (0..t.len())
                .step_by(2)
                .filter_map(|i| u8::from_str_radix(&t[i..i + 2], 16).ok())
                .collect();
            return TeamKey(bytes);
        }
        TeamKey(t.as_bytes().to_vec())
    }

    pub fn from_bytes(bytes: &[u8]) -> TeamKey {
        TeamKey(bytes.to_vec())
    }

    /// Read a key file (text or hex; surrounding whitespace ignored).
    pub fn from_file(path: &std::path::Path) -> Result<TeamKey, KeyError> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| KeyError::Read {
            file: label.clone(),
            source,
        })?;
        let key = Self::from_text(&text);
        if key.0.len() < 16 {
            return Err(KeyError::TooShort(label));
        }
        Ok(key)
    }

    /// The variable a key can come from when no key file is given.
    pub const ENV: &'static str = "TCS_TEAM_KEY";

    /// The key of a command line: from `file` when given, else from
    /// `TCS_TEAM_KEY` when set and not blank, else none.
    pub fn from_file_or_env(file: Option<&std::path::Path>) -> Result<Option<TeamKey>, KeyError> {
        if let Some(f) = file {
            return Self::from_file(f).map(Some);
        }
        Ok(std::env::var(Self::ENV)
            .ok()
            .filter(|k| !k.trim().is_empty())
            .map(|k| Self::from_text(&k)))
    }

    /// A fresh random key (for the studio's embedded robot).
    pub fn generate() -> TeamKey {
        let mut bytes = Vec::with_capacity(32);
        let mut seed = random_u64();
        for _ in 0..32 {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            bytes.push((seed >> 33) as u8);
        }
        TeamKey(bytes)
    }

    pub fn as_bytes(&self) -> &[u8] {
        &self.0
    }
}

/// Entropy from the OS's hasher seed and the clock (enough for sender ids
/// and a generated key on loopback; a team key for the field comes from a
/// file).
pub fn random_u64() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    h.write_u32(std::process::id());
    h.finish()
}

/// Sliding-window replay protection (as in IPsec): counters must increase;
/// a late one within the window is accepted once.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReplayWindow {
    highest: u64,
    seen: u64,
    started: bool,
}

pub const REPLAY_WINDOW: u64 = 64;

impl ReplayWindow {
    /// Would `counter` be accepted? (Does not record it.)
    pub fn check(&self, counter: u64) -> bool {
        if !self.started || counter > self.highest {
            return true;
        }
        let back = self.highest - counter;
        back < REPLAY_WINDOW && self.seen & (1 << back) == 0
    }

    /// Record an accepted counter.
    pub fn accept(&mut self, counter: u64) {
        if !self.started {
            self.started = true;
            self.highest = counter;
            self.seen = 1;
        } else if counter > self.highest {
            let shift = counter - self.highest;
            self.seen = if shift >= REPLAY_WINDOW {
                0
            } else {
                self.seen << shift
            };
            self.seen |= 1;
            self.highest = counter;
        } else {
            self.seen |= 1 << (self.highest - counter);
        }
    }
}

/// Replay windows for a few senders (the studio's side: the robot it
/// talks to, one sender per robot boot). The least recently heard sender
/// is forgotten first; datagrams of a forgotten sender are still bound to
/// the studio's own session nonce, so they cannot be replayed into another
/// conversation.
#[derive(Debug, Default)]
pub struct ReplayGuard {
    windows: Vec<(u64, ReplayWindow)>,
}

/// Senders a [`ReplayGuard`] remembers.
pub const GUARDED_SENDERS: usize = 16;

impl ReplayGuard {
    /// Accept `counter` from `sender` once.
    pub fn admit(&mut self, sender: u64, counter: u64) -> bool {
        let i = match self.windows.iter().position(|(s, _)| *s == sender) {
            Some(i) => i,
            None => {
                if self.windows.len() >= GUARDED_SENDERS {
                    self.windows.remove(0);
                }
                self.windows.push((sender, ReplayWindow::default()));
                self.windows.len() - 1
            }
        };
        let (s, mut w) = self.windows.remove(i);
        let fresh = w.check(counter);
        if fresh {
            w.accept(counter);
        }
        self.windows.push((s, w));
        fresh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replay_window_accepts_each_counter_once() {
        let mut w = ReplayWindow::default();
        for c in [5, 6, 8] {
            assert!(w.check(c));
            w.accept(c);
        }
        assert!(!w.check(6), "replayed");
        assert!(w.check(7), "late but new");
        w.accept(7);
        assert!(!w.check(7));
        w.accept(200);
        assert!(!w.check(100), "too old");
        assert!(w.check(199));
    }

    #[test]
    fn the_replay_guard_admits_each_counter_once_per_sender() {
        let mut g = ReplayGuard::default();
        assert!(g.admit(1, 1));
        assert!(g.admit(2, 1), "another sender has its own window");
        assert!(!g.admit(1, 1));
        for s in 10..10 + GUARDED_SENDERS as u64 {
            assert!(g.admit(s, 5));
        }
        assert!(g.admit(1, 1), "sender 1 was forgotten: bounded memory");
    }

    #[test]
    fn keys_from_text_and_hex_and_never_printed() {
        let hex = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff";
        assert_eq!(TeamKey::from_text(hex).as_bytes().len(), 32);
        assert_eq!(
            TeamKey::from_text("  team chaos secret  \n").as_bytes(),
            b"team chaos secret"
        );
        assert_eq!(format!("{:?}", TeamKey::from_text("secret")), "TeamKey(..)");
        assert_ne!(TeamKey::generate(), TeamKey::generate());
    }
}
