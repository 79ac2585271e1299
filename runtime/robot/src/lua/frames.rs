//! The call stack of a paused script: each frame's function, source,
//! line, locals and upvalues.
//!
//! mlua has no safe reader for locals and upvalues, and the sandbox does
//! not load Lua's `debug` library (scripts must not have it), so this
//! module reads them with the C API's `lua_getstack`, `lua_getlocal` and
//! `lua_getupvalue` (with `lua/cfn`, the robot's only unsafe code). It runs inside
//! the debug hook on the script thread, on the coroutine the hook fired
//! in, and leaves that coroutine's stack as it found it: every value
//! pushed is popped at once. What it reads is bounded: [`MAX_FRAMES`]
//! frames, [`MAX_VARIABLES`] variables per frame, tables [`DEPTH`] levels
//! deep.
#![allow(unsafe_code)]

use std::collections::BTreeMap;
use std::ffi::CStr;

use mlua::{Lua, Value, ffi};
use protocol::debug::StackFrame;

use crate::lua::eval::to_json;

/// Frames reported, innermost first.
pub const MAX_FRAMES: usize = 16;
/// Locals (and, separately, upvalues) reported per frame.
pub const MAX_VARIABLES: usize = 32;
/// How deep tables are shown.
const DEPTH: usize = 2;

/// The call stack of the running coroutine (to be called from a hook).
pub fn capture(lua: &Lua) -> Vec<StackFrame> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        let mut frames = Vec::new();
        let mut level = 0;
        while frames.len() < MAX_FRAMES {
            // SAFETY: `state` is the coroutine the hook runs on, alive for
            // the hook's duration; `ar` is filled by `lua_getstack` for
            // the level asked and used only while that frame exists (the
            // script is stopped in the hook). Each `lua_getlocal` and
            // `lua_getupvalue` that returns a name pushes one value, which
            // `pop_value` pops; `lua_getinfo` with "f" pushes the
            // function, popped after its upvalues are read. The stack has
            // room: it is checked for 2 slots before each frame.
            let frame = unsafe {
                let mut ar: ffi::lua_Debug = std::mem::zeroed();
                if ffi::lua_getstack(state, level, &raw mut ar) == 0 {
                    break;
                }
                level += 1;
                if ffi::lua_getinfo(state, c"Sln".as_ptr(), &raw mut ar) == 0
                    || ffi::lua_checkstack(state, 2) == 0
                {
                    continue;
                }
                let what = text(ar.what);
                if what == "C" {
                    continue; // library functions have no locals to show
                }
                let mut locals = BTreeMap::new();
                let mut n = 1;
                while locals.len() < MAX_VARIABLES {
                    let name = ffi::lua_getlocal(state, &raw const ar, n);
                    if name.is_null() {
                        break;
                    }
                    let value: Value = raw.pop_value();
                    n += 1;
                    let name = text(name);
                    // Lua's own slots: "(temporary)", "(for state)", …
                    if !name.starts_with('(') {
                        locals.insert(name, to_json(&value, DEPTH));
                    }
                }
                let mut upvalues = BTreeMap::new();
                if ffi::lua_getinfo(state, c"f".as_ptr(), &raw mut ar) != 0 {
                    let mut i = 1;
                    while upvalues.len() < MAX_VARIABLES {
                        let name = ffi::lua_getupvalue(state, -1, i);
                        if name.is_null() {
                            break;
                        }
                        let value: Value = raw.pop_value();
                        i += 1;
                        let name = text(name);
                        // The environment is the whole global table.
                        if name != "_ENV" && !name.is_empty() {
                            upvalues.insert(name, to_json(&value, DEPTH));
                        }
                    }
                    ffi::lua_pop(state, 1);
                }
                let source = text(ar.source);
                StackFrame {
                    function: if what == "main" {
                        "main chunk".into()
                    } else if ar.name.is_null() {
                        "?".into()
                    } else {
                        text(ar.name)
                    },
                    source: source
                        .strip_prefix('@')
                        .or_else(|| source.strip_prefix('='))
                        .unwrap_or(&source)
                        .to_owned(),
                    line: u32::try_from(ar.currentline).ok().filter(|l| *l > 0),
                    locals,
                    upvalues,
                }
            };
            frames.push(frame);
        }
        frames
    })
}

/// A C string of Lua's as text.
///
/// # Safety
/// `s` is null or a NUL-terminated string that lives for this call.
unsafe fn text(s: *const std::ffi::c_char) -> String {
    if s.is_null() {
        return String::new();
    }
    // SAFETY: as the caller promises.
    unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
}
