//! The budgeted matcher against Lua's own (`lstrlib.c` in a plain state):
//! the same results, captures and errors, case by case and on seeded
//! random patterns; and a budget that stops catastrophic backtracking.

use mlua::Lua;

use crate::lua::error::ScriptErrorKind;
use crate::lua::limits::{CycleBudget, LuaLimits};
use crate::rng::Rng;

/// Serialises the results of a call (with pcall) so two states compare.
const SHOW: &str = r#"
local f, args = ...
local r = table.pack(pcall(f, table.unpack(args, 1, args.n)))
local out = {}
for i = 1, r.n do
  local v = r[i]
  if type(v) == "string" then
    -- An error keeps its message, not where it was raised.
    if i == 2 and not r[1] then v = v:gsub("^[^:]*:%d+: ", "") end
    out[#out + 1] = string.format("%q", v)
  else
    out[#out + 1] = tostring(v)
  end
end
return table.concat(out, ",")
"#;

const GMATCH_ALL: &str = r#"
return function(s, p, init)
  local out = {}
  for a, b, c in string.gmatch(s, p, init) do
    out[#out + 1] = tostring(a) .. "|" .. tostring(b) .. "|" .. tostring(c)
    if #out > 200 then break end
  end
  return table.concat(out, ";")
end
"#;

struct Pair {
    stock: Lua,
    ours: Lua,
}

impl Pair {
    fn new() -> Self {
        let stock = Lua::new();
        let ours = Lua::new();
        let string: mlua::Table = ours.globals().get("string").unwrap();
        super::install(&ours, &string).unwrap();
        let mut budget = CycleBudget::new(LuaLimits {
            instructions_per_cycle: u64::MAX / 4,
            ..LuaLimits::default()
        });
        budget.reset_until(None);
        ours.set_app_data(budget);
        Self { stock, ours }
    }

    fn show(lua: &Lua, func: &str, args: &[mlua::Value]) -> String {
        let f: mlua::Function = if func == "gmatch" {
            lua.load(GMATCH_ALL).eval().unwrap()
        } else {
            lua.load(format!("return string.{func}")).eval().unwrap()
        };
        let t = lua.create_sequence_from(args.iter().cloned()).unwrap();
        t.set("n", args.len()).unwrap();
        lua.load(SHOW).call::<String>((f, t)).unwrap()
    }

    /// Both give the same for `func(s, p, extra...)`.
    fn check(&self, func: &str, s: &[u8], p: &[u8], extra: &[Extra]) {
        let args = |lua: &Lua| -> Vec<mlua::Value> {
            let mut v = vec![
                mlua::Value::String(lua.create_string(s).unwrap()),
                mlua::Value::String(lua.create_string(p).unwrap()),
            ];
            for e in extra {
                v.push(match e {
                    Extra::Int(i) => mlua::Value::Integer(*i),
                    Extra::Str(t) => mlua::Value::String(lua.create_string(t).unwrap()),
                    Extra::Bool(b) => mlua::Value::Boolean(*b),
                    Extra::Lua(code) => lua.load(*code).eval().unwrap(),
                });
            }
            v
        };
        let want = Self::show(&self.stock, func, &args(&self.stock));
        let got = Self::show(&self.ours, func, &args(&self.ours));
        assert_eq!(
            got,
            want,
            "string.{func}({:?}, {:?}, {extra:?})",
            String::from_utf8_lossy(s),
            String::from_utf8_lossy(p)
        );
    }
}

#[derive(Debug, Clone)]
enum Extra {
    Int(i64),
    Str(&'static str),
    Bool(bool),
    Lua(&'static str),
}

#[test]
fn the_same_results_as_lua_on_hand_picked_cases() {
    use Extra::{Bool, Int, Lua as Code, Str};
    let pair = Pair::new();
    let subjects: &[&[u8]] = &[
        b"",
        b"hello world from Lua",
        b"  key = value ; other=2  ",
        b"THE (quick) fox",
        b"f(a(b)c)d",
        b"aaab",
        b"x = 1.5e3, y = -0x1F",
        b"\0a\0b",
        b"one two  three",
        b"[[nested]] and [x]",
    ];
    let patterns: &[&[u8]] = &[
        b"o",
        b"l+",
        b"%a+",
        b"(%w+)%s*=%s*(%w+)",
        b"^%s*(.-)%s*$",
        b"%((%a+)%)",
        b"%b()",
        b"%f[%a]%a+",
        b"%f[%A]",
        b"()a()",
        b"(a*(.)%w(%s*))",
        b"[%a_][%w_]*",
        b"[^%s]+",
        b"[a-c]+",
        b"[]]",
        b"[^]]+",
        b"%d+%.?%d*",
        b"%x+",
        b".-b",
        b"a?b",
        b"$",
        b"^",
        b"(h)(e)(l)(l)(o)",
        b"(l)%1",
        b"%",
        b"[a",
        b"(()",
        b"%1",
        b"%f",
        b"%b",
        b"\0",
        b"%z",
        b"a-",
        b".*",
        b"(.-)%s",
    ];
    for s in subjects {
        for p in patterns {
            for func in ["find", "match", "gmatch"] {
                pair.check(func, s, p, &[]);
            }
            pair.check("find", s, p, &[Int(3)]);
            pair.check("find", s, p, &[Int(-4)]);
            pair.check("find", s, p, &[Int(1), Bool(true)]);
            pair.check("match", s, p, &[Int(100)]);
            pair.check("gmatch", s, p, &[Int(2)]);
            pair.check("gsub", s, p, &[Str("<%0>")]);
            pair.check("gsub", s, p, &[Str("%1-%%"), Int(2)]);
            pair.check(
                "gsub",
                s,
                p,
                &[Code("return {hello = 'HI', o = false, l = 3}")],
            );
            pair.check(
                "gsub",
                s,
                p,
                &[Code(
                    "return function(a, b) if b then return b .. a end return nil end",
                )],
            );
        }
    }
    pair.check("gsub", b"abc", b"%w", &[Str("%2")]);
    pair.check("gsub", b"abc", b"%w", &[Str("%x")]);
    pair.check("gsub", b"abc", b"%w", &[Str("x%")]);
    pair.check(
        "gsub",
        b"abc",
        b"%w",
        &[Code("return function() return {} end")],
    );
    pair.check("gsub", b"abc", b"", &[Str("-")]);
    pair.check("gsub", b"abc", b"^a", &[Str("-")]);
    pair.check("find", b"abc", b"", &[Int(10)]);
    pair.check("find", b"abc", b"", &[Int(4)]);
}

/// A random pattern over a small alphabet, with every construct.
fn random_pattern(rng: &mut Rng) -> Vec<u8> {
    const ATOMS: &[&[u8]] = &[
        b"a", b"b", b".", b"%a", b"%d", b"%s", b"[ab]", b"[^a]", b"[a-c]", b"%b()", b"%f[%w]",
        b"(", b")", b"()", b"%1", b"^", b"$", b"%", b"[", b"]",
    ];
    const SUFFIX: &[&[u8]] = &[b"", b"", b"*", b"+", b"-", b"?"];
    let mut p = Vec::new();
    for _ in 0..=rng.index(6) {
        p.extend_from_slice(ATOMS[rng.index(ATOMS.len())]);
        p.extend_from_slice(SUFFIX[rng.index(SUFFIX.len())]);
    }
    p
}

fn random_subject(rng: &mut Rng) -> Vec<u8> {
    const CHARS: &[u8] = b"aab b1(c)2 ";
    (0..rng.index(12))
        .map(|_| CHARS[rng.index(CHARS.len())])
        .collect()
}

#[test]
fn the_same_results_as_lua_on_seeded_random_patterns() {
    let pair = Pair::new();
    let mut rng = Rng::fork(7, "patterns");
    for _ in 0..3000 {
        let (s, p) = (random_subject(&mut rng), random_pattern(&mut rng));
        for func in ["find", "match", "gmatch"] {
            pair.check(func, &s, &p, &[]);
        }
        pair.check("gsub", &s, &p, &[Extra::Str("[%0]")]);
    }
}

/// A sandboxed state with the default limits and a cycle started.
fn robot_state() -> Lua {
    let limits = LuaLimits::default();
    let lua = crate::lua::sandbox::new_state(limits).unwrap();
    // Simulated time: a loaded machine must not trip the wall clock.
    crate::lua::limits::begin(&lua, None);
    lua
}

#[test]
fn catastrophic_backtracking_trips_the_budget_at_the_calling_line() {
    for code in [
        r#"local s = ("a"):rep(3000) local r = s:find(".-.-.-.-.-b")"#,
        r#"local r = string.match(("a"):rep(100), "(.-)(.-)(.-)(.-)(.-)(.-)b")"#,
        r#"for w in string.gmatch(("a"):rep(5000), ".-.-.-b") do end"#,
        r#"local r = string.gsub(("a"):rep(2000), ".-.-.-b", "x")"#,
    ] {
        let lua = robot_state();
        let err = lua
            .load(format!("\n{code}"))
            .set_name("=hostile")
            .exec()
            .unwrap_err();
        let kind = lua.app_data_ref::<CycleBudget>().and_then(|b| b.tripped);
        assert_eq!(kind, Some(ScriptErrorKind::Budget), "{code}: {err}");
        assert!(err.to_string().contains("hostile:2:"), "{code}: {err}");
    }
}

#[test]
fn errors_are_strings_a_script_can_catch() {
    let lua = robot_state();
    let (ok, msg): (bool, String) = lua
        .load("return pcall(string.find, 'abc', '[a')")
        .eval()
        .unwrap();
    assert!(!ok);
    assert!(msg.contains("malformed pattern (missing ']')"), "{msg}");
    let msg: String = lua
        .load("local ok, e = pcall(function() return ('x'):match('(') end) return e")
        .eval()
        .unwrap();
    assert!(msg.contains("unfinished capture"), "{msg}");
}
