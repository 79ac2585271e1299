//! The raw readers behind `chaos.lps_getLpo`, `gsGetMyPos`,
//! `getGlobalBall` and `getBallVel`: they return their numbers as several
//! values, and the Lua wrappers of [`crate::lua::chaos`] make the tables
//! (a table constructor in Lua costs far less than filling a table from
//! outside). Their errors are located two frames up, past the wrapper.

use std::ffi::c_int;

use mlua::{Lua, ffi};

use super::{Fail, State, entry, function, integer, push_number, with_chaos};
use crate::objects::ObjectId;

fn push_bool(state: State, b: bool) {
    // SAFETY: one of the free slots (at most seven values are pushed).
    unsafe { ffi::lua_pushboolean(state, c_int::from(b)) }
}

fn push_count(state: State, n: u64) {
    match i64::try_from(n) {
        // SAFETY: as above.
        Ok(i) => unsafe { ffi::lua_pushinteger(state, i) },
        Err(_) => push_number(state, n as f64),
    }
}

/// `rho, theta, anchoring, seen, age, x, y` of LPS object `i`.
fn lpo(state: State) -> Result<c_int, Fail> {
    let Some(object) = integer(state, 1).and_then(ObjectId::from_lua_index) else {
        // Two frames up: past the Lua wrapper that builds the table.
        return Err(super::unknown(
            state,
            1,
            "lps_getLpo: unknown object",
            super::rules::OBJECTS,
            2,
        ));
    };
    let v = with_chaos(state, |s| s.inputs.lps[object.index()])?;
    for n in [v.rho, v.theta, v.anchoring] {
        push_number(state, n);
    }
    push_bool(state, v.seen);
    push_count(state, v.age);
    push_number(state, v.x);
    push_number(state, v.y);
    Ok(7)
}

/// `x, y, theta, quality, sx, sy, stheta` of the global pose.
fn pos(state: State) -> Result<c_int, Fail> {
    let g = with_chaos(state, |s| s.inputs.gs)?;
    for n in [g.x, g.y, g.theta, g.quality, g.sx, g.sy, g.stheta] {
        push_number(state, n);
    }
    Ok(7)
}

/// `x, y, quality` of the global ball; its source is pushed by the
/// caller (a string push may allocate, and so raise).
fn ball(state: State) -> Result<(&'static str, c_int), Fail> {
    let b = with_chaos(state, |s| s.inputs.ball)?;
    for n in [b.x, b.y, b.quality] {
        push_number(state, n);
    }
    Ok((b.source, 4))
}

/// `vx, vy` of the ball, field frame.
fn vel(state: State) -> Result<c_int, Fail> {
    let (vx, vy) = with_chaos(state, |s| s.inputs.ball_vel)?;
    push_number(state, vx);
    push_number(state, vy);
    Ok(2)
}

unsafe extern "C-unwind" fn lpo_c(state: State) -> c_int {
    // SAFETY: called by Lua as a C function on `state`.
    unsafe { entry(state, lpo) }
}

unsafe extern "C-unwind" fn pos_c(state: State) -> c_int {
    // SAFETY: called by Lua as a C function on `state`.
    unsafe { entry(state, pos) }
}

unsafe extern "C-unwind" fn ball_c(state: State) -> c_int {
    let mut source = "";
    // SAFETY: called by Lua as a C function on `state`; the source is a
    // static string, pushed once `entry` has returned (this frame owns
    // nothing, so a memory error may jump out of it).
    unsafe {
        let n = entry(state, |state| {
            let (s, n) = ball(state)?;
            source = s;
            Ok(n)
        });
        ffi::lua_pushlstring(state, source.as_ptr().cast(), source.len());
        n
    }
}

unsafe extern "C-unwind" fn vel_c(state: State) -> c_int {
    // SAFETY: called by Lua as a C function on `state`.
    unsafe { entry(state, vel) }
}

/// The raw readers, by the names of the `chaos` functions they serve.
pub fn functions(lua: &Lua) -> mlua::Result<[(&'static str, mlua::Function); 4]> {
    Ok([
        ("lps_getLpo", function(lua, lpo_c)?),
        ("gsGetMyPos", function(lua, pos_c)?),
        ("getGlobalBall", function(lua, ball_c)?),
        ("getBallVel", function(lua, vel_c)?),
    ])
}
