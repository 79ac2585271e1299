//! The standard library's costly C functions, charged before they run
//! (see [`crate::lua::stdlib`]), as C closures around Lua's own function.
//!
//! A closure reads what the call will build, move or visit from its
//! arguments ([`Args`]), charges it to the cycle's budget (a call that does
//! not fit is an error at the script's line, before any work), then calls
//! the original function (its first upvalue) with the same arguments and
//! returns all its results. Before, the wrapper was an mlua callback that
//! turned every argument and result into Rust values and back: about
//! 0.5 µs a call; `string.format` in a loop paid it every time.
//!
//! The original runs in a protected call, so that an out-of-memory error is
//! marked final for the cycle before it is raised again (a `pcall` in the
//! script cannot then swallow it); any error is re-raised as it came.

use std::ffi::c_int;
use std::fmt::Write;
use std::marker::PhantomData;

use mlua::{Lua, ffi};

use super::{Fail, Message, State, entry};
use crate::lua::limits::CycleBudget;
use crate::lua::stdlib::Charge;

/// The arguments of a charged call, read without converting them.
pub struct Args<'a> {
    state: State,
    count: c_int,
    call: PhantomData<&'a ()>,
}

impl Args<'_> {
    /// How many arguments the call has.
    pub fn len(&self) -> usize {
        self.count.max(0) as usize
    }

    /// Stack index of the 0-based argument `i`, if there is one.
    fn index(&self, i: usize) -> Option<c_int> {
        let i = c_int::try_from(i).ok()?;
        (i < self.count).then_some(i + 1)
    }

    /// Argument `i` as an integer: an integer, or a finite float cut to
    /// one.
    pub fn int_of(&self, i: usize) -> Option<i64> {
        let k = self.index(i)?;
        // SAFETY: reading a number argument.
        unsafe {
            if ffi::lua_type(self.state, k) != ffi::LUA_TNUMBER {
                return None;
            }
            if ffi::lua_isinteger(self.state, k) != 0 {
                return Some(ffi::lua_tointegerx(self.state, k, std::ptr::null_mut()));
            }
            let f = ffi::lua_tonumberx(self.state, k, std::ptr::null_mut());
            f.is_finite().then_some(f as i64)
        }
    }

    /// The length of argument `i` as a string: a string's bytes, a
    /// number's text (as Lua would write it), 0 for anything else.
    pub fn len_of(&self, i: usize) -> u64 {
        let Some(k) = self.index(i) else { return 0 };
        // SAFETY: a string's length is read in place; a number is copied
        // to the top and converted there (the argument itself stays a
        // number), then popped. The stack has room: one slot.
        unsafe {
            match ffi::lua_type(self.state, k) {
                ffi::LUA_TSTRING => ffi::lua_rawlen(self.state, k) as u64,
                ffi::LUA_TNUMBER => {
                    if ffi::lua_checkstack(self.state, 1) == 0 {
                        return 0;
                    }
                    ffi::lua_pushvalue(self.state, k);
                    let mut len = 0;
                    ffi::lua_tolstring(self.state, -1, &raw mut len);
                    ffi::lua_settop(self.state, -2);
                    len as u64
                }
                _ => 0,
            }
        }
    }
}

/// Charge what `charge` says the call costs to the cycle's budget.
fn charge(state: State, charge: Charge) -> Result<(), Fail> {
    // SAFETY: reading the argument count is always allowed.
    let count = unsafe { ffi::lua_gettop(state) };
    let args = Args {
        state,
        count,
        call: PhantomData,
    };
    let n = charge.cost(&args);
    super::with_data::<CycleBudget, _>(state, |b| b.charge(n).map(|k| b.message(k)))?
        .map_or(Ok(()), |msg| Err(Message::of(format_args!("{msg}"))))
}

/// Mark the cycle out of memory.
fn trip_memory(state: State) {
    let _ = super::with_data::<CycleBudget, _>(state, CycleBudget::trip_memory);
}

/// The original's "bad argument" error (on the top of the stack) with
/// the function's name in it, located at the script's line. Called from
/// the closure, the original cannot tell its own name or where it was
/// called from, so its message says "to '?'" and no line.
fn named_argument_error(state: State) -> Option<Fail> {
    const UNNAMED: &[u8] = b" to '?' ";
    let text = super::string(state, -1)?;
    let at = text.windows(UNNAMED.len()).position(|w| w == UNNAMED)?;
    if !text.starts_with(b"bad argument #") {
        return None;
    }
    let name = super::string(state, ffi::lua_upvalueindex(3))?;
    let mut m = Message::at(1);
    let _ = write!(
        m,
        "{} to '{}' {}",
        String::from_utf8_lossy(&text[..at]),
        String::from_utf8_lossy(name),
        String::from_utf8_lossy(&text[at + UNNAMED.len()..])
    );
    Some(m)
}

/// The closure: charge, then call the original (upvalue 1) with every
/// argument and return its results. What it charges is upvalue 2, a
/// [`Charge`] as its index in [`Charge::ALL`]; upvalue 3 is the
/// function's name (`string.rep`), for its errors.
unsafe extern "C-unwind" fn charged(state: State) -> c_int {
    // SAFETY: called by Lua as a C closure made by `wrap`, whose upvalues
    // are the original function and a cost index. `entry` returns only
    // when the charge fits; from then on this frame owns nothing, so the
    // original's error may jump out of it. The original is put below the
    // arguments (one slot, checked) and called with them all.
    unsafe {
        let kind = ffi::lua_tointegerx(state, ffi::lua_upvalueindex(2), std::ptr::null_mut());
        let what = usize::try_from(kind)
            .ok()
            .and_then(|k| Charge::ALL.get(k).copied())
            .unwrap_or(Charge::Count);
        entry(state, |state| charge(state, what).map(|()| 0));
        ffi::luaL_checkstack(state, 1, c"too many arguments".as_ptr());
        let nargs = ffi::lua_gettop(state);
        ffi::lua_pushvalue(state, ffi::lua_upvalueindex(1));
        ffi::lua_rotate(state, 1, 1);
        let status = ffi::lua_pcall(state, nargs, ffi::LUA_MULTRET, 0);
        if status != ffi::LUA_OK {
            if status == ffi::LUA_ERRMEM {
                // Out of memory is final for the cycle (a pcall cannot
                // catch it).
                trip_memory(state);
            } else if let Some(named) = named_argument_error(state) {
                let msg: Message = *named;
                super::raise(state, &msg);
            }
            ffi::lua_error(state);
        }
        ffi::lua_gettop(state)
    }
}

/// Replace `table[name]` (known to scripts as `full_name`) by its
/// charged closure, which costs what `charge` says.
pub fn wrap(
    lua: &Lua,
    table: &mlua::Table,
    name: &str,
    full_name: &str,
    charge: Charge,
) -> mlua::Result<()> {
    let original: mlua::Function = table.get(name)?;
    // SAFETY: the original function, the index and the name are pushed by
    // mlua before this runs; `lua_pushcclosure` pops the three as the
    // closure's upvalues and pushes the closure, which mlua takes as the
    // result.
    let wrapped: mlua::Function = unsafe {
        lua.exec_raw((original, charge as i64, full_name), |state| {
            ffi::lua_pushcclosure(state, charged, 3);
        })
    }?;
    table.set(name, wrapped)
}
