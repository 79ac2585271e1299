//! The `robot` binary end to end: flags honoured, JSON out, errors named.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn robot() -> Command {
    Command::new(env!("CARGO_BIN_EXE_robot"))
}

fn behaviors() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../behaviors")
}

/// Run `robot ARGS --behaviors <the workspace's behaviors>`.
fn robot_with_behaviors(args: &[&str]) -> std::process::Output {
    robot()
        .args(args)
        .arg("--behaviors")
        .arg(behaviors())
        .output()
        .unwrap()
}

fn json_line(out: &[u8]) -> serde_json::Value {
    let text = String::from_utf8_lossy(out);
    let line = text.lines().last().unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| panic!("not JSON ({e}): {text}"))
}

/// Send `signal` (`-TERM`, `-STOP` …) to process `pid`.
fn robot_kill(pid: u32, signal: &str) -> bool {
    Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .is_ok_and(|s| s.success())
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("robot-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn sim_prints_the_summary_with_every_field() {
    let out = robot_with_behaviors(&[
        "sim",
        "--behavior",
        "go2ball",
        "--seconds",
        "12",
        "--seed",
        "3",
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = json_line(&out.stdout);
    assert_eq!(s["cycles"], 120);
    assert_eq!(s["sim_seconds"].as_f64().unwrap(), 12.0);
    assert!(
        s["wall_seconds"].as_f64().unwrap() < 12.0,
        "headless runs faster than real time"
    );
    assert_eq!(s["script_errors"], 0);
    assert!(s["ball_seen_cycles"].as_u64().unwrap() > 30);
    assert_eq!(s["goals"]["home"], 0);
    assert_eq!(s["goals"]["away"], 0);
    for who in ["robot", "estimate"] {
        for k in ["x", "y", "theta"] {
            assert!(s["final"][who][k].is_number(), "final.{who}.{k}");
        }
    }
    assert!(s["final"]["ball"]["x"].is_number() && s["final"]["ball"]["y"].is_number());
    assert!(s["cycle_us"]["median"].as_u64().unwrap() <= s["cycle_us"]["max"].as_u64().unwrap());
    // go2ball walked up to the ball: the body is near it at the end.
    let (rx, ry) = (
        s["final"]["robot"]["x"].as_f64().unwrap(),
        s["final"]["robot"]["y"].as_f64().unwrap(),
    );
    let (bx, by) = (
        s["final"]["ball"]["x"].as_f64().unwrap(),
        s["final"]["ball"]["y"].as_f64().unwrap(),
    );
    assert!(
        (rx - bx).hypot(ry - by) < 400.0,
        "robot {rx},{ry} ball {bx},{by}"
    );
}

#[test]
fn the_same_seed_gives_the_same_run_and_the_script_cache_flag_is_honoured() {
    let run = |cache: &str, seed: &str| {
        let out = robot_with_behaviors(&[
            "sim",
            "--behavior",
            "lookball",
            "--seconds",
            "5",
            "--quiet",
            "--seed",
            seed,
            "--script-cache",
            cache,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        json_line(&out.stdout)
    };
    let a = run("reload", "4");
    let b = run("bytecode", "4");
    assert_eq!(a["script_cache"], "reload");
    assert_eq!(b["script_cache"], "bytecode");
    assert_eq!(a["final"], b["final"]);
    assert_ne!(run("bytecode", "5")["final"], b["final"]);
    let bad = robot()
        .args(["sim", "--script-cache", "jit"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("reload, source or bytecode"));
}

#[test]
fn trace_has_one_object_per_cycle_with_lps_gs_setpoints_and_truth() {
    let dir = temp("trace");
    let trace = dir.join("t.jsonl");
    let out = robot()
        .args([
            "sim",
            "--behavior",
            "go2ball",
            "--seconds",
            "3",
            "--quiet",
            "--trace",
        ])
        .arg(&trace)
        .arg("--behaviors")
        .arg(behaviors())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&trace).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 30);
    let last = &lines[29];
    assert_eq!(last["cycle"], 30);
    assert_eq!(last["behavior"], "go2ball");
    assert_eq!(last["lps"].as_array().unwrap().len(), 7);
    assert_eq!(last["lps"][0]["object"], "BALL");
    for k in ["rho", "theta", "anchoring", "seen", "age", "x", "y", "need"] {
        assert!(!last["lps"][0][k].is_null(), "lps field {k}");
    }
    for k in ["x", "y", "theta", "quality", "sx", "sy", "stheta"] {
        assert!(last["gs"][k].is_number(), "gs field {k}");
    }
    for k in ["vlin", "vlat", "vrot"] {
        assert!(last["setpoints"][k].is_number() && last["applied"][k].is_number());
    }
    assert!(last["errors"].as_array().unwrap().is_empty());
    assert_eq!(last["game_state"], "PLAYING");
    assert!(last["truth"]["robot"]["x"].is_number());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn realtime_runs_at_the_speed_of_the_clock() {
    let out = robot_with_behaviors(&[
        "sim",
        "--behavior",
        "lookball",
        "--seconds",
        "1",
        "--realtime",
        "--quiet",
    ]);
    assert!(out.status.success());
    let wall = json_line(&out.stdout)["wall_seconds"].as_f64().unwrap();
    assert!(wall >= 0.95, "{wall}");
}

#[test]
fn a_missing_behavior_or_directory_is_a_clear_error() {
    let out = robot_with_behaviors(&["sim", "--behavior", "nosuch", "--seconds", "1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("nosuch.lua") && err.contains("not found"),
        "{err}"
    );
    let out = robot()
        .args(["sim", "--behaviors", "/nonexistent/dir"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/dir"));
}

#[test]
fn script_errors_are_counted_and_echoed_with_file_and_line() {
    let dir = temp("errors");
    std::fs::write(
        dir.join("oops.lua"),
        "chaos.setVlin(100)\nlocal x = nil + 1\n",
    )
    .unwrap();
    let out = robot()
        .args(["sim", "--behavior", "oops", "--seconds", "2"])
        .arg("--behaviors")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(json_line(&out.stdout)["script_errors"], 20);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("oops.lua:2:"), "{err}");
    assert_eq!(
        err.matches("script error").count(),
        1,
        "the same error is echoed once: {err}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn scenario_prints_runs_successes_and_details() {
    let out = robot_with_behaviors(&["scenario", "go2ball", "--seed", "2", "--runs", "3"]);
    let r = json_line(&out.stdout);
    assert_eq!(r["runs"], 3);
    assert_eq!(r["details"].as_array().unwrap().len(), 3);
    assert_eq!(r["details"][0]["seed"], 2);
    assert_eq!(out.status.success(), r["successes"] == 3);
    let bad = robot().args(["scenario", "nope"]).output().unwrap();
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown scenario 'nope'"));
}

#[test]
fn fuzzy_eval_gives_fuzzylites_numbers_for_the_reference_controller() {
    let vectors: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzzy/testdata/fuzzy/strafe-vectors.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let c = &vectors["controllers"][0];
    let dir = temp("fll");
    let fll = dir.join("strafe.fll");
    std::fs::write(&fll, c["fll"].as_str().unwrap()).unwrap();
    for case in c["cases"].as_array().unwrap().iter().take(8) {
        let y = case["inputs"]["ballY"].as_f64().unwrap();
        let out = robot()
            .args(["fuzzy", "eval"])
            .arg(&fll)
            .arg("--input")
            .arg(format!("ballY={y}"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let got = json_line(&out.stdout)["outputs"]["strafe"].clone();
        match case["expected"]["strafe"]["fuzzylite_centroid_1000"].as_f64() {
            Some(want) => assert!(
                (got.as_f64().unwrap() - want).abs() < 1e-9,
                "ballY={y}: {got} vs {want}"
            ),
            None => assert!(got.is_null()),
        }
    }
    // Errors name the problem: a missing input, an unsupported feature with its line.
    let out = robot().args(["fuzzy", "eval"]).arg(&fll).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing --input ballY=VALUE"));
    let bad = dir.join("bad.fll");
    std::fs::write(
        &bad,
        c["fll"]
            .as_str()
            .unwrap()
            .replace("Centroid 1000", "MeanOfMaximum"),
    )
    .unwrap();
    let out = robot()
        .args(["fuzzy", "eval"])
        .arg(&bad)
        .args(["--input", "ballY=0"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.fll:14:") && err.contains("MeanOfMaximum"),
        "{err}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_trace_carries_the_activation_tree_with_rule_truths() {
    let dir = temp("hbmtrace");
    let trace = dir.join("gk.jsonl");
    let out = robot()
        .args([
            "sim",
            "--behavior",
            "goalkeeper",
            "--seconds",
            "2",
            "--quiet",
            "--trace",
        ])
        .arg(&trace)
        .arg("--behaviors")
        .arg(behaviors())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&trace).unwrap();
    let last: serde_json::Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    let tree = &last["hbm"];
    assert_eq!(tree["behavior"], "goalkeeper");
    assert_eq!(tree["activation"], 1.0);
    let children: Vec<&str> = tree["children"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["behavior"].as_str().unwrap())
        .collect();
    assert!(
        children.contains(&"gkclearb") && children.contains(&"gkscanobj"),
        "{children:?}"
    );
    let any_rule = tree["children"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["ran"] == true)
        .flat_map(|c| c["children"].as_array().unwrap())
        .flat_map(|g| g["rules"].as_array().unwrap())
        .next()
        .unwrap()
        .clone();
    assert!(
        any_rule["truth"].is_number()
            && any_rule["term"].is_string()
            && any_rule["var"].is_string()
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sim_runs_an_hfsm_project_or_its_generated_lua() {
    let dir = temp("hfsm");
    let project = Path::new(env!("CARGO_MANIFEST_DIR")).join("../projects/attacker.hfsm.json");
    let trace = dir.join("t.jsonl");
    let out = robot()
        .args(["sim", "--seconds", "6", "--quiet", "--hfsm"])
        .arg(&project)
        .arg("--trace")
        .arg(&trace)
        .arg("--behaviors")
        .arg(behaviors())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = json_line(&out.stdout);
    assert!(
        s["hfsm_path"].as_str().unwrap().starts_with("Attacker/"),
        "{s}"
    );
    assert_eq!(s["script_errors"], 0);
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(
        lines
            .iter()
            .all(|l| l["hfsm_path"].as_str().unwrap().starts_with("Attacker/"))
    );
    let tested: Vec<&serde_json::Value> = lines
        .iter()
        .flat_map(|l| l["hfsm_transitions"].as_array().unwrap())
        .collect();
    assert!(!tested.is_empty());
    assert!(
        tested
            .iter()
            .all(|t| t["name"].is_string() && t["result"].is_boolean() && t["level"].is_number())
    );
    let behaviors_run: std::collections::BTreeSet<&str> = lines
        .iter()
        .map(|l| l["behavior"].as_str().unwrap())
        .collect();
    assert!(
        behaviors_run.contains("faceball") || behaviors_run.contains("go2ball"),
        "{behaviors_run:?}"
    );

    // The generated Lua runs the same way.
    let p = runtime::hfsm::Project::load(&project).unwrap();
    let lua = dir.join("attacker.lua");
    std::fs::write(
        &lua,
        runtime::hfsm::codegen::generate(&p, "attacker.hfsm.json").unwrap(),
    )
    .unwrap();
    let out = robot_with_behaviors(&[
        "sim",
        "--seconds",
        "3",
        "--quiet",
        "--hfsm",
        lua.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        json_line(&out.stdout)["hfsm_path"]
            .as_str()
            .unwrap()
            .starts_with("Attacker/")
    );
    // A missing file is a clear error.
    let out = robot_with_behaviors(&["sim", "--hfsm", "/nonexistent/x.hfsm.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.hfsm.json"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sim_takes_its_game_state_from_the_gamecontroller_port_and_team_given() {
    use runtime::game::GameState;
    use runtime::gamecontroller::GameControlData;
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let dir = temp("gc");
    let trace = dir.join("trace.jsonl");
    let mut child = robot()
        .args(["sim", "--realtime", "--seconds", "2", "--quiet"])
        .args([
            "--gamecontroller-port",
            &port.to_string(),
            "--team",
            "9",
            "--player",
            "4",
        ])
        .arg("--trace")
        .arg(&trace)
        .arg("--behaviors")
        .arg(behaviors())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // FINISHED for team 9 with player 4 penalised; another team's packet
    // says STANDBY and must change nothing.
    let mut ours = GameControlData {
        state: GameState::Finished,
        ..GameControlData::default()
    };
    ours.teams[0].team_number = 9;
    ours.teams[0].players[3].penalty = 1;
    let mut theirs = ours;
    theirs.state = GameState::Standby;
    theirs.teams[0].team_number = 10;
    let gc = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    for _ in 0..15 {
        let _ = gc.send_to(&theirs.encode(), ("127.0.0.1", port));
        let _ = gc.send_to(&ours.encode(), ("127.0.0.1", port));
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    assert!(child.wait().unwrap().success());
    let states: Vec<String> = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["game_state"]
                .as_str()
                .unwrap()
                .to_owned()
        })
        .collect();
    assert!(states.iter().any(|s| s == "PENALIZED"), "{states:?}");
    assert!(
        !states.iter().any(|s| s == "STANDBY"),
        "another team's packet was taken"
    );
    std::fs::remove_dir_all(dir).unwrap();
    // A player number out of range is refused by name.
    let out = robot_with_behaviors(&["sim", "--player", "0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--player"));
}

/// The last `n` records of a trace being written (fewer while it is
/// short; a line being written is skipped).
fn last_records(trace: &Path, n: usize) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(trace).unwrap_or_default();
    let records: Vec<serde_json::Value> = text
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect();
    records[records.len().saturating_sub(n)..].to_vec()
}

/// Two `robot sim` processes of one team talk over UDP: each hears the
/// other, they agree on one attacker, and a taken team port is refused by
/// number. Real time between two processes: the test waits for the
/// agreement however long a busy machine takes to reach it (not a fixed
/// number of seconds), then stops both.
#[test]
fn two_sim_processes_play_as_a_team_over_udp() {
    let free = || {
        std::net::UdpSocket::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port()
    };
    let (pa, pb) = (free(), free());
    let dir = temp("team-udp");
    let (ta, tb) = (dir.join("a.jsonl"), dir.join("b.jsonl"));
    // Player 2 walks to its ball, player 3 stands: 2 gets nearer, and
    // both must know it.
    let start = |player: &str, port: u16, mate: u16, behavior: &str, trace: &Path| {
        robot()
            .args(["sim", "--realtime", "--seconds", "600", "--quiet"])
            .args(["--behavior", behavior])
            .args(["--no-gamecontroller", "--team", "7", "--player", player])
            .args(["--team-port", &port.to_string()])
            .args(["--mate", &format!("127.0.0.1:{mate}")])
            .arg("--trace")
            .arg(trace)
            .arg("--behaviors")
            .arg(behaviors())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let a = start("2", pa, pb, "go2ball", &ta);
    let b = start("3", pb, pa, "stand", &tb);
    let heard =
        |r: &serde_json::Value| r["team"]["mates"].as_array().is_some_and(|m| !m.is_empty());
    // Agreed for 3 s of cycles on end (a few team messages each way).
    let agreed_for = 30;
    let agree = |ra: &[serde_json::Value], rb: &[serde_json::Value]| {
        ra.len() == agreed_for
            && rb.len() == agreed_for
            && ra.iter().all(|r| r["role"] == "attacker" && heard(r))
            && rb.iter().all(|r| r["role"] == "defender" && heard(r))
    };
    let until = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let mut agreed = false;
    while !agreed && std::time::Instant::now() < until {
        std::thread::sleep(std::time::Duration::from_millis(100));
        agreed = agree(
            &last_records(&ta, agreed_for),
            &last_records(&tb, agreed_for),
        );
    }
    for c in [&a, &b] {
        let _ = robot_kill(c.id(), "-TERM");
    }
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(
        agreed,
        "no agreement within 2 minutes: {:?} / {:?}",
        last_records(&ta, 1)
            .first()
            .map(|r| (&r["role"], &r["team"])),
        last_records(&tb, 1)
            .first()
            .map(|r| (&r["role"], &r["team"]))
    );
    let mut roles = Vec::new();
    for (out, mate) in [(&a, 3), (&b, 2)] {
        // Stopped by the signal: 130, with the summary written.
        assert_eq!(
            out.status.code(),
            Some(130),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let t = json_line(&out.stdout)["team"].clone();
        assert!(t["sent"].as_u64().unwrap() >= 5, "{t}");
        assert!(t["received"].as_u64().unwrap() >= 5, "{t}");
        assert_eq!(t["mates"], serde_json::json!([mate]), "{t}");
        roles.push(t["role"].as_str().unwrap().to_owned());
    }
    assert_eq!(roles, ["attacker", "defender"]);
    std::fs::remove_dir_all(&dir).unwrap();
    // A team port in use: the robot says which and how to change it.
    let taken = std::net::UdpSocket::bind("0.0.0.0:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let out = robot_with_behaviors(&["sim", "--seconds", "1", "--quiet", "--team-port", &port]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&port) && err.contains("--team-port"), "{err}");
    // Without any team flag there is no team in the summary.
    let out = robot_with_behaviors(&["sim", "--seconds", "1", "--quiet", "--no-gamecontroller"]);
    assert!(json_line(&out.stdout).get("team").is_none());
}

/// A behaviors directory with the shipped files and one hostile behavior.
fn hostile_dir(name: &str, script: &str) -> PathBuf {
    let dir = temp(name);
    for e in std::fs::read_dir(behaviors()).unwrap().flatten() {
        std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
    }
    std::fs::write(dir.join("hostile.lua"), script).unwrap();
    dir
}

#[test]
fn a_hostile_script_in_real_time_leaves_the_robot_cycling_at_its_period() {
    // Catastrophic backtracking from the second cycle on: C code the count
    // hook never sees.
    let dir = hostile_dir(
        "hostile-rt",
        "if chaos.getBehaviorInfo().timer >= 100 then local r = string.find(('a'):rep(3000), '.-.-.-.-.-b') end\nchaos.setVlin(100)\n",
    );
    let trace = dir.join("trace.jsonl");
    let trace_arg = trace.display().to_string();
    let out = sim_hostile(
        &dir,
        &[
            "--realtime",
            "--seconds",
            "2",
            "--trace",
            &trace_arg,
            "--no-gamecontroller",
        ],
    );
    assert_ok(&out);
    let s = json_line(&out.stdout);
    assert_eq!(s["cycles"], 20, "10 Hz for 2 s");
    assert!(s["wall_seconds"].as_f64().unwrap() < 2.5, "{s}");
    assert!(s["script_errors"].as_u64().unwrap() >= 3);
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for l in &lines {
        let us = l["cycle_us"].as_u64().unwrap();
        assert!(us <= 200_000, "a cycle took {us} µs");
        if !l["errors"].as_array().unwrap().is_empty() {
            assert_eq!(l["applied"]["vlin"].as_f64().unwrap(), 0.0, "stopped");
        }
    }
    // Named, and after three offences disabled with the fallback in place.
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("hostile.lua:1"), "{stderr}");
    assert_eq!(lines.last().unwrap()["behavior"], "stand");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Attacks on work the count hook cannot see, run by `robot sim` in
/// simulated time: stopped by the budgets alone, so two runs print the
/// same summary (wall-clock fields aside), it says it is reproducible, and
/// the robot ends on its fallback.
#[test]
fn hostile_scripts_in_simulated_time_are_stopped_by_the_budget_alike_every_run() {
    let attacks = [
        r#"local z = ("\0"):rep(1024):rep(1024) local t = {} for i = 1, 64 do t[i] = z end table.sort(t)"#,
        "local n = 0 local p = setmetatable({}, { __len = function() n = n + 1 if n == 1 then return 1 end return (1 << 31) - 2 end, __index = rawlen, __newindex = rawset }) table.insert(p, 1, 'x') table.insert(p, 1, 'y')",
        r#"local a = ("\0"):rep(1 << 22) for i = 1, 1e6 do local c = a < a .. "" end"#,
        r#"local c = {} for i = 1, 30000 do c[i] = "::l" .. i .. ":: goto l" .. i end local f = load(table.concat(c, " "))"#,
    ];
    for (k, attack) in attacks.iter().enumerate() {
        let dir = hostile_dir(
            &format!("hostile-sim-{k}"),
            &format!(
                "if chaos.getBehaviorInfo().timer >= 100 then {attack} end\nchaos.setVlin(100)\n"
            ),
        );
        let run = || {
            let out = sim_hostile(&dir, &["--seconds", "3", "--quiet", "--no-gamecontroller"]);
            assert_ok(&out);
            let mut s = json_line(&out.stdout);
            let m = s.as_object_mut().unwrap();
            m.retain(|key, _| !key.starts_with("wall_") && key != "cycle_us");
            s
        };
        let first = run();
        assert_eq!(first, run(), "attack {k}");
        assert_eq!(first["reproducible"], true, "attack {k}: {first}");
        assert!(first["script_errors"].as_u64().unwrap() >= 3, "attack {k}");
        assert_eq!(first["cycles"], 30, "attack {k}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// `robot sim` of the behavior `hostile` in `dir` with more arguments.
fn sim_hostile(dir: &Path, args: &[&str]) -> std::process::Output {
    robot()
        .args(["sim", "--behavior", "hostile", "--behaviors"])
        .arg(dir)
        .args(args)
        .output()
        .unwrap()
}

fn assert_ok(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A second of `hostile` in `dir` with the limits file `limits`.
fn sim_with_limits(dir: &Path, limits: &Path) -> std::process::Output {
    let limits = limits.display().to_string();
    sim_hostile(dir, &["--seconds", "1", "--quiet", "--lua-limits", &limits])
}

#[test]
fn lua_limits_come_from_a_file_and_a_bad_one_is_refused_by_name() {
    let dir = hostile_dir(
        "limits",
        "local s = 0 for i = 1, 5e5 do s = s + i end\nchaos.setVlin(10)\n",
    );
    let limits = dir.join("limits.json");
    std::fs::write(&limits, r#"{"instructions_per_cycle": 100000}"#).unwrap();
    let out = sim_with_limits(&dir, &limits);
    assert_ok(&out);
    assert!(
        json_line(&out.stdout)["script_errors"].as_u64().unwrap() >= 3,
        "the tight budget applies"
    );
    std::fs::write(&limits, r#"{"instructions_per_cycle": 0}"#).unwrap();
    let out = sim_with_limits(&dir, &limits);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("limits.json") && err.contains("instructions_per_cycle"),
        "{err}"
    );
    std::fs::write(&limits, r#"{"instructions_per_cyle": 5}"#).unwrap();
    let out = sim_with_limits(&dir, &limits);
    assert!(
        !out.status.success(),
        "an unknown field is a typo, not a default"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_robot_whose_script_hangs_with_its_summary() {
    let dir = hostile_dir("sigint", "while true do end");
    let child = robot()
        .args([
            "sim",
            "--behavior",
            "hostile",
            "--realtime",
            "--seconds",
            "600",
        ])
        .arg("--behaviors")
        .arg(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let sent = std::time::Instant::now();
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let took = sent.elapsed();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        took < std::time::Duration::from_secs(3),
        "stopped after {took:?}"
    );
    let summary = json_line(&out.stdout);
    let cycles = summary["cycles"].as_u64().unwrap();
    assert!(
        (10..=30).contains(&cycles),
        "{cycles} cycles in about 1.5 s"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted: finishing"));
    let _ = std::fs::remove_dir_all(dir);
}
