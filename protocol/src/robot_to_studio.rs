//! Messages from a robot to a studio.

use serde::{Deserialize, Serialize};

use crate::envelope::ProtocolError;
use crate::telemetry::TelemetryFrame;

/// A script the robot has.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ScriptInfo {
    pub name: String,
    /// Content hash (16 hex digits, FNV-1a of the source).
    pub hash: String,
    pub bytes: usize,
}

/// A push put in place: what its acknowledgement says, as fields.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Pushed {
    pub name: tc_base::names::ScriptName,
    /// The version now in place (1 for the first).
    pub version: u32,
    /// The file the robot keeps it in, in its behaviors folder.
    pub saved_as: String,
    /// An HFSM project: validated and generated on the robot.
    pub project: bool,
}

impl Pushed {
    /// The acknowledgement in words.
    pub fn message(&self) -> String {
        let (name, version, file) = (&self.name, self.version, &self.saved_as);
        if self.project {
            format!("{name} v{version} in place (project validated and generated, saved as {file})")
        } else {
            format!("{name} v{version} in place (compiled, saved as {file})")
        }
    }
}

/// Why a command was refused: where (for a script that does not compile)
/// and what.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rejection {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column: Option<u32>,
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LogLevel {
    /// A Lua `print` or `chaos.log`.
    Print,
    /// A script error (compile, runtime, budget, memory).
    Error,
    /// The robot itself (a script replaced, a push rejected, …).
    Info,
}

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct LogLine {
    /// Robot time, ms.
    pub t_ms: u64,
    pub level: LogLevel,
    /// The behavior that printed or failed, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub behavior: Option<String>,
    pub text: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Message {
    Hello {
        version: u8,
        robot_id: u32,
        team: String,
        player: u8,
        script_cache: String,
        scripts: Vec<ScriptInfo>,
        /// The HFSM the robot runs, if any.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        hfsm: Option<String>,
        /// The session the studio's datagrams carry from now on.
        session: u64,
    },
    /// The robot holds no session for the datagram's sender and number
    /// (it restarted, or forgot the studio among many): say hello again.
    /// Sent with session 0; it only ever causes a new hello.
    UnknownSession,
    /// A chunked message the robot will not reassemble (too large).
    ChunkRefused {
        msg_id: u64,
        reason: String,
    },
    /// The robot will not talk (incompatible version, not allowed).
    Refused {
        reason: String,
    },
    Ack {
        request: u64,
        message: String,
        /// A push's outcome as fields (the message says it in words).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pushed: Option<Pushed>,
    },
    Reject {
        request: u64,
        rejection: Rejection,
    },
    /// Which chunks of a message are still missing.
    ChunkStatus {
        msg_id: u64,
        count: u16,
        missing: Vec<u16>,
    },
    Script {
        request: u64,
        name: String,
        source: String,
    },
    Scripts {
        request: u64,
        scripts: Vec<ScriptInfo>,
    },
    Pong {
        request: u64,
        sent_ms: u64,
        robot_ms: u64,
    },
    /// The answer to a debug command.
    DebugState {
        request: u64,
        state: Box<crate::debug::DebugState>,
    },
    Telemetry(Box<TelemetryFrame>),
    /// A cycle's tape, to studios subscribed with `Include::tape`.
    Tape(Box<crate::tape::CycleTape>),
    Log {
        lines: Vec<LogLine>,
    },
}

impl Message {
    /// The request this message answers, if any.
    pub fn answers(&self) -> Option<u64> {
        match self {
            Message::Ack { request, .. }
            | Message::Reject { request, .. }
            | Message::Script { request, .. }
            | Message::Scripts { request, .. }
            | Message::Pong { request, .. }
            | Message::DebugState { request, .. } => Some(*request),
            _ => None,
        }
    }
}

/// The message as JSON. (Today's messages always encode; an error is
/// still an error, never an empty datagram.)
pub fn encode(m: &Message) -> Result<Vec<u8>, ProtocolError> {
    serde_json::to_vec(m).map_err(|e| ProtocolError::Unencodable(e.to_string()))
}

pub fn decode(bytes: &[u8]) -> Result<Message, ProtocolError> {
    serde_json::from_slice(bytes).map_err(|e| ProtocolError::Malformed(e.to_string()))
}
