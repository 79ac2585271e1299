//! Messages larger than one datagram travel as chunks:
//!
//! | bytes | field |
//! |---|---|
//! | 0..8 | message id (per sender) |
//! | 8..10 | chunk index |
//! | 10..12 | chunk count |
//! | 12..16 | total length of the message |
//! | 16..48 | SHA-256 of the whole message |
//! | 48.. | the chunk's bytes |
//!
//! The [`Reassembler`] keeps partial messages for a while, within a memory
//! bound, ignores duplicates, and hands out a message only when every chunk
//! arrived and the checksum of the whole matches.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use sha2::{Digest, Sha256};

use crate::envelope::{MAX_PAYLOAD, ProtocolError};

pub const CHUNK_HEADER: usize = 48;
/// Bytes of message per chunk.
pub const CHUNK_DATA: usize = 1024;
const _: () = assert!(CHUNK_HEADER + CHUNK_DATA <= MAX_PAYLOAD);

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chunk {
    pub msg_id: u64,
    pub index: u16,
    pub count: u16,
    pub total_len: u32,
    pub checksum: [u8; 32],
    pub data: Vec<u8>,
}

pub fn checksum(bytes: &[u8]) -> [u8; 32] {
    Sha256::digest(bytes).into()
}

/// Split a message into chunks.
pub fn split(msg_id: u64, message: &[u8]) -> Result<Vec<Chunk>, ProtocolError> {
    let count = message.len().div_ceil(CHUNK_DATA).max(1);
    let count = u16::try_from(count).map_err(|_| {
        ProtocolError::Malformed(format!("message of {} bytes is too large", message.len()))
    })?;
    let total_len = u32::try_from(message.len())
        .map_err(|_| ProtocolError::Malformed("message too large".into()))?;
    let sum = checksum(message);
    Ok((0..count)
        .map(|i| {
            let start = usize::from(i) * CHUNK_DATA;
            let end = (start + CHUNK_DATA).min(message.len());
            Chunk {
                msg_id,
                index: i,
                count,
                total_len,
                checksum: sum,
                data: message[start..end].to_vec(),
            }
        })
        .collect())
}

impl Chunk {
    pub fn encode(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(CHUNK_HEADER + self.data.len());
        b.extend_from_slice(&self.msg_id.to_le_bytes());
        b.extend_from_slice(&self.index.to_le_bytes());
        b.extend_from_slice(&self.count.to_le_bytes());
        b.extend_from_slice(&self.total_len.to_le_bytes());
        b.extend_from_slice(&self.checksum);
        b.extend_from_slice(&self.data);
        b
    }

    pub fn decode(b: &[u8]) -> Result<Chunk, ProtocolError> {
        if b.len() < CHUNK_HEADER {
            return Err(ProtocolError::Truncated(b.len()));
        }
        let mut id = [0u8; 8];
        id.copy_from_slice(&b[0..8]);
        let index = u16::from_le_bytes([b[8], b[9]]);
        let count = u16::from_le_bytes([b[10], b[11]]);
        let total_len = u32::from_le_bytes([b[12], b[13], b[14], b[15]]);
        let mut sum = [0u8; 32];
        sum.copy_from_slice(&b[16..48]);
        let data = b[CHUNK_HEADER..].to_vec();
        if count == 0 || index >= count {
            return Err(ProtocolError::Malformed(format!(
                "chunk {index} of {count}"
            )));
        }
        let expected = if index + 1 == count {
            (total_len as usize).checked_sub(usize::from(index) * CHUNK_DATA)
        } else {
            Some(CHUNK_DATA)
        };
        if expected != Some(data.len())
            || (total_len as usize).div_ceil(CHUNK_DATA).max(1) != usize::from(count)
        {
            return Err(ProtocolError::Malformed(
                "chunk size does not match the message length".into(),
            ));
        }
        Ok(Chunk {
            msg_id: u64::from_le_bytes(id),
            index,
            count,
            total_len,
            checksum: sum,
            data,
        })
    }
}

#[derive(Debug)]
struct Partial {
    count: u16,
    total_len: u32,
    checksum: [u8; 32],
    parts: Vec<Option<Vec<u8>>>,
    received: u16,
    /// Bytes this partial message holds (its chunks and its slot table).
    held: usize,
    /// When its last new chunk arrived.
    active: Instant,
}

/// What adding a chunk did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Progress {
    /// Still waiting; the indices not received yet.
    Waiting { missing: Vec<u16> },
    /// Complete and verified.
    Complete(Vec<u8>),
}

/// Limits of the reassembler.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReassemblyLimits {
    /// A partial message with no new chunk for this long is dropped.
    pub timeout: Duration,
    /// Total bytes of all partial messages.
    pub max_bytes: usize,
    /// The largest message accepted; also what one sender may hold.
    pub max_message: usize,
}

impl Default for ReassemblyLimits {
    fn default() -> Self {
        Self {
            timeout: Duration::from_secs(10),
            max_bytes: 4 << 20,
            max_message: MAX_MESSAGE,
        }
    }
}

/// The largest message either side accepts by default (a push's JSON).
pub const MAX_MESSAGE: usize = 1 << 20;

/// Bytes charged per chunk slot of a partial message.
const SLOT_BYTES: usize = 32;

/// Reassembles chunked messages within a memory bound that no sender can
/// take for itself: memory is charged for the chunks that arrived (not for
/// the length a first chunk claims), one sender holds at most one
/// message's worth, and when the whole budget is in use the partial message
/// that has been idle longest makes room. Only datagrams a receiver
/// admitted (tag, session, counter) should reach it.
#[derive(Debug, Default)]
pub struct Reassembler {
    pub limits: ReassemblyLimits,
    partial: HashMap<(u64, u64), Partial>,
    bytes: usize,
    /// Partial messages dropped (timeout, memory bound, checksum).
    pub dropped: u64,
}

impl Reassembler {
    pub fn new(limits: ReassemblyLimits) -> Self {
        Self {
            limits,
            ..Self::default()
        }
    }

    /// Forget partial messages idle for longer than the timeout.
    pub fn expire(&mut self, now: Instant) {
        let timeout = self.limits.timeout;
        let before = self.partial.len();
        let mut freed = 0;
        self.partial.retain(|_, p| {
            let keep = now.saturating_duration_since(p.active) < timeout;
            if !keep {
                freed += p.held;
            }
            keep
        });
        self.bytes -= freed;
        self.dropped += (before - self.partial.len()) as u64;
    }

    /// Bytes held by partial messages.
    pub fn held_bytes(&self) -> usize {
        self.bytes
    }

    /// Partial messages held.
    pub fn partial_messages(&self) -> usize {
        self.partial.len()
    }

    fn held_by(&self, sender: u64) -> usize {
        self.partial
            .iter()
            .filter(|((s, _), _)| *s == sender)
            .map(|(_, p)| p.held)
            .sum()
    }

    /// Drop the partial message idle longest among those `eligible` picks;
    /// false when there is none.
    fn evict(&mut self, keep: (u64, u64), eligible: impl Fn(u64) -> bool) -> bool {
        let victim = self
            .partial
            .iter()
            .filter(|(k, _)| **k != keep && eligible(k.0))
            .min_by_key(|(_, p)| p.active)
            .map(|(k, _)| *k);
        match victim.and_then(|k| self.partial.remove(&k)) {
            Some(p) => {
                self.bytes -= p.held;
                self.dropped += 1;
                true
            }
            None => false,
        }
    }

    /// Make room for `more` bytes of `key`'s sender: first within the
    /// sender's own allowance, then within the whole budget.
    fn make_room(&mut self, key: (u64, u64), more: usize) -> Result<(), ProtocolError> {
        let sender = key.0;
        let own_limit = self.limits.max_message + SLOT_BYTES * usize::from(u16::MAX);
        while self.held_by(sender) + more > own_limit {
            if !self.evict(key, |s| s == sender) {
                break;
            }
        }
        while self.bytes + more > self.limits.max_bytes {
            if !self.evict(key, |_| true) {
                self.dropped += 1;
                return Err(ProtocolError::Malformed(
                    "the reassembly budget is in use: try again".into(),
                ));
            }
        }
        Ok(())
    }

    /// Add a chunk from `sender`.
    pub fn add(
        &mut self,
        sender: u64,
        chunk: Chunk,
        now: Instant,
    ) -> Result<Progress, ProtocolError> {
        self.expire(now);
        let key = (sender, chunk.msg_id);
        let total = chunk.total_len as usize;
        if total > self.limits.max_message {
            return Err(ProtocolError::TooLarge {
                bytes: total as u64,
                limit: self.limits.max_message as u64,
            });
        }
        if !self.partial.contains_key(&key) {
            let slots = SLOT_BYTES * usize::from(chunk.count);
            self.make_room(key, slots + chunk.data.len())?;
            self.bytes += slots;
            self.partial.insert(
                key,
                Partial {
                    count: chunk.count,
                    total_len: chunk.total_len,
                    checksum: chunk.checksum,
                    parts: vec![None; usize::from(chunk.count)],
                    received: 0,
                    held: slots,
                    active: now,
                },
            );
        }
        let Some(p) = self.partial.get(&key) else {
            return Err(ProtocolError::Malformed("lost partial message".into()));
        };
        if p.count != chunk.count || p.total_len != chunk.total_len || p.checksum != chunk.checksum
        {
            return Err(ProtocolError::Malformed(
                "chunk does not belong to the message with its id".into(),
            ));
        }
        let new = p.parts[usize::from(chunk.index)].is_none();
        if new {
            self.make_room(key, chunk.data.len())?;
        }
        let Some(p) = self.partial.get_mut(&key) else {
            return Err(ProtocolError::Malformed("lost partial message".into()));
        };
        if new {
            p.held += chunk.data.len();
            self.bytes += chunk.data.len();
            p.parts[usize::from(chunk.index)] = Some(chunk.data);
            p.received += 1;
            p.active = now;
        }
        if p.received < p.count {
            let missing = p
                .parts
                .iter()
                .enumerate()
                .filter(|(_, x)| x.is_none())
                .map(|(i, _)| i as u16)
                .collect();
            return Ok(Progress::Waiting { missing });
        }
        let Some(p) = self.partial.remove(&key) else {
            return Err(ProtocolError::Malformed("lost partial message".into()));
        };
        self.bytes -= p.held;
        let whole: Vec<u8> = p.parts.into_iter().flatten().flatten().collect();
        if checksum(&whole) != p.checksum {
            self.dropped += 1;
            return Err(ProtocolError::Malformed(
                "checksum of the reassembled message does not match".into(),
            ));
        }
        Ok(Progress::Complete(whole))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_and_reassemble_in_any_order_with_duplicates() {
        let msg: Vec<u8> = (0..5000u32).map(|i| (i % 251) as u8).collect();
        let chunks = split(7, &msg).unwrap();
        assert_eq!(chunks.len(), 5);
        let mut r = Reassembler::default();
        let now = Instant::now();
        let order = [3, 0, 3, 4, 1, 0, 2];
        let mut done = None;
        for (k, &i) in order.iter().enumerate() {
            let c = Chunk::decode(&chunks[i].encode()).unwrap();
            match r.add(1, c, now).unwrap() {
                Progress::Complete(m) => {
                    assert_eq!(k, order.len() - 1);
                    done = Some(m);
                }
                Progress::Waiting { missing } => assert!(!missing.is_empty()),
            }
        }
        assert_eq!(done.unwrap(), msg);
        assert_eq!(r.held_bytes(), 0);
    }

    #[test]
    fn a_corrupted_chunk_fails_the_checksum_and_nothing_is_delivered() {
        let msg = vec![1u8; 3000];
        let mut chunks = split(1, &msg).unwrap();
        chunks[1].data[5] ^= 0xff;
        let mut r = Reassembler::default();
        let now = Instant::now();
        r.add(1, chunks[0].clone(), now).unwrap();
        r.add(1, chunks[1].clone(), now).unwrap();
        assert!(r.add(1, chunks[2].clone(), now).is_err());
        assert_eq!(r.dropped, 1);
    }

    #[test]
    fn partial_messages_expire_and_memory_is_bounded() {
        let mut r = Reassembler::new(ReassemblyLimits {
            timeout: Duration::from_secs(1),
            max_bytes: 10_000,
            max_message: 8_000,
        });
        let now = Instant::now();
        let a = split(1, &vec![0u8; 6000]).unwrap();
        for c in &a[..5] {
            r.add(9, c.clone(), now).unwrap();
        }
        assert!(r.held_bytes() >= 5 * CHUNK_DATA && r.held_bytes() <= r.limits.max_bytes);
        assert_eq!(
            r.add(9, split(3, &vec![0u8; 9000]).unwrap()[0].clone(), now),
            Err(ProtocolError::TooLarge {
                bytes: 9000,
                limit: 8000
            }),
            "too large, with the figures"
        );
        r.expire(now + Duration::from_secs(2));
        assert_eq!(r.held_bytes(), 0);
        assert_eq!(r.dropped, 1);
    }

    #[test]
    fn forged_first_chunks_claiming_the_maximum_cannot_starve_a_real_push() {
        // The default budget is four maximal messages. Five senders each
        // send only the first chunk of a message claiming 1 MiB: that
        // reserves nothing but what arrived, and a real push of 600 kB
        // from a sixth completes at once.
        let mut r = Reassembler::default();
        let now = Instant::now();
        for s in 0..5u64 {
            let forged = Chunk {
                msg_id: 1,
                index: 0,
                count: (MAX_MESSAGE / CHUNK_DATA) as u16,
                total_len: MAX_MESSAGE as u32,
                checksum: [0; 32],
                data: vec![0; CHUNK_DATA],
            };
            r.add(100 + s, forged, now).unwrap();
        }
        let msg: Vec<u8> = (0..600_000u32).map(|i| (i % 253) as u8).collect();
        let mut done = None;
        for c in split(7, &msg).unwrap() {
            if let Progress::Complete(m) = r.add(1, c, now).unwrap() {
                done = Some(m);
            }
        }
        assert_eq!(done.unwrap(), msg);
    }

    #[test]
    fn one_sender_holds_at_most_one_message_and_idle_partials_make_room() {
        let mut r = Reassembler::default();
        let t0 = Instant::now();
        // A greedy sender streams almost-complete messages without ever
        // finishing one: it keeps at most one message's worth.
        for id in 0..6u64 {
            let chunks = split(id, &vec![id as u8; MAX_MESSAGE]).unwrap();
            let n = chunks.len();
            for c in chunks.into_iter().take(n - 1) {
                r.add(66, c, t0).unwrap();
            }
        }
        let own = r.held_bytes();
        assert!(
            own <= MAX_MESSAGE + SLOT_BYTES * usize::from(u16::MAX),
            "one sender holds {own}"
        );
        // Three more stalled senders fill the rest of the budget ...
        for s in 0..3u64 {
            let chunks = split(1, &vec![1u8; MAX_MESSAGE]).unwrap();
            let n = chunks.len();
            for c in chunks.into_iter().take(n - 1) {
                r.add(200 + s, c, t0).unwrap();
            }
        }
        assert!(r.held_bytes() <= r.limits.max_bytes);
        // ... and a whole new push a moment later still completes: the
        // partials idle longest make room.
        let later = t0 + Duration::from_millis(500);
        let msg = vec![5u8; MAX_MESSAGE];
        let mut done = false;
        for c in split(9, &msg).unwrap() {
            done |= matches!(r.add(1, c, later).unwrap(), Progress::Complete(_));
        }
        assert!(done);
        assert!(r.held_bytes() <= r.limits.max_bytes);
    }

    #[test]
    fn malformed_chunks_are_refused() {
        let c = split(1, &[0u8; 2000]).unwrap();
        let mut bad = c[0].encode();
        bad.truncate(100);
        assert!(Chunk::decode(&bad).is_err());
        let mut wrong_index = c[0].clone();
        wrong_index.index = 5;
        assert!(Chunk::decode(&wrong_index.encode()).is_err());
        assert!(Chunk::decode(&[0u8; 10]).is_err());
    }
}
