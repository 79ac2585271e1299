//! Messages from a studio to a robot. Every command carries a `request`
//! id: the robot answers it once (acknowledgement or rejection) and answers
//! a repeated request with the same reply, without applying it again.

use serde::{Deserialize, Serialize};

use crate::envelope::ProtocolError;

/// What a pushed script is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScriptKind {
    /// A Lua script: a low-level behavior (`behaviors/<name>.lua`) or a
    /// generated HFSM file, which the robot keeps and runs alike (`hfsm`,
    /// which older studios send for the latter, reads as this).
    #[serde(alias = "hfsm")]
    Behavior,
    /// An HFSM project (`hfsm-project/1` JSON): the robot validates it,
    /// generates its Lua and keeps the project as its file.
    Project,
}

/// The script name a file pushes as: the file name without `.lua` or
/// `.hfsm.json`, which must be letters, digits, `_` and `-` (so
/// `go2ball.backup.lua` is refused rather than replacing `go2ball`).
pub fn script_name(file_name: &str) -> Result<(ScriptKind, String), String> {
    let (kind, stem) = if let Some(stem) = file_name.strip_suffix(".hfsm.json") {
        (ScriptKind::Project, stem)
    } else if let Some(stem) = file_name.strip_suffix(".lua") {
        (ScriptKind::Behavior, stem)
    } else {
        return Err(format!(
            "{file_name}: only behaviors (*.lua) and HFSM projects (*.hfsm.json) can be pushed"
        ));
    };
    match tc_base::names::ScriptName::new(stem) {
        Ok(name) => Ok((kind, name.into_string())),
        Err(e) => Err(format!(
            "{file_name}: {e}; a script's name is its file name without the extension: rename the file"
        )),
    }
}

/// What a telemetry subscription includes beyond the always-present core.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
// The wire's flags, one per optional part of the telemetry.
#[allow(clippy::struct_excessive_bools)]
pub struct Include {
    /// The HBM activation tree.
    pub tree: bool,
    /// The transitions the HFSM step tested.
    pub transitions: bool,
    /// Log lines (Lua prints, script errors).
    pub log: bool,
    /// Every cycle's tape ([`crate::tape::CycleTape`]: the scripts'
    /// inputs, state and decisions), for a recording that can be re-run.
    #[serde(default)]
    pub tape: bool,
}

impl Default for Include {
    fn default() -> Self {
        Self {
            tree: true,
            transitions: true,
            log: true,
            tape: false,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Message {
    /// Start of a conversation (the only message sent with session 0):
    /// the robot answers with its own hello, sealed with `nonce` and naming
    /// the session for the studio's next datagrams, or refuses an
    /// incompatible version.
    Hello {
        version: u8,
        client: String,
        /// The studio's random session nonce (not 0).
        nonce: u64,
    },
    /// Telemetry at `rate_hz` (at most the control rate) for ~10 s; renew
    /// to keep it flowing.
    Subscribe {
        rate_hz: f64,
        include: Include,
    },
    Unsubscribe,
    /// Replace (or create) a script. Compiled on the robot first.
    PushScript {
        request: u64,
        kind: ScriptKind,
        name: String,
        source: String,
    },
    /// The robot's current source of a script.
    PullScript {
        request: u64,
        name: String,
    },
    ListScripts {
        request: u64,
    },
    /// Run one low-level behavior alone (no HFSM).
    RunBehavior {
        request: u64,
        name: String,
    },
    /// Run an HFSM script as the high-level step.
    RunHfsm {
        request: u64,
        name: String,
    },
    /// Zero set-points, stay stopped until a run command.
    Stop {
        request: u64,
    },
    Ping {
        request: u64,
        sent_ms: u64,
    },
    /// A debugger command (breakpoints, pause, step, continue, status).
    Debug {
        request: u64,
        command: crate::debug::DebugCommand,
    },
}

impl Message {
    /// The request id of a command, if it has one.
    pub fn request(&self) -> Option<u64> {
        match self {
            Message::PushScript { request, .. }
            | Message::PullScript { request, .. }
            | Message::ListScripts { request }
            | Message::RunBehavior { request, .. }
            | Message::RunHfsm { request, .. }
            | Message::Stop { request }
            | Message::Ping { request, .. }
            | Message::Debug { request, .. } => Some(*request),
            _ => None,
        }
    }
}

/// The message as JSON. (Today's messages always encode; an error is
/// still an error, never an empty datagram.)
pub fn encode(m: &Message) -> Result<Vec<u8>, ProtocolError> {
    serde_json::to_vec(m).map_err(|e| ProtocolError::Unencodable(e.to_string()))
}

/// Decode one message; anything but exactly one well-formed message is refused.
pub fn decode(bytes: &[u8]) -> Result<Message, ProtocolError> {
    serde_json::from_slice(bytes).map_err(|e| ProtocolError::Malformed(e.to_string()))
}
