//! A simulated run is a function of its inputs (teams, seed, options),
//! whatever the machine is doing: the same match played on a quiet
//! machine and on one oversubscribed three times over — busy threads
//! beside it, the match process itself stopped and continued with
//! SIGSTOP and SIGCONT — prints the same summary, apart from the fields
//! that measure the wall clock. So does a tournament's plan run as
//! separate processes, all at once, against the tournament played in one
//! process.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// Threads that spin until dropped: the machine is busy with other work.
struct Busy {
    stop: Arc<AtomicBool>,
    threads: Vec<std::thread::JoinHandle<()>>,
}

impl Busy {
    fn start(n: usize) -> Busy {
        let stop = Arc::new(AtomicBool::new(false));
        let threads = (0..n)
            .map(|_| {
                let stop = Arc::clone(&stop);
                std::thread::spawn(move || {
                    let mut x = 0u64;
                    while !stop.load(Ordering::Relaxed) {
                        x = std::hint::black_box(x.wrapping_mul(6_364_136_223_846_793_005) + 1);
                    }
                })
            })
            .collect();
        Busy { stop, threads }
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// Drop the fields that measure the wall clock (they differ on every run
/// by nature), wherever they are.
fn without_wall_clock(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !is_wall_clock(k));
            for x in m.values_mut() {
                without_wall_clock(x);
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(without_wall_clock),
        _ => {}
    }
}

fn is_wall_clock(key: &str) -> bool {
    key.starts_with("wall_") || key.starts_with("cycle_us")
}

fn match_args(seed: &str) -> Vec<String> {
    let r = root();
    [
        "match",
        "--home-team",
        r.to_str().unwrap(),
        "--away-team",
        r.join("teams/baseline").to_str().unwrap(),
        "--seed",
        seed,
        "--minutes",
        "2",
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect()
}

fn spawn(args: &[String]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_robot"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn finish(child: Child) -> serde_json::Value {
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut v: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&out.stdout).trim()).unwrap();
    without_wall_clock(&mut v);
    v
}

fn signal(pid: u32, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .is_ok_and(|s| s.success());
    // The process may have ended in between: nothing to stop then.
    let _ = ok;
}

/// Stop and continue `children` while they run, every few tens of
/// milliseconds, each stop long enough to look like a hang to a wall
/// clock (a loaded machine deschedules a process just so, only less
/// often).
fn stop_and_continue(children: &mut [Child], times: usize) {
    for k in 0..times {
        std::thread::sleep(Duration::from_millis(20 + 7 * (k as u64 % 5)));
        let running: Vec<u32> = children
            .iter_mut()
            .filter_map(|c| c.try_wait().unwrap().is_none().then(|| c.id()))
            .collect();
        if running.is_empty() {
            return;
        }
        for &pid in &running {
            signal(pid, "-STOP");
        }
        std::thread::sleep(Duration::from_millis(120));
        for &pid in &running {
            signal(pid, "-CONT");
        }
    }
}

#[test]
fn the_same_match_on_a_quiet_and_on_an_oversubscribed_machine_has_the_same_summary() {
    let args = match_args("31");
    let quiet = finish(spawn(&args));
    let loaded = {
        let _busy = Busy::start(3 * cores());
        let mut child = [spawn(&args)];
        stop_and_continue(&mut child, 40);
        let [child] = child;
        finish(child)
    };
    assert_eq!(loaded, quiet, "the loaded run played another match");
    assert_eq!(
        quiet["reproducible"],
        serde_json::Value::Bool(true),
        "{quiet}"
    );
}

#[test]
fn a_plan_run_all_at_once_beside_busy_threads_merges_into_the_in_process_tournament() {
    let r = root();
    let baseline = r.join("teams/baseline");
    let common = [
        "--home-team",
        r.to_str().unwrap(),
        "--away-team",
        baseline.to_str().unwrap(),
        "--seeds",
        "5-7",
        "--minutes",
        "1",
        "--players",
        "3",
        "--json",
    ];
    let mut played = vec!["tournament".to_owned(), "--jobs".into(), "1".into()];
    played.extend(common.iter().map(|s| (*s).to_owned()));
    let in_process = finish(spawn(&played));

    let mut plan = vec!["tournament".to_owned(), "--plan".into()];
    plan.extend(common.iter().map(|s| (*s).to_owned()));
    let out = Command::new(env!("CARGO_BIN_EXE_robot"))
        .args(&plan)
        .output()
        .unwrap();
    assert!(out.status.success());
    let lines: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_owned)
        .collect();
    assert_eq!(lines.len(), 3, "{lines:?}");
    let results = {
        let _busy = Busy::start(2 * cores());
        let started = Instant::now();
        let mut children: Vec<Child> = lines
            .iter()
            .map(|l| {
                Command::new("sh")
                    .arg("-c")
                    .arg(l)
                    .stdout(Stdio::piped())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        stop_and_continue(&mut children, 40);
        let mut text = String::new();
        for c in children {
            let out = c.wait_with_output().unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            text.push_str(&String::from_utf8_lossy(&out.stdout));
        }
        assert!(started.elapsed() < Duration::from_secs(600));
        text
    };
    let mut merge = Command::new(env!("CARGO_BIN_EXE_robot"))
        .args(["tournament", "--merge", "-", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(merge.stdin.as_mut().unwrap(), results.as_bytes()).unwrap();
    drop(merge.stdin.take());
    let merged = finish(merge);
    assert_eq!(merged, in_process);
}

/// A match recorded while the machine is oversubscribed and the recording
/// process is stopped and continued re-runs exactly: replaying every
/// robot's recorded inputs with the same scripts decides as recorded,
/// cycle for cycle.
#[test]
fn a_match_recorded_under_load_replays_with_no_divergent_cycle() {
    let dir = std::env::temp_dir().join(format!("tc-determinism-rec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rec = dir.join("loaded.mcap");
    let r = root();
    let args: Vec<String> = [
        "match",
        "--home-team",
        r.to_str().unwrap(),
        "--away-team",
        r.to_str().unwrap(),
        "--players",
        "2",
        "--minutes",
        "0.5",
        "--seed",
        "9",
        "--record",
        rec.to_str().unwrap(),
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect();
    let summary = {
        let _busy = Busy::start(3 * cores());
        let mut child = [spawn(&args)];
        stop_and_continue(&mut child, 40);
        let [child] = child;
        finish(child)
    };
    assert_eq!(summary["reproducible"], serde_json::Value::Bool(true));
    let file = runtime::recording::read::TapeFile::open(&rec, |_| true).unwrap();
    assert_eq!(file.infos.len(), 4);
    for info in &file.infos {
        let project = r.join("projects").join(info.project.as_deref().unwrap());
        let report = runtime::whatif::replay::replay_diff(
            &file,
            &runtime::whatif::replay::ReplayOptions {
                hfsm: Some(project),
                behaviors: r.join("behaviors"),
                robot: Some(info.name.clone()),
                ..runtime::whatif::replay::ReplayOptions::default()
            },
            |_| {},
        )
        .unwrap();
        assert!(report.cycles > 300, "{report:?}");
        assert_eq!(
            report.diverged_cycles, 0,
            "robot {} ({} player {}): {report:?}",
            info.name, info.side, info.player
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
