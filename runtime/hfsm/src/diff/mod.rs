//! A semantic diff of two projects (`studio diff`): machines, states and
//! transitions added, removed, renamed or changed, with code as a line
//! diff. Node positions are ignored unless asked for.
//!
//! Renames are matched sensibly: an item removed and one added in the same
//! place (a state in the same machine, a transition in the same machine)
//! whose content is the same apart from its name — or, for a machine, whose
//! states and transitions are the same — is a rename. References follow:
//! a transition whose `from`/`to` changed only because its state was
//! renamed is not reported as changed.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::model::{Machine, Project, State, Transition};

/// One difference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Change {
    /// `project`, `machine`, `state` or `transition`.
    pub item: String,
    /// `added`, `removed`, `renamed` or `changed`.
    pub kind: String,
    /// The machine it is in (none for a machine or the project).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub machine: Option<String>,
    /// Its name (in B for a rename; in A when removed).
    pub name: String,
    /// Its name in A, for a rename.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub was: Option<String>,
    /// What changed: field, old value, new value (code as a line diff in
    /// `diff`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fields: Vec<FieldChange>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldChange {
    pub field: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub old: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub new: Option<String>,
    /// For code: the lines, each `-`, `+` or ` ` and the text.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub diff: Vec<String>,
}

/// How to compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DiffOptions {
    /// Report moved nodes too.
    pub positions: bool,
}

/// Lines of `a` and `b` as a diff: `-` only in `a`, `+` only in `b`, ` `
/// in both (longest common subsequence; code fragments are short).
pub fn line_diff(a: &str, b: &str) -> Vec<String> {
    let a: Vec<&str> = a.lines().collect();
    let b: Vec<&str> = b.lines().collect();
    let (n, m) = (a.len(), b.len());
    // lcs[i][j]: the longest common subsequence of a[i..] and b[j..].
    let mut lcs = vec![vec![0usize; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[i][j] = if a[i] == b[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::new();
    while i < n || j < m {
        if i < n && j < m && a[i] == b[j] {
            out.push(format!(" {}", a[i]));
            i += 1;
            j += 1;
        } else if j < m && (i == n || lcs[i][j + 1] >= lcs[i + 1][j]) {
            out.push(format!("+{}", b[j]));
            j += 1;
        } else {
            out.push(format!("-{}", a[i]));
            i += 1;
        }
    }
    out
}

/// The behaviors a piece of code selects (`setBehavior("x")`), in order.
pub fn behaviors_of(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("setBehavior(") {
        rest = &rest[at + "setBehavior(".len()..];
        let trimmed = rest.trim_start();
        let Some(quote) = trimmed.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            continue;
        };
        let body = &trimmed[1..];
        if let Some(end) = body.find(quote) {
            out.push(body[..end].to_owned());
        }
    }
    out
}

fn code_change(field: &str, a: &str, b: &str) -> Vec<FieldChange> {
    if a == b {
        return Vec::new();
    }
    let mut out = vec![FieldChange {
        field: field.to_owned(),
        old: None,
        new: None,
        diff: line_diff(a, b),
    }];
    let (ba, bb) = (behaviors_of(a), behaviors_of(b));
    if ba != bb {
        out.push(FieldChange {
            field: "behavior".into(),
            old: Some(ba.join(", ")),
            new: Some(bb.join(", ")),
            diff: Vec::new(),
        });
    }
    out
}

fn value_change(field: &str, a: String, b: String) -> Option<FieldChange> {
    (a != b).then(|| FieldChange {
        field: field.to_owned(),
        old: Some(a),
        new: Some(b),
        diff: Vec::new(),
    })
}

fn state_fields(a: &State, b: &State, options: DiffOptions) -> Vec<FieldChange> {
    let mut out = code_change(
        "code",
        a.code.as_deref().unwrap_or_default(),
        b.code.as_deref().unwrap_or_default(),
    );
    out.extend(value_change(
        "machine",
        a.machine.clone().unwrap_or_default(),
        b.machine.clone().unwrap_or_default(),
    ));
    if options.positions {
        let pos = |p: Option<[f64; 2]>| p.map_or_else(String::new, |[x, y]| format!("{x}, {y}"));
        out.extend(value_change("pos", pos(a.pos), pos(b.pos)));
    }
    if a.extra != b.extra {
        out.extend(value_change(
            "extra",
            serde_json::to_string(&a.extra).unwrap_or_default(),
            serde_json::to_string(&b.extra).unwrap_or_default(),
        ));
    }
    out
}

/// `renames` maps A's state names to B's.
fn transition_fields(
    a: &Transition,
    b: &Transition,
    renames: &BTreeMap<String, String>,
) -> Vec<FieldChange> {
    let follow = |s: &str| renames.get(s).cloned().unwrap_or_else(|| s.to_owned());
    let mut out = Vec::new();
    if follow(&a.from) != b.from {
        out.extend(value_change("from", a.from.clone(), b.from.clone()));
    }
    if follow(&a.to) != b.to {
        out.extend(value_change("target", a.to.clone(), b.to.clone()));
    }
    out.extend(value_change(
        "priority",
        a.priority.to_string(),
        b.priority.to_string(),
    ));
    out.extend(code_change("code", &a.code, &b.code));
    if a.extra != b.extra {
        out.extend(value_change(
            "extra",
            serde_json::to_string(&a.extra).unwrap_or_default(),
            serde_json::to_string(&b.extra).unwrap_or_default(),
        ));
    }
    out
}

/// Pair the items of `a` and `b` by name, then the unpaired ones by
/// `same` (a rename): (a, b) pairs with `renamed`, and the leftovers.
struct Pairs<'a, T> {
    both: Vec<(&'a T, &'a T, bool)>,
    removed: Vec<&'a T>,
    added: Vec<&'a T>,
}

impl<T> Pairs<'_, T> {
    /// The `item`s only in A (removed) and only in B (added), named by
    /// `name`, in `machine`.
    fn one_sided(
        &self,
        item: &str,
        machine: Option<&str>,
        name: impl Fn(&T) -> &str,
        out: &mut Vec<Change>,
    ) {
        for x in &self.removed {
            out.push(change(item, "removed", machine, name(x)));
        }
        for x in &self.added {
            out.push(change(item, "added", machine, name(x)));
        }
    }
}

/// Pair the items of `a` with those of `b`: by name, then an item only
/// in A with the first item only in B that is the same under another
/// name (`same_a(x) == same_b(y)`: a rename). Items are looked up by
/// hashing, so two machines of 100 000 states pair in linear time.
fn pair<'a, T, K: std::hash::Hash + Eq>(
    a: &'a [T],
    b: &'a [T],
    name: impl Fn(&'a T) -> &'a str,
    same_a: impl Fn(&'a T) -> K,
    same_b: impl Fn(&'a T) -> K,
) -> Pairs<'a, T> {
    use std::collections::{HashMap, HashSet, VecDeque};
    // The first of a name, as a search would find it.
    let mut in_b: HashMap<&str, usize> = HashMap::with_capacity(b.len());
    for (k, y) in b.iter().enumerate() {
        in_b.entry(name(y)).or_insert(k);
    }
    let in_a: HashSet<&str> = a.iter().map(&name).collect();
    let mut both: Vec<(usize, (&T, &T, bool))> = Vec::new();
    let mut removed: Vec<&T> = Vec::new();
    for x in a {
        match in_b.get(name(x)) {
            Some(&k) => both.push((k, (x, &b[k], false))),
            None => removed.push(x),
        }
    }
    let added_at: Vec<usize> = (0..b.len())
        .filter(|&k| !in_a.contains(name(&b[k])))
        .collect();
    let mut same: HashMap<K, VecDeque<usize>> = HashMap::new();
    for &k in &added_at {
        same.entry(same_b(&b[k])).or_default().push_back(k);
    }
    let mut taken: HashSet<usize> = HashSet::new();
    removed.retain(
        |x| match same.get_mut(&same_a(x)).and_then(VecDeque::pop_front) {
            Some(k) => {
                taken.insert(k);
                both.push((k, (*x, &b[k], true)));
                false
            }
            None => true,
        },
    );
    let added = added_at
        .into_iter()
        .filter(|k| !taken.contains(k))
        .map(|k| &b[k])
        .collect();
    // In B's order.
    both.sort_by_key(|(k, _)| *k);
    Pairs {
        both: both.into_iter().map(|(_, p)| p).collect(),
        removed,
        added,
    }
}

/// What a machine is under any name: its states and transitions, in
/// order.
type MachineKey<'a> = (
    Vec<(&'a str, (Option<&'a str>, Option<&'a str>))>,
    Vec<(&'a str, &'a str, &'a str, &'a str)>,
);

fn same_machine(m: &Machine) -> MachineKey<'_> {
    let states = m
        .states
        .iter()
        .map(|s| (s.name.as_str(), same_state(s)))
        .collect();
    let transitions = m
        .transitions
        .iter()
        .map(|t| {
            (
                t.name.as_str(),
                t.code.as_str(),
                t.from.as_str(),
                t.to.as_str(),
            )
        })
        .collect();
    (states, transitions)
}

/// What a state is under any name: its code and the machine it runs.
fn same_state(s: &State) -> (Option<&str>, Option<&str>) {
    (s.code.as_deref(), s.machine.as_deref())
}

fn change(item: &str, kind: &str, machine: Option<&str>, name: &str) -> Change {
    Change {
        item: item.to_owned(),
        kind: kind.to_owned(),
        machine: machine.map(str::to_owned),
        name: name.to_owned(),
        was: None,
        fields: Vec::new(),
    }
}

/// The change of an item found in both projects: renamed (with what
/// else changed), changed, or none.
fn paired(
    item: &str,
    machine: Option<&str>,
    was: &str,
    name: &str,
    renamed: bool,
    fields: Vec<FieldChange>,
) -> Option<Change> {
    if !renamed && fields.is_empty() {
        return None;
    }
    let mut c = change(
        item,
        if renamed { "renamed" } else { "changed" },
        machine,
        name,
    );
    if renamed {
        c.was = Some(was.to_owned());
    }
    c.fields = fields;
    Some(c)
}

fn machine_changes(
    a: &Machine,
    b: &Machine,
    options: DiffOptions,
    machine_renames: &BTreeMap<String, String>,
    out: &mut Vec<Change>,
) {
    let m = Some(b.name.as_str());
    let states = pair(&a.states, &b.states, |s| &s.name, same_state, same_state);
    let renames: BTreeMap<String, String> = states
        .both
        .iter()
        .filter(|(_, _, r)| *r)
        .map(|(x, y, _)| (x.name.clone(), y.name.clone()))
        .collect();
    let follow = |s: &str| renames.get(s).cloned().unwrap_or_else(|| s.to_owned());
    if follow(&a.initial) != b.initial {
        let mut c = change("machine", "changed", None, &b.name);
        c.fields.extend(value_change(
            "initial",
            a.initial.clone(),
            b.initial.clone(),
        ));
        out.push(c);
    }
    states.one_sided("state", m, |s| &s.name, out);
    for (x, y, renamed) in &states.both {
        let mut fields = state_fields(x, y, options);
        // A meta-state whose machine was renamed follows it.
        fields.retain(|f| {
            !(f.field == "machine"
                && f.old
                    .as_ref()
                    .and_then(|o| machine_renames.get(o))
                    .is_some_and(|n| Some(n) == f.new.as_ref()))
        });
        out.extend(paired("state", m, &x.name, &y.name, *renamed, fields));
    }
    // A transition under any name: its ends (A's after the renames),
    // code and priority.
    let ts = pair(
        &a.transitions,
        &b.transitions,
        |t| &t.name,
        |x| (follow(&x.from), follow(&x.to), x.code.clone(), x.priority),
        |y| (y.from.clone(), y.to.clone(), y.code.clone(), y.priority),
    );
    ts.one_sided("transition", m, |t| &t.name, out);
    for (x, y, renamed) in &ts.both {
        let fields = transition_fields(x, y, &renames);
        out.extend(paired("transition", m, &x.name, &y.name, *renamed, fields));
    }
}

/// Every difference from `a` to `b`.
pub fn diff(a: &Project, b: &Project, options: DiffOptions) -> Vec<Change> {
    let mut out = Vec::new();
    let mut top = change("project", "changed", None, &b.name);
    top.fields
        .extend(value_change("name", a.name.clone(), b.name.clone()));
    let machines = pair(
        &a.machines,
        &b.machines,
        |m| &m.name,
        same_machine,
        same_machine,
    );
    let machine_renames: BTreeMap<String, String> = machines
        .both
        .iter()
        .filter(|(_, _, r)| *r)
        .map(|(x, y, _)| (x.name.clone(), y.name.clone()))
        .collect();
    let root = machine_renames.get(&a.root).unwrap_or(&a.root);
    if *root != b.root {
        top.fields
            .extend(value_change("root", a.root.clone(), b.root.clone()));
    }
    if a.extra != b.extra {
        top.fields.extend(value_change(
            "extra",
            serde_json::to_string(&a.extra).unwrap_or_default(),
            serde_json::to_string(&b.extra).unwrap_or_default(),
        ));
    }
    if !top.fields.is_empty() {
        out.push(top);
    }
    machines.one_sided("machine", None, |m| &m.name, &mut out);
    for (x, y, renamed) in &machines.both {
        if *renamed {
            let mut c = change("machine", "renamed", None, &y.name);
            c.was = Some(x.name.clone());
            out.push(c);
        }
        machine_changes(x, y, options, &machine_renames, &mut out);
    }
    out
}

impl Change {
    /// The change in words: `state Attacker/FaceBall renamed to LookAtBall`,
    /// `transition Attacker/BallFar changed`.
    pub fn headline(&self) -> String {
        let place = self
            .machine
            .as_ref()
            .map_or_else(String::new, |m| format!("{m}/"));
        match (self.kind.as_str(), &self.was) {
            ("renamed", Some(was)) => {
                format!("{} {place}{was} renamed to {}", self.item, self.name)
            }
            (kind, _) => format!("{} {place}{} {kind}", self.item, self.name),
        }
    }
}

/// The changes in words, one per line (code diffs indented below).
pub fn render(changes: &[Change]) -> String {
    let mut out = String::new();
    for c in changes {
        out.push_str(&c.headline());
        out.push('\n');
        for f in &c.fields {
            match (&f.old, &f.new) {
                (Some(o), Some(n)) => {
                    let _ = writeln!(out, "  {}: {o} -> {n}", f.field);
                }
                _ => {
                    let _ = writeln!(out, "  {}:", f.field);
                }
            }
            for l in &f.diff {
                out.push_str("    ");
                out.push_str(l);
                out.push('\n');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
