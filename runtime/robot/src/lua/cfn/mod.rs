//! The library functions behaviors call most, as plain Lua C functions.
//!
//! A behavior's rules are built from a handful of calls made dozens of
//! times a run: the membership functions and connectives ([`numbers`]),
//! `fuzzy.rule`, `fuzzy.use`, `fuzzy.need`, `fuzzy.kick` ([`rules`]) and
//! the raw readers behind `chaos.lps_getLpo`, `gsGetMyPos`,
//! `getGlobalBall`, `getBallVel` ([`data`]); and the charging wrappers
//! of the standard library's costly functions ([`charged`]). Through
//! mlua's callback machinery each call cost about 0.4 µs (argument
//! conversion, the protected call set up around the Rust closure,
//! reference bookkeeping); as C functions they cost about what
//! `math.abs` costs (the `hbm` bench has the figures).
//!
//! Written in Lua instead, they would be slower than mlua's callbacks: the
//! count hook makes every Lua instruction stop in `luaG_traceexec`, and
//! `type()` looks its answer up as a string.
//!
//! What the functions do, their results and their error messages are the
//! API's: [`rules`] records into the same frame through the same
//! [`ChaosState`] methods, and tests compare [`numbers`] with
//! [`tc_fuzzy::membership`] bit for bit.
//!
//! # Safety
//! Each function uses the C API only on the state that calls it: it reads
//! its arguments by index (an index past the top reads as "none", which
//! Lua allows), pushes at most seven values (the stack is grown first when
//! more than `LUA_MINSTACK` are pushed), and raises errors with
//! `lua_error`, which does not return: the error leaves the function by a
//! long jump. So the work is done in a Rust closure that has returned —
//! dropping everything it owned — before [`entry`] raises; the message is
//! carried in a fixed buffer ([`Message`]) that needs no drop, and a
//! panic is caught inside [`entry`], never unwound into Lua's C code.
//! The charged closures also call Lua functions (the wrapped original, a
//! table's `__len`), always in protected mode; the original's error is
//! raised again from the closure's own frame once its charge is done,
//! when that frame owns nothing.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_int};
use std::fmt::Write;
use std::panic::{AssertUnwindSafe, catch_unwind};

use mlua::{Lua, ffi};

use crate::lua::chaos::{ChaosState, clamp_truth};

pub mod charged;
pub mod data;
pub mod numbers;
pub mod rules;

/// An error message built without allocating, so nothing is left to drop
/// when Lua's error jumps out of the function. Longer text is cut.
pub struct Message {
    bytes: [u8; 512],
    len: usize,
    /// The stack level the error is located at: 1 for the function's
    /// caller, 2 past a Lua wrapper.
    level: c_int,
}

/// A failed call's message. Boxed, so that the results of the functions
/// stay small: a call that succeeds moves no buffer around.
type Fail = Box<Message>;

impl Message {
    fn at(level: c_int) -> Fail {
        Box::new(Self {
            bytes: [0; 512],
            len: 0,
            level,
        })
    }

    /// A message from formatted text, located at the caller.
    fn of(args: std::fmt::Arguments<'_>) -> Fail {
        let mut m = Self::at(1);
        let _ = m.write_fmt(args);
        m
    }

    #[cfg(test)]
    fn text(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or("?")
    }
}

impl Write for Message {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let room = self.bytes.len() - self.len;
        let mut n = s.len().min(room);
        while !s.is_char_boundary(n) {
            n -= 1;
        }
        self.bytes[self.len..self.len + n].copy_from_slice(&s.as_bytes()[..n]);
        self.len += n;
        Ok(())
    }
}

/// The raw state a C function runs on.
type State = *mut ffi::lua_State;

/// Run a C function's work `f` (which pushes its results and says how
/// many) and return to Lua, or raise its error located at the script's
/// line.
///
/// # Safety
/// `state` is the state running the C function that calls this, and the
/// caller owns nothing that needs dropping (an error jumps out of its
/// frame).
unsafe fn entry(state: State, f: impl FnOnce(State) -> Result<c_int, Fail>) -> c_int {
    let result = match catch_unwind(AssertUnwindSafe(|| f(state))) {
        Ok(r) => r,
        Err(_) => Err(Message::of(format_args!(
            "internal error in a library function (please report it)"
        ))),
    };
    match result {
        Ok(n) => n,
        Err(boxed) => {
            // Out of its box (freed here): the copy on this frame needs no
            // drop.
            let msg: Message = *boxed;
            // SAFETY: as this function's contract says; `f`'s frame is
            // gone, the panic payload and the box dropped.
            unsafe { raise(state, &msg) }
        }
    }
}

/// Raise `msg` as a Lua error located `msg.level` frames up.
///
/// # Safety
/// As [`entry`].
unsafe fn raise(state: State, msg: &Message) -> ! {
    // SAFETY: `luaL_where` and `lua_pushlstring` push one value each (two
    // of the free slots a C function has), `lua_concat` leaves one, and
    // `lua_error` jumps.
    unsafe {
        ffi::luaL_where(state, msg.level);
        ffi::lua_pushlstring(state, msg.bytes.as_ptr().cast(), msg.len);
        ffi::lua_concat(state, 2);
        ffi::lua_error(state)
    }
}

/// The name of the type of argument `i` (a missing one is a nil, as the
/// API has always said).
fn type_name(state: State, i: c_int) -> &'static str {
    // SAFETY: any index may be asked for its type; Lua's type names are
    // static strings.
    unsafe {
        let t = ffi::lua_type(state, i);
        if t == ffi::LUA_TNONE {
            return "nil";
        }
        CStr::from_ptr(ffi::lua_typename(state, t))
            .to_str()
            .unwrap_or("?")
    }
}

/// Argument `i` as a float, if it is a number (a string is not).
fn number(state: State, i: c_int) -> Option<f64> {
    // SAFETY: as above; `lua_tonumberx` only reads.
    unsafe {
        (ffi::lua_type(state, i) == ffi::LUA_TNUMBER)
            .then(|| ffi::lua_tonumberx(state, i, std::ptr::null_mut()))
    }
}

/// Argument `i` as an integer, if it is a number with an integer value.
fn integer(state: State, i: c_int) -> Option<i64> {
    // SAFETY: as above; `lua_tointegerx` only reads.
    unsafe {
        if ffi::lua_type(state, i) != ffi::LUA_TNUMBER {
            return None;
        }
        let mut ok = 0;
        let v = ffi::lua_tointegerx(state, i, &raw mut ok);
        (ok != 0).then_some(v)
    }
}

/// Argument `i` as a string's bytes, if it is a string (a number is not).
/// The bytes are Lua's, alive while the argument is on the stack: for the
/// call.
fn string<'a>(state: State, i: c_int) -> Option<&'a [u8]> {
    // SAFETY: the argument is a string, so `lua_tolstring` does not
    // convert it in place; the pointer and length are Lua's, valid while
    // the value is on the stack, which outlasts the call.
    unsafe {
        if ffi::lua_type(state, i) != ffi::LUA_TSTRING {
            return None;
        }
        let mut len = 0;
        let p = ffi::lua_tolstring(state, i, &raw mut len);
        (!p.is_null()).then(|| std::slice::from_raw_parts(p.cast::<u8>(), len))
    }
}

/// What a value argument looks like in an error: a number as itself,
/// anything else by its type.
fn shown(state: State, i: c_int, out: &mut Message) {
    match (integer(state, i), number(state, i)) {
        (Some(n), _) => {
            let _ = write!(out, "{n}");
        }
        (None, Some(n)) => {
            let _ = write!(out, "{n}");
        }
        _ => {
            let _ = write!(out, "(a {})", type_name(state, i));
        }
    }
}

/// `"{head} ARG {tail}"`, ARG being argument `i` as [`shown`]: the
/// error for a value that names nothing the function knows.
fn unknown(state: State, i: c_int, head: &str, tail: &str, level: c_int) -> Fail {
    let mut m = Message::at(level);
    let _ = write!(m, "{head} ");
    shown(state, i, &mut m);
    let _ = write!(m, " {tail}");
    m
}

/// Argument `i` as a truth: a boolean is 1 or 0, a number is clamped to
/// [0, 1] (NaN is 0).
fn truth(state: State, func: &str, i: c_int) -> Result<f64, Fail> {
    // SAFETY: as above.
    unsafe {
        match ffi::lua_type(state, i) {
            ffi::LUA_TNUMBER => Ok(clamp_truth(ffi::lua_tonumberx(
                state,
                i,
                std::ptr::null_mut(),
            ))),
            ffi::LUA_TBOOLEAN => Ok(if ffi::lua_toboolean(state, i) == 0 {
                0.0
            } else {
                1.0
            }),
            _ => Err(Message::of(format_args!(
                "{func}: the truth must be a number in [0, 1], got {}",
                type_name(state, i)
            ))),
        }
    }
}

/// Push one number.
fn push_number(state: State, v: f64) {
    // SAFETY: a C function has `LUA_MINSTACK` (20) free slots; callers
    // push at most seven values.
    unsafe { ffi::lua_pushnumber(state, v) }
}

/// Run `f` on the library state of the Lua state that calls.
fn with_chaos<R>(state: State, f: impl FnOnce(&mut ChaosState) -> R) -> Result<R, Fail> {
    with_data(state, f)
}

/// Run `f` on the app data `T` of the Lua state that calls.
fn with_data<T: 'static, R>(state: State, f: impl FnOnce(&mut T) -> R) -> Result<R, Fail> {
    // SAFETY: `state` belongs to a `Lua` made by mlua (the host's), which
    // outlives every call into it; the reference is used only here.
    let lua: &Lua = unsafe { Lua::get_or_init_from_ptr(state) };
    match lua.try_app_data_mut::<T>() {
        Ok(Some(mut s)) => Ok(f(&mut s)),
        _ => Err(Message::of(format_args!(
            "the robot's library state is missing"
        ))),
    }
}

/// The line of the Lua code calling the running C function.
fn caller_line(state: State) -> Option<u32> {
    // SAFETY: `lua_getstack` fills `ar` for level 1 (the caller) when it
    // exists; `lua_getinfo` with "l" reads only that frame's line.
    unsafe {
        let mut ar: ffi::lua_Debug = std::mem::zeroed();
        if ffi::lua_getstack(state, 1, &raw mut ar) == 0
            || ffi::lua_getinfo(state, c"l".as_ptr(), &raw mut ar) == 0
        {
            return None;
        }
        u32::try_from(ar.currentline).ok()
    }
}

/// Put each C function of `functions` into `table` under its name.
fn install(
    lua: &Lua,
    table: &mlua::Table,
    functions: &[(&str, ffi::lua_CFunction)],
) -> mlua::Result<()> {
    for &(name, f) in functions {
        table.set(name, function(lua, f)?)?;
    }
    Ok(())
}

/// Make a Lua function of the C function `f`.
fn function(lua: &Lua, f: ffi::lua_CFunction) -> mlua::Result<mlua::Function> {
    // SAFETY: every function of this module keeps the contract of the
    // module's documentation.
    unsafe { lua.create_c_function(f) }
}

#[cfg(test)]
mod tests {
    use std::fmt::Write;

    use super::Message;

    #[test]
    fn a_message_longer_than_its_buffer_is_cut_at_a_character() {
        let mut m = Message::at(1);
        let _ = write!(m, "{}", "é".repeat(300));
        // 256 two-byte characters fill the 512 bytes exactly; one more
        // byte would split a character.
        assert_eq!(m.text().chars().count(), 256);
        let _ = write!(m, "x");
        assert_eq!(m.text().len(), 512);
        let mut m = Message::at(1);
        let _ = write!(m, "a{}", "é".repeat(300));
        assert_eq!(m.text().len(), 511, "the last character is left out whole");
    }
}
