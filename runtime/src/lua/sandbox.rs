//! The sandboxed Lua state (SPEC §4): base library without `dofile` and
//! `loadfile`, `load` restricted to text chunks, `collectgarbage` limited to
//! harmless options; `math`, `string`, `table`, `utf8`; no `io`, `os`,
//! `debug`, `package`/`require`. `print` is redirected by the host; `pcall`
//! and `xpcall` cannot swallow the abort of a tripped budget.

use mlua::{Lua, LuaOptions, StdLib};

use crate::lua::limits::{CycleBudget, LuaLimits, install_hook};

/// Lua source run once at start-up to narrow the base library.
const NARROW_BASE: &str = r#"
local budget_tripped = ...
local raw_load, raw_collect, raw_pcall, raw_xpcall, raw_error = load, collectgarbage, pcall, xpcall, error
-- A script cannot catch the abort of a tripped budget.
local function rethrow(ok, ...)
  if not ok and budget_tripped() then raw_error((...), 0) end
  return ok, ...
end
pcall = function(f, ...) return rethrow(raw_pcall(f, ...)) end
xpcall = function(f, handler, ...) return rethrow(raw_xpcall(f, handler, ...)) end
dofile, loadfile = nil, nil
load = function(chunk, chunkname, _mode, env)
  return raw_load(chunk, chunkname, "t", env)
end
collectgarbage = function(opt, ...)
  opt = opt or "collect"
  if opt == "collect" or opt == "count" or opt == "step" or opt == "isrunning" then
    return raw_collect(opt, ...)
  end
  error("collectgarbage(\"" .. tostring(opt) .. "\") is not allowed on the robot", 2)
end
"#;

/// A new sandboxed state with the memory limit set and the count hook
/// installed (the budget itself is in the app data).
pub fn new_state(limits: LuaLimits) -> mlua::Result<Lua> {
    let lua = Lua::new_with(
        StdLib::MATH | StdLib::STRING | StdLib::TABLE | StdLib::UTF8,
        LuaOptions::default(),
    )?;
    let tripped = lua.create_function(|lua, ()| {
        Ok(lua
            .app_data_ref::<CycleBudget>()
            .is_some_and(|b| b.tripped.is_some()))
    })?;
    lua.load(NARROW_BASE)
        .set_name("=sandbox")
        .call::<()>(tripped)?;
    lua.set_memory_limit(limits.memory_bytes)?;
    lua.set_app_data(CycleBudget::new(limits));
    install_hook(&lua, limits.hook_interval)?;
    Ok(lua)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> Lua {
        let lua = new_state(LuaLimits::default()).unwrap();
        if let Some(mut b) = lua.app_data_mut::<CycleBudget>() {
            b.reset();
        }
        lua
    }

    #[test]
    fn dangerous_libraries_are_absent() {
        let lua = state();
        let absent: Vec<String> = lua
            .load(
                r#"local out = {}
                for _, n in ipairs({"io", "os", "debug", "package", "require", "dofile", "loadfile", "coroutine"}) do
                  if _G[n] ~= nil then out[#out + 1] = n end
                end
                return table.concat(out, ",")"#,
            )
            .eval::<String>()
            .map(|present| present.split(',').filter(|s| !s.is_empty()).map(str::to_owned).collect())
            .unwrap();
        assert!(absent.is_empty(), "present: {absent:?}");
        let present: bool = lua
            .load("return math.sqrt ~= nil and string.format ~= nil and table.insert ~= nil and utf8.char ~= nil")
            .eval()
            .unwrap();
        assert!(present);
    }

    #[test]
    fn load_accepts_text_and_refuses_bytecode() {
        let lua = state();
        let v: i64 = lua.load("return load('return 41 + 1')()").eval().unwrap();
        assert_eq!(v, 42);
        let refused: bool = lua
            .load("local f, err = load(string.dump(function() return 1 end)); return f == nil and err:find('binary') ~= nil")
            .eval()
            .unwrap();
        assert!(refused);
        let stop = lua.load("collectgarbage('stop')").exec();
        assert!(stop.is_err());
    }
}
