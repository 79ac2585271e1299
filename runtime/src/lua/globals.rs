//! Typed persistent globals (`chaos.setGlobal` / `chaos.getGlobal`): a
//! Rust-side table that survives script reloads.

use std::collections::BTreeMap;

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

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Globals {
    values: BTreeMap<String, GlobalValue>,
}

impl Globals {
    /// Store `value` under `key` as `ty`, checking the value fits the type.
    pub fn set(&mut self, key: &str, ty: GlobalType, value: &mlua::Value) -> Result<(), String> {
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
            (GlobalType::Float, mlua::Value::Number(n)) => GlobalValue::Float(*n),
            (ty, v) => {
                let got = match v {
                    mlua::Value::Number(n) => format!("number {n}"),
                    mlua::Value::Integer(i) => format!("integer {i}"),
                    mlua::Value::String(s) => format!("string \"{}\"", s.to_string_lossy()),
                    other => other.type_name().to_owned(),
                };
                return Err(format!(
                    "setGlobal(\"{key}\"): a {} global cannot hold {got}",
                    ty.name()
                ));
            }
        };
        self.values.insert(key.to_owned(), stored);
        Ok(())
    }

    pub fn get(&self, key: &str) -> Option<&GlobalValue> {
        self.values.get(key)
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}
