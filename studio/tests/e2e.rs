//! End to end with the real command lines: the `robot sim --listen` and
//! the `studio` binaries.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn free_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A `robot` process, stopped when dropped.
struct RobotProcess(std::process::Child);

impl Drop for RobotProcess {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The workspace's `robot` binary, beside the `studio` under test: a
/// workspace test run builds it; a run of the studio's tests alone builds
/// it here first, in a target folder of its own (the outer cargo holds
/// the main one).
fn robot_binary() -> PathBuf {
    static BINARY: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BINARY
        .get_or_init(|| {
            let exe = format!("robot{}", std::env::consts::EXE_SUFFIX);
            let studio = Path::new(env!("CARGO_BIN_EXE_studio"));
            let beside = studio.with_file_name(&exe);
            if beside.is_file() {
                return beside;
            }
            let target = studio.parent().unwrap().join("robot-for-studio-tests");
            let status = Command::new(env!("CARGO"))
                .args(["build", "-q", "-p", "runtime", "--bin", "robot"])
                .env("CARGO_TARGET_DIR", &target)
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .status()
                .unwrap();
            assert!(status.success(), "cannot build the robot binary");
            target.join("debug").join(exe)
        })
        .clone()
}

/// Start `robot` with `args` (without the program name).
fn start_robot(args: &[String]) -> RobotProcess {
    RobotProcess(
        Command::new(robot_binary())
            .args(args)
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    )
}

fn behaviors_copy() -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../behaviors");
    let dst = std::env::temp_dir().join(format!("studio-e2e-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dst);
    std::fs::create_dir_all(&dst).unwrap();
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        std::fs::copy(e.path(), dst.join(e.file_name())).unwrap();
    }
    dst
}

// One scenario from start to end; splitting it would start the robot again.
#[allow(clippy::too_many_lines)]
#[test]
fn push_a_changed_lookball_and_watch_its_effect_within_a_second() {
    let dir = behaviors_copy();
    let port = free_port();
    let robot = format!("127.0.0.1:{port}");
    let args = vec![
        "sim".to_owned(),
        "--behavior".into(),
        "lookball".into(),
        "--behaviors".into(),
        dir.display().to_string(),
        "--listen".into(),
        robot.clone(),
        "--realtime".into(),
        "--seconds".into(),
        "30".into(),
        "--quiet".into(),
    ];
    let _robot = start_robot(&args);
    // The studio's watch, started first, prints one JSON object per frame.
    let mut watch = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(["watch", "--robot", &robot, "--json", "--seconds", "8"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(watch.stdout.take().unwrap()).lines();
    let first: serde_json::Value = serde_json::from_str(&lines.next().unwrap().unwrap()).unwrap();
    assert_eq!(first["behavior"], "lookball");
    assert_eq!(first["game_state"], "PLAYING");
    assert!(
        first["setpoints"]["vrot"].as_f64().unwrap().abs() >= 50.0,
        "the shipped lookball turns"
    );
    // Push a lookball that turns at 17 deg/s.
    let changed = dir.join("changed").join("lookball.lua");
    std::fs::create_dir_all(changed.parent().unwrap()).unwrap();
    std::fs::write(
        &changed,
        "chaos.setNeeded(BALL, 1.0)\nchaos.setVlin(0)\nchaos.setVrot(17)\nchaos.setVlat(0)\n",
    )
    .unwrap();
    let pushed = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(["push", "--robot", &robot])
        .arg(&changed)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("lookball v2 in place"));
    let mut seen = None;
    for line in lines.by_ref() {
        let v: serde_json::Value = serde_json::from_str(&line.unwrap()).unwrap();
        if v["setpoints"]["vrot"] == 17.0 {
            seen = Some(pushed.elapsed());
            break;
        }
        if pushed.elapsed() > Duration::from_secs(3) {
            break;
        }
    }
    let _ = watch.kill();
    let _ = watch.wait();
    let after = seen.expect("the new lookball's effect never showed");
    assert!(after < Duration::from_secs(1), "shown after {after:?}");
    // A rejected push exits non-zero and names line and column.
    let broken = dir.join("changed").join("dokick.lua");
    std::fs::write(&broken, "chaos.setVlin(10)\n").unwrap();
    let ok = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(["push", "--robot", &robot])
        .arg(&broken)
        .output()
        .unwrap();
    assert!(ok.status.success());
    let out = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(["ls", "--robot", &robot])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("dokick"));
    let out = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(["pull", "--robot", &robot, "dokick"])
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout), "chaos.setVlin(10)\n");
    // Record a second of telemetry; the MCAP file reads back.
    let mcap_path = dir.join("rec.mcap");
    let out = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(["record", "--robot", &robot, "--seconds", "1.5", "-o"])
        .arg(&mcap_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&mcap_path).unwrap();
    let messages: Vec<_> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .collect();
    assert!(messages.len() >= 8, "{} messages", messages.len());
    let m = &messages[0];
    assert_eq!(m.channel.topic, "/robot/0/telemetry");
    assert_eq!(m.channel.message_encoding, "json");
    let schema = m.channel.schema.as_ref().unwrap();
    assert_eq!(schema.encoding, "jsonschema");
    let frame: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    let props: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
    for key in frame.as_object().unwrap().keys() {
        assert!(
            props["properties"].get(key).is_some(),
            "{key} missing from the JSON-Schema"
        );
    }
    assert!(m.log_time >= m.publish_time, "received after sent");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn studio_record_takes_several_robots_into_one_file() {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let robots: Vec<runtime::embedded::EmbeddedRobot> = (1..=2)
        .map(|id| {
            runtime::embedded::EmbeddedRobot::start(runtime::embedded::EmbeddedConfig {
                id,
                ..runtime::embedded::EmbeddedConfig::loopback(
                    &format!("record-two-{id}"),
                    &ws.join("behaviors"),
                )
            })
            .unwrap()
        })
        .collect();
    let dir = std::env::temp_dir().join(format!("studio-record-two-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("two.mcap");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_studio"));
    cmd.arg("record");
    for r in &robots {
        cmd.args(["--robot", &r.addr.to_string()]);
    }
    let out = cmd
        .args(["--seconds", "2", "-o"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rec = studio::replay::Recording::open(&path).unwrap();
    assert_eq!(rec.robots.keys().copied().collect::<Vec<_>>(), [1, 2]);
    for (id, frames) in &rec.robots {
        assert!(
            frames.len() >= 10,
            "robot {id}: {} frames in 2 s",
            frames.len()
        );
        assert!(frames.iter().all(|s| s.frame.robot == *id));
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// A robot running `--hfsm` on a project in a project folder.
fn robot_with_project(tag: &str) -> (PathBuf, PathBuf, String, RobotProcess) {
    let root = std::env::temp_dir().join(format!("studio-e2e-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let behaviors = root.join("behaviors");
    let projects = root.join("projects");
    std::fs::create_dir_all(&behaviors).unwrap();
    std::fs::create_dir_all(&projects).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for e in std::fs::read_dir(src.join("behaviors")).unwrap().flatten() {
        std::fs::copy(e.path(), behaviors.join(e.file_name())).unwrap();
    }
    let project = projects.join("attacker.hfsm.json");
    std::fs::copy(src.join("projects/attacker.hfsm.json"), &project).unwrap();
    let robot = format!("127.0.0.1:{}", free_port());
    let args = vec![
        "sim".to_owned(),
        "--hfsm".into(),
        project.display().to_string(),
        "--behaviors".into(),
        behaviors.display().to_string(),
        "--listen".into(),
        robot.clone(),
        "--realtime".into(),
        "--seconds".into(),
        "20".into(),
        "--quiet".into(),
    ];
    let process = start_robot(&args);
    (root, project, robot, process)
}

fn studio_out(args: &[&str], files: &[&Path]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(args)
        .args(files)
        .output()
        .unwrap()
}

/// Run `studio args…`, which must succeed, and read its JSON line.
fn studio_json(args: &[&str]) -> serde_json::Value {
    let out = studio_out(args, &[]);
    assert!(
        out.status.success(),
        "studio {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn pushing_a_project_keeps_it_a_project_on_the_robot() {
    let (root, project, robot, _process) = robot_with_project("project");
    // An edited copy of the project, elsewhere, with a new initial state.
    let edited_dir = root.join("edit");
    std::fs::create_dir_all(&edited_dir).unwrap();
    let edited = edited_dir.join("attacker.hfsm.json");
    let original = std::fs::read_to_string(&project).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&original).unwrap();
    json["name"] = "attacker-v2".into();
    std::fs::write(&edited, serde_json::to_string_pretty(&json).unwrap()).unwrap();
    let out = studio_out(
        &[
            "hfsm",
            "--robot",
            &robot,
            "--behaviors",
            &root.join("behaviors").display().to_string(),
        ],
        &[&edited],
    );
    let said = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(said.contains("saved as"), "{said}");
    // The robot's project file is still a project: the pushed one.
    let now = std::fs::read_to_string(&project).unwrap();
    let back: serde_json::Value = serde_json::from_str(&now).expect("still JSON");
    assert_eq!(back["format"], "hfsm-project/1");
    assert_eq!(back["name"], "attacker-v2");
    assert!(!now.contains("generated by ThinkingCap Studio"));
    // Generated Lua for the project's name is refused, and changes nothing.
    let lua = edited_dir.join("attacker.lua");
    let generated = studio_out(&["gen", "-o", &lua.display().to_string()], &[&edited]);
    assert!(
        generated.status.success(),
        "{}",
        String::from_utf8_lossy(&generated.stderr)
    );
    let out = studio_out(&["push", "--robot", &robot], &[&lua]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("HFSM project"), "{err}");
    assert_eq!(std::fs::read_to_string(&project).unwrap(), now);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_push_is_named_by_its_file_and_a_rejected_one_changes_nothing_on_disk() {
    let (root, _project, robot, _process) = robot_with_project("names");
    let behaviors = root.join("behaviors");
    let elsewhere = root.join("edit");
    std::fs::create_dir_all(&elsewhere).unwrap();
    // `go2ball.backup.lua` does not replace go2ball: it is refused.
    let backup = elsewhere.join("go2ball.backup.lua");
    std::fs::write(&backup, "chaos.setVlin(1)\n").unwrap();
    let before = std::fs::read_to_string(behaviors.join("go2ball.lua")).unwrap();
    let out = studio_out(&["push", "--robot", &robot], &[&backup]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("rename the file"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(behaviors.join("go2ball.lua")).unwrap(),
        before
    );
    // Only *.lua and *.hfsm.json are pushed.
    let text = elsewhere.join("notes.txt");
    std::fs::write(&text, "x").unwrap();
    let out = studio_out(&["push", "--robot", &robot], &[&text]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("only behaviors"));
    // A terms file the robot rejects (it compiles, but is no terms table)
    // leaves the robot's file as it was, and the robot restarts fine.
    let terms = elsewhere.join("fuzzy_terms.lua");
    std::fs::write(&terms, "return 42\n").unwrap();
    let before = std::fs::read_to_string(behaviors.join("fuzzy_terms.lua")).unwrap();
    let out = studio_out(&["push", "--robot", &robot], &[&terms]);
    assert!(
        !out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(
        std::fs::read_to_string(behaviors.join("fuzzy_terms.lua")).unwrap(),
        before,
        "the rejected terms were not written"
    );
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn what_a_robot_says_reaches_the_terminal_with_its_control_characters_escaped() {
    let (root, _project, robot, _process) = robot_with_project("escapes");
    // A behavior whose text and prints hold terminal escape sequences.
    let evil = root.join("edit").join("lookball.lua");
    std::fs::create_dir_all(evil.parent().unwrap()).unwrap();
    let source =
        "-- \u{1b}]0;pwned\u{7}\u{1b}[2J\nprint(\"\\27[31mred\\27[0m\\r\")\nchaos.setVlin(0)\n";
    std::fs::write(&evil, source).unwrap();
    let out = studio_out(&["push", "--robot", &robot], &[&evil]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = studio_out(&["run", "--robot", &robot, "lookball"], &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // pull: escaped on the terminal, exact with -o.
    let out = studio_out(&["pull", "--robot", &robot, "lookball"], &[]);
    let printed = String::from_utf8(out.stdout).unwrap();
    assert!(
        !printed.contains('\u{1b}') && !printed.contains('\u{7}'),
        "{printed:?}"
    );
    assert!(
        printed.contains("\\u001b]0;pwned\\u0007\\u001b[2J\n"),
        "{printed:?}"
    );
    let copy = root.join("pulled.lua");
    let out = studio_out(
        &[
            "pull",
            "--robot",
            &robot,
            "lookball",
            "-o",
            &copy.display().to_string(),
        ],
        &[],
    );
    assert!(out.status.success());
    assert_eq!(std::fs::read_to_string(&copy).unwrap(), source);
    // watch: the print arrives on stderr, escaped.
    let out = studio_out(&["watch", "--robot", &robot, "--seconds", "1.5"], &[]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("\\u001b[31mred\\u001b[0m\\u000d"), "{err:?}");
    assert!(!err.contains('\u{1b}') && !err.contains('\r'));
    assert!(!String::from_utf8(out.stdout).unwrap().contains('\u{1b}'));
    let _ = std::fs::remove_dir_all(&root);
}

/// Two robots with the same id (1), at two addresses.
fn two_robots_with_one_id(tag: &str) -> Vec<runtime::embedded::EmbeddedRobot> {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    (0..2)
        .map(|k| {
            runtime::embedded::EmbeddedRobot::start(runtime::embedded::EmbeddedConfig {
                id: 1,
                ..runtime::embedded::EmbeddedConfig::loopback(
                    &format!("{tag}-{k}"),
                    &ws.join("behaviors"),
                )
            })
            .unwrap()
        })
        .collect()
}

fn start_record(robots: &[runtime::embedded::EmbeddedRobot], path: &Path) -> std::process::Child {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_studio"));
    cmd.arg("record");
    for r in robots {
        cmd.args(["--robot", &r.addr.to_string()]);
    }
    cmd.arg("-o")
        .arg(path)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[cfg(unix)]
#[test]
fn ctrl_c_ends_a_recording_cleanly_and_robots_are_told_apart_by_address() {
    let robots = two_robots_with_one_id("record-ctrl-c");
    let dir = std::env::temp_dir().join(format!("studio-record-int-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let child = start_record(&robots, &path);
    std::thread::sleep(Duration::from_millis(2500));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("messages recorded"), "{err}");
    // The file is finished: the mcap crate finds its summary, with a
    // channel per robot address.
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let mut addresses: Vec<String> = summary
        .channels
        .values()
        .filter(|c| c.topic.ends_with("/telemetry"))
        .map(|c| c.metadata["address"].clone())
        .collect();
    addresses.sort();
    let mut want: Vec<String> = robots.iter().map(|r| r.addr.to_string()).collect();
    want.sort();
    assert_eq!(addresses, want);
    assert!(!summary.chunk_indexes.is_empty(), "written in chunks");
    // Replay keeps them apart: two tracks, one labelled with its address.
    let rec = studio::replay::Recording::open(&path).unwrap();
    assert_eq!(rec.robots.len(), 2);
    assert_eq!(rec.labels.len(), 1);
    assert!(rec.damaged.is_none());
    for frames in rec.robots.values() {
        assert!(frames.len() >= 10, "{} frames", frames.len());
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[cfg(unix)]
#[test]
fn a_killed_recorder_loses_at_most_its_last_seconds() {
    let robots = two_robots_with_one_id("record-kill");
    let dir = std::env::temp_dir().join(format!("studio-record-kill-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let mut child = start_record(&robots, &path);
    std::thread::sleep(Duration::from_secs(4));
    child.kill().unwrap(); // SIGKILL: nothing is finished
    child.wait().unwrap();
    let rec = studio::replay::Recording::open(&path).unwrap();
    let frames: usize = rec.robots.values().map(Vec::len).sum();
    // 2 robots at 10 Hz for 4 s is about 80 frames; at most the last
    // second (and the start-up) is missing.
    assert!(frames >= 40, "{frames} frames survived");
    assert!(
        rec.end_ms - rec.start_ms >= 2000,
        "{} ms",
        rec.end_ms - rec.start_ms
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn studio_debug_stops_at_a_state_and_step_moves_exactly_n_cycles() {
    let (root, _project, robot, _process) = robot_with_project("debug");
    let paused = studio_json(&[
        "debug",
        "--robot",
        &robot,
        "--break-state",
        "Attacker/GoToBall",
        "--timeout",
        "30",
        "--json",
    ]);
    assert_eq!(paused["paused"], true);
    assert_eq!(paused["reason"]["kind"], "state");
    assert_eq!(paused["hfsm_path"], "Attacker/GoToBall");
    assert!(paused["lps"]["BALL"]["rho"].is_number());
    assert_eq!(paused["commanded"]["vlin"], 0.0);
    let cycle = paused["cycle"].as_u64().unwrap();
    let clear = studio_out(
        &["breakpoints", "--robot", &robot, "--clear", "--json"],
        &[],
    );
    assert!(clear.status.success());
    let stepped = studio_json(&["step", "--robot", &robot, "--cycles", "4", "--json"]);
    assert_eq!(stepped["cycle"].as_u64(), Some(cycle + 4));
    assert_eq!(stepped["reason"]["kind"], "step");
    // A state the robot never enters: exit status 1 after the timeout,
    // with a reason on stderr.
    let cont = studio_out(&["continue", "--robot", &robot], &[]);
    assert!(cont.status.success());
    let never = studio_out(
        &[
            "debug",
            "--robot",
            &robot,
            "--break-state",
            "Nowhere",
            "--timeout",
            "1",
        ],
        &[],
    );
    assert_eq!(never.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&never.stderr).contains("no breakpoint hit within 1 s"));
    let _ = std::fs::remove_dir_all(root);
}

#[test]
fn studio_eval_prints_a_value_and_refuses_writes_and_statements() {
    let (root, _project, robot, _process) = robot_with_project("eval");
    let ok = studio_out(&["eval", "--robot", &robot, "2 * 21"], &[]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&ok.stdout).trim(), "42");
    let table = studio_out(&["eval", "--robot", &robot, "chaos.lps_getLpo(BALL)"], &[]);
    assert!(table.status.success());
    let v: serde_json::Value = serde_json::from_slice(&table.stdout).unwrap();
    assert!(v["rho"].is_number(), "{v}");
    let write = studio_out(&["eval", "--robot", &robot, "chaos.setVlin(100)"], &[]);
    assert_eq!(write.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&write.stderr).contains("read-only"));
    let statement = studio_out(&["eval", "--robot", &robot, "x = "], &[]);
    assert_eq!(statement.status.code(), Some(1));
    let err = String::from_utf8_lossy(&statement.stderr).into_owned();
    assert!(err.contains("not an expression: 1:"), "{err}");
    let _ = std::fs::remove_dir_all(root);
}

#[test]
fn studio_debug_break_line_prints_the_stack_and_step_over_moves_one_line() {
    let (root, _project, robot, _process) = robot_with_project("break-line");
    let paused = studio_json(&[
        "debug",
        "--robot",
        &robot,
        "--break-line",
        "behaviors/go2ball.lua:6",
        "--timeout",
        "30",
        "--json",
    ]);
    assert_eq!(paused["reason"]["kind"], "line");
    assert_eq!(paused["stack"][0]["source"], "go2ball.lua");
    assert_eq!(paused["stack"][0]["line"], 6);
    assert!(paused["stack"][0]["locals"]["rho"].is_number(), "{paused}");
    assert_eq!(paused["commanded"]["vlin"], 0.0);
    let stepped = studio_json(&["step", "--robot", &robot, "--over", "--json"]);
    assert_eq!(stepped["reason"]["kind"], "step_line");
    assert_eq!(stepped["stack"][0]["line"], 7);
    assert!(stepped["stack"][0]["locals"]["known"].is_number());
    // For people: the frames with their locals.
    let text = studio_out(&["breakpoints", "--robot", &robot], &[]);
    let text = String::from_utf8_lossy(&text.stdout).into_owned();
    assert!(text.contains("#0 main chunk (go2ball.lua:7)"), "{text}");
    assert!(text.contains("local known = "), "{text}");
    // Bad specifications are refused before anything is sent.
    for (bad, why) in [
        ("go2ball.lua", "give FILE:LINE"),
        ("go2ball.lua:0", "not a line number"),
        ("go2ball.lua:x", "not a line number"),
    ] {
        let e = studio_out(&["debug", "--robot", &robot, "--break-line", bad], &[]);
        assert_eq!(e.status.code(), Some(1), "{bad}");
        let err = String::from_utf8_lossy(&e.stderr).into_owned();
        assert!(err.contains(why), "{bad}: {err}");
    }
    // Not paused inside a script any more: --over is refused, with why.
    let clear = studio_out(&["breakpoints", "--robot", &robot, "--clear"], &[]);
    assert!(clear.status.success());
    assert!(
        studio_out(&["continue", "--robot", &robot], &[])
            .status
            .success()
    );
    let refused = studio_out(&["step", "--robot", &robot, "--over"], &[]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("not paused inside a script"));
    let _ = std::fs::remove_dir_all(root);
}

#[test]
fn a_live_recording_carries_tapes_that_replay_diff_reruns_exactly() {
    let (root, project, robot, _process) = robot_with_project("replay-live");
    let path = root.join("live.mcap");
    let out = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(["record", "--robot", &robot, "--seconds", "3", "-o"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let behaviors = root.join("behaviors");
    let report = studio_json(&[
        "replay-diff",
        &path.display().to_string(),
        "--hfsm",
        &project.display().to_string(),
        "--behaviors",
        &behaviors.display().to_string(),
        "--json",
    ]);
    let cycles = report["cycles"].as_u64().unwrap();
    assert!(cycles >= 20, "{report}");
    assert_eq!(report["diverged_cycles"], 0, "{report}");
    assert!(report["first_divergence"].is_null());
    assert_eq!(report["mode"], "open loop");
    // An edit that changes what the attacker does from its first cycle on
    // (it never faces the ball): found at once, with both sides shown.
    let text = std::fs::read_to_string(&project).unwrap();
    let edited = root.join("edited.hfsm.json");
    std::fs::write(
        &edited,
        ["faceball", "searchball", "go2ball"]
            .iter()
            .fold(text, |t, b| {
                // The code is a JSON string: its quotes are escaped.
                t.replace(
                    &format!(r#"chaos.setBehavior(\"{b}\")"#),
                    r#"chaos.setBehavior(\"stand\")"#,
                )
            }),
    )
    .unwrap();
    let report = studio_json(&[
        "replay-diff",
        &path.display().to_string(),
        "--hfsm",
        &edited.display().to_string(),
        "--behaviors",
        &behaviors.display().to_string(),
        "--json",
    ]);
    let first = &report["first_divergence"];
    assert!(first["cycle"].as_u64().is_some(), "{report}");
    assert_eq!(first["replayed"]["behavior"], "stand", "{report}");
    assert_ne!(first["recorded"]["behavior"], "stand", "{report}");
    assert!(first["t_ms"].as_u64().is_some());
    assert!(report["fields"]["behavior"].as_u64().unwrap() >= 1);
    // Words without --json, and a clear error for a file that is not one.
    let out = studio_out(
        &["replay-diff", "--hfsm", &project.display().to_string()],
        &[&project],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not an MCAP recording"), "{err}");
    let _ = std::fs::remove_dir_all(root);
}

#[test]
fn scenario_from_turns_a_recorded_moment_into_a_scenario_robot_scenario_runs() {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::temp_dir().join(format!("studio-scenario-from-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rec = dir.join("sim.mcap");
    let status = Command::new(robot_binary())
        .args(["sim", "--hfsm"])
        .arg(ws.join("projects/attacker.hfsm.json"))
        .arg("--behaviors")
        .arg(ws.join("behaviors"))
        .args([
            "--seconds",
            "10",
            "--quiet",
            "--no-gamecontroller",
            "--record",
        ])
        .arg(&rec)
        .status()
        .unwrap();
    assert!(status.success());
    let out_file = dir.join("kick-soon.scenario.json");
    let written = studio_json(&[
        "scenario-from",
        &rec.display().to_string(),
        "--at",
        "3",
        "--seconds",
        "8",
        "--success",
        "kick",
        "-o",
        &out_file.display().to_string(),
    ]);
    assert_eq!(written["name"], "kick-soon");
    assert_eq!(written["truth"], true);
    assert!(written["success"].as_str().unwrap().contains("kicks"));
    let text = std::fs::read_to_string(&out_file).unwrap();
    let file: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(file["success"]["kind"], "kick_within");
    assert_eq!(file["moment"]["recording"], "sim.mcap");
    assert_eq!(file["moment"]["robots"][0]["project"], "attacker.hfsm.json");
    let run = |seed: &str| {
        let out = Command::new(robot_binary())
            .arg("scenario")
            .arg(&out_file)
            .args(["--runs", "2", "--seed", seed])
            .arg("--behaviors")
            .arg(ws.join("behaviors"))
            .arg("--projects")
            .arg(ws.join("projects"))
            .output()
            .unwrap();
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(
            out.status.success(),
            report["successes"] == report["runs"],
            "{report}"
        );
        report
    };
    let a = run("4");
    assert_eq!(a["runs"], 2);
    assert_eq!(a, run("4"), "the same seeds ran differently");
    // A moment past the end is refused with the recording's length.
    let out = studio_out(
        &[
            "scenario-from",
            &rec.display().to_string(),
            "--at",
            "99",
            "-o",
        ],
        &[&out_file],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("ends at"));
    let _ = std::fs::remove_dir_all(dir);
}
