//! The Lua side of the budgeted matcher: `string.find`, `match`,
//! `gmatch` and `gsub` with Lua's argument rules and error messages.

use mlua::{Function, Lua, MultiValue, Table, Value};

use super::{Capture, ESC, M, Matcher, SPECIALS};
use crate::lua::limits::charge_at;

fn capture_values(lua: &Lua, src: &[u8], caps: &[Capture]) -> M<Vec<Value>> {
    caps.iter()
        .map(|c| match *c {
            Capture::Text(a, b) => lua.create_string(&src[a..b]).map(Value::String),
            Capture::Position(p) => Ok(Value::Integer(p as i64)),
        })
        .collect()
}

/// `luaL_checklstring`: a string, or a number converted to one.
fn string_arg(lua: &Lua, func: &str, n: usize, v: Option<&Value>) -> M<mlua::LuaString> {
    match v {
        Some(Value::String(s)) => Ok(s.clone()),
        Some(v @ (Value::Integer(_) | Value::Number(_))) => {
            lua.coerce_string(v.clone())?.ok_or_else(|| {
                located(
                    lua,
                    &format!("bad argument #{n} to '{func}' (string expected)"),
                )
            })
        }
        other => Err(located(
            lua,
            &format!(
                "bad argument #{n} to '{func}' (string expected, got {})",
                other.map_or("no value", Value::type_name)
            ),
        )),
    }
}

/// `luaL_optinteger`.
fn int_arg(lua: &Lua, func: &str, n: usize, v: Option<&Value>, default: i64) -> M<i64> {
    match v {
        None | Some(Value::Nil) => Ok(default),
        Some(Value::Integer(i)) => Ok(*i),
        Some(Value::Number(f)) if f.fract() == 0.0 && f.abs() < 9.2e18 => Ok(*f as i64),
        Some(Value::Number(_)) => Err(located(
            lua,
            &format!("bad argument #{n} to '{func}' (number has no integer representation)"),
        )),
        Some(Value::String(s)) => {
            let text = s.to_string_lossy();
            let t = text.trim();
            t.parse::<i64>()
                .ok()
                .or_else(|| {
                    t.parse::<f64>()
                        .ok()
                        .filter(|f| f.fract() == 0.0)
                        .map(|f| f as i64)
                })
                .ok_or_else(|| {
                    located(
                        lua,
                        &format!("bad argument #{n} to '{func}' (number expected, got string)"),
                    )
                })
        }
        Some(other) => Err(located(
            lua,
            &format!(
                "bad argument #{n} to '{func}' (number expected, got {})",
                other.type_name()
            ),
        )),
    }
}

/// `posrelatI`: a 1-based start position from a possibly negative one.
fn posrelat(pos: i64, len: usize) -> usize {
    if pos > 0 {
        pos as usize
    } else if pos == 0 || pos.unsigned_abs() as usize > len {
        1
    } else {
        len - pos.unsigned_abs() as usize + 1
    }
}

fn truthy(v: Option<&Value>) -> bool {
    !matches!(v, None | Some(Value::Nil | Value::Boolean(false)))
}

/// `string.find` (`find`) and `string.match`.
fn find_aux(lua: &Lua, args: &MultiValue, find: bool) -> M<MultiValue> {
    let func = if find { "find" } else { "match" };
    let s = string_arg(lua, func, 1, args.front())?;
    let p = string_arg(lua, func, 2, args.get(1))?;
    let (s, p) = (s.as_bytes(), p.as_bytes());
    let (s, p): (&[u8], &[u8]) = (&s, &p);
    let init = posrelat(int_arg(lua, func, 3, args.get(2), 1)?, s.len()) - 1;
    if init > s.len() {
        return Ok(MultiValue::from_vec(vec![Value::Nil]));
    }
    if find && (truthy(args.get(3)) || !p.iter().any(|c| SPECIALS.contains(c))) {
        charge_at(lua, (s.len() - init) as u64 / 16 + 1, 2)?;
        if let Some(at) = memchr::memmem::find(&s[init..], p) {
            let start = init + at;
            return Ok(MultiValue::from_vec(vec![
                Value::Integer(start as i64 + 1),
                Value::Integer((start + p.len()) as i64),
            ]));
        }
        return Ok(MultiValue::from_vec(vec![Value::Nil]));
    }
    let anchor = p.first() == Some(&b'^');
    let p = if anchor { &p[1..] } else { p };
    let mut m = Matcher::new(lua, s, p);
    let mut s1 = init;
    loop {
        m.reprep();
        if let Some(e) = m.do_match(s1, 0)? {
            let mut out = Vec::new();
            if find {
                out.push(Value::Integer(s1 as i64 + 1));
                out.push(Value::Integer(e as i64));
                out.extend(capture_values(lua, s, &m.captures(s1, e, false)?)?);
            } else {
                out.extend(capture_values(lua, s, &m.captures(s1, e, true)?)?);
            }
            return Ok(MultiValue::from_vec(out));
        }
        s1 += 1;
        if s1 > s.len() || anchor {
            break;
        }
    }
    Ok(MultiValue::from_vec(vec![Value::Nil]))
}

/// `string.gmatch`: an iterator over the matches.
fn gmatch(lua: &Lua, args: &MultiValue) -> M<Function> {
    let s = string_arg(lua, "gmatch", 1, args.front())?;
    let p = string_arg(lua, "gmatch", 2, args.get(1))?;
    let len = s.as_bytes().len();
    let mut init = posrelat(int_arg(lua, "gmatch", 3, args.get(2), 1)?, len) - 1;
    if init > len {
        init = len + 1;
    }
    let mut src = init;
    let mut last: Option<usize> = None;
    lua.create_function_mut(move |lua, ()| status(lua, step(lua, &s, &p, &mut src, &mut last)))
}

/// One step of a `gmatch` iterator.
fn step(
    lua: &Lua,
    s: &mlua::LuaString,
    p: &mlua::LuaString,
    src: &mut usize,
    last: &mut Option<usize>,
) -> M<MultiValue> {
    {
        let (sb, pb) = (s.as_bytes(), p.as_bytes());
        let (sb, pb): (&[u8], &[u8]) = (&sb, &pb);
        let mut m = Matcher::new(lua, sb, pb);
        while *src <= sb.len() {
            m.reprep();
            if let Some(e) = m.do_match(*src, 0)?
                && Some(e) != *last
            {
                let start = *src;
                *src = e;
                *last = Some(e);
                let caps = m.captures(start, e, true)?;
                return Ok(MultiValue::from_vec(capture_values(lua, sb, &caps)?));
            }
            *src += 1;
        }
        Ok(MultiValue::new())
    }
}

/// The replacement of `string.gsub`.
enum Repl {
    Text(Vec<u8>),
    Table(Table),
    Function(Function),
}

/// A buffer for `gsub`'s result, bounded by the memory the Lua state has
/// left (it lives outside the Lua allocator).
struct Out<'a> {
    lua: &'a Lua,
    bytes: Vec<u8>,
    room: usize,
}

impl Out<'_> {
    fn add(&mut self, b: &[u8]) -> M<()> {
        if self.bytes.len() + b.len() > self.room {
            return Err(mlua::Error::MemoryError("not enough memory".into()));
        }
        charge_at(self.lua, b.len() as u64 / 16, 2)?;
        self.bytes.extend_from_slice(b);
        Ok(())
    }
}

fn add_text(m: &Matcher, out: &mut Out, news: &[u8], s: usize, e: usize) -> M<()> {
    let mut i = 0;
    while let Some(at) = memchr::memchr(ESC, &news[i..]) {
        out.add(&news[i..i + at])?;
        let c = news.get(i + at + 1).copied().unwrap_or(0);
        if c == ESC {
            out.add(&[ESC])?;
        } else if c == b'0' {
            out.add(&m.src[s..e])?;
        } else if c.is_ascii_digit() {
            match m.get_capture(usize::from(c - b'1'), s, e)? {
                Capture::Text(a, b) => out.add(&m.src[a..b])?,
                Capture::Position(p) => out.add(p.to_string().as_bytes())?,
            }
        } else {
            return Err(m.error("invalid use of '%' in replacement string"));
        }
        i += at + 2;
    }
    out.add(&news[i.min(news.len())..])
}

/// Add the replacement of match `s..e`; whether something changed.
fn add_value(lua: &Lua, m: &Matcher, out: &mut Out, s: usize, e: usize, repl: &Repl) -> M<bool> {
    let value: Value = match repl {
        Repl::Text(t) => {
            add_text(m, out, t, s, e)?;
            return Ok(true);
        }
        Repl::Function(f) => {
            let caps = capture_values(lua, m.src, &m.captures(s, e, true)?)?;
            f.call::<Value>(MultiValue::from_vec(caps))?
        }
        Repl::Table(t) => {
            let first = capture_values(lua, m.src, &[m.get_capture(0, s, e)?])?;
            t.get::<Value>(first.into_iter().next().unwrap_or(Value::Nil))?
        }
    };
    match value {
        Value::Nil | Value::Boolean(false) => {
            out.add(&m.src[s..e])?;
            Ok(false)
        }
        v @ (Value::String(_) | Value::Integer(_) | Value::Number(_)) => {
            let text = lua
                .coerce_string(v)?
                .map(|s| s.as_bytes().to_vec())
                .unwrap_or_default();
            out.add(&text)?;
            Ok(true)
        }
        other => Err(m.error(&format!(
            "invalid replacement value (a {})",
            other.type_name()
        ))),
    }
}

/// `string.gsub`.
fn gsub(lua: &Lua, args: &MultiValue) -> M<MultiValue> {
    let subject = string_arg(lua, "gsub", 1, args.front())?;
    let pattern = string_arg(lua, "gsub", 2, args.get(1))?;
    let repl = match args.get(2) {
        Some(Value::String(t)) => Repl::Text(t.as_bytes().to_vec()),
        Some(v @ (Value::Integer(_) | Value::Number(_))) => Repl::Text(
            lua.coerce_string(v.clone())?
                .map(|s| s.as_bytes().to_vec())
                .unwrap_or_default(),
        ),
        Some(Value::Table(t)) => Repl::Table(t.clone()),
        Some(Value::Function(f)) => Repl::Function(f.clone()),
        other => {
            return Err(located(
                lua,
                &format!(
                    "bad argument #3 to 'gsub' (string/function/table expected, got {})",
                    other.map_or("no value", Value::type_name)
                ),
            ));
        }
    };
    let (sb, pb) = (subject.as_bytes(), pattern.as_bytes());
    let (src, p): (&[u8], &[u8]) = (&sb, &pb);
    let max_s = int_arg(lua, "gsub", 4, args.get(3), src.len() as i64 + 1)?;
    let anchor = p.first() == Some(&b'^');
    let p = if anchor { &p[1..] } else { p };
    let limit = lua_memory_left(lua);
    let mut out = Out {
        lua,
        bytes: Vec::new(),
        room: limit / 2,
    };
    let mut m = Matcher::new(lua, src, p);
    let (mut s, mut last, mut n, mut changed) = (0usize, None, 0i64, false);
    while n < max_s {
        m.reprep();
        match m.do_match(s, 0)? {
            Some(e) if Some(e) != last => {
                n += 1;
                changed |= add_value(lua, &m, &mut out, s, e, &repl)?;
                s = e;
                last = Some(e);
            }
            _ if s < src.len() => {
                out.add(&src[s..=s])?;
                s += 1;
            }
            _ => break,
        }
        if anchor {
            break;
        }
    }
    let result = if changed {
        out.add(&src[s..])?;
        Value::String(lua.create_string(&out.bytes)?)
    } else {
        Value::String(subject.clone())
    };
    Ok(MultiValue::from_vec(vec![result, Value::Integer(n)]))
}

/// Bytes the Lua state may still allocate.
fn lua_memory_left(lua: &Lua) -> usize {
    let limit = lua
        .app_data_ref::<crate::lua::limits::CycleBudget>()
        .map_or(16 << 20, |b| b.limits.lua_state_bytes());
    limit.saturating_sub(lua.used_memory())
}

/// An error of the matcher located at the script's line: the Rust side
/// is called by a small Lua wrapper, so the script is two levels up.
pub(super) fn located(lua: &Lua, msg: &str) -> mlua::Error {
    let at = lua.inspect_stack(2, |d| {
        let src = d.source().short_src.map(std::borrow::Cow::into_owned);
        (src, d.current_line())
    });
    match at {
        Some((Some(src), Some(line))) => mlua::Error::runtime(format!("{src}:{line}: {msg}")),
        _ => mlua::Error::runtime(msg.to_owned()),
    }
}

/// `Ok((true, results…))`, or `(false, message)` for an error the script
/// may catch as a string (as Lua's own matcher raises them); a tripped
/// budget or a memory error stays an error.
fn status(lua: &Lua, r: M<MultiValue>) -> M<MultiValue> {
    match r {
        Ok(mut v) => {
            v.push_front(Value::Boolean(true));
            Ok(v)
        }
        Err(e) => {
            let tripped = lua
                .app_data_ref::<crate::lua::limits::CycleBudget>()
                .is_some_and(|b| b.tripped.is_some());
            match e {
                mlua::Error::RuntimeError(msg) if !tripped => Ok(MultiValue::from_vec(vec![
                    Value::Boolean(false),
                    Value::String(lua.create_string(&msg)?),
                ])),
                other => Err(other),
            }
        }
    }
}

const GLUE: &str = r"
local find, match, gmatch, gsub, string = ...
local error = error
local function check(ok, ...)
  if ok then return ... end
  error((...), 0)
end
string.find = function(...) return check(find(...)) end
string.match = function(...) return check(match(...)) end
string.gsub = function(...) return check(gsub(...)) end
string.gmatch = function(...)
  local step = check(gmatch(...))
  return function() return check(step()) end
end
";

/// Put the budgeted pattern functions into `string`.
pub fn install(lua: &Lua, string: &Table) -> mlua::Result<()> {
    let find =
        lua.create_function(|lua, args: MultiValue| status(lua, find_aux(lua, &args, true)))?;
    let matcher =
        lua.create_function(|lua, args: MultiValue| status(lua, find_aux(lua, &args, false)))?;
    let gmatcher = lua.create_function(|lua, args: MultiValue| {
        status(
            lua,
            gmatch(lua, &args).map(|f| MultiValue::from_vec(vec![Value::Function(f)])),
        )
    })?;
    let gsubber = lua.create_function(|lua, args: MultiValue| status(lua, gsub(lua, &args)))?;
    lua.load(GLUE).set_name("=string").call::<()>((
        find,
        matcher,
        gmatcher,
        gsubber,
        string.clone(),
    ))
}
