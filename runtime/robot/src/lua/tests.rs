//! Behaviour of the Lua host through the real control cycle: the paper's
//! behaviors, the sandbox limits, the loading strategies, persistence.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use crate::cycle::CycleRecord;
use crate::geometry::{Point, Pose};
use crate::lua::{LoadStrategy, ScriptErrorKind, ScriptEvent};
use crate::objects::ObjectId;
use crate::testutil::{Rig, RigOptions};

/// The paper's lookball, as the paper writes it, without the `chaos.`
/// prefix.
const PAPER_LOOKBALL: &str = r#"
if getBehaviorInfo().isNew > 0 then
  if lps_getLpo(BALL).theta > 0 then sgn = 1.0 else sgn = -1.0 end
  setGlobal("BALL_DIRECTION", INTEGER, sgn)
end
setNeeded(BALL, 1.0)
setVlin(0)
if getBehaviorInfo().timer < 400 then
  setVrot(50 * sgn)
else
  setVrot(100 * sgn)
end
setVlat(0)
"#;

/// A rig whose cycles only the other limits stop: the wall clock of a
/// loaded machine stays out of the way.
fn rig_without_wall_clock(files: &[(&str, &str)]) -> Rig {
    Rig::new(RigOptions {
        files,
        config: crate::cycle::ControllerConfig {
            lua: crate::lua::LuaLimits {
                wall_ms_per_cycle: 60_000,
                abandon_after_ms: 120_000,
                ..crate::lua::LuaLimits::default()
            },
            ..crate::cycle::ControllerConfig::default()
        },
        ..RigOptions::default()
    })
}

fn rig(files: &[(&str, &str)], behavior: &str) -> Rig {
    Rig::new(RigOptions {
        files,
        behavior,
        ..RigOptions::default()
    })
}

#[test]
fn the_papers_lookball_runs_and_turns_towards_the_ball_side() {
    // Ball at the robot's left rear: theta > 0, so sgn = +1.
    let mut r = Rig::new(RigOptions {
        files: &[
            ("lookball.lua", PAPER_LOOKBALL),
            (
                "prefixed.lua",
                &PAPER_LOOKBALL
                    .replace("(BALL", "(chaos.BALL")
                    .replace("setV", "chaos.setV"),
            ),
        ],
        behavior: "lookball",
        robot: Pose::new(0.0, 0.0, 0.0),
        ball: Point::new(-800.0, 600.0),
        ..RigOptions::default()
    });
    let recs = r.cycles(8);
    assert!(
        recs.iter().all(|c| c.errors.is_empty()),
        "{:?}",
        recs[0].errors
    );
    // Never seen: theta 180 > 0 → left.
    let vrot: Vec<f64> = recs.iter().map(|c| c.setpoints.vrot).collect();
    assert_eq!(
        &vrot[..4],
        &[50.0, 50.0, 50.0, 50.0],
        "slow for the first 400 ms"
    );
    assert!(
        vrot[4..].iter().all(|&v| v == 100.0),
        "then faster: {vrot:?}"
    );
    assert!(
        recs.iter()
            .all(|c| c.setpoints.vlin == 0.0 && c.setpoints.vlat == 0.0)
    );
    assert_eq!(recs[0].lps[ObjectId::Ball.index()].need, 1.0);
    let g = r.ctl.host().unwrap().globals();
    assert_eq!(
        g.get("BALL_DIRECTION"),
        Some(&crate::lua::globals::GlobalValue::Integer(1))
    );
    // The same code with the chaos. prefix behaves the same.
    r.ctl.set_behavior("prefixed");
    let rec = r.cycle();
    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
    assert_eq!(rec.setpoints.vrot.abs(), 50.0);
}

#[test]
fn the_papers_lookball_turns_right_for_a_ball_seen_on_the_right() {
    let mut r = Rig::new(RigOptions {
        files: &[
            ("lookball.lua", PAPER_LOOKBALL),
            ("look.lua", "chaos.setNeeded(BALL, 1)"),
        ],
        behavior: "look",
        robot: Pose::new(0.0, 0.0, 0.0),
        ball: Point::new(900.0, -300.0),
        ..RigOptions::default()
    });
    // Look until the ball is seen on the right.
    let seen = (0..30).any(|_| r.cycle().lps[ObjectId::Ball.index()].view.seen);
    assert!(seen);
    r.ctl.set_behavior("lookball");
    let rec = r.cycle();
    assert_eq!(rec.setpoints.vrot, -50.0);
}

#[test]
fn the_papers_kickable_transition() {
    let script = r"
local function Kickable() return chaos.lps_getLpo(BALL).rho < 600 end
chaos.setNeeded(BALL, 1.0)
chaos.log(tostring(Kickable()))
";
    for (ball_x, expect) in [(400.0, "true"), (1500.0, "false")] {
        let mut r = Rig::new(RigOptions {
            files: &[("k.lua", script)],
            behavior: "k",
            robot: Pose::new(0.0, 0.0, 0.0),
            ball: Point::new(ball_x, 0.0),
            ..RigOptions::default()
        });
        let recs = r.cycles(5);
        assert!(recs[4].lps[ObjectId::Ball.index()].view.anchoring > 0.4);
        assert_eq!(recs[4].log, vec![expect.to_owned()], "ball at {ball_x}");
    }
}

#[test]
fn never_seen_objects_never_yield_nan() {
    let script = r#"
local function check(t, what)
  for k, v in pairs(t) do
    if type(v) == "number" and (v ~= v or v == math.huge or v == -math.huge) then
      error(what .. "." .. k .. " is not finite")
    end
  end
end
for i = BALL, LM4 do check(chaos.lps_getLpo(i), "lpo" .. i) end
check(chaos.gsGetMyPos(), "pos")
check(chaos.getGlobalBall(), "ball")
check(chaos.getBallVel(), "vel")
local b = chaos.lps_getLpo(BALL)
chaos.log(b.anchoring, b.theta)
"#;
    let mut r = Rig::new(RigOptions {
        files: &[("n.lua", script)],
        behavior: "n",
        robot: Pose::new(0.0, 0.0, 0.0),
        ball: Point::new(-2000.0, 0.0), // behind, never seen with the head forward
        ..RigOptions::default()
    });
    let first = r.cycle();
    assert!(first.errors.is_empty(), "{:?}", first.errors);
    assert_eq!(
        first.log,
        vec!["0.0\t180.0".to_owned()],
        "unknown ball straight behind"
    );
    for rec in r.cycles(50) {
        assert!(rec.errors.is_empty(), "{:?}", rec.errors);
    }
}

#[test]
fn a_runaway_script_is_aborted_then_disabled_and_a_new_version_runs() {
    use ScriptErrorKind::{Budget, Disabled};
    let script = r"
local t = chaos.getBehaviorInfo().timer
if t >= 300 and t < 600 then
  -- catching the abort does not help
  while true do pcall(function() while true do end end) end
end
chaos.setVlin(200)
";
    let mut r = rig_without_wall_clock(&[
        ("b.lua", script),
        ("stand.lua", "chaos.setVlin(0) chaos.setVrot(0)"),
    ]);
    let limit = r.ctl.host().unwrap().limits().instructions_per_cycle;
    let recs = r.cycles(10);
    let kinds: Vec<Option<ScriptErrorKind>> = recs
        .iter()
        .map(|c| c.errors.first().map(|e| e.kind))
        .collect();
    assert_eq!(
        kinds,
        vec![
            None,
            None,
            None,
            Some(Budget),
            Some(Budget),
            Some(Budget),
            Some(Disabled),
            Some(Disabled),
            Some(Disabled),
            Some(Disabled)
        ]
    );
    for c in &recs[3..6] {
        assert_eq!(
            c.errors[0].line,
            Some(5),
            "located in the loop: {:?}",
            c.errors[0]
        );
        assert_eq!(
            c.applied.vlin, 0.0,
            "the robot stops walking for that cycle"
        );
        assert!(c.lua_instructions <= limit + 1000);
    }
    // Disabled: the fallback stands in, and says why.
    for c in &recs[6..] {
        assert_eq!(c.behavior, "stand", "the fallback runs");
        assert_eq!(c.applied.vlin, 0.0);
        assert!(
            c.errors[0].message.contains("disabled after 3 offences"),
            "{}",
            c.errors[0].message
        );
    }
    assert_eq!(r.ctl.watchdog().stats.disabled, 1);
    // A new version runs again.
    r.ctl.replace_script("b", "chaos.setVlin(150)").unwrap();
    let rec = r.cycle();
    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
    assert_eq!(rec.setpoints.vlin, 150.0);
}

#[test]
fn a_slow_script_is_stopped_by_the_wall_time_limit() {
    let mut r = Rig::new(RigOptions {
        files: &[(
            "b.lua",
            "if chaos.getBehaviorInfo().timer == 100 then while true do end end\nchaos.setVlin(50)",
        )],
        config: crate::cycle::ControllerConfig {
            lua: crate::lua::LuaLimits {
                instructions_per_cycle: u64::MAX / 2,
                wall_ms_per_cycle: 30,
                ..crate::lua::LuaLimits::default()
            },
            ..crate::cycle::ControllerConfig::default()
        },
        ..RigOptions::default()
    });
    let recs = r.cycles(3);
    assert!(recs[0].errors.is_empty());
    assert_eq!(recs[1].errors[0].kind, ScriptErrorKind::WallTime);
    assert_eq!(recs[1].errors[0].line, Some(1));
    assert!(recs[2].errors.is_empty());
    assert_eq!(recs[2].setpoints.vlin, 50.0);
}

#[test]
fn a_memory_bomb_is_stopped() {
    let script = r"
if chaos.getBehaviorInfo().timer == 100 then
  local t = {}
  for i = 1, 1e9 do t[i] = {} end
end
if chaos.getBehaviorInfo().timer == 200 then
  keep = {}
  for i = 1, 1e9 do keep[i] = {i} end
end
chaos.setVlin(100)
";
    let mut r = rig_without_wall_clock(&[("b.lua", script)]);
    let recs = r.cycles(5);
    assert!(recs[0].errors.is_empty());
    for c in &recs[1..3] {
        assert_eq!(c.errors.len(), 1, "t={}", c.t_ms);
        assert_eq!(
            c.errors[0].kind,
            ScriptErrorKind::Memory,
            "{:?}",
            c.errors[0]
        );
    }
    // What the first bomb held is garbage; the second kept its table in a
    // global, so the next cycle is short of memory too (a third offence
    // would disable the script and give it a fresh state).
    assert!(recs[4].errors.len() <= 1);
    let used = r.ctl.host().unwrap().used_memory();
    assert!(
        used <= r.ctl.host().unwrap().limits().lua_state_bytes(),
        "within the limit: {used}"
    );
}

#[test]
fn a_runtime_error_is_reported_with_file_line_and_traceback() {
    let script = "chaos.setVlin(10)\nlocal t = nil\nlocal v = t.field\n";
    let mut r = rig(&[("broken.lua", script)], "broken");
    let rec = r.cycle();
    let e = &rec.errors[0];
    assert_eq!(e.kind, ScriptErrorKind::Runtime);
    assert_eq!(e.line, Some(3));
    assert!(e.file.as_deref().unwrap().ends_with("broken.lua"));
    assert!(e.message.contains("attempt to index"), "{}", e.message);
    assert!(e.traceback.as_deref().unwrap().contains("stack traceback"));
    assert_eq!(rec.applied.vlin, 0.0);
    // An error raised by the library is located at the calling line too.
    let mut r = rig(&[("bad.lua", "\n\nchaos.lps_getLpo(42)\n")], "bad");
    let e = &r.cycle().errors[0];
    assert_eq!(e.line, Some(3), "{e:?}");
    assert!(e.message.contains("unknown object"), "{}", e.message);
}

#[test]
fn a_missing_behavior_is_an_error_naming_the_file() {
    let mut r = rig(&[], "nosuch");
    let rec = r.cycle();
    assert_eq!(rec.errors[0].kind, ScriptErrorKind::Io);
    assert!(
        rec.errors[0].to_string().contains("nosuch.lua"),
        "{}",
        rec.errors[0]
    );
}

fn comparable(c: &CycleRecord) -> serde_json::Value {
    let mut v = serde_json::to_value(c).unwrap();
    v.as_object_mut().unwrap().remove("cycle_us");
    v
}

#[test]
fn the_three_loading_strategies_give_identical_runs() {
    let go2ball =
        std::fs::read_to_string(crate::testutil::behaviors_dir().join("go2ball.lua")).unwrap();
    let run = |strategy| {
        let mut r = Rig::new(RigOptions {
            files: &[("go2ball.lua", &go2ball)],
            behavior: "go2ball",
            strategy,
            robot: Pose::new(-1500.0, 500.0, 1.0),
            ball: Point::new(300.0, -400.0),
            seed: 7,
            ..RigOptions::default()
        });
        r.cycles(150).iter().map(comparable).collect::<Vec<_>>()
    };
    let bytecode = run(LoadStrategy::Bytecode);
    assert_eq!(bytecode, run(LoadStrategy::Source));
    assert_eq!(bytecode, run(LoadStrategy::Reload));
    assert!(
        bytecode
            .iter()
            .any(|c| c["setpoints"]["vlin"].as_f64().unwrap() > 100.0),
        "it walked"
    );
}

/// Cycle until `pred` holds (at most a minute of wall time: a busy
/// machine is slow to deliver file events).
fn cycle_until(r: &mut Rig, mut pred: impl FnMut(&CycleRecord) -> bool) -> Vec<CycleRecord> {
    let start = Instant::now();
    let mut seen = Vec::new();
    while start.elapsed() < Duration::from_secs(60) {
        let c = r.cycle();
        let done = pred(&c);
        seen.push(c);
        if done {
            return seen;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("condition not reached; last record {:?}", seen.last());
}

#[test]
fn a_changed_file_runs_under_every_strategy() {
    for strategy in LoadStrategy::ALL {
        let mut r = Rig::new(RigOptions {
            files: &[("b.lua", "chaos.setVlin(100)")],
            behavior: "b",
            strategy,
            watch: true,
            ..RigOptions::default()
        });
        assert_eq!(r.cycle().setpoints.vlin, 100.0);
        r.dir.write("b.lua", "chaos.setVlin(200)");
        let recs = cycle_until(&mut r, |c| c.setpoints.vlin == 200.0);
        if strategy != LoadStrategy::Reload {
            assert!(
                recs.iter().any(|c| c
                    .script_events
                    .iter()
                    .any(|e| matches!(e, ScriptEvent::Replaced { version: 2, .. }))),
                "{strategy}"
            );
        }
    }
}

#[test]
fn a_broken_file_is_rejected_and_the_old_code_keeps_running() {
    for strategy in LoadStrategy::ALL {
        let mut r = Rig::new(RigOptions {
            files: &[("b.lua", "chaos.setVlin(100)")],
            behavior: "b",
            strategy,
            watch: true,
            ..RigOptions::default()
        });
        r.cycle();
        r.dir.write("b.lua", "chaos.setVlin(300\n");
        let recs = cycle_until(&mut r, |c| !c.script_events.is_empty());
        let ScriptEvent::Rejected { error } = &recs.last().unwrap().script_events[0] else {
            panic!(
                "{strategy}: expected a rejection, got {:?}",
                recs.last().unwrap().script_events
            );
        };
        assert_eq!(error.kind, ScriptErrorKind::Syntax);
        assert!(error.line.is_some(), "{error:?}");
        for c in r.cycles(5) {
            assert_eq!(c.setpoints.vlin, 100.0, "{strategy}: old code still runs");
            assert!(c.script_events.is_empty(), "{strategy}: reported once");
        }
        assert_eq!(r.ctl.script_errors(), 1);
    }
}

#[test]
fn an_api_replacement_is_compiled_first_and_applied_atomically() {
    let mut r = rig(&[("b.lua", "chaos.setVlin(100)")], "b");
    r.cycle();
    let err = r
        .ctl
        .host_mut()
        .unwrap()
        .replace("b", "chaos.setVlin(")
        .unwrap_err();
    assert_eq!(err.kind, ScriptErrorKind::Syntax);
    assert_eq!(
        std::fs::read_to_string(r.dir.path().join("b.lua")).unwrap(),
        "chaos.setVlin(100)"
    );
    assert_eq!(r.cycle().setpoints.vlin, 100.0);
    let version = r
        .ctl
        .host_mut()
        .unwrap()
        .replace("b", "chaos.setVlin(250)")
        .unwrap();
    assert_eq!(version, 2);
    assert_eq!(r.cycle().setpoints.vlin, 250.0);
    assert_eq!(
        std::fs::read_to_string(r.dir.path().join("b.lua")).unwrap(),
        "chaos.setVlin(250)"
    );
    assert!(
        r.ctl
            .host_mut()
            .unwrap()
            .replace("../evil", "x = 1")
            .is_err(),
        "no paths as names"
    );
}

/// A project may not take a behavior's name: it would stand in for the
/// behavior everywhere, and the behavior could not be pushed back.
#[test]
fn a_project_named_as_a_behavior_is_refused_and_the_behavior_stays() {
    let mut r = rig(&[("go2ball.lua", "chaos.setVlin(100)")], "go2ball");
    r.cycle();
    let script = crate::lua::scripts::Script::lua("chaos.setVlin(0)");
    let project = crate::lua::scripts::PushedProject {
        json: "{}".into(),
        map: std::sync::Arc::new(crate::hfsm::locate::SourceMap::default()),
    };
    let err = r
        .ctl
        .replace_project("go2ball", &script.lua, &project)
        .unwrap_err();
    assert!(
        err.message.contains("a project cannot be named go2ball"),
        "{err}"
    );
    assert!(!r.dir.path().join("go2ball.hfsm.json").exists());
    assert_eq!(r.cycle().setpoints.vlin, 100.0);
    // The behavior itself can still be pushed.
    r.ctl
        .replace_script("go2ball", "chaos.setVlin(150)")
        .unwrap();
    assert_eq!(r.cycle().setpoints.vlin, 150.0);
}

#[test]
fn typed_globals_and_lua_globals_survive_a_reload() {
    let mut r = rig(
        &[(
            "b.lua",
            "count = (count or 0) + 1\nchaos.setGlobal(\"N\", INTEGER, 5)\nchaos.setGlobal(\"S\", STRING, \"hi\")",
        )],
        "b",
    );
    r.cycles(3);
    r.ctl
        .host_mut()
        .unwrap()
        .replace("b", "chaos.log(chaos.getGlobal(\"N\"), math.type(chaos.getGlobal(\"N\")), chaos.getGlobal(\"S\"), count, chaos.getGlobal(\"nope\"))")
        .unwrap();
    let rec = r.cycle();
    assert_eq!(rec.log, vec!["5\tinteger\thi\t3\tnil".to_owned()]);
}

#[test]
fn a_global_of_the_wrong_type_is_an_error_naming_the_key() {
    let cases = [
        ("chaos.setGlobal(\"HALF\", INTEGER, 0.5)", "HALF"),
        ("chaos.setGlobal(\"NAN\", INTEGER, 0/0)", "NAN"),
        ("chaos.setGlobal(\"WORD\", FLOAT, \"abc\")", "WORD"),
        ("chaos.setGlobal(\"NUM\", STRING, 3)", "NUM"),
        ("chaos.setGlobal(\"T\", 99, 3)", "T"),
    ];
    for (code, key) in cases {
        let mut r = rig(&[("b.lua", code)], "b");
        let rec = r.cycle();
        assert_eq!(rec.errors.len(), 1, "{code}");
        assert!(
            rec.errors[0].message.contains(key),
            "{code}: {}",
            rec.errors[0].message
        );
        assert_eq!(rec.errors[0].line, Some(1));
    }
    let mut r = rig(
        &[(
            "b.lua",
            "chaos.setGlobal(\"I\", INTEGER, 1.0)\nchaos.setGlobal(\"F\", FLOAT, 2)\nchaos.log(math.type(chaos.getGlobal(\"I\")), math.type(chaos.getGlobal(\"F\")))",
        )],
        "b",
    );
    assert_eq!(r.cycle().log, vec!["integer\tfloat".to_owned()]);
}

#[test]
fn is_new_is_one_only_on_the_first_call_after_activation() {
    let script = "local i = chaos.getBehaviorInfo()\nchaos.log(i.isNew, i.timer)";
    let mut r = rig(&[("a.lua", script), ("b.lua", script)], "a");
    let logs = |recs: Vec<CycleRecord>| {
        recs.into_iter()
            .map(|c| c.log.join(","))
            .collect::<Vec<_>>()
    };
    assert_eq!(logs(r.cycles(3)), ["1\t0", "0\t100", "0\t200"]);
    r.ctl.set_behavior("b");
    assert_eq!(logs(r.cycles(2)), ["1\t0", "0\t100"]);
    r.ctl.set_behavior("a");
    assert_eq!(logs(r.cycles(2)), ["1\t0", "0\t100"]);
}

#[test]
fn the_high_level_script_selects_the_behavior_and_reports_its_path() {
    let high = "if chaos.getBehaviorInfo().timer < 200 then chaos.setBehavior(\"a\") else chaos.setBehavior(\"b\") end\nchaos.setHfsmState(\"Root/Pick\")";
    let mut r = Rig::new(RigOptions {
        files: &[
            ("high.lua", high),
            ("a.lua", "chaos.setVlin(10)"),
            ("b.lua", "chaos.setVlin(20)"),
        ],
        behavior: "a",
        config: crate::cycle::ControllerConfig {
            high_level: Some("high".into()),
            ..crate::cycle::ControllerConfig::default()
        },
        ..RigOptions::default()
    });
    let recs = r.cycles(4);
    let names: Vec<&str> = recs.iter().map(|c| c.behavior.as_str()).collect();
    assert_eq!(names, ["a", "a", "b", "b"]);
    assert_eq!(recs[3].setpoints.vlin, 20.0);
    assert_eq!(recs[0].hfsm_path.as_deref(), Some("Root/Pick"));
}

#[test]
fn the_library_is_complete() {
    let names = [
        "lps_getLpo",
        "gsGetMyPos",
        "getGlobalBall",
        "getBallVel",
        "getMates",
        "setVlin",
        "setVlat",
        "setVrot",
        "setKick",
        "setNeeded",
        "trackLandMarks",
        "setBehavior",
        "getRole",
        "bookBall",
        "releaseBookedBall",
        "haveBookedBall",
        "getBehaviorInfo",
        "setGlobal",
        "getGlobal",
        "getCurrentState",
        "setHfsmState",
        "log",
    ];
    let constants = [
        "BALL",
        "NET1",
        "NET2",
        "LM1",
        "LM2",
        "LM3",
        "LM4",
        "KICK_FORWARD",
        "KICK_HEAD",
        "KICK_ARMS",
        "KICK_LEFT",
        "KICK_RIGHT",
        "STRING",
        "INTEGER",
        "FLOAT",
        "INITIAL",
        "READY",
        "SET",
        "PLAYING",
        "FINISHED",
        "STANDBY",
        "PENALIZED",
        "ROLE_GOALKEEPER",
        "ROLE_ATTACKER",
        "ROLE_DEFENDER",
        "ROLE_SUPPORTER",
    ];
    let mut code = String::from("local missing = {}\n");
    for n in names {
        writeln!(code, "if type(chaos.{n}) ~= 'function' or type({n}) ~= 'function' then missing[#missing+1] = '{n}' end").unwrap();
    }
    for c in constants {
        writeln!(code, "if math.type(chaos.{c}) ~= 'integer' or {c} ~= chaos.{c} then missing[#missing+1] = '{c}' end").unwrap();
    }
    code.push_str("chaos.log(table.concat(missing, ','))\n");
    code.push_str(
        r"
local p = chaos.gsGetMyPos()
local gb = chaos.getGlobalBall()
local v = chaos.getBallVel()
local role = chaos.getRole()
local booked = chaos.bookBall()
local h = chaos.haveBookedBall()
chaos.releaseBookedBall()
local h2 = chaos.haveBookedBall()
chaos.log(p.quality >= 0 and p.quality <= 1, p.sx ~= nil, p.stheta ~= nil, gb.source, v.vx, #chaos.getMates(),
  role.role == ROLE_ATTACKER, role.name, booked, h.booked, h.owner, h2.booked, h2.owner,
  chaos.getCurrentState() == PLAYING)
chaos.setKick(KICK_FORWARD)
",
    );
    let mut r = rig(&[("all.lua", &code)], "all");
    let rec = r.cycle();
    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
    assert_eq!(rec.log[0], "", "missing: {}", rec.log[0]);
    assert_eq!(
        rec.log[1],
        "true\ttrue\ttrue\town\t0.0\t0\ttrue\tattacker\ttrue\ttrue\t0\tfalse\tnil\ttrue"
    );
    assert_eq!(rec.setpoints.kick, Some(crate::body::Kick::Forward));
}

#[test]
fn track_landmarks_asserts_needs_for_the_least_recently_seen() {
    let mut r = rig(&[("t.lua", "chaos.trackLandMarks()")], "t");
    let recs = r.cycles(30);
    let last = recs.last().unwrap();
    let needs: Vec<(ObjectId, f64)> = last
        .lps
        .iter()
        .filter(|e| e.need > 0.0)
        .map(|e| (e.object, e.need))
        .collect();
    assert!(!needs.is_empty() && needs.len() <= 2, "{needs:?}");
    assert!(needs.iter().all(|(o, n)| o.is_static() && *n <= 0.9));
    assert_eq!(last.lps[ObjectId::Ball.index()].need, 0.0);
}

#[test]
fn needs_are_reset_every_cycle() {
    let script = "if chaos.getBehaviorInfo().timer < 200 then chaos.setNeeded(NET2, 0.8) end";
    let mut r = rig(&[("b.lua", script)], "b");
    let needs: Vec<f64> = r
        .cycles(4)
        .iter()
        .map(|c| c.lps[ObjectId::Net2.index()].need)
        .collect();
    assert_eq!(needs, [0.8, 0.8, 0.0, 0.0]);
}

#[test]
fn every_shipped_behavior_runs_without_errors() {
    let dir = crate::testutil::behaviors_dir();
    let store = crate::lua::ScriptStore::new(&dir, LoadStrategy::Bytecode);
    let names = store.names_on_disk();
    assert!(names.len() >= 5, "{names:?}");
    // Every file, so sub-behaviors and the terms file are there too.
    let files = crate::testutil::lua_files(&dir);
    let files = crate::testutil::borrowed(&files);
    for name in names {
        let mut r = Rig::new(RigOptions {
            files: &files,
            behavior: &name,
            robot: Pose::new(-1200.0, 300.0, 2.0),
            ball: Point::new(-400.0, -200.0),
            ..RigOptions::default()
        });
        for c in r.cycles(100) {
            assert!(c.errors.is_empty(), "{name}: {:?}", c.errors);
        }
    }
}

#[test]
fn shipped_behaviors_are_valid_for_stock_luac() {
    // Independent reference: the stock Lua 5.4 compiler (apt package lua5.4).
    let dir = crate::testutil::behaviors_dir();
    for name in crate::lua::ScriptStore::new(&dir, LoadStrategy::Bytecode).names_on_disk() {
        let path = dir.join(format!("{name}.lua"));
        let out = stocklua::luac_parse()
            .arg(&path)
            .output()
            .unwrap_or_else(|e| panic!("{}: {e}", stocklua::describe()));
        assert!(
            out.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn the_fuzzy_docs_list_exactly_the_installed_functions() {
    let lua = mlua::Lua::new();
    super::chaos::install(
        &lua,
        super::LuaHost::new_globals(&super::LuaLimits::default()),
        super::LuaLimits::default(),
    )
    .unwrap();
    super::fuzzy_api::install(&lua).unwrap();
    let fuzzy: mlua::Table = lua.globals().get("fuzzy").unwrap();
    let mut installed: Vec<String> = fuzzy
        .pairs::<String, mlua::Value>()
        .filter_map(Result::ok)
        .filter(|(_, v)| v.is_function())
        .map(|(k, _)| k)
        .collect();
    installed.sort();
    let mut documented: Vec<String> = super::fuzzy_api::DOCS
        .iter()
        .map(|d| d.0.to_owned())
        .collect();
    documented.sort();
    assert_eq!(installed, documented);
    for (name, call, _) in super::fuzzy_api::DOCS {
        assert!(call.starts_with(&format!("fuzzy.{name}(")), "{call}");
        assert!(super::syntax::check_source(call).is_ok(), "{call}");
    }
}

#[test]
fn the_chaos_docs_list_exactly_the_installed_functions() {
    let lua = mlua::Lua::new();
    super::chaos::install(
        &lua,
        super::LuaHost::new_globals(&super::LuaLimits::default()),
        super::LuaLimits::default(),
    )
    .unwrap();
    let chaos: mlua::Table = lua.globals().get("chaos").unwrap();
    let mut installed: Vec<String> = chaos
        .pairs::<String, mlua::Value>()
        .filter_map(Result::ok)
        .filter(|(_, v)| v.is_function())
        .map(|(k, _)| k)
        .collect();
    installed.sort();
    let mut documented: Vec<String> = super::chaos::DOCS.iter().map(|d| d.0.to_owned()).collect();
    documented.sort();
    assert_eq!(installed, documented);
    for (name, call, _) in super::chaos::DOCS {
        assert!(call.starts_with(&format!("chaos.{name}(")), "{call}");
        assert!(super::syntax::check_source(call).is_ok(), "{call}");
    }
}
