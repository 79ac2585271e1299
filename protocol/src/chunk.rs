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
    started: Instant,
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
    pub timeout: Duration,
    /// Total bytes of all partial messages.
    pub max_bytes: usize,
    /// The largest message accepted.
    pub max_message: usize,
}

impl Default for ReassemblyLimits {
    fn default() -> Self {
        Self {
            timeout: Duration::from_secs(10),
            max_bytes: 4 << 20,
            max_message: 1 << 20,
        }
    }
}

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

    /// Forget partial messages older than the timeout.
    pub fn expire(&mut self, now: Instant) {
        let timeout = self.limits.timeout;
        let before = self.partial.len();
        let mut freed = 0;
        self.partial.retain(|_, p| {
            let keep = now.duration_since(p.started) < timeout;
            if !keep {
                freed += p.total_len as usize;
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
            return Err(ProtocolError::Malformed(format!(
                "message of {total} bytes is larger than {} accepted",
                self.limits.max_message
            )));
        }
        if !self.partial.contains_key(&key) {
            if self.bytes + total > self.limits.max_bytes {
                self.dropped += 1;
                return Err(ProtocolError::Malformed(
                    "too many partial messages: try again".into(),
                ));
            }
            self.bytes += total;
            self.partial.insert(
                key,
                Partial {
                    count: chunk.count,
                    total_len: chunk.total_len,
                    checksum: chunk.checksum,
                    parts: vec![None; usize::from(chunk.count)],
                    received: 0,
                    started: now,
                },
            );
        }
        let Some(p) = self.partial.get_mut(&key) else {
            return Err(ProtocolError::Malformed("lost partial message".into()));
        };
        if p.count != chunk.count || p.total_len != chunk.total_len || p.checksum != chunk.checksum
        {
            return Err(ProtocolError::Malformed(
                "chunk does not belong to the message with its id".into(),
            ));
        }
        let slot = &mut p.parts[usize::from(chunk.index)];
        if slot.is_none() {
            *slot = Some(chunk.data);
            p.received += 1;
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
        self.bytes -= p.total_len as usize;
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
        let b = split(2, &vec![0u8; 6000]).unwrap();
        r.add(9, a[0].clone(), now).unwrap();
        assert!(
            r.add(9, b[0].clone(), now).is_err(),
            "over the memory bound"
        );
        assert!(
            r.add(9, split(3, &vec![0u8; 9000]).unwrap()[0].clone(), now)
                .is_err(),
            "too large"
        );
        r.expire(now + Duration::from_secs(2));
        assert_eq!(r.held_bytes(), 0);
        assert!(
            r.add(9, b[0].clone(), now + Duration::from_secs(2)).is_ok(),
            "room again"
        );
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
