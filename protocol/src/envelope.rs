//! The datagram envelope, little-endian:
//!
//! | bytes | field |
//! |---|---|
//! | 0..4 | magic `TCSP` |
//! | 4 | datagram layout version (`ENVELOPE_VERSION`; the message set's version is in the hello) |
//! | 5 | kind: 0 message (JSON), 1 chunk |
//! | 6 | flags: bit 0 = HMAC tag present |
//! | 7 | reserved, 0 |
//! | 8..16 | sender id (random per endpoint) |
//! | 16..24 | session (see [`crate::session`]; 0 only on a studio's hello) |
//! | 24..32 | counter (per sender, increasing) |
//! | 32..34 | payload length n |
//! | 34..34+n | payload |
//! | +32 | HMAC-SHA256 over everything before it (when flagged) |
//!
//! Nothing may follow; the whole datagram is at most [`crate::MAX_DATAGRAM`].
//! The opener checks layout and tag only; which counters and sessions are
//! fresh is decided by the receiver's session table or replay guard.

use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;

use crate::auth::{TeamKey, random_u64};
use crate::{ENVELOPE_VERSION, MAX_DATAGRAM};

pub const MAGIC: [u8; 4] = *b"TCSP";
pub const HEADER_LEN: usize = 34;
pub const TAG_LEN: usize = 32;
/// The most payload one datagram can carry with a tag.
pub const MAX_PAYLOAD: usize = MAX_DATAGRAM - HEADER_LEN - TAG_LEN;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Message = 0,
    Chunk = 1,
}

/// Why a datagram (or a message) was refused. Each is counted by the
/// receiver; none panics.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProtocolError {
    #[error("datagram too short ({0} bytes)")]
    Truncated(usize),
    #[error("datagram too long ({0} bytes, at most {MAX_DATAGRAM})")]
    Oversized(usize),
    #[error("not a ThinkingCap Studio datagram")]
    BadMagic,
    #[error("datagram layout version {got}, this side speaks {ENVELOPE_VERSION}")]
    WrongVersion { got: u8 },
    #[error("unknown datagram kind {0}")]
    BadKind(u8),
    #[error("{0} bytes after the end of the datagram")]
    TrailingBytes(usize),
    #[error("the datagram carries no authentication tag, but a team key is configured")]
    Unauthenticated,
    #[error("the datagram carries an authentication tag, but no team key is configured")]
    UnexpectedTag,
    #[error("authentication failed (wrong team key, or the datagram was altered)")]
    BadMac,
    #[error("replayed or too old (counter {0})")]
    Replayed(u64),
    #[error("no such session (the robot restarted or forgot this studio): say hello again")]
    UnknownSession,
    #[error("only a hello may come without a session")]
    SessionRequired,
    #[error("too large: {}, limit {}", crate::human_bytes(*bytes), crate::human_bytes(*limit))]
    TooLarge { bytes: u64, limit: u64 },
    #[error("malformed message: {0}")]
    Malformed(String),
    #[error("cannot encode the message: {0}")]
    Unencodable(String),
}

type HmacSha256 = Hmac<Sha256>;

fn tag(key: &TeamKey, data: &[u8]) -> [u8; TAG_LEN] {
    let mut mac = <HmacSha256 as KeyInit>::new_from_slice(key.as_bytes())
        .expect("HMAC takes keys of any length");
    mac.update(data);
    mac.finalize().into_bytes().into()
}

/// Writes datagrams for one sender: a random sender id, an increasing
/// counter, the tag when a key is set.
#[derive(Debug)]
pub struct Sealer {
    key: Option<TeamKey>,
    sender: u64,
    counter: u64,
}

impl Sealer {
    pub fn new(key: Option<TeamKey>) -> Self {
        Self {
            key,
            sender: random_u64(),
            counter: 0,
        }
    }

    pub fn sender(&self) -> u64 {
        self.sender
    }

    /// One datagram of `session` around `payload` (at most [`MAX_PAYLOAD`] bytes).
    pub fn seal(
        &mut self,
        kind: Kind,
        session: u64,
        payload: &[u8],
    ) -> Result<Vec<u8>, ProtocolError> {
        let total = HEADER_LEN + payload.len() + if self.key.is_some() { TAG_LEN } else { 0 };
        if total > MAX_DATAGRAM {
            return Err(ProtocolError::Oversized(total));
        }
        self.counter += 1;
        let mut d = Vec::with_capacity(total);
        d.extend_from_slice(&MAGIC);
        d.push(ENVELOPE_VERSION);
        d.push(kind as u8);
        d.push(u8::from(self.key.is_some()));
        d.push(0);
        d.extend_from_slice(&self.sender.to_le_bytes());
        d.extend_from_slice(&session.to_le_bytes());
        d.extend_from_slice(&self.counter.to_le_bytes());
        d.extend_from_slice(&(payload.len() as u16).to_le_bytes());
        d.extend_from_slice(payload);
        if let Some(key) = &self.key {
            let t = tag(key, &d);
            d.extend_from_slice(&t);
        }
        Ok(d)
    }
}

/// A datagram that passed every check.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Opened {
    pub kind: Kind,
    pub sender: u64,
    pub session: u64,
    pub counter: u64,
    pub payload: Vec<u8>,
}

/// A datagram's fields, unchecked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Parsed<'a> {
    pub kind: Kind,
    pub sender: u64,
    pub session: u64,
    pub counter: u64,
    pub payload: &'a [u8],
    pub tag: Option<&'a [u8]>,
}

/// Checks datagrams: layout, version, tag.
#[derive(Debug)]
pub struct Opener {
    key: Option<TeamKey>,
}

impl Opener {
    pub fn new(key: Option<TeamKey>) -> Self {
        Self { key }
    }

    /// Parse without checking the tag or the counter (for tests and tools).
    pub fn parse(d: &[u8]) -> Result<Parsed<'_>, ProtocolError> {
        if d.len() > MAX_DATAGRAM {
            return Err(ProtocolError::Oversized(d.len()));
        }
        if d.len() < HEADER_LEN {
            return Err(ProtocolError::Truncated(d.len()));
        }
        if d[0..4] != MAGIC {
            return Err(ProtocolError::BadMagic);
        }
        if d[4] != ENVELOPE_VERSION {
            return Err(ProtocolError::WrongVersion { got: d[4] });
        }
        let kind = match d[5] {
            0 => Kind::Message,
            1 => Kind::Chunk,
            k => return Err(ProtocolError::BadKind(k)),
        };
        let tagged = d[6] & 1 == 1;
        if d[6] & !1 != 0 || d[7] != 0 {
            return Err(ProtocolError::Malformed("reserved bits set".into()));
        }
        let u64_at = |i: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&d[i..i + 8]);
            u64::from_le_bytes(b)
        };
        let sender = u64_at(8);
        let session = u64_at(16);
        let counter = u64_at(24);
        let n = usize::from(u16::from_le_bytes([d[32], d[33]]));
        let end = HEADER_LEN + n;
        let total = end + if tagged { TAG_LEN } else { 0 };
        if d.len() < total {
            return Err(ProtocolError::Truncated(d.len()));
        }
        if d.len() > total {
            return Err(ProtocolError::TrailingBytes(d.len() - total));
        }
        Ok(Parsed {
            kind,
            sender,
            session,
            counter,
            payload: &d[HEADER_LEN..end],
            tag: tagged.then(|| &d[end..total]),
        })
    }

    /// Check a datagram's layout and tag (not whether it is fresh).
    pub fn open(&self, d: &[u8]) -> Result<Opened, ProtocolError> {
        let p = Self::parse(d)?;
        match (&self.key, p.tag) {
            (Some(_), None) => return Err(ProtocolError::Unauthenticated),
            (None, Some(_)) => return Err(ProtocolError::UnexpectedTag),
            (Some(key), Some(t)) => {
                let mut mac = <HmacSha256 as KeyInit>::new_from_slice(key.as_bytes())
                    .map_err(|_| ProtocolError::BadMac)?;
                mac.update(&d[..d.len() - TAG_LEN]);
                mac.verify_slice(t).map_err(|_| ProtocolError::BadMac)?;
            }
            (None, None) => {}
        }
        Ok(Opened {
            kind: p.kind,
            sender: p.sender,
            session: p.session,
            counter: p.counter,
            payload: p.payload.to_vec(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key() -> TeamKey {
        TeamKey::from_text("a team key of some length")
    }

    #[test]
    fn sealed_datagrams_open() {
        let mut s = Sealer::new(Some(key()));
        let o = Opener::new(Some(key()));
        let d = s.seal(Kind::Message, 7, b"{\"type\":\"ping\"}").unwrap();
        let opened = o.open(&d).unwrap();
        assert_eq!(opened.payload, b"{\"type\":\"ping\"}");
        assert_eq!(opened.sender, s.sender());
        assert_eq!((opened.session, opened.counter), (7, 1));
        let mut s = Sealer::new(None);
        let o = Opener::new(None);
        assert_eq!(
            o.open(&s.seal(Kind::Chunk, 1, b"x").unwrap()).unwrap().kind,
            Kind::Chunk
        );
    }

    #[test]
    fn every_rejection_path_rejects() {
        let mut s = Sealer::new(Some(key()));
        let good = s.seal(Kind::Message, 3, b"hello").unwrap();
        let o = Opener::new(Some(key()));
        // Wrong version.
        let mut v = good.clone();
        v[4] = ENVELOPE_VERSION + 1;
        assert_eq!(
            o.open(&v),
            Err(ProtocolError::WrongVersion {
                got: ENVELOPE_VERSION + 1
            })
        );
        // Bad magic.
        let mut m = good.clone();
        m[0] = b'X';
        assert_eq!(o.open(&m), Err(ProtocolError::BadMagic));
        // Truncated anywhere.
        for cut in [0, 10, HEADER_LEN, good.len() - 1] {
            assert!(
                matches!(o.open(&good[..cut]), Err(ProtocolError::Truncated(_))),
                "cut {cut}"
            );
        }
        // Trailing garbage.
        let mut t = good.clone();
        t.push(0);
        assert_eq!(o.open(&t), Err(ProtocolError::TrailingBytes(1)));
        // Oversized.
        assert!(matches!(
            o.open(&vec![0; MAX_DATAGRAM + 1]),
            Err(ProtocolError::Oversized(_))
        ));
        // Altered payload or tag: bad MAC.
        let mut a = good.clone();
        a[HEADER_LEN] ^= 1;
        assert_eq!(o.open(&a), Err(ProtocolError::BadMac));
        // Wrong key.
        let other = Opener::new(Some(TeamKey::from_text("another key entirely")));
        assert_eq!(other.open(&good), Err(ProtocolError::BadMac));
        // Missing tag with a key configured, and a tag without a key.
        let mut plain = Sealer::new(None);
        assert_eq!(
            o.open(&plain.seal(Kind::Message, 3, b"x").unwrap()),
            Err(ProtocolError::Unauthenticated)
        );
        assert_eq!(
            Opener::new(None).open(&good),
            Err(ProtocolError::UnexpectedTag)
        );
        // Unknown kind and reserved bits.
        let mut k = good.clone();
        k[5] = 9;
        assert_eq!(o.open(&k), Err(ProtocolError::BadKind(9)));
        // The session is inside the tag: changing it is an alteration.
        let mut sess = good.clone();
        sess[16] ^= 1;
        assert_eq!(o.open(&sess), Err(ProtocolError::BadMac));
        // Finally the good one opens (freshness is the session table's job).
        assert_eq!(o.open(&good).unwrap().session, 3);
    }

    #[test]
    fn payloads_that_do_not_fit_are_refused_when_sealing() {
        let mut s = Sealer::new(Some(key()));
        assert!(s.seal(Kind::Message, 1, &vec![0; MAX_PAYLOAD]).is_ok());
        assert!(matches!(
            s.seal(Kind::Message, 1, &vec![0; MAX_PAYLOAD + 1]),
            Err(ProtocolError::Oversized(_))
        ));
    }
}
