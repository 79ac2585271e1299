//! The sandboxed Lua state (the README's section on scripts).
//!
//! Libraries: the base library without `dofile` and `loadfile`; `math`,
//! `string` (without `dump`), `table`, `utf8`. No `io`, `os`, `debug`,
//! `coroutine`, `package`/`require`. `print` is the host's.
//!
//! What a script can do to the host, and to the other scripts, is closed
//! by design rather than patched case by case:
//! * **Work the count hook cannot see is paid for.** Costly C functions
//!   are charged before they run ([`crate::lua::stdlib`]), patterns run on
//!   a budgeted matcher ([`crate::lua::pattern`]), Lua itself counts the
//!   work of single instructions and library loops that grows with their
//!   operands ([`crate::lua::work`]), compiling and collecting are
//!   charged, no script code can run with the hook off — finalizers
//!   (`__gc`) are refused by `setmetatable`, and `xpcall`'s message
//!   handler runs after the stack has unwound, like any other code — and
//!   weak tables, whose collection can cost the square of their size in
//!   one step, are refused.
//! * **A tripped limit is final for the cycle**: `pcall` and `xpcall`
//!   cannot swallow it, nor a memory error.
//! * **The API is shared and read-only.** The global table holds only the
//!   scripts' own globals; the libraries, `chaos`, `fuzzy` and the
//!   constants are read through it from a base no script can reach, and
//!   the library tables themselves are read-only views. `rawset` refuses
//!   them, their metatables (and the string metatable and the global
//!   table's) are locked, `pairs` walks them without handing the real
//!   table out, so no behavior can change the API for another.
//!   A script's own globals work as the paper's behaviors use them.

use mlua::{Lua, LuaOptions, StdLib};

use crate::lua::limits::{CycleBudget, LuaLimits, install_hook};

/// Lua run once at start-up to narrow the base library.
const NARROW_BASE: &str = r##"
local tripped, trip_memory, charge_compile, charge_gc, script_bytes = ...
local raw_load, raw_collect, raw_pcall, raw_error, raw_type, raw_select =
  load, collectgarbage, pcall, error, type, select
local raw_setmetatable, raw_rawget, raw_concat = setmetatable, rawget, table.concat
local MEMERR = "not enough memory"

-- A tripped limit, or running out of memory, is final for the cycle.
local function final(e)
  if e == MEMERR then trip_memory() end
  if tripped() then raw_error(e, 0) end
end
local function rethrow(ok, ...)
  if not ok then final((...)) end
  return ok, ...
end
pcall = function(f, ...) return rethrow(raw_pcall(f, ...)) end

-- The message handler runs once the stack has unwound, under the budget
-- like any other code (Lua runs it inside the error, where a hook that
-- raised the error is off).
local function handled(ok, ...)
  if not ok then final((...)) end
  return false, ...
end
xpcall = function(f, handler, ...)
  local function after(ok, ...)
    if ok then return true, ... end
    local e = ...
    final(e)
    return handled(raw_pcall(handler, e))
  end
  return after(raw_pcall(f, ...))
end

dofile, loadfile = nil, nil

-- Text chunks only, of a bounded size, paid for by their size.
load = function(chunk, chunkname, _mode, ...)
  if raw_type(chunk) == "function" then
    local parts, n, size = {}, 0, 0
    while true do
      local piece = chunk()
      if piece == nil or piece == "" then break end
      if raw_type(piece) ~= "string" then
        return nil, "reader function must return a string"
      end
      size = size + #piece
      if size > script_bytes then
        return nil, "chunk larger than the " .. script_bytes .. " bytes a script may have"
      end
      n = n + 1
      parts[n] = piece
    end
    chunk = raw_concat(parts)
  end
  if raw_type(chunk) == "string" then
    if #chunk > script_bytes then
      return nil, "chunk of " .. #chunk .. " bytes is larger than the " .. script_bytes .. " bytes a script may have"
    end
    charge_compile(#chunk)
  end
  if raw_select("#", ...) == 0 then
    return raw_load(chunk, chunkname, "t")
  end
  return raw_load(chunk, chunkname, "t", (...))
end

collectgarbage = function(opt, ...)
  opt = opt or "collect"
  if opt == "collect" or opt == "step" then
    charge_gc()
    return raw_collect(opt, ...)
  end
  if opt == "count" or opt == "isrunning" then
    return raw_collect(opt, ...)
  end
  raw_error("collectgarbage(\"" .. tostring(opt) .. "\") is not allowed on the robot", 2)
end

-- No finalizers, no to-be-closed values and no weak tables: Lua runs
-- `__gc` with the hook off, a `__close` that runs while a tripped budget
-- unwinds runs with the hook off too, and the collector's work on weak
-- keys (ephemerons) can grow with the square of a table's size inside one
-- step nobody can stop. An object is marked for finalization only if its
-- metatable has `__gc` when it is set; `__close` and `__mode` are looked
-- up later, so a metatable in use is guarded: none of the keys can be
-- added to it later, by assignment or by `rawset`.
local raw_rawset, raw_getmetatable = rawset, getmetatable
local GUARDED = raw_setmetatable({}, { __mode = "k" })
local function forbidden(k)
  return k == "__gc" or k == "__close" or k == "__mode"
end
local function refuse(k, level)
  if k == "__mode" then
    raw_error("setmetatable: weak tables (__mode) are not allowed in robot scripts (the collector's work on them is outside the cycle's budget)", level)
  end
  raw_error("setmetatable: " .. k .. " metamethods are not allowed in robot scripts (they would run outside the cycle's budget)", level)
end
local GUARD = {
  __newindex = function(t, k, v)
    if forbidden(k) then refuse(k, 2) end
    raw_rawset(t, k, v)
  end,
  __metatable = "locked: this table is a metatable in use",
}
setmetatable = function(t, mt)
  if raw_type(mt) == "table" and not GUARDED[mt] then
    if raw_rawget(mt, "__gc") ~= nil then refuse("__gc", 2) end
    if raw_rawget(mt, "__close") ~= nil then refuse("__close", 2) end
    if raw_rawget(mt, "__mode") ~= nil then refuse("__mode", 2) end
    if raw_getmetatable(mt) ~= nil then
      raw_error("setmetatable: a table with a metatable of its own cannot be a metatable on the robot", 2)
    end
    raw_setmetatable(mt, GUARD)
    GUARDED[mt] = true
  end
  return raw_setmetatable(t, mt)
end
rawset = function(t, k, v)
  if GUARDED[t] and forbidden(k) then refuse(k, 2) end
  return raw_rawset(t, k, v)
end

-- The sealing step sets its own metatables with the real function.
return raw_setmetatable
"##;

/// Lua run once the API is installed: the global table keeps only the
/// scripts' own globals, everything else is read through a locked base.
const SEAL: &str = r#"
local G, raw_setmetatable = ...
local raw_getmetatable, raw_rawset, raw_next, raw_error, raw_type, raw_tostring, raw_ipairs =
  getmetatable, rawset, next, error, type, tostring, ipairs
local LOCKED = "locked: the API is shared by every behavior"

local BASE, PROTECTED = {}, {}
for k, v in raw_next, G do BASE[k] = v end
for k in raw_next, BASE do raw_rawset(G, k, nil) end

-- A read-only view of a library table. Nothing hands out the real
-- table: `pairs` walks it with an iterator of the view's own (Lua's own
-- `__pairs` would return the table as its state), `next` and `rawget`
-- see the empty view.
local function freeze(real, name)
  local view = {}
  local function walk(_, k) return raw_next(real, k) end
  raw_setmetatable(view, {
    __index = real,
    __newindex = function(_, k)
      raw_error(name .. "." .. raw_tostring(k) .. " is read-only on the robot (the API is shared by every behavior)", 2)
    end,
    __pairs = function(v) return walk, v, nil end,
    __len = function() return #real end,
    __metatable = LOCKED,
  })
  PROTECTED[view] = true
  return view
end
for _, name in raw_ipairs({ "string", "table", "math", "utf8", "chaos", "fuzzy" }) do
  if raw_type(BASE[name]) == "table" then BASE[name] = freeze(BASE[name], name) end
end
BASE._G = G

BASE.rawset = function(t, k, v)
  if PROTECTED[t] or (t == G and BASE[k] ~= nil) then
    raw_error("rawset: " .. raw_tostring(k) .. " is part of the robot's API and read-only", 2)
  end
  return raw_rawset(t, k, v)
end

raw_setmetatable(G, {
  __index = BASE,
  __newindex = function(t, k, v)
    if BASE[k] ~= nil then
      raw_error("'" .. raw_tostring(k) .. "' is part of the robot's API and cannot be replaced", 2)
    end
    raw_rawset(t, k, v)
  end,
  __metatable = LOCKED,
})

local smt = raw_getmetatable("")
raw_rawset(smt, "__metatable", LOCKED)
"#;

/// A new sandboxed state with the memory limit set, the costly library
/// functions charged and the count hook installed (the budget itself is
/// in the app data). Call [`seal`] once the API is installed.
pub fn new_state(limits: LuaLimits) -> mlua::Result<Lua> {
    let lua = Lua::new_with(
        StdLib::MATH | StdLib::STRING | StdLib::TABLE | StdLib::UTF8,
        LuaOptions::default(),
    )?;
    let tripped = lua.create_function(|lua, ()| Ok(is_tripped(lua)))?;
    let trip_memory = lua.create_function(|lua, ()| {
        if let Some(mut b) = lua.app_data_mut::<CycleBudget>() {
            b.trip_memory();
        }
        Ok(())
    })?;
    let charge_compile =
        lua.create_function(|lua, n: usize| crate::lua::stdlib::charge_compile(lua, n))?;
    let charge_gc = lua.create_function(|lua, ()| {
        // A full collection visits the whole heap.
        crate::lua::limits::charge_bytes(lua, lua.used_memory() as u64 * 4, 1)
    })?;
    crate::lua::stdlib::install(&lua)?;
    let raw_setmetatable: mlua::Function = lua.load(NARROW_BASE).set_name("=sandbox").call((
        tripped,
        trip_memory,
        charge_compile,
        charge_gc,
        limits.script_bytes,
    ))?;
    lua.set_memory_limit(limits.lua_state_bytes())?;
    crate::lua::work::init(&lua)?;
    lua.set_app_data(CycleBudget::new(limits));
    lua.set_app_data(RawSetmetatable(raw_setmetatable));
    install_hook(&lua, limits.hook_interval, None)?;
    Ok(lua)
}

/// Lua's own `setmetatable`, kept for sealing.
struct RawSetmetatable(mlua::Function);

/// Has the cycle's budget tripped (or is the state out of memory)?
pub fn is_tripped(lua: &Lua) -> bool {
    crate::lua::limits::settle(lua).is_some()
}

/// Lock the API: call once `chaos`, `fuzzy` and the constants are in.
pub fn seal(lua: &Lua) -> mlua::Result<()> {
    let raw = lua
        .remove_app_data::<RawSetmetatable>()
        .ok_or_else(|| mlua::Error::runtime("sandbox: sealed twice"))?;
    lua.load(SEAL)
        .set_name("=sandbox")
        .call::<()>((lua.globals(), raw.0))
}

#[cfg(test)]
mod tests;
