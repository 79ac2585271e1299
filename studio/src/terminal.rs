//! Text from a robot is untrusted: before it reaches a terminal, control
//! characters are shown as `\u00XX` escapes, so a robot (or a script on
//! it) cannot move the cursor, retitle the window or hide output. The same
//! escape is valid inside JSON strings, so `--json` output stays JSON.

use std::borrow::Cow;
use std::fmt::Write as _;

/// Is `c` a character a terminal may act on (C0 except those in `keep`,
/// DEL, C1)?
fn is_control(c: char, keep: &[char]) -> bool {
    (c.is_control() || ('\u{80}'..='\u{9f}').contains(&c)) && !keep.contains(&c)
}

/// `s` with every control character but those in `keep` escaped.
pub fn escape_controls<'a>(s: &'a str, keep: &[char]) -> Cow<'a, str> {
    if !s.chars().any(|c| is_control(c, keep)) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if is_control(c, keep) {
            let _ = write!(out, "\\u{:04x}", c as u32);
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// One line for the terminal: no control character at all.
pub fn line(s: &str) -> Cow<'_, str> {
    escape_controls(s, &[])
}

/// A text of several lines (a pulled script): newlines and tabs kept.
pub fn text(s: &str) -> Cow<'_, str> {
    escape_controls(s, &['\n', '\t'])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_the_rest_is_kept() {
        let evil = "ok\u{1b}]0;pwned\u{7}\u{1b}[2J\r\u{9b}31m\u{7f}é\tend\n";
        assert_eq!(
            line(evil),
            "ok\\u001b]0;pwned\\u0007\\u001b[2J\\u000d\\u009b31m\\u007fé\\u0009end\\u000a"
        );
        assert_eq!(
            text(evil),
            "ok\\u001b]0;pwned\\u0007\\u001b[2J\\u000d\\u009b31m\\u007fé\tend\n"
        );
        assert!(matches!(line("plain text"), Cow::Borrowed(_)));
        // Valid JSON stays valid JSON, with the same meaning.
        let json = serde_json::to_string(&serde_json::json!({ "beh": "a\u{9b}b\u{1b}" })).unwrap();
        let safe = line(&json);
        assert!(!safe.chars().any(|c| is_control(c, &[])));
        let back: serde_json::Value = serde_json::from_str(&safe).unwrap();
        assert_eq!(back["beh"], "a\u{9b}b\u{1b}");
    }
}
