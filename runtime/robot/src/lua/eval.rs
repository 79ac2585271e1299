//! Read-only Lua expressions: the debugger's watch expressions and
//! conditional breakpoints, evaluated after a cycle's scripts in the
//! robot's own sandboxed state.
//!
//! An expression sees the `chaos` readers (`lps_getLpo`, `gsGetMyPos`,
//! `getGlobal`, …) and constants, their global aliases, and the safe
//! library (`math`, `string`, `tostring`, …) — nothing that changes the
//! robot: a setter is "not available in a read-only expression", an
//! assignment to a global is refused, and a statement does not compile.
//! Each evaluation has a budget of its own (instructions and, in real
//! time, wall time), so a runaway expression costs the cycle little and
//! is never counted against the robot's scripts.

use std::collections::HashMap;
use std::time::Duration;

use mlua::{Function, Lua, Table, Value};
use serde_json::Value as Json;

use crate::lua::limits::with_own_budget;

/// The longest expression, bytes.
pub const MAX_EXPR: usize = 1024;
/// Instructions one evaluation may use.
pub const EVAL_INSTRUCTIONS: u64 = 100_000;
/// Wall time one evaluation may use.
pub const EVAL_WALL: Duration = Duration::from_millis(2);
/// How an expression that ran out of its budget is answered (the start
/// of the message).
pub const OUT_OF_BUDGET: &str = "the expression ran out of its budget";
/// What the watchdog calls the debugger's expressions when they are the
/// ones running: a stuck or late expression is blamed on them, never on
/// the behavior that ran before.
pub const EXPRESSIONS: &str = "(debugger expressions)";
/// How deep tables are shown.
const DEPTH: usize = 3;
/// How many entries of a table are shown.
const ENTRIES: usize = 32;

/// The `chaos` functions that only read.
pub const READERS: [&str; 10] = [
    "lps_getLpo",
    "gsGetMyPos",
    "getGlobalBall",
    "getBallVel",
    "getMates",
    "getRole",
    "haveBookedBall",
    "getBehaviorInfo",
    "getGlobal",
    "getCurrentState",
];

/// The safe globals an expression may use besides `chaos`.
const LIBRARY: [&str; 9] = [
    "math", "string", "tostring", "tonumber", "type", "pairs", "ipairs", "select", "next",
];

const PREFIX: &str = "return (";

/// The read-only environment and the compiled expressions.
pub struct ReadOnly {
    env: Table,
    compiled: HashMap<String, Function>,
}

impl ReadOnly {
    /// Build the environment from the state's `chaos` table and globals.
    pub fn new(lua: &Lua) -> mlua::Result<Self> {
        let globals = lua.globals();
        let chaos: Table = globals.get("chaos")?;
        let view = lua.create_table()?;
        let env = lua.create_table()?;
        // The installed table may be sealed (a read-only proxy): read it by
        // name. Constants and readers keep their global aliases.
        for name in READERS {
            let f: Value = chaos.get(name)?;
            view.raw_set(name, f.clone())?;
            env.raw_set(name, f)?;
        }
        for (name, value) in crate::lua::chaos::constants() {
            view.raw_set(name, value)?;
            env.raw_set(name, value)?;
        }
        for name in LIBRARY {
            env.raw_set(name, globals.get::<Value>(name)?)?;
        }
        let refuse_call = lua.create_function(|_, (_, k): (Value, Value)| -> mlua::Result<()> {
            let k = k.to_string().unwrap_or_default();
            Err(mlua::Error::runtime(format!(
                "chaos.{k} is not available in a read-only expression (it changes the robot, or does not exist)"
            )))
        })?;
        let refuse_write =
            lua.create_function(|_, (_, k): (Value, Value)| -> mlua::Result<()> {
                let k = k.to_string().unwrap_or_default();
                Err(mlua::Error::runtime(format!(
                    "a read-only expression cannot assign {k}"
                )))
            })?;
        let chaos_meta = lua.create_table()?;
        chaos_meta.raw_set("__index", refuse_call)?;
        chaos_meta.raw_set("__newindex", refuse_write.clone())?;
        chaos_meta.raw_set("__metatable", false)?;
        view.set_metatable(Some(chaos_meta))?;
        env.raw_set("chaos", view)?;
        let env_meta = lua.create_table()?;
        env_meta.raw_set("__newindex", refuse_write)?;
        env_meta.raw_set("__metatable", false)?;
        env.set_metatable(Some(env_meta))?;
        Ok(Self {
            env,
            compiled: HashMap::new(),
        })
    }

    /// Compile `expr` (or take it from the cache).
    fn compiled(&mut self, lua: &Lua, expr: &str) -> Result<Function, String> {
        if let Some(f) = self.compiled.get(expr) {
            return Ok(f.clone());
        }
        check(expr)?;
        let f = lua
            .load(format!("{PREFIX}{expr}\n)"))
            .set_name("=expression")
            .set_mode(mlua::chunk::ChunkMode::Text)
            .set_environment(self.env.clone())
            .into_function()
            .map_err(|e| e.to_string())?;
        // Bounded: the debugger keeps few expressions; a studio that sends
        // many different ones refills the cache.
        if self.compiled.len() >= 64 {
            self.compiled.clear();
        }
        self.compiled.insert(expr.to_owned(), f.clone());
        Ok(f)
    }

    /// Evaluate `expr` with a budget of its own; its value as JSON.
    pub fn eval(&mut self, lua: &Lua, expr: &str) -> Result<Json, String> {
        if let Some(b) = lua.app_data_ref::<crate::lua::limits::CycleBudget>()
            && let Some(p) = &b.progress
        {
            p.enter(EXPRESSIONS);
        }
        let f = self.compiled(lua, expr)?;
        // A budget of its own (in simulated time the instructions alone
        // bound it); the scripts' own accounting is as it was after.
        let (result, tripped) = with_own_budget(lua, EVAL_INSTRUCTIONS, Some(EVAL_WALL), || {
            f.call::<Value>(())
        });
        match result {
            Ok(v) => Ok(to_json(&v, DEPTH)),
            Err(_) if tripped == Some(crate::lua::ScriptErrorKind::WallTime) => Err(format!(
                "the expression took over {} ms (a busy machine, or much work)",
                EVAL_WALL.as_millis()
            )),
            Err(_) if tripped.is_some() => Err(format!(
                "{OUT_OF_BUDGET} of {EVAL_INSTRUCTIONS} instructions"
            )),
            Err(e) => Err(first_line(&e.to_string())),
        }
    }
}

/// Why `expr` cannot be an expression: too long, or its syntax error
/// with the column inside the expression.
pub fn check(expr: &str) -> Result<(), String> {
    if expr.len() > MAX_EXPR {
        return Err(format!(
            "an expression of {} bytes (at most {MAX_EXPR})",
            expr.len()
        ));
    }
    if expr.trim().is_empty() {
        return Err("an empty expression".into());
    }
    let wrapped = format!("{PREFIX}{expr}\n)");
    match crate::lua::syntax::check_source(&wrapped) {
        Ok(()) => Ok(()),
        Err(i) => {
            let column = if i.line == 1 {
                i.column.saturating_sub(PREFIX.len() as u32).max(1)
            } else {
                i.column
            };
            Err(format!(
                "not an expression: {}:{column}: {}",
                i.line, i.message
            ))
        }
    }
}

fn first_line(s: &str) -> String {
    s.lines().next().unwrap_or_default().to_owned()
}

/// The bytes of text one value shown may carry in all (its strings and
/// keys; a longer string is cut and says how much): what a studio is sent
/// fits one reply, however long the strings a script holds.
pub const MAX_VALUE_TEXT: usize = 16 << 10;

/// A Lua value as JSON, tables to `depth` levels and [`ENTRIES`] entries,
/// at most [`MAX_VALUE_TEXT`] bytes of text.
pub fn to_json(v: &Value, depth: usize) -> Json {
    let mut room = MAX_VALUE_TEXT;
    to_json_within(v, depth, &mut room)
}

/// `s` as it is shown: cut to the text `room` has left.
fn shown_text(s: &str, room: &mut usize) -> String {
    let keep = s.len().min(*room);
    *room -= keep;
    if keep == s.len() {
        return s.to_owned();
    }
    crate::lua::chaos::truncate(s, keep.max(32))
}

fn to_json_within(v: &Value, depth: usize, room: &mut usize) -> Json {
    match v {
        Value::Nil => Json::Null,
        Value::Boolean(b) => Json::Bool(*b),
        Value::Integer(i) => Json::from(*i),
        Value::Number(n) => serde_json::Number::from_f64(*n)
            .map_or_else(|| Json::String(n.to_string()), Json::Number),
        Value::String(s) => Json::String(shown_text(&s.to_string_lossy(), room)),
        Value::Table(t) if depth == 0 => Json::String(format!("table ({} entries)", t.raw_len())),
        Value::Table(t) => {
            let mut object = serde_json::Map::new();
            for pair in t.clone().pairs::<Value, Value>().take(ENTRIES) {
                let Ok((k, v)) = pair else { break };
                if *room == 0 {
                    object.insert("…".into(), Json::String("(more not shown)".into()));
                    break;
                }
                let key = match &k {
                    Value::String(s) => shown_text(&s.to_string_lossy(), room),
                    other => other.to_string().unwrap_or_default(),
                };
                object.insert(key, to_json_within(&v, depth - 1, room));
            }
            Json::Object(object)
        }
        other => Json::String(other.type_name().to_owned()),
    }
}

#[cfg(test)]
mod tests {
    use crate::testutil::{Rig, RigOptions};

    const STAND: &str = "setVlin(0) setVlat(0) setVrot(0)";

    /// The values of `exprs` after one cycle of a robot that stands.
    fn values(exprs: &[&str]) -> Vec<Result<serde_json::Value, String>> {
        let mut r = Rig::new(RigOptions {
            files: &[("stand.lua", STAND)],
            behavior: "stand",
            ..RigOptions::default()
        });
        r.ctl
            .set_expressions(exprs.iter().map(|e| (*e).to_owned()).collect());
        r.cycles(2).pop().unwrap().values
    }

    #[test]
    fn expressions_read_the_cycles_inputs() {
        let v = values(&[
            "chaos.lps_getLpo(BALL).rho > 0",
            "gsGetMyPos().quality",
            "1 + 2",
            "chaos.getCurrentState() == PLAYING",
            "{a = 1, b = {c = 'x'}}",
        ]);
        assert_eq!(v[0], Ok(serde_json::json!(true)));
        assert!(v[1].as_ref().unwrap().is_number());
        assert_eq!(v[2], Ok(serde_json::json!(3)));
        assert!(v[3].as_ref().unwrap().is_boolean());
        assert_eq!(v[4], Ok(serde_json::json!({"a": 1, "b": {"c": "x"}})));
    }

    #[test]
    fn a_huge_value_is_cut_to_what_a_reply_carries() {
        let v = values(&[
            "('x'):rep(1024):rep(1024)",
            "(function() local t = {} for i = 1, 32 do t[i] = {('y'):rep(64):rep(128), ('z'):rep(64):rep(128)} end return t end)()",
        ]);
        for value in &v {
            let text = serde_json::to_string(value.as_ref().unwrap()).unwrap();
            assert!(
                text.len() < 2 * super::MAX_VALUE_TEXT,
                "{} bytes",
                text.len()
            );
        }
        let s = v[0].as_ref().unwrap().as_str().unwrap();
        assert!(s.ends_with("bytes cut]"), "{}", &s[s.len() - 40..]);
    }

    #[test]
    fn an_expression_cannot_change_the_robot() {
        let v = values(&[
            "chaos.setVlin(100)",
            "setVlin(100)",
            "chaos.setGlobal('X', INTEGER, 1)",
            "rawset(_ENV, 'x', 1)",
            "(function() x = 1 end)()",
        ]);
        for (i, r) in v.iter().enumerate() {
            assert!(r.is_err(), "expression {i} ran: {r:?}");
        }
        let e = v[0].as_ref().unwrap_err();
        assert!(e.contains("not available in a read-only expression"), "{e}");
        assert!(
            v[4].as_ref().unwrap_err().contains("cannot assign x"),
            "{:?}",
            v[4]
        );
    }

    #[test]
    fn every_reader_is_a_chaos_function() {
        for r in super::READERS {
            assert!(
                crate::lua::chaos::DOCS
                    .iter()
                    .any(|(name, _, _)| *name == r),
                "{r} is not in chaos"
            );
        }
    }

    #[test]
    fn a_statement_is_not_an_expression_and_says_where() {
        let e = super::check("x = 1").unwrap_err();
        assert!(e.starts_with("not an expression: 1:"), "{e}");
        assert!(super::check("").is_err());
        assert!(super::check(&"1+".repeat(super::MAX_EXPR)).is_err());
        assert!(super::check("chaos.lps_getLpo(BALL).rho < 300").is_ok());
    }

    #[test]
    fn a_runaway_expression_stops_at_its_own_budget_and_the_robot_goes_on() {
        // Simulated time: the instructions alone stop it, however busy the
        // machine (in real time a loaded machine may stop it first at its
        // 2 ms).
        let mut r = Rig::new(RigOptions {
            files: &[("stand.lua", STAND)],
            behavior: "stand",
            config: crate::cycle::ControllerConfig {
                pacing: crate::lua::limits::Pacing::Simulated,
                ..crate::cycle::ControllerConfig::default()
            },
            ..RigOptions::default()
        });
        r.ctl.set_expressions(vec![
            "(function() while true do end end)()".into(),
            "2 * 21".into(),
        ]);
        for rec in r.cycles(3) {
            let e = rec.values[0].as_ref().unwrap_err();
            assert!(e.contains("ran out of its budget"), "{e}");
            // The next expression has a budget of its own, and the robot's
            // scripts are not blamed.
            assert_eq!(rec.values[1], Ok(serde_json::json!(42)));
            assert!(rec.errors.is_empty(), "{:?}", rec.errors);
        }
    }
}
