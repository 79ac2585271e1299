use super::*;
use crate::lua::chaos;
use crate::lua::error::ScriptErrorKind;

/// A sealed state like a robot's, with a cycle under way.
fn state() -> Lua {
    let limits = LuaLimits::default();
    let lua = new_state(limits).unwrap();
    chaos::install(&lua, crate::lua::LuaHost::new_globals(&limits), limits).unwrap();
    crate::lua::fuzzy_api::install(&lua).unwrap();
    seal(&lua).unwrap();
    reset(&lua);
    lua
}

/// The value of a chunk that must run.
fn eval<T: mlua::FromLuaMulti>(lua: &Lua, code: &str) -> T {
    lua.load(code).eval().unwrap()
}

/// A new cycle in simulated time (no wall-time deadline): these tests
/// are about the other limits, and a loaded machine must not trip that
/// one.
fn reset(lua: &Lua) {
    crate::lua::limits::begin(lua, None);
}

fn tripped_kind(lua: &Lua) -> Option<ScriptErrorKind> {
    crate::lua::limits::settle(lua)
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
            if string.dump ~= nil then out[#out + 1] = "string.dump" end
            return table.concat(out, ",")"#,
        )
        .eval::<String>()
        .map(|present| present.split(',').filter(|s| !s.is_empty()).map(str::to_owned).collect())
        .unwrap();
    assert!(absent.is_empty(), "present: {absent:?}");
    let present: bool = eval(
        &lua,
        "return math.sqrt ~= nil and string.format ~= nil and table.insert ~= nil and utf8.char ~= nil",
    );
    assert!(present);
}

#[test]
fn load_accepts_text_with_or_without_an_environment_and_refuses_bytecode() {
    let lua = state();
    let v: i64 = eval(&lua, "return load('return 41 + 1')()");
    assert_eq!(v, 42);
    // Without an explicit environment the chunk sees the globals.
    let v: i64 = eval(&lua, "answer = 7; return load('return answer * 6')()");
    assert_eq!(v, 42);
    let v: i64 = eval(&lua, "return load('return x', 'c', 't', {x = 5})()");
    assert_eq!(v, 5);
    // An explicit nil environment is an environment of nil, as in Lua.
    let failed: bool = eval(
        &lua,
        "return not pcall(load('return answer', 'c', 't', nil))",
    );
    assert!(failed);
    // A reader function works, within the size limit.
    let v: i64 = eval(
        &lua,
        "local parts = {'return ', '2 + ', '3'}; local i = 0; return load(function() i = i + 1; return parts[i] end)()",
    );
    assert_eq!(v, 5);
    let refused: bool = eval(
        &lua,
        "local f, err = load('\\27Lua'); return f == nil and err:find('binary') ~= nil",
    );
    assert!(refused);
    let too_big: bool = eval(
        &lua,
        "local f, err = load(string.rep(string.rep(' ', 1024), 2048) .. ' '); return f == nil and err:find('larger') ~= nil",
    );
    assert!(too_big);
    let stop = lua.load("collectgarbage('stop')").exec();
    assert!(stop.is_err());
}

#[test]
fn finalizers_are_refused() {
    let lua = state();
    let err = lua
        .load("setmetatable({}, {__gc = function() while true do end end})")
        .exec()
        .unwrap_err();
    assert!(err.to_string().contains("__gc"), "{err}");
    let err = lua
        .load("setmetatable({}, {__gc = false})")
        .exec()
        .unwrap_err();
    assert!(err.to_string().contains("__gc"), "{err}");
    // Nor can one be added to a metatable in use.
    let err = lua
        .load("local mt = {}; local t = setmetatable({}, mt); mt.__gc = function() end")
        .exec()
        .unwrap_err();
    assert!(err.to_string().contains("__gc"), "{err}");
}

#[test]
fn pcall_and_xpcall_cannot_swallow_a_tripped_budget() {
    let lua = state();
    for code in [
        "while true do pcall(function() while true do end end) end",
        "while true do xpcall(function() while true do end end, function(e) return e end) end",
        // A handler that loops is under the budget too.
        "xpcall(function() error('x') end, function() while true do end end)",
    ] {
        reset(&lua);
        let err = lua.load(code).exec().unwrap_err();
        assert_eq!(
            tripped_kind(&lua),
            Some(ScriptErrorKind::Budget),
            "{code}: {err}"
        );
    }
    reset(&lua);
    // An ordinary error is caught, and xpcall's handler sees it.
    let (ok, msg): (bool, String) = eval(
        &lua,
        "return xpcall(function() error('boom', 0) end, function(e) return 'handled ' .. e end)",
    );
    assert!(!ok);
    assert_eq!(msg, "handled boom");
    let (ok, a, b): (bool, i64, i64) = eval(
        &lua,
        "return xpcall(function(x, y) return x, y end, print, 1, 2)",
    );
    assert!(ok && a == 1 && b == 2);
}

#[test]
fn no_value_can_get_a_close_method() {
    // A `__close` would run while a tripped budget unwinds, with the hook
    // off: it can be neither set nor added later, by any route.
    let lua = state();
    for code in [
        "local x <close> = setmetatable({}, {__close = function() while true do end end})",
        "local mt = {} local t = setmetatable({}, mt) mt.__close = function() end",
        "local mt = {} local t = setmetatable({}, mt) rawset(mt, '__close', print)",
        "local mt = {} local t = setmetatable({}, mt) rawset(mt, '__gc', print)",
        "local mt = {} local t = setmetatable({}, mt) setmetatable(mt, {})",
        "local mt = setmetatable({}, {}) setmetatable({}, mt)",
        "local mt = {} setmetatable({}, mt) load('__close = print', 'x', 't', mt)()",
        // The closing value of a generic for.
        "local mt = {} local c = setmetatable({}, mt) mt['__cl' .. 'ose'] = print for k in next, {}, nil, c do end",
    ] {
        reset(&lua);
        let err = lua.load(code).exec().unwrap_err();
        assert!(
            err.to_string().contains("not allowed") || err.to_string().contains("metatable"),
            "{code}: {err}"
        );
    }
    // Metatables still work as scripts use them.
    reset(&lua);
    let v: i64 = lua
        .load(
            "local Class = {} Class.__index = Class \
             local obj = setmetatable({n = 2}, Class) \
             function Class:double() return self.n * 2 end \
             Class.__tostring = function() return 'obj' end \
             return obj:double() + #tostring(obj)",
        )
        .eval()
        .unwrap();
    assert_eq!(v, 7);
}

#[test]
fn a_memory_error_is_final_for_the_cycle() {
    let lua = state();
    let err = lua
        .load(
            r"
            local n = 0
            while true do
              pcall(function() local t = {} for i = 1, 1e9 do t[i] = i end end)
              n = n + 1
            end",
        )
        .exec()
        .unwrap_err();
    assert_eq!(tripped_kind(&lua), Some(ScriptErrorKind::Memory), "{err}");
}

#[test]
fn the_api_and_the_libraries_are_read_only() {
    let lua = state();
    for code in [
        "math = {}",
        "chaos = nil",
        "fuzzy = {}",
        "print = function() end",
        "lps_getLpo = function() end",
        "BALL = 3",
        "_G = {}",
        "math.floor = function() return 0 end",
        "string.rep = nil",
        "chaos.lps_getLpo = function() end",
        "fuzzy.rule = nil",
        "table.insert(chaos, 1)",
        "rawset(chaos, 'lps_getLpo', print)",
        "rawset(math, 'floor', print)",
        "rawset(_G, 'math', {})",
        "setmetatable(_G, {})",
        "setmetatable(math, {})",
        "getmetatable('').__index = {}",
        "setmetatable(chaos, nil)",
    ] {
        reset(&lua);
        assert!(lua.load(code).exec().is_err(), "{code} was allowed");
    }
    reset(&lua);
    let intact: bool = lua
        .load(
            "return math.floor(2.5) == 2 and type(chaos.lps_getLpo) == 'function' \
             and ('x'):rep(3) == 'xxx' and string.rep('y', 2) == 'yy' and BALL == chaos.BALL \
             and getmetatable('') ~= nil and type(getmetatable('')) == 'string'",
        )
        .eval()
        .unwrap();
    assert!(intact);
    // Iterating the libraries still works.
    let n: i64 = eval(
        &lua,
        "local n = 0 for k in pairs(math) do n = n + 1 end return n",
    );
    assert!(n > 20, "{n}");
}

#[test]
fn scripts_keep_their_own_globals() {
    let lua = state();
    lua.load("sgn = 1.0; function helper(x) return x * 2 end; HFSM = HFSM or {}")
        .exec()
        .unwrap();
    let v: f64 = eval(&lua, "sgn = -sgn; return helper(sgn)");
    assert_eq!(v, -2.0);
    let raw: bool = eval(
        &lua,
        "rawset(_G, 'mine', 3); return rawget(_G, 'mine') == 3 and _G.mine == 3",
    );
    assert!(raw);
}

#[test]
fn costly_c_functions_are_charged_before_they_run() {
    let lua = state();
    for code in [
        "local s = string.rep('x', 64 * 1024 * 1024)",
        "local s = string.rep('ab', 1e8, ',')",
        "local t = {} for i = 1, 100 do t[i] = i end local s = string.rep(string.rep('x', 1e6), 10) for i = 1, 1e6 do local u = s:upper() end",
        "local s = string.rep('x', 1e6) for i = 1, 1e6 do local q = string.format('%q', s) end",
        "local t = {} for i = 1, 1e5 do t[i] = i end for i = 1, 1e6 do table.insert(t, 1, i) end",
        "local s = string.rep('x', 1e6) for i = 1, 1e6 do local b = s:sub(2) end",
        "while true do collectgarbage() end",
        "local s = string.rep('return 1 ', 1e5) while true do load(s) end",
    ] {
        reset(&lua);
        let err = lua.load(code).exec().unwrap_err();
        // Charged: the instruction budget (or the memory limit) stopped it,
        // not the wall clock after the fact.
        assert!(
            matches!(
                tripped_kind(&lua),
                Some(ScriptErrorKind::Budget | ScriptErrorKind::Memory)
            ),
            "{code}: {:?} {err}",
            tripped_kind(&lua)
        );
    }
}

/// The charged library functions answer exactly as Lua's own: the same
/// results (every one of them, in order) and the same error messages.
#[test]
fn charged_functions_give_lua_s_own_results_and_errors() {
    let lua = state();
    let stock = mlua::Lua::new();
    let calls = [
        "string.format('%5.2f|%q|%s', 3.14159, 'a\\n', nil)",
        "string.rep('ab', 3, ',')",
        "string.rep('x', 0)",
        "('hello'):sub(-3)",
        "string.byte('abc', 1, -1)",
        "string.upper('MiXed'), string.reverse('abc')",
        "string.char(72, 105)",
        "string.unpack('<i4', string.pack('<i4', 7))",
        "table.concat({1, 2.5, 'x'}, '-')",
        "table.concat({1, 2, 3}, ', ', 2, 3)",
        "table.unpack({1, nil, 3}, 1, 3)",
        "select('#', 1, nil, 3, nil)",
        "select(-2, 'a', 'b', 'c')",
        "select(2, 'a', 'b', 'c')",
        "tostring(nil), tostring(1.5), tostring(10)",
        "tonumber('0x10'), tonumber('z', 36), tonumber('nope')",
        "utf8.char(72, 228, 8364), utf8.len('häh'), utf8.codepoint('hä', 1, -1)",
        "(function() local t = {3, 1, 2} table.sort(t) table.insert(t, 1, 0) table.remove(t) return table.unpack(t) end)()",
        "table.move({1, 2, 3}, 1, 3, 2)[3]",
        "table.pack(1, nil, 3).n",
        "pcall(string.rep)",
        "pcall(table.concat, {{}})",
        "pcall(string.format, '%d', 1.5)",
        "pcall(select, 0, 'a')",
        "pcall(utf8.char, -1)",
        "pcall(table.insert, {}, 1, 2, 3)",
    ];
    for call in calls {
        let code = format!(
            "local r = table.pack({call}) local out = {{}} for i = 1, r.n do out[i] = tostring(r[i]) end return r.n .. ':' .. table.concat(out, '|')"
        );
        reset(&lua);
        let got: String = lua
            .load(&code)
            .eval()
            .unwrap_or_else(|e| panic!("{call}: {e}"));
        let want: String = stock.load(&code).eval().unwrap();
        assert_eq!(got, want, "{call}");
    }
    // Called from a script, a bad argument is an error at its line that
    // names the function.
    reset(&lua);
    let e = lua
        .load("local x = 1\nlocal s = string.rep()")
        .set_name("@b.lua")
        .exec()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("b.lua:2: bad argument #1 to 'string.rep' (string expected, got no value)"),
        "{e}"
    );
}

/// A table whose `__len` claims a huge length, or answers differently
/// each time it is asked, and whose `__index` and `__newindex` are C
/// functions (no Lua code runs, so the count hook would not see the
/// walk): the table library counts each element it visits and stops at
/// the budget — whatever the length said before.
#[test]
fn a_proxy_s_walk_is_counted_element_by_element() {
    let lua = state();
    let proxy = "local n = 0 local p = setmetatable({}, { __len = function() n = n + 1 if n == 1 then return 1 end return (1 << 31) - 2 end, __index = rawlen, __newindex = rawset })";
    for tail in [
        "local s = table.concat(p) s = table.concat(p)",
        "table.insert(p, 1, 'x') table.insert(p, 1, 'y')",
        "table.remove(p, 1) table.remove(p, 1)",
        "local m = table.move(p, 1, (1 << 31), 2)",
        "table.sort(p) table.sort(p)",
        "local a = table.unpack(p) local b = table.unpack(p)",
    ] {
        let code = format!("{proxy} {tail}");
        reset(&lua);
        let err = lua
            .load(&code)
            .exec()
            .expect_err(&format!("{tail}: it ran to the end"));
        let kind = tripped_kind(&lua);
        // Stopped by the budget (unpack's huge answer by the stack's own
        // bound, as in stock Lua).
        assert!(
            kind == Some(ScriptErrorKind::Budget) || err.to_string().contains("too many results"),
            "{tail}: {kind:?} {err}"
        );
    }
    // An odd `__len` counts nothing here and fails in the function itself.
    reset(&lua);
    let msg: String = eval(
        &lua,
        "local p = setmetatable({}, { __len = function() return 'x' end }) local ok, e = pcall(table.concat, p) return e",
    );
    assert!(msg.contains("integer"), "{msg}");
}
