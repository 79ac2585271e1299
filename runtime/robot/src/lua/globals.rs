//! Typed persistent globals (`chaos.setGlobal` / `chaos.getGlobal`): a
//! Rust-side table that survives script reloads and a fresh Lua state,
//! bounded in count and bytes (part of the scripts' memory bound).

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

/// The Lua type constants `STRING`, `INTEGER`, `FLOAT`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum GlobalType {
    String = 1,
    Integer = 2,
    Float = 3,
}

impl GlobalType {
    pub const ALL: [GlobalType; 3] = [GlobalType::String, GlobalType::Integer, GlobalType::Float];

    pub fn from_lua(v: i64) -> Option<Self> {
        Self::ALL.into_iter().find(|t| *t as i64 == v)
    }

    pub const fn name(self) -> &'static str {
        match self {
            GlobalType::String => "STRING",
            GlobalType::Integer => "INTEGER",
            GlobalType::Float => "FLOAT",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum GlobalValue {
    Integer(i64),
    Float(f64),
    String(String),
}

impl GlobalValue {
    /// As a cycle's tape holds it.
    pub fn to_tape(&self) -> protocol::tape::TapeGlobal {
        match self {
            GlobalValue::Integer(i) => protocol::tape::TapeGlobal::Integer(*i),
            GlobalValue::Float(f) => protocol::tape::TapeGlobal::Float(*f),
            GlobalValue::String(s) => protocol::tape::TapeGlobal::String(s.clone()),
        }
    }

    pub fn from_tape(v: &protocol::tape::TapeGlobal) -> Self {
        match v {
            protocol::tape::TapeGlobal::Integer(i) => GlobalValue::Integer(*i),
            protocol::tape::TapeGlobal::Float(f) => GlobalValue::Float(*f),
            protocol::tape::TapeGlobal::String(s) => GlobalValue::String(s.clone()),
        }
    }

    /// Bytes this value counts for, with its key, against the bound.
    fn bytes(&self, key: &str) -> usize {
        ENTRY_OVERHEAD
            + key.len()
            + match self {
                GlobalValue::String(s) => s.len(),
                _ => 8,
            }
    }
}

/// The longest string value shown in telemetry, bytes.
pub const SHOWN_STRING: usize = 48;

/// Bytes counted per global besides its key and value.
const ENTRY_OVERHEAD: usize = 32;

/// The bounds of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct GlobalBounds {
    pub count: usize,
    pub bytes: usize,
}

impl Default for GlobalBounds {
    fn default() -> Self {
        Self {
            count: 256,
            bytes: 64 << 10,
        }
    }
}

/// Why `setGlobal` refused a value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GlobalError {
    #[error("setGlobal(\"{key}\"): a {ty} global cannot hold {got}")]
    WrongType {
        key: String,
        ty: &'static str,
        got: String,
    },
    #[error("setGlobal(\"{key}\"): already {count} globals, the most a robot keeps")]
    TooMany { key: String, count: usize },
    #[error(
        "setGlobal(\"{key}\"): the globals would take {bytes} bytes, more than the {max} a robot keeps"
    )]
    TooBig {
        key: String,
        bytes: usize,
        max: usize,
    },
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Globals {
    values: BTreeMap<String, GlobalValue>,
    #[serde(skip)]
    bounds: GlobalBounds,
    #[serde(skip)]
    bytes: usize,
    /// Grows with every change (for tapes: were they changed since?).
    #[serde(skip)]
    rev: u64,
}

/// The globals of a robot, shared by its Lua states (a fresh state after
/// a script was disabled keeps them).
pub type SharedGlobals = Arc<Mutex<Globals>>;

impl Globals {
    pub fn with_bounds(bounds: GlobalBounds) -> Self {
        Self {
            bounds,
            ..Self::default()
        }
    }

    /// Bytes the table counts for.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// Store `value` under `key` as `ty`, checking the value fits the type
    /// and the table its bounds.
    pub fn set(
        &mut self,
        key: &str,
        ty: GlobalType,
        value: &mlua::Value,
    ) -> Result<(), GlobalError> {
        let stored = match (ty, value) {
            (GlobalType::String, mlua::Value::String(s)) => {
                GlobalValue::String(s.to_string_lossy())
            }
            (GlobalType::Integer, mlua::Value::Integer(i)) => GlobalValue::Integer(*i),
            (GlobalType::Integer, mlua::Value::Number(n))
                if n.is_finite() && n.fract() == 0.0 && n.abs() < 9.0e15 =>
            {
                GlobalValue::Integer(*n as i64)
            }
            (GlobalType::Float, mlua::Value::Integer(i)) => GlobalValue::Float(*i as f64),
            (GlobalType::Float, mlua::Value::Number(n)) if n.is_finite() => GlobalValue::Float(*n),
            (ty, v) => {
                let got = match v {
                    mlua::Value::Number(n) => format!("number {n}"),
                    mlua::Value::Integer(i) => format!("integer {i}"),
                    mlua::Value::String(s) => format!("string \"{}\"", s.to_string_lossy()),
                    other => other.type_name().to_owned(),
                };
                return Err(GlobalError::WrongType {
                    key: key.to_owned(),
                    ty: ty.name(),
                    got,
                });
            }
        };
        let old = self.values.get(key).map_or(0, |v| v.bytes(key));
        let new_bytes = self.bytes - old + stored.bytes(key);
        if old == 0 && self.values.len() >= self.bounds.count {
            return Err(GlobalError::TooMany {
                key: key.to_owned(),
                count: self.bounds.count,
            });
        }
        if new_bytes > self.bounds.bytes {
            return Err(GlobalError::TooBig {
                key: key.to_owned(),
                bytes: new_bytes,
                max: self.bounds.bytes,
            });
        }
        self.bytes = new_bytes;
        self.values.insert(key.to_owned(), stored);
        self.rev += 1;
        Ok(())
    }

    /// The revision: it grows with every change.
    pub fn rev(&self) -> u64 {
        self.rev
    }

    /// Every global, by name.
    pub fn values(&self) -> impl Iterator<Item = (&str, &GlobalValue)> {
        self.values.iter().map(|(k, v)| (k.as_str(), v))
    }

    /// Replace every global with `values` (a replay seeding a fresh Lua
    /// state), within the bounds: what does not fit is left out and
    /// named in the error.
    pub fn restore(
        &mut self,
        values: impl IntoIterator<Item = (String, GlobalValue)>,
    ) -> Result<(), GlobalError> {
        self.values.clear();
        self.bytes = 0;
        self.rev += 1;
        let mut first_error = None;
        for (key, value) in values {
            let bytes = self.bytes + value.bytes(&key);
            if self.values.len() >= self.bounds.count {
                first_error.get_or_insert(GlobalError::TooMany {
                    key,
                    count: self.bounds.count,
                });
                continue;
            }
            if bytes > self.bounds.bytes {
                first_error.get_or_insert(GlobalError::TooBig {
                    key,
                    bytes,
                    max: self.bounds.bytes,
                });
                continue;
            }
            self.bytes = bytes;
            self.values.insert(key, value);
        }
        first_error.map_or(Ok(()), Err)
    }

    pub fn get(&self, key: &str) -> Option<&GlobalValue> {
        self.values.get(key)
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Up to `max` globals from the `from`-th on (by name, wrapping
    /// round), as JSON; strings cut to [`SHOWN_STRING`] bytes. For the
    /// telemetry's moving window.
    pub fn window(&self, from: usize, max: usize) -> Vec<(String, serde_json::Value)> {
        let n = self.values.len();
        if n == 0 {
            return Vec::new();
        }
        self.values
            .iter()
            .cycle()
            .skip(from % n)
            .take(max.min(n))
            .map(|(k, v)| {
                let value = match v {
                    GlobalValue::Integer(i) => serde_json::Value::from(*i),
                    GlobalValue::Float(f) => serde_json::Value::from(*f),
                    GlobalValue::String(s) if s.len() > SHOWN_STRING => {
                        let mut cut = SHOWN_STRING;
                        while !s.is_char_boundary(cut) {
                            cut -= 1;
                        }
                        serde_json::Value::from(format!("{}… ({} bytes)", &s[..cut], s.len()))
                    }
                    GlobalValue::String(s) => serde_json::Value::from(s.as_str()),
                };
                (k.clone(), value)
            })
            .collect()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}
