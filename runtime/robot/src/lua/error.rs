//! Script errors as data: what failed, where (file, line), and the Lua
//! traceback. A script error never stops the control loop.

use std::fmt;

use serde::{Deserialize, Serialize};

/// What kind of failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScriptErrorKind {
    /// The file does not compile.
    Syntax,
    /// An error raised while running.
    Runtime,
    /// The per-cycle instruction budget ran out (a runaway script).
    Budget,
    /// The per-cycle wall-time limit ran out.
    WallTime,
    /// The Lua state's memory limit was reached.
    Memory,
    /// The behavior file could not be read.
    Io,
    /// A behavior uses itself (directly or indirectly).
    Recursion,
    /// The script is disabled after repeated offences, until a new
    /// version of it is pushed or saved.
    Disabled,
    /// The scripts did not finish within Lua's share of the cycle; the
    /// control loop went on without them.
    Overrun,
    /// In simulated time: the scripts used more CPU time in one cycle
    /// than a stuck call may ([`crate::lua::LuaLimits::stuck_after_ms`])
    /// and were stopped; the run is no longer reproducible.
    Stuck,
}

impl ScriptErrorKind {
    /// An offence: a limit tripped or the cycle overran (counted towards
    /// disabling the script), as opposed to an ordinary error.
    pub fn is_offence(self) -> bool {
        matches!(
            self,
            ScriptErrorKind::Budget
                | ScriptErrorKind::WallTime
                | ScriptErrorKind::Memory
                | ScriptErrorKind::Overrun
                | ScriptErrorKind::Stuck
        )
    }
}

/// The longest message a script error carries, bytes (a longer one is cut
/// and says how much, as a log line is: a script's `error()` may raise a
/// string of megabytes every cycle).
pub const MAX_MESSAGE_BYTES: usize = 1024;
/// The longest traceback kept, bytes.
pub const MAX_TRACEBACK_BYTES: usize = 4096;

/// A script error, reported with file, line, message and traceback.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
pub struct ScriptError {
    pub kind: ScriptErrorKind,
    /// The behavior (or HFSM) being run.
    pub behavior: String,
    /// Path of the file, when there is one.
    pub file: Option<String>,
    pub line: Option<u32>,
    /// The column, when known (a project's code: where the failing line
    /// starts in the project file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column: Option<u32>,
    pub message: String,
    pub traceback: Option<String>,
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.as_deref().unwrap_or(&self.behavior);
        match (self.line, self.column) {
            (Some(line), Some(col)) => write!(f, "{file}:{line}:{col}: {}", self.message),
            (Some(line), None) => write!(f, "{file}:{line}: {}", self.message),
            _ => write!(f, "{file}: {}", self.message),
        }
    }
}

impl ScriptError {
    pub fn new(
        kind: ScriptErrorKind,
        behavior: &str,
        file: Option<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            kind,
            behavior: behavior.to_owned(),
            file,
            line: None,
            column: None,
            message: crate::lua::chaos::truncate(&message.into(), MAX_MESSAGE_BYTES),
            traceback: None,
        }
    }

    /// Build from an mlua error raised by chunk `chunk_name` (as given to
    /// `set_name`, without the leading `@`).
    pub fn from_lua(
        err: &mlua::Error,
        kind_hint: Option<ScriptErrorKind>,
        behavior: &str,
        file: Option<String>,
        chunk_name: &str,
    ) -> Self {
        let (kind, text, traceback) = flatten(err);
        let kind = kind_hint.unwrap_or(kind);
        let (line, message) = split_location(&text, chunk_name);
        let line = line.or_else(|| {
            traceback
                .as_deref()
                .and_then(|t| first_line_in(t, chunk_name))
        });
        Self {
            kind,
            behavior: behavior.to_owned(),
            file,
            line,
            column: None,
            message: crate::lua::chaos::truncate(&message, MAX_MESSAGE_BYTES),
            traceback: traceback.map(|t| crate::lua::chaos::truncate(&t, MAX_TRACEBACK_BYTES)),
        }
    }
}

/// The innermost message, the kind it implies, and the traceback.
fn flatten(err: &mlua::Error) -> (ScriptErrorKind, String, Option<String>) {
    match err {
        mlua::Error::SyntaxError { message, .. } => {
            (ScriptErrorKind::Syntax, message.clone(), None)
        }
        mlua::Error::MemoryError(m) => (ScriptErrorKind::Memory, m.clone(), None),
        mlua::Error::RuntimeError(m) => {
            let (msg, tb) = match m.split_once("\nstack traceback:") {
                Some((msg, tb)) => (msg.to_owned(), Some(format!("stack traceback:{tb}"))),
                None => (m.clone(), None),
            };
            (ScriptErrorKind::Runtime, msg, tb)
        }
        mlua::Error::CallbackError { traceback, cause } => {
            let (kind, msg, inner_tb) = flatten(cause);
            (kind, msg, inner_tb.or_else(|| Some(traceback.clone())))
        }
        mlua::Error::WithContext { cause, .. } => flatten(cause),
        other => (ScriptErrorKind::Runtime, other.to_string(), None),
    }
}

/// Split `"<chunk>:<line>: message"` into the line and the message. Also
/// understands `[string "<chunk>"]:<line>:` prefixes.
fn split_location(text: &str, chunk: &str) -> (Option<u32>, String) {
    for prefix in [format!("{chunk}:"), format!("[string \"{chunk}\"]:")] {
        if let Some(pos) = text.find(&prefix) {
            let rest = &text[pos + prefix.len()..];
            if let Some((num, msg)) = rest.split_once(':')
                && let Ok(line) = num.trim().parse::<u32>()
            {
                return (Some(line), msg.trim().to_owned());
            }
        }
    }
    (None, text.trim().to_owned())
}

/// The first `<chunk>:<line>:` frame of a traceback.
fn first_line_in(traceback: &str, chunk: &str) -> Option<u32> {
    let prefix = format!("{chunk}:");
    traceback.lines().find_map(|l| {
        let l = l.trim();
        let rest = l.strip_prefix(&prefix)?;
        rest.split(':').next()?.parse().ok()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_chunk_line_message() {
        let (line, msg) = split_location(
            "lookball.lua:12: attempt to index a nil value",
            "lookball.lua",
        );
        assert_eq!(line, Some(12));
        assert_eq!(msg, "attempt to index a nil value");
        let (line, _) = split_location("[string \"x.lua\"]:3: 'end' expected", "x.lua");
        assert_eq!(line, Some(3));
        let (line, msg) = split_location("no location here", "x.lua");
        assert_eq!((line, msg.as_str()), (None, "no location here"));
    }

    #[test]
    fn finds_the_line_in_a_traceback() {
        let tb = "stack traceback:\n\t[C]: in ?\n\tgo2ball.lua:7: in main chunk";
        assert_eq!(first_line_in(tb, "go2ball.lua"), Some(7));
    }

    #[test]
    fn a_huge_message_and_traceback_are_cut_and_say_how_much() {
        let huge = format!("b.lua:3: {}", "E".repeat(1 << 20));
        let e = ScriptError::from_lua(
            &mlua::Error::RuntimeError(format!(
                "{huge}\nstack traceback:\n{}",
                "x".repeat(1 << 16)
            )),
            None,
            "b",
            None,
            "b.lua",
        );
        assert_eq!(e.line, Some(3));
        assert!(e.message.len() <= MAX_MESSAGE_BYTES, "{}", e.message.len());
        assert!(e.message.ends_with(" bytes cut]"), "{}", &e.message[1000..]);
        assert!(e.traceback.as_ref().unwrap().len() <= MAX_TRACEBACK_BYTES);
        let made = ScriptError::new(ScriptErrorKind::Runtime, "b", None, "é".repeat(4000));
        assert!(made.message.len() <= MAX_MESSAGE_BYTES);
    }

    #[test]
    fn display_names_file_and_line() {
        let mut e = ScriptError {
            kind: ScriptErrorKind::Runtime,
            behavior: "b".into(),
            file: Some("behaviors/b.lua".into()),
            line: Some(4),
            column: None,
            message: "boom".into(),
            traceback: None,
        };
        assert_eq!(e.to_string(), "behaviors/b.lua:4: boom");
        e.column = Some(9);
        assert_eq!(e.to_string(), "behaviors/b.lua:4:9: boom");
    }
}
