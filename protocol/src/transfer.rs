//! Turning messages into datagrams and back: one datagram when the message
//! fits, chunks otherwise; on the receiving side the envelope checks, the
//! receiver's admission (session and counter), then reassembly.

use std::time::Instant;

use crate::chunk::{Chunk, Progress, Reassembler, split};
use crate::envelope::{Kind, MAX_PAYLOAD, Opened, Opener, ProtocolError, Sealer};

/// The datagrams of `session` that carry `message` (JSON bytes); `msg_id`
/// names its chunks when it needs more than one datagram.
pub fn datagrams(
    sealer: &mut Sealer,
    session: u64,
    message: &[u8],
    msg_id: u64,
) -> Result<Vec<Vec<u8>>, ProtocolError> {
    if message.len() <= MAX_PAYLOAD {
        return Ok(vec![sealer.seal(Kind::Message, session, message)?]);
    }
    split(msg_id, message)?
        .iter()
        .map(|c| sealer.seal(Kind::Chunk, session, &c.encode()))
        .collect()
}

/// The chunks of a message, to resend some of them.
pub fn chunks(message: &[u8], msg_id: u64) -> Result<Vec<Chunk>, ProtocolError> {
    split(msg_id, message)
}

/// What arrived.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Received {
    /// A whole message (JSON bytes), in one datagram or reassembled.
    Message {
        sender: u64,
        /// The session and counter of the (last) datagram.
        session: u64,
        counter: u64,
        msg_id: Option<u64>,
        bytes: Vec<u8>,
    },
    /// A chunk of a message still incomplete.
    Partial {
        sender: u64,
        msg_id: u64,
        count: u16,
        missing: Vec<u16>,
    },
}

/// The receiving side: envelope checks, admission and reassembly.
#[derive(Debug)]
pub struct Inbox {
    pub opener: Opener,
    pub reassembler: Reassembler,
}

impl Inbox {
    pub fn new(opener: Opener, reassembler: Reassembler) -> Self {
        Self {
            opener,
            reassembler,
        }
    }

    /// Open `datagram`, let `admit` decide whether it is fresh and belongs
    /// to a session (nothing it refuses reaches the reassembler), then
    /// reassemble.
    pub fn receive(
        &mut self,
        datagram: &[u8],
        now: Instant,
        admit: impl FnOnce(&Opened) -> Result<(), ProtocolError>,
    ) -> Result<Received, ProtocolError> {
        let opened = self.opener.open(datagram)?;
        admit(&opened)?;
        match opened.kind {
            Kind::Message => Ok(Received::Message {
                sender: opened.sender,
                session: opened.session,
                counter: opened.counter,
                msg_id: None,
                bytes: opened.payload,
            }),
            Kind::Chunk => {
                let chunk = Chunk::decode(&opened.payload)?;
                let (msg_id, count) = (chunk.msg_id, chunk.count);
                match self.reassembler.add(opened.sender, chunk, now)? {
                    Progress::Complete(bytes) => Ok(Received::Message {
                        sender: opened.sender,
                        session: opened.session,
                        counter: opened.counter,
                        msg_id: Some(msg_id),
                        bytes,
                    }),
                    Progress::Waiting { missing } => Ok(Received::Partial {
                        sender: opened.sender,
                        msg_id,
                        count,
                        missing,
                    }),
                }
            }
        }
    }
}
