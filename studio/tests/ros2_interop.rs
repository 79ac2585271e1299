//! The ROS 2 body against an independent implementation: a small robot
//! written in Python with Eclipse Cyclone DDS (`tests/ros2/fake_robot.py`)
//! and the ROS 2 message definitions walks on the Twist commands of
//! `robot ros2`, which sees it through its odometry and detections; the
//! studio's command line pushes, runs, stops and debugs it on the way.
//!
//! DDS announces itself by multicast on every interface, and the tests
//! talk to nothing but loopback: the test runs itself again inside a
//! private network namespace that holds only `lo` (`unshare --net`, as
//! root or with a user namespace), and refuses to run anywhere else. Both
//! participants are configured for loopback as well.
//!
//! Needs `unshare` and `ip` (util-linux, iproute2) and Python's
//! `cyclonedds` (`.ci/run` installs it; `pip install cyclonedds`). Without
//! them the test says what is missing and passes, unless
//! `TCS_REQUIRE_ROS2_INTEROP=1` (set by `.ci/run`) makes that a failure.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde_json::Value;

/// Set in the run inside the namespace.
const INSIDE: &str = "TCS_ROS2_NETNS";
/// The robot process: the test binary again, running `robot_process`.
const ROBOT_ARGS: &str = "TCS_ROS2_ROBOT_ARGS";
const TEST: &str = "a_cyclone_dds_robot_is_driven_pushed_stopped_and_debugged_over_ros2";
const NAMESPACE: &str = "/tc";
const DOMAIN: &str = "7";
/// Cyclone DDS on the loopback interface only, multicast on it.
const CYCLONE_LOOPBACK: &str = r#"<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces><AllowMulticast>true</AllowMulticast></General></Domain></CycloneDDS>"#;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace")
        .to_path_buf()
}

#[test]
fn a_cyclone_dds_robot_is_driven_pushed_stopped_and_debugged_over_ros2() {
    if std::env::var_os(INSIDE).is_some() {
        inside();
        return;
    }
    let required = std::env::var("TCS_REQUIRE_ROS2_INTEROP").is_ok_and(|v| v == "1");
    if let Some(missing) = missing_tools() {
        assert!(
            !required,
            "the ROS 2 interop test cannot run: {missing} (TCS_REQUIRE_ROS2_INTEROP=1)"
        );
        eprintln!("SKIPPED the ROS 2 interop test: {missing}; .ci/run installs what it needs");
        return;
    }
    let exe = std::env::current_exe().expect("test binary");
    let setup = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$0\" --exact \"$1\" --nocapture --test-threads 1";
    let mut cmd = Command::new("unshare");
    if !is_root() {
        cmd.arg("--map-root-user");
    }
    let status = cmd
        .args(["--net", "--", "sh", "-c", setup])
        .arg(&exe)
        .arg(TEST)
        .env(INSIDE, "1")
        .status()
        .expect("unshare");
    assert!(
        status.success(),
        "the test inside the namespace failed: {status}"
    );
}

/// The robot process (run by the test inside the namespace, never alone):
/// `robot` with the arguments in the environment.
#[test]
#[ignore = "the robot process of the ROS 2 interop test; it runs it itself"]
fn robot_process() {
    let Ok(args) = std::env::var(ROBOT_ARGS) else {
        return;
    };
    let args: Vec<String> = serde_json::from_str(&args).expect("robot args");
    runtime::interrupt::install().expect("Ctrl+C handler");
    let code = runtime::cli::main_with(std::iter::once("robot".to_owned()).chain(args));
    std::process::exit(i32::from(code != std::process::ExitCode::SUCCESS));
}

fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status").is_ok_and(|s| {
        s.lines()
            .find(|l| l.starts_with("Uid:"))
            .is_some_and(|l| l.split_whitespace().nth(1) == Some("0"))
    })
}

/// What the test needs and this machine lacks, if anything.
fn missing_tools() -> Option<String> {
    let runs = |cmd: &str, args: &[&str]| {
        Command::new(cmd)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    if !runs("unshare", &["--version"]) {
        return Some("`unshare` (util-linux) is not installed".into());
    }
    if !runs("ip", &["-V"]) {
        return Some("`ip` (iproute2) is not installed".into());
    }
    if !runs("python3", &["-c", "import cyclonedds.domain"]) {
        return Some("Python's cyclonedds is not installed (pip install cyclonedds)".into());
    }
    let mut probe = Command::new("unshare");
    if !is_root() {
        probe.arg("--map-root-user");
    }
    if !probe
        .args(["--net", "true"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
    {
        return Some("this user cannot make a network namespace (unshare --net)".into());
    }
    None
}

/// The interfaces of this process's network namespace.
fn interfaces() -> Vec<String> {
    let dev = std::fs::read_to_string("/proc/self/net/dev").expect("/proc/self/net/dev");
    dev.lines()
        .skip(2)
        .filter_map(|l| l.split(':').next())
        .map(|n| n.trim().to_owned())
        .collect()
}

/// Kills its process when dropped (a failed test leaves nothing behind).
struct Guard(Child);

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The Python robot's reports, as they come.
#[derive(Clone, Default)]
struct Reports(Arc<Mutex<Vec<Value>>>);

impl Reports {
    fn len(&self) -> usize {
        self.0.lock().expect("reports").len()
    }

    fn since(&self, from: usize) -> Vec<Value> {
        self.0.lock().expect("reports")[from..].to_vec()
    }

    /// The first report from `from` on that `pred` accepts, within `secs`.
    fn wait(&self, from: usize, secs: f64, what: &str, pred: impl Fn(&Value) -> bool) -> Value {
        let end = Instant::now() + Duration::from_secs_f64(secs);
        let mut seen = from;
        loop {
            let now = self.since(seen);
            if let Some(v) = now.iter().find(|v| pred(v)) {
                return v.clone();
            }
            seen += now.len();
            assert!(Instant::now() < end, "{what}: not within {secs} s");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn twists(&self, from: usize) -> Vec<Value> {
        self.since(from)
            .into_iter()
            .filter(|v| v["ev"] == "twist")
            .collect()
    }

    fn last_state(&self) -> Value {
        self.since(0)
            .into_iter()
            .rev()
            .find(|v| v["ev"] == "state")
            .expect("a state report")
    }
}

/// The pushed behavior's command once it holds: turning at 30 °/s
/// (0.5236 rad/s on the wire) on the spot.
fn spinning(v: &Value) -> bool {
    v["ev"] == "twist"
        && (v["wz"].as_f64().unwrap_or(0.0) - 30f64.to_radians()).abs() < 0.01
        && v["vx"].as_f64() == Some(0.0)
        && v["vy"].as_f64() == Some(0.0)
}

fn is_zero_twist(v: &Value) -> bool {
    ["vx", "vy", "wz"]
        .iter()
        .all(|k| v[k].as_f64().unwrap_or(1.0) == 0.0)
}

fn studio(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(args)
        .output()
        .expect("studio");
    assert!(
        out.status.success(),
        "studio {args:?}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The robot's newest telemetry frame, as `studio watch --json` gives it.
fn telemetry(robot: &str) -> Value {
    let out = studio(&["watch", "--robot", robot, "--json", "--seconds", "1"]);
    let last = out
        .lines()
        .rev()
        .find(|l| l.starts_with('{'))
        .expect("a telemetry frame");
    serde_json::from_str(last).expect("telemetry JSON")
}

fn order(stdin: &mut ChildStdin, line: &str) {
    writeln!(stdin, "{line}").expect("to the Python robot");
    stdin.flush().expect("flush");
}

fn inside() {
    let ifs = interfaces();
    assert!(
        ifs == ["lo"],
        "refusing to run: this network namespace has {ifs:?}, not only lo; the test makes a private one when run as usual"
    );
    let ws = workspace();
    let tmp = std::env::temp_dir().join(format!("tc-ros2-interop-{}", std::process::id()));
    let behaviors = tmp.join("behaviors");
    std::fs::create_dir_all(&behaviors).expect("temp dir");
    for e in std::fs::read_dir(ws.join("behaviors")).expect("behaviors") {
        let p = e.expect("entry").path();
        if p.extension().is_some_and(|x| x == "lua") {
            std::fs::copy(&p, behaviors.join(p.file_name().expect("name"))).expect("copy");
        }
    }
    let field = runtime::field::FieldConfig::default();
    let landmarks: serde_json::Map<String, Value> = runtime::objects::ObjectId::LANDMARKS
        .iter()
        .map(|&o| {
            let p = field.landmark_position(o).expect("a landmark");
            (
                o.name().to_lowercase(),
                serde_json::json!([p.x / 1000.0, p.y / 1000.0]),
            )
        })
        .collect();

    // The Python robot.
    let mut python = Command::new("python3")
        .arg(ws.join("tests/ros2/fake_robot.py"))
        .args(["--namespace", NAMESPACE, "--domain", DOMAIN])
        // `=`: a value that starts with '-' is not an option.
        .args(["--pose=-1.5,-0.6,0.0", "--ball=0.0,0.0"])
        .arg("--landmarks")
        .arg(Value::Object(landmarks).to_string())
        .env("CYCLONEDDS_URI", CYCLONE_LOOPBACK)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3");
    let to_python = python.stdin.take().expect("stdin");
    let out = python.stdout.take().expect("stdout");
    let _python = Guard(python);
    let reports = Reports::default();
    let sink = reports.clone();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if let Ok(v) = serde_json::from_str::<Value>(&line) {
                sink.0.lock().expect("reports").push(v);
            }
        }
    });
    reports.wait(0, 20.0, "the Python robot starts", |v| v["ev"] == "ready");

    // The robot, on loopback only.
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .expect("a free port")
        .port();
    let addr = format!("127.0.0.1:{port}");
    let args = serde_json::to_string(&[
        "ros2",
        "--behavior",
        "go2ball",
        "--behaviors",
        &behaviors.display().to_string(),
        "--namespace",
        NAMESPACE,
        "--domain-id",
        DOMAIN,
        "--interface",
        "127.0.0.1",
        "--listen",
        &addr,
    ])
    .expect("args");
    let robot = Command::new(std::env::current_exe().expect("test binary"))
        .args(["--exact", "robot_process", "--ignored", "--nocapture"])
        .env(ROBOT_ARGS, args)
        .env_remove(INSIDE)
        .stdout(Stdio::piped())
        .spawn()
        .expect("the robot");
    let mut run = Run {
        reports,
        to_python,
        addr,
        robot: Guard(robot),
        ws,
        tmp: tmp.clone(),
        behaviors,
    };
    run.go2ball_walks_to_the_ball();
    run.dokick_kicks();
    run.pushes_take_effect();
    run.stop_stands_within_a_cycle();
    run.stale_inputs_stand();
    run.bad_messages_are_counted();
    run.the_debugger_holds_it();
    run.ctrl_c_ends_with_a_summary();
    let _ = std::fs::remove_dir_all(&tmp);
}

/// The two participants of a run and what the test knows of them.
struct Run {
    reports: Reports,
    to_python: ChildStdin,
    addr: String,
    robot: Guard,
    ws: PathBuf,
    tmp: PathBuf,
    behaviors: PathBuf,
}

impl Run {
    fn go2ball_walks_to_the_ball(&mut self) {
        let reports = &self.reports;
        // 1. go2ball walks the Python robot to the ball. A wrong sign turns
        // it away, a wrong unit sends it off the field.
        reports.wait(0, 40.0, "go2ball reaches the ball", |v| {
            v["ev"] == "state" && {
                let (x, y) = (
                    v["x"].as_f64().unwrap_or(9.0),
                    v["y"].as_f64().unwrap_or(9.0),
                );
                let b = &v["ball"];
                (x - b[0].as_f64().unwrap_or(0.0)).hypot(y - b[1].as_f64().unwrap_or(0.0)) < 0.3
            }
        });
        // In m/s: within the walk limits (350 and 250 mm/s), and walking.
        let twists = reports.twists(0);
        let fastest = |k: &str| {
            twists
                .iter()
                .filter_map(|t| t[k].as_f64())
                .fold(0.0_f64, |m, v| m.max(v.abs()))
        };
        assert!(
            fastest("vx") <= 0.35 + 1e-9,
            "vx up to {} m/s",
            fastest("vx")
        );
        assert!(
            fastest("vy") <= 0.25 + 1e-9,
            "vy up to {} m/s",
            fastest("vy")
        );
        assert!(fastest("vx") > 0.1, "it walked: vx up to {}", fastest("vx"));
        let s = reports.last_state();
        let (x, y, th) = (
            s["x"].as_f64().unwrap(),
            s["y"].as_f64().unwrap(),
            s["theta"].as_f64().unwrap(),
        );
        // What the viewers get: the pose estimate in the field frame (metres,
        // radians) and the LPS ball in the robot's frame.
        let est = &s["est"];
        assert_eq!(est[3], "field", "{s}");
        assert!(
            (est[0].as_f64().unwrap() - x).hypot(est[1].as_f64().unwrap() - y) < 0.5,
            "pose estimate {est} against the truth {x:.2}, {y:.2}"
        );
        assert!((est[2].as_f64().unwrap() - th).abs() < 0.5, "{est} vs {th}");
        let marker = &s["ball_marker"];
        assert_eq!(marker[2], "base_link", "{s}");
        let true_range = (0.0 - x).hypot(0.0 - y);
        let range = marker[0]
            .as_f64()
            .unwrap()
            .hypot(marker[1].as_f64().unwrap());
        assert!(
            (range - true_range).abs() < 0.15,
            "{marker} vs {true_range}"
        );
    }

    fn dokick_kicks(&mut self) {
        let (reports, addr) = (&self.reports, &self.addr);
        // 2. dokick kicks it: the kick arrives.
        let from = reports.len();
        studio(&["run", "--robot", addr, "dokick"]);
        let kick = reports.wait(from, 30.0, "dokick kicks", |v| v["ev"] == "kick");
        assert!(
            kick["kick"].as_str().unwrap().starts_with("KICK_"),
            "{kick}"
        );
    }

    fn pushes_take_effect(&mut self) {
        let (reports, addr, tmp, ws, behaviors) = (
            &self.reports,
            &self.addr,
            &self.tmp,
            &self.ws,
            &self.behaviors,
        );
        // 3. A changed behavior pushed while it runs takes effect: 30 °/s is
        // 0.5236 rad/s on the wire.
        let changed = tmp.join("push").join("go2ball.lua");
        std::fs::create_dir_all(changed.parent().unwrap()).unwrap();
        std::fs::write(
            &changed,
            "chaos.setVlin(0)\nchaos.setVlat(0)\nchaos.setVrot(30)\nchaos.setNeeded(BALL, 1.0)\n",
        )
        .unwrap();
        studio(&["push", "--robot", addr, &changed.display().to_string()]);
        let from = reports.len();
        studio(&["run", "--robot", addr, "go2ball"]);
        reports.wait(from, 5.0, "the pushed go2ball turns at 30°/s", spinning);

        // 4. An HFSM project pushed with `studio hfsm` runs: its path is on
        // the hfsm_path topic.
        let from = reports.len();
        studio(&[
            "hfsm",
            "--robot",
            addr,
            &ws.join("projects/attacker.hfsm.json").display().to_string(),
            "--behaviors",
            &behaviors.display().to_string(),
        ]);
        reports.wait(from, 5.0, "the attacker's path on hfsm_path", |v| {
            v["ev"] == "string"
                && v["topic"] == "hfsm_path"
                && v["data"]
                    .as_str()
                    .is_some_and(|p| p.starts_with("Attacker/"))
        });
    }

    fn stop_stands_within_a_cycle(&mut self) {
        let (reports, addr) = (&self.reports, &self.addr);
        // 5. `studio stop`: a zero Twist within one cycle (at most the one
        // already on its way), and zero from then on while it keeps cycling.
        let from = reports.len();
        studio(&["run", "--robot", addr, "go2ball"]);
        reports.wait(from, 5.0, "spinning again", spinning);
        studio(&["stop", "--robot", addr]);
        let after_stop = reports.len();
        std::thread::sleep(Duration::from_secs(1));
        let twists = reports.twists(after_stop);
        assert!(twists.len() >= 5, "the robot cycles on: {twists:?}");
        let moving = twists.iter().take_while(|t| !is_zero_twist(t)).count();
        assert!(moving <= 1, "moving twists after the stop: {twists:?}");
        assert!(twists[moving..].iter().all(is_zero_twist), "{twists:?}");
    }

    fn stale_inputs_stand(&mut self) {
        let (reports, addr, to_python) = (&self.reports, &self.addr, &mut self.to_python);
        // 6. Odometry stops: the robot stands within its 300 ms (3 cycles,
        // and the one on its way), says why, and walks on when it is back.
        let from = reports.len();
        studio(&["run", "--robot", addr, "go2ball"]);
        reports.wait(from, 5.0, "spinning again", spinning);
        // 7. Detections stop: standing within 1 s (10 cycles and one).
        for (topic, cycles) in [("odom", 4), ("detections", 11)] {
            let what = if topic == "odom" { "odometry" } else { topic };
            let from = reports.len();
            order(to_python, &format!("pause {topic}"));
            reports.wait(from, 5.0, "the input paused", |v| v["ev"] == "paused");
            reports.wait(from, 5.0, "the robot stands", |v| {
                v["ev"] == "twist" && is_zero_twist(v)
            });
            let moving = reports
                .twists(from)
                .iter()
                .take_while(|t| !is_zero_twist(t))
                .count();
            assert!(
                moving <= cycles,
                "{moving} moving twists after {what} stopped"
            );
            let f = telemetry(addr);
            let why = f["body"]["halted"].as_str().unwrap_or_default().to_owned();
            assert!(
                why.contains(&format!("no {what} on {topic}")),
                "telemetry: {}",
                f["body"]
            );
            let from = reports.len();
            order(to_python, &format!("resume {topic}"));
            reports.wait(from, 5.0, "walking again", spinning);
        }
    }

    fn bad_messages_are_counted(&mut self) {
        let (reports, addr, to_python) = (&self.reports, &self.addr, &mut self.to_python);
        // 8. Bad messages are dropped and counted; the robot walks on.
        let from = reports.len();
        order(to_python, "bad");
        reports.wait(from, 5.0, "bad messages sent", |v| v["ev"] == "bad");
        std::thread::sleep(Duration::from_millis(500));
        let f = telemetry(addr);
        let body = &f["body"];
        assert!(body["dropped"].as_u64().unwrap_or(0) >= 4, "{body}");
        assert!(body["halted"].is_null(), "{body}");
        assert!(
            reports.twists(from).iter().any(spinning),
            "it walks on through bad messages"
        );
    }

    fn the_debugger_holds_it(&mut self) {
        let (reports, addr) = (&self.reports, &self.addr);
        // 9. `studio debug --break-when` pauses it: zero Twist while paused;
        // `continue` lets it walk on.
        studio(&[
            "debug",
            "--robot",
            addr,
            "--break-when",
            "chaos.lps_getLpo(BALL).anchoring >= 0",
            "--once",
            "--timeout",
            "10",
        ]);
        let paused = reports.len();
        std::thread::sleep(Duration::from_secs(1));
        let twists = reports.twists(paused);
        assert!(
            twists.len() >= 5,
            "held, the robot still commands: {twists:?}"
        );
        let moving = twists.iter().take_while(|t| !is_zero_twist(t)).count();
        assert!(moving <= 1, "moving while paused: {twists:?}");
        assert!(twists[moving..].iter().all(is_zero_twist), "{twists:?}");
        let from = reports.len();
        studio(&["continue", "--robot", addr]);
        reports.wait(from, 5.0, "walking again after continue", spinning);
    }

    fn ctrl_c_ends_with_a_summary(&mut self) {
        let (reports, robot, to_python) = (&self.reports, &mut self.robot, &mut self.to_python);
        // 10. Ctrl+C: the robot ends with its summary and a last zero Twist.
        let from = reports.len();
        let pid = robot.0.id().to_string();
        let killed = Command::new("kill").args(["-INT", &pid]).status().unwrap();
        assert!(killed.success());
        let mut out = String::new();
        std::io::Read::read_to_string(robot.0.stdout.as_mut().unwrap(), &mut out).unwrap();
        let summary: Value = out.lines().find(|l| l.starts_with('{')).map_or_else(
            || panic!("no summary in {out}"),
            |l| serde_json::from_str(l).expect("summary JSON"),
        );
        assert!(summary["dropped"].as_u64().unwrap() >= 4, "{summary}");
        assert!(summary["halted_cycles"].as_u64().unwrap() >= 3, "{summary}");
        assert_eq!(summary["script_errors"], 0, "{summary}");
        assert_eq!(summary["publish_errors"], 0, "{summary}");
        reports.wait(from, 5.0, "a last zero Twist", |v| {
            v["ev"] == "twist" && is_zero_twist(v)
        });
        order(to_python, "quit");
    }
}
