//! The standard library functions whose C code does work the count hook
//! cannot see, wrapped so that work is paid for.
//!
//! Each wrapper computes what the call will build, move or visit from its
//! arguments and charges it to the cycle's budget *before* the C function
//! runs; a call that would not fit trips the budget at once, at the
//! calling line, instead of running for seconds. Lua's own functions do
//! the work (same results, same error messages); only the patterns are
//! reimplemented ([`crate::lua::pattern`]), because their cost cannot be
//! known in advance.

use mlua::{Function, Lua, MultiValue, Table, Value};

use crate::lua::limits::{BYTES_PER_INSTRUCTION, charge, charge_bytes};

fn len_of(lua: &Lua, v: Option<&Value>) -> u64 {
    match v {
        Some(Value::String(s)) => s.as_bytes().len() as u64,
        Some(v @ (Value::Integer(_) | Value::Number(_))) => lua
            .coerce_string(v.clone())
            .ok()
            .flatten()
            .map_or(0, |s| s.as_bytes().len() as u64),
        _ => 0,
    }
}

fn int_of(v: Option<&Value>) -> Option<i64> {
    match v {
        Some(Value::Integer(i)) => Some(*i),
        Some(Value::Number(f)) if f.is_finite() => Some(*f as i64),
        _ => None,
    }
}

/// A 1-based position as the string library reads it (negative from the
/// end), clipped to `0..=len`.
fn position(v: Option<&Value>, default: i64, len: u64) -> u64 {
    let p = int_of(v).unwrap_or(default);
    if p >= 0 {
        (p as u64).min(len)
    } else {
        len.saturating_sub(p.unsigned_abs() - 1)
    }
}

/// The length of a table argument (`#t`, metamethods included; a failing
/// `__len` counts 0 here and fails in the function itself).
fn table_len(v: Option<&Value>) -> u64 {
    match v {
        Some(Value::Table(t)) => t
            .len()
            .ok()
            .and_then(|n| u64::try_from(n).ok())
            .unwrap_or(0),
        _ => 0,
    }
}

type Cost = fn(&Lua, &MultiValue) -> u64;

/// Wrap `table[name]` so that each call first charges `cost(args)`
/// instruction equivalents.
fn wrap(lua: &Lua, table: &Table, name: &str, cost: Cost) -> mlua::Result<()> {
    let original: Function = table.get(name)?;
    let wrapped = lua.create_function(move |lua, args: MultiValue| {
        charge(lua, cost(lua, &args))?;
        let result = original.call::<MultiValue>(args);
        if let Err(mlua::Error::MemoryError(_)) = &result
            && let Some(mut b) = lua.app_data_mut::<crate::lua::limits::CycleBudget>()
        {
            // Out of memory is final for the cycle (pcall cannot catch it).
            b.trip_memory();
        }
        result
    })?;
    table.set(name, wrapped)
}

fn bytes(n: u64) -> u64 {
    n / BYTES_PER_INSTRUCTION
}

fn rep_cost(lua: &Lua, a: &MultiValue) -> u64 {
    let n = int_of(a.get(1)).unwrap_or(0).max(0) as u64;
    let s = len_of(lua, a.front());
    let sep = len_of(lua, a.get(2));
    let total = s.saturating_add(sep).saturating_mul(n).saturating_sub(sep);
    // One step per repetition and the bytes copied.
    n.saturating_add(bytes(total))
}

fn format_cost(lua: &Lua, a: &MultiValue) -> u64 {
    // `%q` looks at every byte of a string (an instruction's worth each,
    // measured); widths are at most two digits in Lua.
    let strings: u64 = a.iter().map(|v| len_of(lua, Some(v))).sum();
    a.len() as u64 * 8 + strings
}

fn whole_string_cost(lua: &Lua, a: &MultiValue) -> u64 {
    // A byte at a time (`upper`, `lower`, `reverse`).
    1 + len_of(lua, a.front()) / 4
}

fn sub_cost(lua: &Lua, a: &MultiValue) -> u64 {
    let len = len_of(lua, a.front());
    let i = position(a.get(1), 1, len);
    let j = position(a.get(2), -1, len);
    1 + bytes(j.saturating_sub(i.max(1)) + 1)
}

fn byte_cost(lua: &Lua, a: &MultiValue) -> u64 {
    let len = len_of(lua, a.front());
    let i = position(a.get(1), 1, len);
    let j = position(a.get(2), int_of(a.get(1)).unwrap_or(1), len);
    // One value pushed per byte.
    1 + j.saturating_sub(i.max(1)) + 1
}

fn args_strings_cost(lua: &Lua, a: &MultiValue) -> u64 {
    let strings: u64 = a.iter().map(|v| len_of(lua, Some(v))).sum();
    a.len() as u64 + bytes(strings)
}

fn concat_cost(lua: &Lua, a: &MultiValue) -> u64 {
    let n = table_len(a.front());
    let i = int_of(a.get(2)).unwrap_or(1);
    let j = int_of(a.get(3)).unwrap_or(n as i64);
    let count = (j.saturating_sub(i).saturating_add(1)).max(0) as u64;
    let sep = len_of(lua, a.get(1));
    count.saturating_add(bytes(count.saturating_mul(sep)))
}

fn shift_cost(_: &Lua, a: &MultiValue) -> u64 {
    // insert(t, pos, v) / remove(t, pos) shift the elements after pos.
    let n = table_len(a.front());
    let pos = if a.len() >= 3 { int_of(a.get(1)) } else { None };
    let moved = pos.map_or(1, |p| (n as i64).saturating_sub(p).max(0) as u64 + 1);
    1 + moved
}

fn remove_cost(_: &Lua, a: &MultiValue) -> u64 {
    let n = table_len(a.front());
    let moved = int_of(a.get(1)).map_or(1, |p| (n as i64).saturating_sub(p).max(0) as u64 + 1);
    1 + moved
}

fn move_cost(_: &Lua, a: &MultiValue) -> u64 {
    let f = int_of(a.get(1)).unwrap_or(1);
    let e = int_of(a.get(2)).unwrap_or(0);
    1 + (e.saturating_sub(f).saturating_add(1)).max(0) as u64
}

fn sort_cost(_: &Lua, a: &MultiValue) -> u64 {
    let n = table_len(a.front());
    let log = 64 - u64::from(n.max(1).leading_zeros());
    1 + n.saturating_mul(log)
}

fn unpack_cost(_: &Lua, a: &MultiValue) -> u64 {
    let i = int_of(a.get(1)).unwrap_or(1);
    let j = match int_of(a.get(2)) {
        Some(j) => j,
        None => table_len(a.front()) as i64,
    };
    1 + (j.saturating_sub(i).saturating_add(1)).max(0) as u64
}

fn utf8_range_cost(lua: &Lua, a: &MultiValue) -> u64 {
    1 + len_of(lua, a.front())
}

fn count_cost(_: &Lua, a: &MultiValue) -> u64 {
    1 + a.len() as u64
}

/// Charge the standard library's costly functions; drop `string.dump`
/// (binary chunks cannot be loaded on the robot anyway).
pub fn install(lua: &Lua) -> mlua::Result<()> {
    let globals = lua.globals();
    let string: Table = globals.get("string")?;
    string.set("dump", Value::Nil)?;
    wrap(lua, &string, "rep", rep_cost)?;
    wrap(lua, &string, "format", format_cost)?;
    wrap(lua, &string, "sub", sub_cost)?;
    wrap(lua, &string, "byte", byte_cost)?;
    for name in ["upper", "lower", "reverse"] {
        wrap(lua, &string, name, whole_string_cost)?;
    }
    for name in ["pack", "unpack", "packsize", "char"] {
        wrap(lua, &string, name, args_strings_cost)?;
    }
    crate::lua::pattern::install(lua, &string)?;
    let table: Table = globals.get("table")?;
    wrap(lua, &table, "concat", concat_cost)?;
    wrap(lua, &table, "insert", shift_cost)?;
    wrap(lua, &table, "remove", remove_cost)?;
    wrap(lua, &table, "move", move_cost)?;
    wrap(lua, &table, "sort", sort_cost)?;
    wrap(lua, &table, "unpack", unpack_cost)?;
    wrap(lua, &table, "pack", count_cost)?;
    let utf8: Table = globals.get("utf8")?;
    for name in ["codepoint", "len", "offset"] {
        wrap(lua, &utf8, name, utf8_range_cost)?;
    }
    wrap(lua, &utf8, "char", count_cost)?;
    for name in ["tonumber", "tostring", "select"] {
        wrap(lua, &globals, name, args_strings_cost)?;
    }
    Ok(())
}

/// Charge for compiling `n` bytes of source (the parser is C code).
pub fn charge_compile(lua: &Lua, n: usize) -> mlua::Result<()> {
    charge_bytes(lua, 4 * n as u64, 1)
}
