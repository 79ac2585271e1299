//! The one rule for a script's name: a behavior's file stem, a project's,
//! what `chaos.setBehavior` names and what the link carries. Letters,
//! digits, `_` and `-`, at most [`ScriptName::MAX_LEN`] bytes: a file name
//! on every system, never a path.

use serde::{Deserialize, Serialize};

/// A checked script name.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct ScriptName(String);

/// Why a text is not a script name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScriptNameError {
    #[error("a script's name cannot be empty")]
    Empty,
    #[error("'{shown}…' is {len} bytes long; a script's name has at most {max}", max = ScriptName::MAX_LEN)]
    TooLong { shown: String, len: usize },
    #[error("'{name}' is not a script's name: it has {what} (letters, digits, '_' and '-' only)")]
    BadChar { name: String, what: String },
}

impl ScriptName {
    /// The longest name, in bytes.
    pub const MAX_LEN: usize = 64;

    pub fn new(name: &str) -> Result<Self, ScriptNameError> {
        if name.is_empty() {
            return Err(ScriptNameError::Empty);
        }
        if let Some(c) = name.chars().find(|&c| !Self::allowed(c)) {
            let shown: String = name.chars().take(Self::MAX_LEN).collect();
            let what = if c.is_control() || c.is_whitespace() {
                format!("the character U+{:04X}", u32::from(c))
            } else {
                format!("'{c}'")
            };
            return Err(ScriptNameError::BadChar { name: shown, what });
        }
        if name.len() > Self::MAX_LEN {
            return Err(ScriptNameError::TooLong {
                shown: name[..Self::MAX_LEN].to_owned(),
                len: name.len(),
            });
        }
        Ok(Self(name.to_owned()))
    }

    /// Whether `name` is a script name.
    pub fn is_valid(name: &str) -> bool {
        Self::new(name).is_ok()
    }

    /// A name made from any file stem: other characters become `_`, it is
    /// cut at the longest length, and an empty one is `fallback` (which
    /// must itself be a name).
    pub fn sanitized(stem: &str, fallback: &str) -> Self {
        let s: String = stem
            .chars()
            .map(|c| if Self::allowed(c) { c } else { '_' })
            .take(Self::MAX_LEN)
            .collect();
        if s.is_empty() {
            Self(fallback.to_owned())
        } else {
            Self(s)
        }
    }

    const fn allowed(c: char) -> bool {
        c.is_ascii_alphanumeric() || c == '_' || c == '-'
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }

    pub fn into_string(self) -> String {
        self.0
    }
}

impl std::fmt::Display for ScriptName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl AsRef<str> for ScriptName {
    fn as_ref(&self) -> &str {
        &self.0
    }
}

impl TryFrom<String> for ScriptName {
    type Error = ScriptNameError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        Self::new(&s)
    }
}

impl From<ScriptName> for String {
    fn from(n: ScriptName) -> String {
        n.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_file_stems_of_at_most_64_bytes() {
        for ok in ["go2ball", "gk_clear-2", "A", &"x".repeat(64)] {
            assert_eq!(ScriptName::new(ok).unwrap().as_str(), ok);
        }
        assert_eq!(ScriptName::new(""), Err(ScriptNameError::Empty));
        let long = "x".repeat(65);
        let e = ScriptName::new(&long).unwrap_err();
        assert!(matches!(e, ScriptNameError::TooLong { len: 65, .. }));
        assert!(e.to_string().contains("at most 64"), "{e}");
        for bad in ["a/b", "../x", "a b", "a.lua", "ä", "a\0", "a\n"] {
            assert!(!ScriptName::is_valid(bad), "{bad:?}");
        }
        let e = ScriptName::new("a\nb").unwrap_err().to_string();
        assert!(e.contains("U+000A"), "{e}");
    }

    #[test]
    fn a_name_refused_on_the_wire_does_not_deserialize() {
        let ok: ScriptName = serde_json::from_str("\"lookball\"").unwrap();
        assert_eq!(ok.as_str(), "lookball");
        assert!(serde_json::from_str::<ScriptName>("\"../etc\"").is_err());
        assert_eq!(serde_json::to_string(&ok).unwrap(), "\"lookball\"");
    }

    #[test]
    fn any_stem_sanitises_to_a_name() {
        assert_eq!(
            ScriptName::sanitized("my project.v2", "hfsm").as_str(),
            "my_project_v2"
        );
        assert_eq!(ScriptName::sanitized("", "hfsm").as_str(), "hfsm");
        let cut = ScriptName::sanitized(&"é".repeat(100), "hfsm");
        assert!(ScriptName::is_valid(cut.as_str()));
    }
}
