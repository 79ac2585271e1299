//! Lua syntax checking by compiling (never by patterns): the line, an
//! estimated column (from the token Lua names in its message) and the
//! message of the first syntax error.
//!
//! Files are read as `lua` and `luac` read them (`luaL_loadfilex`): a
//! UTF-8 byte-order mark is skipped, and so is a first line starting with
//! `#` (a shebang), keeping its newline so line numbers stay right. The
//! robot loads its script files the same way ([`file_text`]).

use std::borrow::Cow;
use std::hash::{Hash, Hasher};

use serde::{Deserialize, Serialize};

/// A stable content hash (FNV-1a over the bytes), used for change detection
/// and reported to the studio.
pub fn content_hash(source: &str) -> u64 {
    let mut h = FnvHasher(0xcbf2_9ce4_8422_2325);
    source.hash(&mut h);
    h.finish()
}

struct FnvHasher(u64);
impl Hasher for FnvHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SyntaxIssue {
    pub line: u32,
    pub column: u32,
    pub message: String,
}

/// Compile `source` as a chunk without running it.
pub fn check(lua: &mlua::Lua, source: &str) -> Result<(), SyntaxIssue> {
    match lua.load(source).set_name("=fragment").into_function() {
        Ok(_) => Ok(()),
        Err(e) => Err(issue(source, &e)),
    }
}

/// A stand-alone checker (its own small Lua state).
pub fn check_source(source: &str) -> Result<(), SyntaxIssue> {
    let lua = mlua::Lua::new();
    check(&lua, source)
}

/// What Lua compiles of a file's bytes: without a leading byte-order mark
/// and with a first `#` line emptied (its newline kept).
pub fn file_bytes(bytes: &[u8]) -> Cow<'_, [u8]> {
    let b = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if b.first() != Some(&b'#') {
        return if b.len() == bytes.len() {
            Cow::Borrowed(bytes)
        } else {
            Cow::Borrowed(b)
        };
    }
    let end = b.iter().position(|&c| c == b'\n').unwrap_or(b.len());
    Cow::Borrowed(&b[end..])
}

/// [`file_bytes`] of a text.
pub fn file_text(text: &str) -> &str {
    let t = text.strip_prefix('\u{feff}').unwrap_or(text);
    if !t.starts_with('#') {
        return t;
    }
    &t[t.find('\n').unwrap_or(t.len())..]
}

/// Check a Lua file's bytes as `luac -p` does (they need not be UTF-8). A
/// precompiled chunk is refused: robots load source only.
pub fn check_file(bytes: &[u8]) -> Result<(), SyntaxIssue> {
    let code = file_bytes(bytes);
    if code.starts_with(b"\x1bLua") {
        return Err(SyntaxIssue {
            line: 1,
            column: 1,
            message: "a precompiled (binary) chunk, not Lua source: robots load source only".into(),
        });
    }
    let lua = mlua::Lua::new();
    match lua
        .load(code.as_ref())
        .set_name("=fragment")
        .set_mode(mlua::chunk::ChunkMode::Text)
        .into_function()
    {
        Ok(_) => Ok(()),
        Err(e) => Err(issue(&String::from_utf8_lossy(&code), &e)),
    }
}

fn issue(source: &str, err: &mlua::Error) -> SyntaxIssue {
    let text = match err {
        mlua::Error::SyntaxError { message, .. } => message.clone(),
        other => other.to_string(),
    };
    // "fragment:LINE: MESSAGE"
    let (line, message) = text
        .strip_prefix("fragment:")
        .and_then(|rest| rest.split_once(':'))
        .and_then(|(l, m)| l.parse::<u32>().ok().map(|l| (l, m.trim().to_owned())))
        .unwrap_or((1, text.trim().to_owned()));
    let column = column_of(source, line, &message);
    SyntaxIssue {
        line,
        column,
        message,
    }
}

/// Byte offset where line `line` (1-based) starts.
fn line_start(source: &str, line: u32) -> usize {
    if line <= 1 {
        return 0;
    }
    source
        .match_indices('\n')
        .nth(line as usize - 2)
        .map_or(source.len(), |(i, _)| i + 1)
}

/// The column (1-based) of the token the message is "near".
fn column_of(source: &str, line: u32, message: &str) -> u32 {
    let text_line = source
        .lines()
        .nth(line.saturating_sub(1) as usize)
        .unwrap_or("");
    let Some(near) = message.rsplit_once(" near ").map(|(_, n)| n) else {
        return 1;
    };
    if near == "<eof>" {
        return text_line.chars().count() as u32 + 1;
    }
    let token = near
        .strip_prefix('\'')
        .and_then(|n| n.strip_suffix('\''))
        .unwrap_or(near);
    // At most a few candidates: each costs a compile of the text before it.
    let occurrences: Vec<usize> = text_line
        .match_indices(token)
        .map(|(i, _)| i)
        .take(32)
        .collect();
    // Lua gives no column: the culprit is the first occurrence of the token
    // at which the source, cut just after it, fails with the same message.
    let start = line_start(source, line);
    let lua = mlua::Lua::new();
    let culprit = occurrences.iter().copied().find(|&b| {
        let cut = &source[..start + b + token.len()];
        match lua.load(cut).set_name("=fragment").into_function() {
            Err(mlua::Error::SyntaxError { message: m, .. }) => {
                m.ends_with(message) && m.starts_with(&format!("fragment:{line}:"))
            }
            _ => false,
        }
    });
    culprit
        .or_else(|| occurrences.first().copied())
        .map_or(1, |byte| text_line[..byte].chars().count() as u32 + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_line_and_column() {
        let e = check_source("local a = 1\nlocal b = = 2\n").unwrap_err();
        assert_eq!((e.line, e.column), (2, 11), "{e:?}");
        let e = check_source("if x then\n  y()\n").unwrap_err();
        assert_eq!(e.line, 3, "{e:?}");
        assert!(e.message.contains("'end' expected"), "{e:?}");
        let e = check_source("return chaos.lps_getLpo(BALL).rho < 600)").unwrap_err();
        assert_eq!((e.line, e.column), (1, 40), "{e:?}");
        assert!(check_source("return 1").is_ok());
    }

    #[test]
    fn files_are_read_as_luac_reads_them() {
        // A shebang line is skipped and line numbers stay right.
        assert!(check_file(b"#!/usr/bin/lua\nreturn 1\n").is_ok());
        let e = check_file(b"#!/usr/bin/lua\nlocal x = = 1\n").unwrap_err();
        assert_eq!(e.line, 2, "{e:?}");
        // A byte-order mark, then possibly a shebang.
        assert!(check_file(b"\xEF\xBB\xBFreturn 1").is_ok());
        assert!(check_file(b"\xEF\xBB\xBF# comment line\nreturn 1").is_ok());
        // '#' elsewhere is the length operator, and on line 1 only.
        assert!(check_file(b"return #{}").is_ok());
        assert!(check_file(b"return 1\n#!x\n").is_err());
        // Not UTF-8: Lua strings are bytes.
        assert!(check_file(b"return '\xff\xfe'").is_ok());
        // Precompiled chunks are refused.
        assert!(
            check_file(b"\x1bLuaT\x00")
                .unwrap_err()
                .message
                .contains("precompiled")
        );
        assert_eq!(file_text("#!lua\nx()"), "\nx()");
        assert_eq!(file_text("\u{feff}x()"), "x()");
    }
}
