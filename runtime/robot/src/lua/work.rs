//! The work a script causes that the count hook cannot see, as Lua
//! counts it itself.
//!
//! The robots' Lua is the official 5.4.9 with a few files changed
//! (`vendor/lua-src`, its `robot/lrobot.h`): the code that does work in
//! proportion to its operands — comparing, concatenating and testing the
//! equality of long strings, the table library's loops, the compiler's
//! jump lists and gotos, a string table chain made to collide — counts it
//! as it goes, in instruction equivalents, into counters of the state.
//! The count hook adds what was counted to the cycle's budget and tells
//! Lua how much more may be done ([`settle`]); past that, Lua arms the
//! hook for the very next instruction (which raises the budget's error),
//! a comparison stops at once, and a table function or the compiler
//! raises [`SPENT`]. So one VM instruction or one library call can no
//! longer run on past the budget, and what it cost is part of the
//! deterministic budget, not of the wall clock.
#![allow(unsafe_code)]

use mlua::{Lua, ffi};

// SAFETY (of the declarations): the functions are those of
// `robot/lrobot.c`, built into the Lua library that mlua links; their
// C signatures are these.
unsafe extern "C-unwind" {
    fn lua_initwork(state: *mut ffi::lua_State);
}

unsafe extern "C" {
    fn lua_takework(state: *mut ffi::lua_State) -> usize;
    fn lua_setworklimit(state: *mut ffi::lua_State, limit: usize);
}

/// The error text of a table function or of the compiler stopped by a
/// spent budget (the host puts the budget's own message in its place).
pub const SPENT: &str = "script aborted: the cycle's budget is spent";

/// Give the state its work counters (once, when it is made); until then
/// Lua counts nothing.
pub fn init(lua: &Lua) -> mlua::Result<()> {
    // SAFETY: `lua_initwork` may raise a memory error; `exec_raw` runs it
    // in protected mode, on the Lua's own state.
    unsafe {
        lua.exec_raw::<()>((), |state| {
            lua_initwork(state);
        })
    }
}

/// Take the work Lua counted since the last call (it starts again from
/// zero): `account` is given it and answers how much more may be done
/// before the count hook must run at once.
pub fn settle_with(lua: &Lua, account: impl FnOnce(u64) -> u64) {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: neither function raises, allocates or calls back; they
        // read and write the counters of the state, which is alive and
        // used by this thread for the call. `account` is Rust code that
        // does not touch the state.
        unsafe {
            let done = lua_takework(state) as u64;
            let limit = account(done);
            lua_setworklimit(state, usize::try_from(limit).unwrap_or(usize::MAX));
        }
    });
}

/// [`settle_with`] a fixed limit: the work counted since the last call.
pub fn settle(lua: &Lua, limit: u64) -> u64 {
    let mut done = 0;
    settle_with(lua, |d| {
        done = d;
        limit
    });
    done
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_counts_the_bytes_of_long_string_work_and_stops_at_its_limit() {
        let lua = Lua::new();
        init(&lua).unwrap();
        settle(&lua, u64::MAX);
        // Short strings are part of their instruction's cost.
        lua.load("local a, b = 'abc', 'abd'; local c = a < b; local d = a .. b")
            .exec()
            .unwrap();
        assert_eq!(settle(&lua, u64::MAX), 0);
        // Comparing two strings of 64 KiB: about a unit per 16 bytes.
        lua.load("local s = ('x'):rep(65536); local t = s .. ''; local c = s < t")
            .exec()
            .unwrap();
        let w = settle(&lua, u64::MAX);
        assert!((4096..=4200).contains(&w), "{w}");
        // Two strings of 1 MiB of NUL bytes compared: the bytes at once
        // (65 537 units), then two units a segment until the limit, where
        // the comparison stops. Run to its end, its 1 Mi segments would
        // have counted 2 Mi units more.
        settle(&lua, 100_000);
        lua.load("local z = ('\\0'):rep(1 << 20); local c = z < z .. ''")
            .exec()
            .unwrap();
        let w = settle(&lua, u64::MAX);
        assert!((100_000..100_010).contains(&w), "stopped at its limit: {w}");
    }

    #[test]
    fn the_table_library_and_the_compiler_raise_once_the_budget_is_spent() {
        let lua = Lua::new();
        init(&lua).unwrap();
        settle(&lua, 1000);
        let e = lua
            .load("local t = {} for i = 1, 5000 do t[i] = i end table.sort(t, function(a, b) return a > b end)")
            .exec()
            .unwrap_err();
        assert!(e.to_string().contains(SPENT), "{e}");
        settle(&lua, 1000);
        let chain = "if x then ".to_owned() + &"elseif x then ".repeat(2000) + "end";
        let e = lua.load(&chain).exec().unwrap_err();
        assert!(e.to_string().contains(SPENT), "{e}");
        // With room, the same chunk compiles.
        settle(&lua, u64::MAX);
        lua.load(&chain).exec().unwrap();
    }
}
