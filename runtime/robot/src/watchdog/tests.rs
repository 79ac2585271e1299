//! The hostile suite: scripts written to stall, starve, kill or poison
//! the robot, each run on the real runtime (controller, watchdog, script
//! thread). For every one the loop holds its period, the scripts' memory
//! stays within its bound, the offender is reported, and the robot goes
//! on: the offender disabled with the fallback standing in, and a new
//! version running normally. The suite runs four times: with the scripts
//! on their own thread and on the calling thread (as in a match), each in
//! real time and in simulated time — where every attack must be stopped
//! by a deterministic budget, never by the stuck guard.

use std::time::{Duration, Instant};

use crate::cycle::{ControllerConfig, CycleRecord};
use crate::lua::limits::Pacing;
use crate::lua::{LuaLimits, ScriptErrorKind};
use crate::testutil::{Rig, RigOptions};
use crate::watchdog::{STACK_BYTES, ThinkOn};

/// Hostile from the third cycle on (before: it walks).
fn hostile(body: &str) -> String {
    format!("if chaos.getBehaviorInfo().timer >= 200 then\n{body}\nend\nchaos.setVlin(100)\n")
}

const STAND: &str = "chaos.setVlin(0) chaos.setVlat(0) chaos.setVrot(0)";

/// Every kind of attack, by name.
const ATTACKS: &[(&str, &str)] = &[
    ("loop", "while true do end"),
    (
        "pcall_loop",
        "while true do pcall(function() while true do end end) end",
    ),
    (
        "finalizer",
        "local t = setmetatable({}, {__gc = function() while true do end end}) t = nil for i = 1, 1e6 do local x = {} end",
    ),
    (
        "late_finalizer",
        "local mt = {} local t = setmetatable({}, mt) mt.__gc = function() while true do end end",
    ),
    (
        "handler_loop",
        "xpcall(function() error('x') end, function() while true do end end)",
    ),
    (
        "heavy_handler",
        "for i = 1, 1e6 do xpcall(function() error('x') end, function(e) local s = 0 for j = 1, 1e4 do s = s + j end return s end) end",
    ),
    (
        "close_loop",
        "local ok = pcall(function() local g <close> = setmetatable({}, {__close = function() while true do end end}) while true do end end) while true do end",
    ),
    (
        "late_close",
        "local mt = {} local c = setmetatable({}, mt) mt.__close = function() while true do end end for k in next, {}, nil, c do end",
    ),
    (
        "pattern",
        r#"local r = string.find(("a"):rep(3000), ".-.-.-.-.-b")"#,
    ),
    (
        "pattern_small",
        r#"local r = string.find(("a"):rep(100), ".-.-.-.-.-b")"#,
    ),
    (
        "gsub_pattern",
        r#"local r = string.gsub(("a"):rep(3000), "(.-)(.-)(.-)b", "%1")"#,
    ),
    (
        "recursion",
        "local function f(n) return 1 + f(n + 1) end local r = f(1)",
    ),
    (
        "recursion_caught",
        "local function f(n) return 1 + f(n + 1) end while true do pcall(f, 1) end",
    ),
    ("rep", "local s = string.rep('x', 60 * 1024 * 1024)"),
    (
        "rep_loop",
        "for i = 1, 1e6 do local s = string.rep('x', 4 * 1024 * 1024) end",
    ),
    (
        "format_q",
        "local s = string.rep('\\0', 1e6) for i = 1, 1e6 do local q = string.format('%q', s) end",
    ),
    (
        "concat_loop",
        "local s = string.rep('x', 4e6) for i = 1, 1e6 do local t = s .. i end",
    ),
    ("memory", "keep = {} for i = 1, 1e9 do keep[i] = {i} end"),
    (
        "memory_strings",
        "keep = {} for i = 1, 1e9 do keep[i] = string.rep('y', 1000) .. i end",
    ),
    (
        "globals",
        "for i = 1, 1e9 do chaos.setGlobal('k' .. i, STRING, string.rep('x', 1000)) end",
    ),
    (
        "log_flood",
        "local s = string.rep('x', 1024 * 1024) for i = 1, 1e9 do print(s) end",
    ),
    (
        "path_flood",
        "for i = 1, 1e9 do chaos.setHfsmState(string.rep('x', 1024 * 1024)) end",
    ),
    (
        "rules_flood",
        "for i = 1, 1e9 do fuzzy.rule(1, GO, 'fast') end",
    ),
    (
        "insert_front",
        "local t = {} for i = 1, 2e5 do t[i] = i end for i = 1, 1e6 do table.insert(t, 1, i) end",
    ),
    ("collect", "while true do collectgarbage() end"),
    (
        "load_loop",
        "local s = string.rep('local a = 1 ', 8e4) while true do load(s) end",
    ),
    (
        "sort",
        "local t = {} for i = 1, 3e5 do t[i] = -i end table.sort(t) table.sort(t, function(a, b) while true do end end)",
    ),
    // One comparison of two strings of NUL bytes costs a C call per byte.
    (
        "sort_nul_strings",
        r#"local z = ("\0"):rep(1024):rep(1024) local t = {} for i = 1, 64 do t[i] = z end table.sort(t)"#,
    ),
    (
        "compare_long",
        r#"local a = ("\0"):rep(1 << 22) for i = 1, 1e6 do local c = a < a .. "" end"#,
    ),
    (
        "equal_long",
        r#"local a, b = ("x"):rep(1 << 22), ("x"):rep(1 << 22) for i = 1, 1e6 do local c = a == b end"#,
    ),
    // A `__len` that answers 1 the first time and 2^31 - 2 after, with C
    // functions for `__index` and `__newindex`: no Lua code runs in the
    // walk.
    (
        "len_toggle",
        "local n = 0 local p = setmetatable({}, { __len = function() n = n + 1 if n == 1 then return 1 end return (1 << 31) - 2 end, __index = rawlen, __newindex = rawset }) table.insert(p, 1, 'x') table.insert(p, 1, 'y')",
    ),
    // Weak keys: the collector's ephemeron work is refused outright.
    (
        "weak_keys",
        "local t = setmetatable({}, { __mode = 'k' }) local k = {} for i = 1, 1e5 do local n = {} t[k] = n k = n end collectgarbage()",
    ),
    // Chunks that are slow to compile (stock Lua takes about a second
    // for each): a long `elseif` chain, and each of many gotos looking
    // for its label among all before it.
    (
        "slow_compile",
        r#"local f = load("if x then " .. ("elseif x then "):rep(20000) .. "end")"#,
    ),
    (
        "gotos",
        r#"local c = {} for i = 1, 30000 do c[i] = "::l" .. i .. ":: goto l" .. i end local f = load(table.concat(c, " "))"#,
    ),
];

fn limits() -> LuaLimits {
    LuaLimits {
        // Three offences disable; the suite's scripts always offend.
        ..LuaLimits::default()
    }
}

fn rig_on(script: &str, think_on: ThinkOn, pacing: Pacing) -> Rig {
    Rig::new(RigOptions {
        files: &[
            ("b.lua", script),
            ("stand.lua", STAND),
            ("fuzzy_terms.lua", crate::hbm::terms::DEFAULT_TERMS_SOURCE),
        ],
        config: ControllerConfig {
            lua: limits(),
            think_on,
            pacing,
            ..ControllerConfig::default()
        },
        ..RigOptions::default()
    })
}

/// The loop held its period in every cycle.
fn assert_period(name: &str, recs: &[CycleRecord], period_ms: u64) {
    for c in recs {
        assert!(
            c.cycle_us <= 2 * period_ms * 1000,
            "{name}: cycle at {} ms took {} µs",
            c.t_ms,
            c.cycle_us
        );
    }
}

/// How long a test robot may take to settle after an attack (the state
/// back, replaced or its fallback running): the abandon time, with room
/// for a loaded machine.
const SETTLE: Duration = Duration::from_secs(30);
/// The test robot is not paced; while it waits for its state it cycles
/// this often (a real one every 100 ms).
const PACE: Duration = Duration::from_millis(5);

#[test]
fn no_hostile_script_stalls_starves_or_kills_the_loop() {
    survive_every_attack(ThinkOn::ScriptThread, Pacing::RealTime);
}

/// The same attacks with the scripts on the thread that runs the cycle
/// (a match's thinking thread, with a script thread's stack): the count
/// hook alone must stop every one within the cycle.
#[test]
fn no_hostile_script_stalls_starves_or_kills_the_loop_on_the_calling_thread() {
    on_a_script_stack(|| survive_every_attack(ThinkOn::CallingThread, Pacing::RealTime));
}

/// In simulated time no wall clock helps: every attack is stopped by the
/// deterministic budgets alone (the stuck guard never fires), on the
/// script thread and on the calling thread.
#[test]
fn every_hostile_script_is_stopped_by_a_deterministic_budget_in_simulated_time() {
    survive_every_attack(ThinkOn::ScriptThread, Pacing::Simulated);
    on_a_script_stack(|| survive_every_attack(ThinkOn::CallingThread, Pacing::Simulated));
}

fn on_a_script_stack(f: impl FnOnce() + Send + 'static) {
    let t = std::thread::Builder::new()
        .stack_size(STACK_BYTES)
        .spawn(f)
        .expect("a thread");
    if let Err(panic) = t.join() {
        std::panic::resume_unwind(panic);
    }
}

/// On the calling thread every cycle ran there, and none was late (the
/// hook stopped each attack within the cycle); in simulated time no wall
/// clock and no stuck guard stopped anything.
fn assert_stopped_where_it_should(
    name: &str,
    r: &Rig,
    recs: &[CycleRecord],
    think_on: ThinkOn,
    pacing: Pacing,
) {
    let stats = r.ctl.watchdog().stats;
    if think_on == ThinkOn::CallingThread {
        assert_eq!(stats.calling_thread_cycles, 12, "{name}");
        assert_eq!(stats.overruns, 0, "{name}: {stats:?}");
    } else {
        assert_eq!(stats.calling_thread_cycles, 0, "{name}");
    }
    if pacing == Pacing::Simulated {
        assert_eq!(stats.stuck, 0, "{name}: {stats:?}");
        assert_eq!(stats.overruns, 0, "{name}: {stats:?}");
        assert!(
            recs.iter()
                .flat_map(|c| &c.errors)
                .all(|e| e.kind != ScriptErrorKind::WallTime),
            "{name}: the wall clock decided"
        );
    }
}

fn survive_every_attack(think_on: ThinkOn, pacing: Pacing) {
    let mut worst = 0u64;
    for (name, body) in ATTACKS {
        let mut r = rig_on(&hostile(body), think_on, pacing);
        let period = r.ctl.config.period_ms;
        let recs = r.cycles(12);
        if pacing == Pacing::RealTime {
            assert_period(name, &recs, period);
        }
        worst = worst.max(recs.iter().map(|c| c.cycle_us).max().unwrap_or(0));
        // It walked before, and stands (or is stopped) once hostile.
        assert_eq!(
            recs[1].setpoints.vlin, 100.0,
            "{name}: {:?}",
            recs[1].errors
        );
        let hostile_cycles = &recs[2..];
        let first = hostile_cycles
            .iter()
            .find(|c| !c.errors.is_empty())
            .unwrap_or_else(|| panic!("{name}: no error reported"));
        assert_eq!(first.applied.vlin, 0.0, "{name}: stopped at once");
        assert!(
            first
                .errors
                .iter()
                .any(|e| e.behavior == "b" || e.message.contains("b.lua")),
            "{name}: the offender is named: {:?}",
            first.errors
        );
        // After repeated offences the script is disabled and the fallback
        // stands in (an attack the sandbox refuses outright is an ordinary
        // error, every cycle, and never walks).
        let last = recs.last().unwrap_or_else(|| unreachable!());
        assert_eq!(last.applied.vlin, 0.0, "{name}: {:?}", last.errors);
        let watchdog = r.ctl.watchdog();
        let offended = watchdog.stats.disabled > 0;
        assert_stopped_where_it_should(name, &r, &recs, think_on, pacing);
        eprintln!(
            "{name:16} first: {:?} {:.60} | max cycle {} µs | {:?}",
            first.errors[0].kind,
            first.errors[0].message,
            recs.iter().map(|c| c.cycle_us).max().unwrap_or(0),
            watchdog.stats
        );
        if offended {
            // The fallback runs — once the fresh Lua state is built: on a
            // loaded machine that may take a cycle or two, which stand
            // still without Lua and hold the period like any other.
            let mut last = last.clone();
            let until = Instant::now() + SETTLE;
            while last.behavior != "stand" && Instant::now() < until {
                assert_eq!(last.applied.vlin, 0.0, "{name}: {:?}", last.errors);
                std::thread::sleep(PACE);
                last = r.cycle();
                assert_period(name, std::slice::from_ref(&last), period);
            }
            assert_eq!(last.behavior, "stand", "{name}: the fallback runs");
            assert!(
                last.errors
                    .iter()
                    .any(|e| e.kind == ScriptErrorKind::Disabled),
                "{name}: {:?}",
                last.errors
            );
        }
        // Memory within the bound, globals within theirs.
        if let Some(host) = r.ctl.host() {
            assert!(
                host.used_memory() <= host.limits().lua_state_bytes(),
                "{name}: {} bytes",
                host.used_memory()
            );
            assert!(host.globals().bytes() <= host.limits().globals_bytes);
        }
        for c in &recs {
            assert!(c.log.len() <= limits().log_lines_per_cycle + 1, "{name}");
            assert!(
                c.log
                    .iter()
                    .all(|l| l.len() <= limits().log_line_bytes + 64)
            );
            assert!(
                c.hfsm_path
                    .as_ref()
                    .is_none_or(|p| p.len() <= limits().hfsm_path_bytes + 8)
            );
        }
        // A new version runs normally (the state may still be coming back
        // from a hung thread: a paced robot has it back, or replaced,
        // within `abandon_after_ms`).
        let until = Instant::now() + SETTLE;
        while r.ctl.host().is_none() && Instant::now() < until {
            std::thread::sleep(PACE);
            let rec = r.cycle();
            assert_period(name, std::slice::from_ref(&rec), period);
        }
        r.ctl
            .replace_script("b", "chaos.setVlin(150)")
            .unwrap_or_else(|e| panic!("{name}: cannot push a fix: {e}"));
        let mut fixed = r.cycles(3);
        let rec = fixed.pop().unwrap_or_else(|| unreachable!());
        assert!(rec.errors.is_empty(), "{name}: {:?}", rec.errors);
        assert_eq!(rec.setpoints.vlin, 150.0, "{name}");
    }
    eprintln!("worst cycle across the hostile suite ({think_on:?}, {pacing:?}): {worst} µs");
}

/// The goalkeeper's project for `cycles` cycles with its scripts on
/// `think_on`: the records, timings cleared.
fn goalie_records(think_on: ThinkOn, cycles: usize) -> Vec<CycleRecord> {
    let dir = crate::testutil::behaviors_dir();
    let files = crate::testutil::lua_files(&dir);
    let files = crate::testutil::borrowed(&files);
    let project = std::fs::read_to_string(dir.join("../projects/goalie.hfsm.json"))
        .expect("the goalie project");
    let mut r = Rig::new(RigOptions {
        files: &files,
        behavior: "stand",
        player_one: true,
        robot: crate::geometry::Pose::new(-2400.0, 200.0, 0.3),
        ball: crate::geometry::Point::new(-1200.0, -400.0),
        hfsm: Some(("goalie.hfsm.json", &project)),
        config: ControllerConfig {
            think_on,
            ..ControllerConfig::default()
        },
        ..RigOptions::default()
    });
    let mut recs = r.cycles(cycles);
    for c in &mut recs {
        c.cycle_us = 0;
    }
    assert_eq!(
        r.ctl.watchdog().stats.calling_thread_cycles,
        if think_on == ThinkOn::CallingThread {
            cycles as u64
        } else {
            0
        }
    );
    recs
}

#[test]
fn scripts_on_the_calling_thread_give_the_same_cycles_as_on_their_own() {
    let own = goalie_records(ThinkOn::ScriptThread, 60);
    let here = std::thread::Builder::new()
        .stack_size(STACK_BYTES)
        .spawn(|| goalie_records(ThinkOn::CallingThread, 60))
        .expect("a thread")
        .join()
        .expect("the goalie ran");
    // The keeper did things worth comparing: behaviors ran, it moved.
    assert!(
        own.iter().all(|c| c.errors.is_empty()),
        "{:?}",
        own[0].errors
    );
    assert!(
        own.iter()
            .any(|c| c.applied.vlin.abs() + c.applied.vlat.abs() > 0.0)
    );
    assert!(own.iter().all(|c| c.lua_instructions > 0));
    for (a, b) in own.iter().zip(&here) {
        assert_eq!(a, b, "cycle {}", a.cycle);
    }
}

#[test]
fn a_line_breakpoint_pauses_scripts_that_run_on_the_calling_thread() {
    use crate::lua::line_debug::Resume;
    let mut r = Rig::new(RigOptions {
        files: &[("b.lua", "local a = 1\nchaos.setVlin(80)\n")],
        config: ControllerConfig {
            think_on: ThinkOn::CallingThread,
            ..ControllerConfig::default()
        },
        ..RigOptions::default()
    });
    assert_eq!(r.cycle().setpoints.vlin, 80.0);
    assert_eq!(r.ctl.watchdog().stats.calling_thread_cycles, 1);
    // A breakpoint: this cycle's scripts go to the script thread, which
    // can wait at the line while the control loop goes on.
    r.ctl.set_line_breakpoints(vec![("b".to_owned(), 2)]);
    let mut body = r.world.body(0);
    assert!(r.ctl.cycle_or_pause(&mut body).is_none(), "paused");
    assert_eq!(r.ctl.line_pause().map(|p| p.line), Some(2));
    r.ctl.set_line_breakpoints(Vec::new());
    let rec = r
        .ctl
        .resume_cycle(&mut body, Resume::Continue)
        .expect("the cycle ends");
    assert_eq!(rec.setpoints.vlin, 80.0);
    assert_eq!(r.ctl.watchdog().stats.calling_thread_cycles, 1);
    // No breakpoint left: back on the calling thread.
    assert_eq!(r.cycle().setpoints.vlin, 80.0);
    assert_eq!(r.ctl.watchdog().stats.calling_thread_cycles, 2);
}

#[test]
fn poisoning_leaves_every_other_behavior_unaffected() {
    let victim = "local b = chaos.lps_getLpo(BALL) \
                  chaos.setVlin(math.floor(10.7) * 10) \
                  if ('x'):rep(2) ~= 'xx' or string.rep('y', 2) ~= 'yy' then error('string poisoned') end \
                  if type(fuzzy.tri) ~= 'function' or b.rho == nil then error('api poisoned') end";
    for poison in [
        "rawset(chaos, 'lps_getLpo', function() return {} end)",
        "chaos.lps_getLpo = function() return {} end",
        "getmetatable('').__index = {rep = function() return 'no' end}",
        "math = {floor = function() return 0 end}",
        "math.floor = function() return 0 end",
        "fuzzy = nil",
        "rawset(_G, 'fuzzy', nil)",
        "setmetatable(_G, {__index = function() return nil end, __metatable = 'mine'})",
        "string.rep = function() return 'no' end",
        "lps_getLpo = nil",
        "_G.chaos = {}",
        "local mt = getmetatable(chaos) if type(mt) == 'table' then mt.__index = {} end",
        // `pairs` hands out no real table to write through.
        "local _, m = pairs(math) m.floor = function() return 0 end",
        "local _, s = pairs(string) s.rep = nil",
        "local _, c = pairs(chaos) c.lps_getLpo = nil",
        "local _, f = pairs(fuzzy) f.tri = nil",
        "local it, m = pairs(math) local k = it(m, nil) rawset(m, 'floor', nil)",
        "for _, lib in ipairs({math, string, chaos, fuzzy, table}) do local _, t = pairs(lib) for k in pairs(t) do pcall(rawset, t, k, nil) end end",
        "local k, v = next(math) if k then math[k] = nil end",
    ] {
        let mut r = Rig::new(RigOptions {
            files: &[
                ("poison.lua", &format!("{poison}\nchaos.setVlin(1)")),
                ("victim.lua", victim),
                ("fuzzy_terms.lua", crate::hbm::terms::DEFAULT_TERMS_SOURCE),
            ],
            behavior: "poison",
            ..RigOptions::default()
        });
        // Refused with an error, or (reading a locked metatable) no effect.
        r.cycle();
        r.ctl.set_behavior("victim");
        for rec in r.cycles(3) {
            assert!(rec.errors.is_empty(), "{poison}: {:?}", rec.errors);
            assert_eq!(rec.setpoints.vlin, 100.0, "{poison}");
        }
    }
}

/// A script disabled by overruns alone (the state was away each time, the
/// budget never tripped: no hook runs in its loop) is gone from the state
/// once the state is back: the state is replaced and the fallback runs.
#[test]
fn a_script_disabled_while_its_state_was_away_is_replaced_when_the_state_returns() {
    let mut r = Rig::new(RigOptions {
        files: &[
            ("b.lua", "for i = 1, 3e7 do end chaos.setVlin(100)"),
            ("stand.lua", STAND),
            ("fuzzy_terms.lua", crate::hbm::terms::DEFAULT_TERMS_SOURCE),
        ],
        config: ControllerConfig {
            lua: LuaLimits {
                // The count hook never runs and no instruction budget
                // trips: only the watchdog's wait sees the script.
                hook_interval: u32::MAX,
                instructions_per_cycle: u64::MAX / 2,
                wall_ms_per_cycle: 5,
                grace_ms: 5,
                offences_to_disable: 2,
                ..LuaLimits::default()
            },
            ..ControllerConfig::default()
        },
        ..RigOptions::default()
    });
    let until = Instant::now() + SETTLE * 4;
    let mut last = r.cycle();
    while last.behavior != "stand" && Instant::now() < until {
        assert_ne!(last.applied.vlin, 100.0, "an overrunning cycle never walks");
        std::thread::sleep(PACE);
        last = r.cycle();
    }
    let stats = r.ctl.watchdog().stats;
    assert_eq!(stats.disabled, 1, "{stats:?}");
    assert!(stats.overruns >= 2, "{stats:?}");
    assert_eq!(
        last.behavior, "stand",
        "the fallback runs: {:?}",
        last.errors
    );
    assert!(
        last.errors
            .iter()
            .any(|e| e.kind == ScriptErrorKind::Disabled),
        "the state knows b is disabled: {:?}",
        last.errors
    );
}

/// A robot whose scripts pause at a line: `r.ctl` paused inside its
/// cycle at `script:line`.
fn paused_at(files: &[(&str, &str)], behavior: &str, line: u32) -> Rig {
    let mut r = Rig::new(RigOptions {
        files,
        behavior,
        ..RigOptions::default()
    });
    r.ctl
        .set_line_breakpoints(vec![(behavior.to_owned(), line)]);
    let mut body = r.world.body(0);
    assert!(r.ctl.cycle_or_pause(&mut body).is_none(), "paused");
    assert_eq!(r.ctl.line_pause().map(|p| p.line), Some(line));
    r
}

#[test]
fn a_robot_dropped_while_its_script_is_paused_lets_the_script_thread_end() {
    let r = paused_at(&[("b.lua", "local a = 1\nlocal b = 2\n")], "b", 2);
    let progress = std::sync::Arc::clone(&r.ctl.watchdog().worker.progress);
    drop(r);
    let end = Instant::now() + Duration::from_secs(60);
    // The thread (and the Lua state that holds the other copies) is gone.
    while std::sync::Arc::strong_count(&progress) > 1 {
        assert!(Instant::now() < end, "the paused script thread never ended");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn a_paused_runaway_loop_pauses_at_each_pass_and_still_trips_a_limit_when_let_go() {
    use crate::lua::line_debug::Resume;
    let looping = "local n = 0\nwhile true do\n  n = n + 1\nend\n";
    let mut r = paused_at(&[("b.lua", looping)], "b", 3);
    // Each pass of the loop stops at the line again, the counter on.
    for pass in 1..=3 {
        let top = r.ctl.line_pause().expect("paused").stack[0].clone();
        assert_eq!(top.locals["n"].as_i64(), Some(pass - 1));
        std::thread::sleep(Duration::from_millis(30));
        let mut body = r.world.body(0);
        assert!(r.ctl.resume_cycle(&mut body, Resume::Continue).is_none());
    }
    // Paused well past Lua's share of a cycle, and yet the loop is stopped
    // by its instruction budget once the breakpoint is gone, as always.
    r.ctl.set_line_breakpoints(Vec::new());
    let mut body = r.world.body(0);
    let record = r
        .ctl
        .resume_cycle(&mut body, Resume::Continue)
        .expect("the cycle ends");
    // (Its instructions or its wall time, whichever runs out first: the
    // line hook stays on until the cycle ends and slows it down.)
    let kinds: Vec<ScriptErrorKind> = record.errors.iter().map(|e| e.kind).collect();
    assert!(
        kinds == [ScriptErrorKind::Budget] || kinds == [ScriptErrorKind::WallTime],
        "{:?}",
        record.errors
    );
    // Had the pauses been charged, the deadline would have passed at the
    // first count hook after them (every 1000 instructions); on a loaded
    // machine the loop may get little of its 40 ms, but ten hooks' worth.
    assert!(
        record.lua_instructions > 10_000,
        "stopped right after the pause: {}",
        record.lua_instructions
    );
    assert_eq!(r.ctl.watchdog().stats.overruns, 0, "a pause is no overrun");
}

#[test]
fn pushes_wait_for_a_paused_script_and_say_so() {
    let mut r = paused_at(&[("b.lua", "local a = 1\nlocal b = 2\n")], "b", 1);
    let e = r
        .ctl
        .replace_script("b", "chaos.setVlin(1)")
        .expect_err("refused while paused");
    assert!(e.message.contains("paused at b.lua:1"), "{}", e.message);
    // So is an eval, with where, and neither is an overrun.
    let v = r.ctl.eval(vec!["1 + 1".into()]);
    assert!(
        matches!(v.first(), Some(Err(e)) if e.contains("paused at b.lua:1")),
        "{v:?}"
    );
    assert_eq!(r.ctl.watchdog().stats.overruns, 0);
    let mut body = r.world.body(0);
    r.ctl.set_line_breakpoints(Vec::new());
    assert!(
        r.ctl
            .resume_cycle(&mut body, crate::lua::line_debug::Resume::Continue)
            .is_some()
    );
    assert!(r.ctl.replace_script("b", "chaos.setVlin(1)").is_ok());
}

/// Calls that never return — a C function no budget reaches (here the
/// test's own, put into each state in turn) — one after another: each
/// script thread is abandoned in its turn and a fresh state takes over, so
/// a second and a third stuck call leave the robot with Lua as the first
/// did; once the calls return, their threads end and a new version runs.
#[test]
fn a_second_and_a_third_stuck_call_each_get_a_fresh_state() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let release = Arc::new(AtomicBool::new(false));
    let mut r = Rig::new(RigOptions {
        files: &[
            ("b.lua", "chaos.setVlin(100)"),
            ("stand.lua", STAND),
            ("fuzzy_terms.lua", crate::hbm::terms::DEFAULT_TERMS_SOURCE),
        ],
        config: ControllerConfig {
            lua: LuaLimits {
                abandon_after_ms: 200,
                ..limits()
            },
            ..ControllerConfig::default()
        },
        ..RigOptions::default()
    });
    let deadline = || Instant::now() + Duration::from_secs(60);
    for round in 1..=3u64 {
        // A state at home, given the call that never returns, and a
        // version of `b` that makes it.
        let until = deadline();
        while r.ctl.host().is_none() {
            assert!(
                Instant::now() < until,
                "round {round}: no Lua state came back"
            );
            std::thread::sleep(PACE);
            r.cycle();
        }
        let host = r.ctl.host_mut().unwrap_or_else(|| unreachable!());
        let lua = host.lua();
        let wait = Arc::clone(&release);
        let hang = lua
            .create_function(move |_, ()| {
                while !wait.load(Ordering::Relaxed) {
                    std::thread::sleep(Duration::from_millis(1));
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
        lua.globals()
            .raw_set("hang", hang)
            .unwrap_or_else(|e| panic!("{e}"));
        r.ctl
            .replace_script("b", &format!("hang() chaos.setVlin({round})"))
            .unwrap_or_else(|e| panic!("{e}"));
        let until = deadline();
        while r.ctl.watchdog().stats.abandoned < round {
            assert!(Instant::now() < until, "round {round}: never abandoned");
            std::thread::sleep(PACE);
            let rec = r.cycle();
            assert_eq!(rec.applied.vlin, 0.0, "round {round}: it stands meanwhile");
        }
    }
    assert_eq!(r.ctl.watchdog().stats.abandoned, 3);
    // The robot has Lua: a state at home, running the fallback for the
    // disabled `b`.
    let until = deadline();
    let mut last = r.cycle();
    while last.behavior != "stand" {
        assert!(Instant::now() < until, "no fallback: {:?}", last.errors);
        std::thread::sleep(PACE);
        last = r.cycle();
    }
    // The stuck calls return; a new version runs normally.
    release.store(true, Ordering::Relaxed);
    r.ctl
        .replace_script("b", "chaos.setVlin(150)")
        .unwrap_or_else(|e| panic!("{e}"));
    let until = deadline();
    loop {
        let rec = r.cycle();
        if rec.setpoints.vlin == 150.0 && rec.errors.is_empty() {
            break;
        }
        assert!(
            Instant::now() < until,
            "the fix never ran: {:?}",
            rec.errors
        );
        std::thread::sleep(PACE);
    }
}
