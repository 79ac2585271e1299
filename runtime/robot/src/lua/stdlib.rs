//! The standard library functions whose C code does work the count hook
//! cannot see, wrapped so that work is paid for.
//!
//! Each wrapper computes what the call will build, move or visit from its
//! arguments and charges it to the cycle's budget *before* the C function
//! runs; a call that would not fit trips the budget at once, at the
//! calling line, instead of running for seconds. Lua's own functions do
//! the work (same results, same error messages); only the patterns are
//! reimplemented ([`crate::lua::pattern`]), because their cost cannot be
//! known in advance. The table library's loops are counted by Lua itself
//! as they go ([`crate::lua::work`]): what they visit depends on a
//! `__len` and `__index` that may answer differently each time, so no
//! charge computed before the call could hold. The wrappers are C
//! closures ([`crate::lua::cfn::charged`]); this module says what each
//! call costs.

use mlua::{Lua, Table, Value};

use crate::lua::cfn::charged::{Args, wrap};
use crate::lua::limits::{BYTES_PER_INSTRUCTION, charge_bytes};

/// What a charged function's call costs, by the function (its arguments'
/// reading is [`Args`]). A closure made by [`wrap`] keeps its `Charge`
/// as its index in [`Charge::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Charge {
    Rep,
    Format,
    Sub,
    Byte,
    WholeString,
    ArgsStrings,
    Utf8Range,
    Count,
}

impl Charge {
    pub const ALL: [Charge; 8] = [
        Charge::Rep,
        Charge::Format,
        Charge::Sub,
        Charge::Byte,
        Charge::WholeString,
        Charge::ArgsStrings,
        Charge::Utf8Range,
        Charge::Count,
    ];

    /// Instruction equivalents the call with `a` costs.
    pub fn cost(self, a: &Args<'_>) -> u64 {
        match self {
            Charge::Rep => rep_cost(a),
            Charge::Format => format_cost(a),
            Charge::Sub => sub_cost(a),
            Charge::Byte => byte_cost(a),
            Charge::WholeString => whole_string_cost(a),
            Charge::ArgsStrings => args_strings_cost(a),
            Charge::Utf8Range => utf8_range_cost(a),
            Charge::Count => count_cost(a),
        }
    }
}

/// A 1-based position as the string library reads it (negative from the
/// end), clipped to `0..=len`.
fn position(p: Option<i64>, default: i64, len: u64) -> u64 {
    let p = p.unwrap_or(default);
    if p >= 0 {
        (p as u64).min(len)
    } else {
        len.saturating_sub(p.unsigned_abs() - 1)
    }
}

fn bytes(n: u64) -> u64 {
    n / BYTES_PER_INSTRUCTION
}

fn rep_cost(a: &Args<'_>) -> u64 {
    let n = a.int_of(1).unwrap_or(0).max(0) as u64;
    let s = a.len_of(0);
    let sep = a.len_of(2);
    let total = s.saturating_add(sep).saturating_mul(n).saturating_sub(sep);
    // One step per repetition and the bytes copied.
    n.saturating_add(bytes(total))
}

fn strings_len(a: &Args<'_>) -> u64 {
    (0..a.len()).map(|i| a.len_of(i)).sum()
}

fn format_cost(a: &Args<'_>) -> u64 {
    // `%q` looks at every byte of a string (an instruction's worth each,
    // measured); widths are at most two digits in Lua.
    a.len() as u64 * 8 + strings_len(a)
}

fn whole_string_cost(a: &Args<'_>) -> u64 {
    // A byte at a time (`upper`, `lower`, `reverse`).
    1 + a.len_of(0) / 4
}

fn sub_cost(a: &Args<'_>) -> u64 {
    let len = a.len_of(0);
    let i = position(a.int_of(1), 1, len);
    let j = position(a.int_of(2), -1, len);
    1 + bytes(j.saturating_sub(i.max(1)) + 1)
}

fn byte_cost(a: &Args<'_>) -> u64 {
    let len = a.len_of(0);
    let i = position(a.int_of(1), 1, len);
    let j = position(a.int_of(2), a.int_of(1).unwrap_or(1), len);
    // One value pushed per byte.
    1 + j.saturating_sub(i.max(1)) + 1
}

fn args_strings_cost(a: &Args<'_>) -> u64 {
    a.len() as u64 + bytes(strings_len(a))
}

fn utf8_range_cost(a: &Args<'_>) -> u64 {
    1 + a.len_of(0)
}

fn count_cost(a: &Args<'_>) -> u64 {
    1 + a.len() as u64
}

/// Charge the standard library's costly functions; drop `string.dump`
/// (binary chunks cannot be loaded on the robot anyway).
pub fn install(lua: &Lua) -> mlua::Result<()> {
    let globals = lua.globals();
    let string: Table = globals.get("string")?;
    string.set("dump", Value::Nil)?;
    wrap(lua, &string, "rep", "string.rep", Charge::Rep)?;
    wrap(lua, &string, "format", "string.format", Charge::Format)?;
    wrap(lua, &string, "sub", "string.sub", Charge::Sub)?;
    wrap(lua, &string, "byte", "string.byte", Charge::Byte)?;
    for name in ["upper", "lower", "reverse"] {
        wrap(
            lua,
            &string,
            name,
            &format!("string.{name}"),
            Charge::WholeString,
        )?;
    }
    for name in ["pack", "unpack", "packsize", "char"] {
        wrap(
            lua,
            &string,
            name,
            &format!("string.{name}"),
            Charge::ArgsStrings,
        )?;
    }
    crate::lua::pattern::install(lua, &string)?;
    // The table library counts its own loops as it goes (element by
    // element, with the `__len` it read once: see `crate::lua::work`);
    // the closures name its errors and make a memory error final.
    let table: Table = globals.get("table")?;
    for name in [
        "concat", "insert", "remove", "move", "sort", "unpack", "pack",
    ] {
        wrap(lua, &table, name, &format!("table.{name}"), Charge::Count)?;
    }
    let utf8: Table = globals.get("utf8")?;
    for name in ["codepoint", "len", "offset"] {
        wrap(lua, &utf8, name, &format!("utf8.{name}"), Charge::Utf8Range)?;
    }
    wrap(lua, &utf8, "char", "utf8.char", Charge::Count)?;
    for name in ["tonumber", "tostring", "select"] {
        wrap(lua, &globals, name, name, Charge::ArgsStrings)?;
    }
    Ok(())
}

/// Charge for compiling `n` bytes of source (the parser is C code).
pub fn charge_compile(lua: &Lua, n: usize) -> mlua::Result<()> {
    charge_bytes(lua, 4 * n as u64, 1)
}
