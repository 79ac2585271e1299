//! The canonical form of a project file: what [`Project::to_json`] writes.
//!
//! * Two-space indentation, one key per line, a trailing newline, as
//!   `serde_json`'s pretty printer lays it out.
//! * Positions as whole numbers when they are (`340`, not `340.0`).
//! * Keys in the order the file had them — unknown fields keep their
//!   place among the known ones. Objects the file did not have (a new
//!   state) take the format's order (`name`, `code`, `machine`, `pos` for
//!   a state …), unknown fields after, by name.
//!
//! Loading and saving an unchanged canonical file is byte for byte a
//! no-op; `studio fmt` rewrites a file into this form.

use std::sync::Arc;

use serde::Deserialize;
use serde::de::{MapAccess, SeqAccess, Visitor};
use serde_json::Value;

/// The key order of a JSON document: each object's keys in order with
/// their values' trees, each array's items.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct KeyTree {
    keys: Vec<(String, KeyTree)>,
    items: Vec<KeyTree>,
    /// An object's `name`, when it is a string (array items are matched
    /// by it: a state moved in the list keeps its layout).
    name: Option<String>,
}

impl<'de> Deserialize<'de> for KeyTree {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = KeyTree;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("any JSON value")
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<KeyTree, A::Error> {
                let mut keys = Vec::new();
                let mut name = None;
                while let Some(k) = map.next_key::<String>()? {
                    if k == "name" {
                        let v = map.next_value::<Value>()?;
                        name = v.as_str().map(str::to_owned);
                        keys.push((k, KeyTree::default()));
                    } else {
                        keys.push((k, map.next_value::<KeyTree>()?));
                    }
                }
                Ok(KeyTree {
                    keys,
                    items: Vec::new(),
                    name,
                })
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<KeyTree, A::Error> {
                let mut items = Vec::new();
                while let Some(t) = seq.next_element::<KeyTree>()? {
                    items.push(t);
                }
                Ok(KeyTree {
                    keys: Vec::new(),
                    items,
                    name: None,
                })
            }

            fn visit_bool<E>(self, _: bool) -> Result<KeyTree, E> {
                Ok(KeyTree::default())
            }
            fn visit_i64<E>(self, _: i64) -> Result<KeyTree, E> {
                Ok(KeyTree::default())
            }
            fn visit_u64<E>(self, _: u64) -> Result<KeyTree, E> {
                Ok(KeyTree::default())
            }
            fn visit_f64<E>(self, _: f64) -> Result<KeyTree, E> {
                Ok(KeyTree::default())
            }
            fn visit_str<E>(self, _: &str) -> Result<KeyTree, E> {
                Ok(KeyTree::default())
            }
            fn visit_unit<E>(self) -> Result<KeyTree, E> {
                Ok(KeyTree::default())
            }
        }
        d.deserialize_any(V)
    }
}

impl KeyTree {
    fn child(&self, key: &str) -> Option<&KeyTree> {
        self.keys.iter().find(|(k, _)| k == key).map(|(_, t)| t)
    }
}

/// The layout of the file a project was read from (none for a project
/// made in memory). Never part of a project's equality.
#[derive(Debug, Clone, Default)]
pub struct Layout(pub Option<Arc<KeyTree>>);

impl PartialEq for Layout {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Layout {
    /// The layout of `text` (a document that already parsed as a
    /// project).
    pub fn of(text: &str) -> Layout {
        Layout(serde_json::from_str::<KeyTree>(text).ok().map(Arc::new))
    }
}

/// What kind of object of the format a value is (its known keys' order).
#[derive(Clone, Copy)]
enum Kind {
    Project,
    Machine,
    State,
    Transition,
    Other,
}

impl Kind {
    fn order(self) -> &'static [&'static str] {
        match self {
            Kind::Project => &["format", "name", "root", "description", "machines"],
            Kind::Machine => &["name", "initial", "states", "transitions"],
            Kind::State => &["name", "code", "machine", "pos"],
            Kind::Transition => &["name", "from", "to", "priority", "code"],
            Kind::Other => &[],
        }
    }

    /// The kind of the items of this kind's field `key`.
    fn items_of(self, key: &str) -> Kind {
        match (self, key) {
            (Kind::Project, "machines") => Kind::Machine,
            (Kind::Machine, "states") => Kind::State,
            (Kind::Machine, "transitions") => Kind::Transition,
            _ => Kind::Other,
        }
    }
}

/// Write `value` (the project as JSON) in canonical form.
pub fn write(value: &Value, layout: &Layout) -> String {
    let mut out = String::new();
    emit(&mut out, value, Kind::Project, layout.0.as_deref(), 0);
    out.push('\n');
    out
}

fn indent(out: &mut String, level: usize) {
    for _ in 0..level {
        out.push_str("  ");
    }
}

/// The keys of `map` in canonical order: the file's, then the format's,
/// then the rest by name.
fn key_order<'a>(
    map: &'a serde_json::Map<String, Value>,
    kind: Kind,
    tree: Option<&'a KeyTree>,
) -> Vec<&'a str> {
    let mut keys: Vec<&str> = Vec::new();
    if let Some(t) = tree {
        keys.extend(
            t.keys
                .iter()
                .map(|(k, _)| k.as_str())
                .filter(|k| map.contains_key(*k)),
        );
    }
    for k in kind.order() {
        if map.contains_key(*k) && !keys.contains(k) {
            keys.push(k);
        }
    }
    for k in map.keys() {
        if !keys.contains(&k.as_str()) {
            keys.push(k);
        }
    }
    keys
}

fn emit(out: &mut String, value: &Value, kind: Kind, tree: Option<&KeyTree>, level: usize) {
    match value {
        Value::Object(map) if map.is_empty() => out.push_str("{}"),
        Value::Object(map) => {
            let keys = key_order(map, kind, tree);
            out.push_str("{\n");
            for (i, k) in keys.iter().enumerate() {
                indent(out, level + 1);
                out.push_str(&serde_json::to_string(k).unwrap_or_default());
                out.push_str(": ");
                let child = tree.and_then(|t| t.child(k));
                match map.get(*k) {
                    Some(Value::Array(items)) => {
                        emit_array(out, items, kind.items_of(k), child, level + 1);
                    }
                    Some(v) => emit(out, v, Kind::Other, child, level + 1),
                    None => {}
                }
                if i + 1 < keys.len() {
                    out.push(',');
                }
                out.push('\n');
            }
            indent(out, level);
            out.push('}');
        }
        Value::Array(items) => emit_array(out, items, Kind::Other, tree, level),
        other => out.push_str(&serde_json::to_string(other).unwrap_or_default()),
    }
}

fn emit_array(out: &mut String, items: &[Value], kind: Kind, tree: Option<&KeyTree>, level: usize) {
    if items.is_empty() {
        out.push_str("[]");
        return;
    }
    let trees: &[KeyTree] = tree.map_or(&[], |t| t.items.as_slice());
    // Objects of the format are matched by name (the first of a name, as
    // a search would find it), anything else by place; looked up, not
    // searched, so a machine of 100 000 states formats in linear time.
    let mut by_name: std::collections::HashMap<&str, &KeyTree> =
        std::collections::HashMap::with_capacity(trees.len());
    if !matches!(kind, Kind::Other) {
        for t in trees {
            if let Some(n) = t.name.as_deref() {
                by_name.entry(n).or_insert(t);
            }
        }
    }
    out.push_str("[\n");
    for (i, item) in items.iter().enumerate() {
        indent(out, level + 1);
        let t = match (kind, item.get("name").and_then(Value::as_str)) {
            (Kind::Other, _) | (_, None) => trees.get(i),
            (_, Some(name)) => by_name.get(name).copied(),
        };
        emit(out, item, kind, t, level + 1);
        if i + 1 < items.len() {
            out.push(',');
        }
        out.push('\n');
    }
    indent(out, level);
    out.push(']');
}
