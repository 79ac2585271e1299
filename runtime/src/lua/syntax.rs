//! Lua syntax checking by compiling (never by patterns): the line, an
//! estimated column (from the token Lua names in its message) and the
//! message of the first syntax error.

use serde::{Deserialize, Serialize};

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
    let occurrences: Vec<usize> = text_line.match_indices(token).map(|(i, _)| i).collect();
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
}
