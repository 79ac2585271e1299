//! Generation of the single Lua file of a project (projects/README.md): self
//! contained (the stepping engine is in the file), deterministic (same
//! project, same bytes), readable (a comment names every machine, state and
//! transition), and runnable on stock Lua 5.4 given only a `chaos` table and
//! the constants. Running the chunk once performs one step (projects/README.md).

use std::fmt::Write as _;

use crate::model::Project;
use crate::syntax::content_hash;
use crate::validate::{Context, Finding, has_errors, validate};

/// A Lua string literal for `s`.
pub fn lua_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '"' => out.push_str("\\\""),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            // Always three digits: `\7` followed by `45` would read `\745`.
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                let _ = write!(out, "\\{:03}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Comment text on one line.
fn comment(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

const ENGINE: &str = r#"
---------------------------------------------------------------------------
-- The stepping engine
---------------------------------------------------------------------------

-- Machine definitions are built once per version of this file and kept.
HFSM = HFSM or {}
local S = HFSM[PROJECT]
if S == nil then
  S = { path = {} }
  HFSM[PROJECT] = S
end
if S.version ~= VERSION then
  S.M = build()
  S.version = VERSION
end
local M = S.M

-- Raise an error that names the fragment and the line inside it, keeping
-- the position in this file in front (the robot maps it to the project).
local function raise(kind, where, frag, err)
  local msg = tostring(err)
  local file, line, text = msg:match("^([^\n]-):(%d+): (.*)$")
  line = tonumber(line)
  if line and line >= frag.first and line <= frag.last then
    error(string.format("%s:%d: %s: %s %s, line %d: %s", file, line, PROJECT, kind, where, line - frag.first + 1, text), 0)
  end
  error(string.format("%s: %s %s: %s", PROJECT, kind, where, msg), 0)
end

-- The active path down to `level`, for error messages.
local function path_to(level)
  local p = { ROOT }
  for k = 1, level do p[#p + 1] = S.path[k] end
  return table.concat(p, "/")
end

-- Enter `machine` at depth `level`: its initial state, recursively down
-- to a plain state. Deeper levels of the path are left.
local function enter(level, machine)
  for k = #S.path, level, -1 do S.path[k] = nil end
  local name = machine
  while true do
    local m = M[name]
    S.path[level] = m.initial
    local sub = m.states[m.initial].machine
    if sub == nil then return end
    level, name = level + 1, sub
  end
end

-- Keep the stored path as far as it still exists (after a reload of this
-- file), entering initial states below that. True when a state was entered.
local function repair()
  local name, level = ROOT, 1
  while true do
    local m = M[name]
    local st = S.path[level] and m.states[S.path[level]]
    if st == nil then
      enter(level, name)
      return true
    end
    if st.machine == nil then
      for k = #S.path, level + 1, -1 do S.path[k] = nil end
      return false
    end
    name, level = st.machine, level + 1
  end
end

-- 1. Initial entry where needed.
local entered = repair()

-- 2. Transitions, outermost level first, each machine's in checking order;
-- the first that returns true fires, and no other is tested.
local tested = {}
local name = ROOT
local leaf_machine = ROOT
for level = 1, #S.path do
  local m = M[name]
  local active = S.path[level]
  local fired = false
  for _, t in ipairs(m.transitions) do
    if t.from == active then
      local ok, result = pcall(t.guard)
      if not ok then
        raise("transition", name .. "/" .. t.name .. " (from " .. path_to(level) .. ")", t, result)
      end
      local fire = result == true
      tested[#tested + 1] = { level = level, machine = name, name = t.name, from = t.from, to = t.to, result = fire }
      if fire then
        S.path[level] = t.to
        for k = #S.path, level + 1, -1 do S.path[k] = nil end
        local sub = m.states[t.to].machine
        if sub then enter(level + 1, sub) end
        entered = true
        fired = true
        break
      end
    end
  end
  if fired then break end
  local sub = m.states[active].machine
  if sub == nil then break end
  name = sub
end

-- 3. Report the active path (and whether a state was entered, which
-- restarts getBehaviorInfo), then run the active plain state's code.
local parts = { ROOT }
for k = 1, #S.path do
  parts[#parts + 1] = S.path[k]
  if k < #S.path then leaf_machine = M[leaf_machine].states[S.path[k]].machine end
end
chaos.setHfsmState(table.concat(parts, "/"), entered)
if chaos.setHfsmTransitions then chaos.setHfsmTransitions(tested) end
local leaf_name = S.path[#S.path]
local leaf = M[leaf_machine].states[leaf_name]
local ok, err = pcall(leaf.code)
if not ok then
  local where, at = leaf_machine .. "/" .. leaf_name, table.concat(parts, "/")
  if at ~= where then where = where .. " (at " .. at .. ")" end
  raise("state", where, leaf, err)
end
"#;

/// Why a project cannot be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the project has {} error(s); run `studio check` and fix them first", findings.iter().filter(|f| f.severity == crate::Severity::Error).count())]
pub struct GenError {
    pub findings: Vec<Finding>,
}

/// Where the code of one state or transition is: its lines in the
/// generated file and its value in the project (`machines[0].states[2].code`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fragment {
    pub first: u32,
    pub last: u32,
    pub json_path: String,
}

struct Writer {
    text: String,
    line: u32,
    fragments: Vec<Fragment>,
}

impl Writer {
    fn line(&mut self, s: &str) {
        self.text.push_str(s);
        self.text.push('\n');
        self.line += 1 + s.matches('\n').count() as u32;
    }
    fn next_line(&self) -> u32 {
        self.line + 1
    }
}

/// Generate the Lua file of `project`; `source` names the project file in
/// the header. Refuses projects with validation errors.
pub fn generate(project: &Project, source: &str) -> Result<String, GenError> {
    generate_mapped(project, source).map(|(lua, _)| lua)
}

/// [`generate`], with where each state's and transition's code went.
pub fn generate_mapped(
    project: &Project,
    source: &str,
) -> Result<(String, Vec<Fragment>), GenError> {
    let findings = validate(project, &Context::default());
    if has_errors(&findings) {
        return Err(GenError { findings });
    }
    Ok(emit(project, source))
}

fn emit(project: &Project, source: &str) -> (String, Vec<Fragment>) {
    let mut w = Writer {
        text: String::new(),
        line: 0,
        fragments: Vec::new(),
    };
    w.line(&format!(
        "-- {}.lua: generated by ThinkingCap Studio from {}. Do not edit:",
        comment(&project.name),
        comment(source)
    ));
    w.line("-- change the project and generate again.");
    w.line("--");
    w.line(&format!(
        "-- HFSM project {} with root machine {}. Running this chunk once",
        comment(&project.name),
        comment(&project.root)
    ));
    w.line("-- performs one step: enter initial states where needed; test the");
    w.line("-- transitions leaving the active states from the outermost machine");
    w.line("-- inwards, each machine's by priority (ties in file order); fire the first");
    w.line("-- that returns true (at most one per step); report the active path; run");
    w.line("-- the active state's code. The machine's state lives in the global table");
    w.line("-- HFSM and survives reloads of this file.");
    w.line("");
    w.line(&format!("local PROJECT = {}", lua_string(&project.name)));
    w.line(&format!("local ROOT = {}", lua_string(&project.root)));
    // The version identifies the machine definitions (not the header).
    let body = emit_build(project, 0).0;
    w.line(&format!("local VERSION = \"{:016x}\"", content_hash(&body)));
    w.line("");
    let (build, fragments) = emit_build(project, w.line);
    w.text.push_str(&build);
    w.text.push_str(ENGINE);
    (w.text, fragments)
}

/// The `build()` function defining every machine; `offset` is the number of
/// lines before it in the file (so fragment line numbers are exact).
fn emit_build(project: &Project, offset: u32) -> (String, Vec<Fragment>) {
    let mut w = Writer {
        text: String::new(),
        line: offset,
        fragments: Vec::new(),
    };
    w.line("-- Every machine, state and transition of the project, as written in it.");
    w.line("local function build()");
    w.line("local M = {}");
    for (mi, m) in project.machines.iter().enumerate() {
        let mn = lua_string(&m.name);
        w.line("");
        w.line("---------------------------------------------------------------------------");
        w.line(&format!(
            "-- Machine {} (initial state {})",
            comment(&m.name),
            comment(&m.initial)
        ));
        w.line("---------------------------------------------------------------------------");
        w.line(&format!(
            "M[{mn}] = {{ initial = {}, states = {{}}, transitions = {{}} }}",
            lua_string(&m.initial)
        ));
        for (si, s) in m.states.iter().enumerate() {
            let sn = lua_string(&s.name);
            w.line("");
            match (&s.machine, &s.code) {
                (Some(sub), _) => {
                    w.line(&format!(
                        "-- Meta-state {}/{}: an instance of machine {}",
                        comment(&m.name),
                        comment(&s.name),
                        comment(sub)
                    ));
                    w.line(&format!(
                        "M[{mn}].states[{sn}] = {{ machine = {} }}",
                        lua_string(sub)
                    ));
                }
                (None, code) => {
                    let code = code.as_deref().unwrap_or("");
                    // The code starts two lines down (after the comment and the header).
                    let first = w.next_line() + 2;
                    let last = first + code.lines().count().max(1) as u32 - 1;
                    w.fragments.push(Fragment {
                        first,
                        last,
                        json_path: format!("machines[{mi}].states[{si}].code"),
                    });
                    w.line(&format!(
                        "-- State {}/{}",
                        comment(&m.name),
                        comment(&s.name)
                    ));
                    w.line(&format!("M[{mn}].states[{sn}] = {{ first = {first}, last = {last}, code = function(...)"));
                    w.line(code.trim_end_matches('\n'));
                    w.line("end }");
                }
            }
        }
        let mut order: Vec<usize> = (0..m.transitions.len()).collect();
        order.sort_by_key(|&i| m.transitions[i].priority);
        for (k, &i) in order.iter().enumerate() {
            let t = &m.transitions[i];
            w.line("");
            w.line(&format!(
                "-- Transition {}/{}: {} -> {} (priority {})",
                comment(&m.name),
                comment(&t.name),
                comment(&t.from),
                comment(&t.to),
                t.priority
            ));
            // The code starts below the two header lines.
            let first = w.next_line() + 2;
            let last = first + t.code.lines().count().max(1) as u32 - 1;
            w.fragments.push(Fragment {
                first,
                last,
                json_path: format!("machines[{mi}].transitions[{i}].code"),
            });
            w.line(&format!(
                "M[{mn}].transitions[{}] = {{ name = {}, from = {}, to = {}, priority = {},",
                k + 1,
                lua_string(&t.name),
                lua_string(&t.from),
                lua_string(&t.to),
                t.priority
            ));
            w.line(&format!(
                "  first = {first}, last = {last}, guard = function(...)"
            ));
            w.line(t.code.trim_end_matches('\n'));
            w.line("end }");
        }
    }
    w.line("");
    w.line("return M");
    w.line("end");
    (w.text, w.fragments)
}
