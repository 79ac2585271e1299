//! Validation of a project (projects/README.md). Every finding has a severity, a
//! location (machine, state or transition, and line:column inside the
//! code) and a message that says what to do. Lua fragments are checked by
//! compiling them; behavior names in `chaos.setBehavior("...")` against a
//! behaviors directory.
//!
//! Every check looks names up in indexes built once, so validation costs
//! O(n log n) in the size of the project (plus compiling its code): a
//! machine nested 5000 deep is as cheap as 5000 machines side by side.

use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::model::{Machine, Project};
use crate::syntax;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

impl Severity {
    pub fn name(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// Where a finding is.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Location {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub machine: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub state: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transition: Option<String>,
    /// Line and column inside the state's or transition's code.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub column: Option<u32>,
    /// Which of the machine's states (or transitions) it is, by position,
    /// when the name alone does not say (several share it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub index: Option<usize>,
}

impl Location {
    fn project() -> Self {
        Self::default()
    }
    fn machine(m: &str) -> Self {
        Self {
            machine: Some(m.to_owned()),
            ..Self::default()
        }
    }
    fn state(m: &str, s: &str) -> Self {
        Self {
            state: Some(s.to_owned()),
            ..Self::machine(m)
        }
    }
    fn transition(m: &str, t: &str) -> Self {
        Self {
            transition: Some(t.to_owned()),
            ..Self::machine(m)
        }
    }
    fn at(mut self, line: u32, column: u32) -> Self {
        self.line = Some(line);
        self.column = Some(column);
        self
    }

    /// `Machine/State`, `Machine→Transition` or `Machine`.
    pub fn describe(&self) -> String {
        let mut s = match (&self.machine, &self.state, &self.transition) {
            (Some(m), Some(st), _) => format!("state {m}/{st}"),
            (Some(m), None, Some(t)) => format!("transition {m}/{t}"),
            (Some(m), None, None) => format!("machine {m}"),
            _ => "project".to_owned(),
        };
        if let (Some(l), Some(c)) = (self.line, self.column) {
            let _ = write!(s, " line {l}:{c}");
        }
        s
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Finding {
    pub severity: Severity,
    pub location: Location,
    pub message: String,
}

/// What the project may refer to.
#[derive(Debug, Clone, Default)]
pub struct Context {
    /// Known low-level behavior names; `None` skips the check.
    pub behaviors: Option<BTreeSet<String>>,
}

struct Out(Vec<Finding>);

impl Out {
    fn error(&mut self, location: Location, message: String) {
        self.0.push(Finding {
            severity: Severity::Error,
            location,
            message,
        });
    }
    fn warning(&mut self, location: Location, message: String) {
        self.0.push(Finding {
            severity: Severity::Warning,
            location,
            message,
        });
    }
}

fn duplicates<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut seen = BTreeSet::new();
    let mut dup = BTreeSet::new();
    for n in names {
        if !seen.insert(n) {
            dup.insert(n);
        }
    }
    dup.into_iter().collect()
}

/// Names used more than once, each with the positions that use it.
fn shared_names<'a>(names: impl Iterator<Item = &'a str>) -> Vec<(&'a str, Vec<usize>)> {
    let mut at: std::collections::BTreeMap<&str, Vec<usize>> = std::collections::BTreeMap::new();
    for (i, n) in names.enumerate() {
        at.entry(n).or_default().push(i);
    }
    at.into_iter().filter(|(_, v)| v.len() > 1).collect()
}

/// "1st", "2nd", "3rd", "4th"…
fn ordinal(k: usize) -> String {
    let suffix = match (k % 10, k % 100) {
        (1, n) if n != 11 => "st",
        (2, n) if n != 12 => "nd",
        (3, n) if n != 13 => "rd",
        _ => "th",
    };
    format!("{k}{suffix}")
}

/// One error at each of the elements sharing a name.
fn report_shared(out: &mut Out, what: &str, machine: &str, names: Vec<(&str, Vec<usize>)>) {
    for (d, at) in names {
        for (k, &i) in at.iter().enumerate() {
            let mut loc = if what == "state" {
                Location::state(machine, d)
            } else {
                Location::transition(machine, d)
            };
            loc.index = Some(i);
            out.error(
                loc,
                format!(
                    "{} {what}s are called {d} in machine {machine} (this is the {}); rename all but one",
                    at.len(),
                    ordinal(k + 1)
                ),
            );
        }
    }
}

/// The `setBehavior("name")` calls with a literal name: (name, line, column).
pub fn behavior_calls(code: &str) -> Vec<(String, u32, u32)> {
    let mut out = Vec::new();
    for (i, line) in code.lines().enumerate() {
        let mut from = 0;
        while let Some(k) = line[from..].find("setBehavior") {
            let at = from + k + "setBehavior".len();
            from = at;
            let rest = line[at..].trim_start();
            let Some(rest) = rest.strip_prefix('(') else {
                continue;
            };
            let rest = rest.trim_start();
            let Some(quote) = rest.chars().next().filter(|c| *c == '"' || *c == '\'') else {
                continue;
            };
            if let Some(end) = rest[1..].find(quote) {
                let name = &rest[1..=end];
                let col = line.len() - rest.len() + 1;
                out.push((
                    name.to_owned(),
                    i as u32 + 1,
                    line[..col].chars().count() as u32,
                ));
            }
        }
    }
    out
}

/// Past a long comment or string that starts at `from`, its body at
/// `body`, ending with `close`: where it ends, its lines counted.
fn skip_long(
    code: &str,
    from: usize,
    body: usize,
    close: &str,
    line: &mut u32,
    line_start: &mut usize,
) -> usize {
    let end = code[body..]
        .find(close)
        .map_or(code.len(), |k| body + k + close.len());
    for (k, b) in code.as_bytes()[from..end].iter().enumerate() {
        if *b == b'\n' {
            *line += 1;
            *line_start = from + k + 1;
        }
    }
    end
}

/// The words of Lua code outside comments and strings: (word, line,
/// column), lines and columns from 1.
pub fn code_words(code: &str) -> Vec<(String, u32, u32)> {
    let bytes = code.as_bytes();
    let (mut i, mut line, mut line_start) = (0usize, 1u32, 0usize);
    let mut out = Vec::new();
    // The end of a long bracket `[==[` opened at `i`, if one is.
    let long_end = |i: usize| -> Option<(usize, String)> {
        let rest = &code[i..];
        let eqs = rest
            .strip_prefix('[')?
            .chars()
            .take_while(|c| *c == '=')
            .count();
        rest[1 + eqs..]
            .starts_with('[')
            .then(|| (i + eqs + 2, format!("]{}]", "=".repeat(eqs))))
    };
    while i < bytes.len() {
        let c = bytes[i];
        match c {
            b'\n' => {
                line += 1;
                i += 1;
                line_start = i;
            }
            b'-' if code[i..].starts_with("--") => {
                let after = i + 2;
                if let Some((body, close)) = long_end(after) {
                    i = skip_long(code, i, body, &close, &mut line, &mut line_start);
                } else {
                    i = code[i..].find('\n').map_or(bytes.len(), |k| i + k);
                }
            }
            b'[' if long_end(i).is_some() => {
                let (body, close) = long_end(i).unwrap_or((i + 1, "]]".into()));
                i = skip_long(code, i, body, &close, &mut line, &mut line_start);
            }
            b'"' | b'\'' => {
                i += 1;
                while i < bytes.len() && bytes[i] != c && bytes[i] != b'\n' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            c if c.is_ascii_alphabetic() || c == b'_' => {
                let start = i;
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
                let col = code[line_start..start].chars().count() as u32 + 1;
                out.push((code[start..i].to_owned(), line, col));
            }
            _ => i += 1,
        }
    }
    out
}

/// Set-point functions: at the high level the behavior the state selects
/// sets the set-points, so these are overridden.
const SETPOINT_FUNCTIONS: [&str; 3] = ["setVlin", "setVlat", "setVrot"];

/// Warnings about what code at the high level does not do.
fn check_high_level(out: &mut Out, loc: &Location, code: &str, transition: bool) {
    let words = code_words(code);
    for (w, line, col) in &words {
        if SETPOINT_FUNCTIONS.contains(&w.as_str()) {
            out.warning(
                loc.clone().at(*line, *col),
                format!(
                    "{w} has no effect in HFSM code: the behavior the state selects sets the set-points (the HBM runs after the HFSM); call it in a behavior"
                ),
            );
        }
    }
    if transition && !words.iter().any(|(w, _, _)| w == "return") {
        out.warning(
            loc.clone(),
            "this guard never returns a value, so it never fires (a transition fires only when its code returns exactly true); write `return <condition>`".into(),
        );
    }
}

fn check_code(
    out: &mut Out,
    lua: &mlua::Lua,
    loc: &Location,
    code: &str,
    what: &str,
    ctx: &Context,
) {
    if let Err(e) = syntax::check(lua, code) {
        out.error(
            loc.clone().at(e.line, e.column),
            format!(
                "Lua syntax error in the {what}: {}; fix the code",
                e.message
            ),
        );
    }
    if let Some(known) = &ctx.behaviors {
        for (name, line, col) in behavior_calls(code) {
            if !known.contains(&name) {
                out.error(
                    loc.clone().at(line, col),
                    format!(
                        "setBehavior(\"{name}\"): there is no behavior {name}.lua; create it or use one of: {}",
                        known.iter().cloned().collect::<Vec<_>>().join(", ")
                    ),
                );
            }
        }
    }
}

/// Machines by name (the first of duplicates).
struct Index<'a> {
    machines: HashMap<&'a str, usize>,
}

impl<'a> Index<'a> {
    fn new(p: &'a Project) -> Self {
        let mut machines = HashMap::with_capacity(p.machines.len());
        for (i, m) in p.machines.iter().enumerate() {
            machines.entry(m.name.as_str()).or_insert(i);
        }
        Self { machines }
    }

    fn machine(&self, name: &str) -> Option<usize> {
        self.machines.get(name).copied()
    }

    /// The machines the meta-states of machine `i` use (known ones).
    fn subs<'p>(&'p self, p: &'p Project, i: usize) -> impl Iterator<Item = usize> + 'p {
        p.machines[i]
            .states
            .iter()
            .filter_map(|s| s.machine.as_deref().and_then(|n| self.machine(n)))
    }
}

/// Every containment cycle, once each, as chains of machine names (first
/// name repeated at the end): one depth-first search over all machines,
/// iterative so a deep nesting cannot overflow the stack.
fn containment_cycles(p: &Project, index: &Index<'_>) -> Vec<Vec<String>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        OnStack,
        Done,
    }
    let n = p.machines.len();
    let mut mark = vec![Mark::New; n];
    let mut cycles = Vec::new();
    for start in 0..n {
        if mark[start] != Mark::New {
            continue;
        }
        // (machine, its known sub-machines, next to visit)
        let mut stack: Vec<(usize, Vec<usize>, usize)> =
            vec![(start, index.subs(p, start).collect(), 0)];
        let mut depth_of: HashMap<usize, usize> = HashMap::from([(start, 0)]);
        mark[start] = Mark::OnStack;
        while let Some((m, subs, next)) = stack.last_mut() {
            let Some(&sub) = subs.get(*next) else {
                mark[*m] = Mark::Done;
                depth_of.remove(m);
                stack.pop();
                continue;
            };
            *next += 1;
            match mark[sub] {
                Mark::New => {
                    mark[sub] = Mark::OnStack;
                    depth_of.insert(sub, stack.len());
                    let subs = index.subs(p, sub).collect();
                    stack.push((sub, subs, 0));
                }
                Mark::OnStack => {
                    let from = depth_of.get(&sub).copied().unwrap_or(0);
                    let mut chain: Vec<String> = stack[from..]
                        .iter()
                        .map(|(k, _, _)| p.machines[*k].name.clone())
                        .collect();
                    chain.push(p.machines[sub].name.clone());
                    cycles.push(chain);
                }
                Mark::Done => {}
            }
        }
    }
    cycles
}

fn check_machine(
    out: &mut Out,
    lua: &mlua::Lua,
    index: &Index<'_>,
    m: &Machine,
    is_root: bool,
    ctx: &Context,
) {
    let name = m.name.as_str();
    let states: BTreeSet<&str> = m.states.iter().map(|s| s.name.as_str()).collect();
    report_shared(
        out,
        "state",
        name,
        shared_names(m.states.iter().map(|s| s.name.as_str())),
    );
    report_shared(
        out,
        "transition",
        name,
        shared_names(m.transitions.iter().map(|t| t.name.as_str())),
    );
    if !states.contains(m.initial.as_str()) {
        out.error(
            Location::machine(name),
            format!("the initial state {} is not a state of {name}; set the initial state to one of its states", m.initial),
        );
    }
    for s in &m.states {
        let loc = Location::state(name, &s.name);
        match (&s.code, &s.machine) {
            (Some(_), Some(_)) => out.error(
                loc.clone(),
                "a state has either code or a machine, not both; remove one".into(),
            ),
            (None, None) => out.error(
                loc.clone(),
                "the state has neither code nor a machine; give it code or make it a meta-state"
                    .into(),
            ),
            (_, Some(sub)) if index.machine(sub).is_none() => {
                out.error(loc.clone(), format!("meta-state of unknown machine {sub}; create machine {sub} or pick an existing one"));
            }
            _ => {}
        }
        if let Some(code) = &s.code {
            check_code(out, lua, &loc, code, "state code", ctx);
            check_high_level(out, &loc, code, false);
        }
    }
    for t in &m.transitions {
        let loc = Location::transition(name, &t.name);
        if !states.contains(t.from.as_str()) {
            out.error(
                loc.clone(),
                format!(
                    "leaves unknown state {}; a transition links two states of the same machine",
                    t.from
                ),
            );
        }
        if !states.contains(t.to.as_str()) {
            out.error(
                loc.clone(),
                format!(
                    "goes to unknown state {}; a transition links two states of the same machine",
                    t.to
                ),
            );
        }
        if t.code.trim().is_empty() {
            out.error(loc.clone(), "the transition has no code; write a condition, e.g. return chaos.lps_getLpo(BALL).rho < 600".into());
        } else {
            check_code(out, lua, &loc, &t.code, "transition code", ctx);
            check_high_level(out, &loc, &t.code, true);
        }
    }
    check_flow(out, m, is_root);
}

/// Warnings about the flow inside a machine: unreachable states, dead
/// ends in nested machines, shadowed transitions.
fn check_flow(out: &mut Out, m: &Machine, is_root: bool) {
    let name = m.name.as_str();
    // Transitions by the state they leave, in checking order (priority,
    // then file order).
    let mut leaving: HashMap<&str, Vec<&crate::model::Transition>> = HashMap::new();
    for t in &m.transitions {
        leaving.entry(t.from.as_str()).or_default().push(t);
    }
    for ts in leaving.values_mut() {
        ts.sort_by_key(|t| t.priority); // stable: ties keep file order
    }
    // Reachability inside the machine: from the initial state along transitions.
    let mut reached = BTreeSet::from([m.initial.as_str()]);
    let mut frontier = vec![m.initial.as_str()];
    while let Some(s) = frontier.pop() {
        for t in leaving.get(s).into_iter().flatten() {
            if reached.insert(t.to.as_str()) {
                frontier.push(t.to.as_str());
            }
        }
    }
    for s in &m.states {
        if !reached.contains(s.name.as_str()) {
            out.warning(
                Location::state(name, &s.name),
                format!(
                    "unreachable: no transition leads here from {}; add one or remove the state",
                    m.initial
                ),
            );
        }
        if !is_root && !leaving.contains_key(s.name.as_str()) {
            out.warning(
                Location::state(name, &s.name),
                "no transition leaves this state: only a transition of an outer machine can end it"
                    .into(),
            );
        }
    }
    // Equal priorities leaving one state: file order decides, silently.
    let mut sources: Vec<&str> = leaving.keys().copied().collect();
    sources.sort_unstable();
    for from in sources {
        for w in leaving[from].windows(2) {
            // Two of one name are an error already (a duplicate), not a
            // question of order.
            if w[0].priority == w[1].priority && w[0].name != w[1].name {
                out.warning(
                    Location::transition(name, &w[1].name),
                    format!(
                        "{} and {} leave {from} with the same priority {}: {} is checked first because it comes first in the file; give them distinct priorities",
                        w[0].name, w[1].name, w[1].priority, w[0].name
                    ),
                );
            }
        }
    }
    // Shadowed transitions: same source, identical code, checked earlier.
    let mut by_key: HashMap<(&str, String), &str> = HashMap::new();
    let mut seen_states = BTreeSet::new();
    for s in &m.states {
        if !seen_states.insert(s.name.as_str()) {
            continue; // a duplicate name: its transitions were checked once
        }
        for &t in leaving.get(s.name.as_str()).into_iter().flatten() {
            let key = (
                t.from.as_str(),
                t.code.split_whitespace().collect::<Vec<_>>().join(" "),
            );
            if let Some(first) = by_key.get(&key) {
                if *first == t.name {
                    continue; // the same name twice: reported as a duplicate
                }
                out.warning(
                    Location::transition(name, &t.name),
                    format!("never fires: {first} leaves the same state with the same condition and is checked first"),
                );
            } else {
                by_key.insert(key, t.name.as_str());
            }
        }
    }
}

/// Validate a project. Findings are in a stable order (errors first).
pub fn validate(project: &Project, ctx: &Context) -> Vec<Finding> {
    let lua = mlua::Lua::new();
    let mut out = Out(Vec::new());
    for d in duplicates(project.machines.iter().map(|m| m.name.as_str())) {
        out.error(
            Location::machine(d),
            format!("two machines are called {d}; rename one"),
        );
    }
    let index = Index::new(project);
    if index.machine(&project.root).is_none() {
        out.error(
            Location::project(),
            format!(
                "the root machine {} does not exist; set root to one of the machines",
                project.root
            ),
        );
    }
    let mut reported_cycles = BTreeSet::new();
    for chain in containment_cycles(project, &index) {
        let mut key = chain[..chain.len() - 1].to_vec();
        key.sort();
        if !reported_cycles.insert(key) {
            continue;
        }
        out.error(
            Location::machine(&chain[0]),
            format!("machine contains itself: {}; a machine may not contain itself, directly or indirectly", chain.join(" → ")),
        );
    }
    // Machines used from the root.
    let mut used = vec![false; project.machines.len()];
    let mut frontier: Vec<usize> = index.machine(&project.root).into_iter().collect();
    while let Some(i) = frontier.pop() {
        if std::mem::replace(&mut used[i], true) {
            continue;
        }
        frontier.extend(index.subs(project, i));
    }
    for m in &project.machines {
        check_machine(&mut out, &lua, &index, m, m.name == project.root, ctx);
        let used = index.machine(&m.name).is_some_and(|k| used[k]);
        if !used {
            out.warning(
                Location::machine(&m.name),
                format!(
                    "machine {} is not used from the root {}; add a meta-state for it or remove it",
                    m.name, project.root
                ),
            );
        }
    }
    let mut findings = out.0;
    findings.sort_by_key(|f| f.severity);
    findings
}

pub fn has_errors(findings: &[Finding]) -> bool {
    findings.iter().any(|f| f.severity == Severity::Error)
}

impl Finding {
    /// Where the finding is in the project's JSON text (line, column):
    /// inside the code string when it has a line and column, else at the
    /// element.
    pub fn file_position(&self, project: &Project, map: &crate::locate::JsonMap) -> (usize, usize) {
        let loc = &self.location;
        let Some(mi) = loc
            .machine
            .as_ref()
            .and_then(|m| project.machines.iter().position(|x| &x.name == m))
        else {
            let root = if self.message.contains("root") {
                map.position("root")
            } else {
                None
            };
            return root.unwrap_or((1, 1));
        };
        let machine = &project.machines[mi];
        let element = if let Some(s) = &loc.state {
            loc.index
                .or_else(|| machine.states.iter().position(|x| &x.name == s))
                .map(|k| format!("machines[{mi}].states[{k}]"))
        } else if let Some(t) = &loc.transition {
            loc.index
                .or_else(|| machine.transitions.iter().position(|x| &x.name == t))
                .map(|k| format!("machines[{mi}].transitions[{k}]"))
        } else {
            None
        };
        let Some(element) = element else {
            return map.position(&format!("machines[{mi}]")).unwrap_or((1, 1));
        };
        if let (Some(l), Some(c)) = (loc.line, loc.column)
            && let Some(p) = map.position_in_string(&format!("{element}.code"), l, c)
        {
            return p;
        }
        map.position(&element).unwrap_or((1, 1))
    }
}
