//! The debugger on real robot runtimes over the real link: breakpoints,
//! pause, step and continue, with the world held while a robot is paused.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use protocol::debug::{Breakpoint, BreakpointKind, DebugCommand, DebugState, TransitionWhen};
use protocol::studio_to_robot::ScriptKind;
use runtime::body::Actuation;
use runtime::cycle::ControllerConfig;
use runtime::lua::LoadStrategy;
use runtime::matchplay::{Match, MatchConfig};
use runtime::runner::{SimRunConfig, SimRunner};
use studio::link::Client;

const T: Duration = Duration::from_secs(10);

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A private copy of the workspace's behaviors (pushes write into it);
/// the rig that uses it removes it when it is done.
fn behaviors(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("e2e-debug-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    runtime::embedded::copy_behaviors(&workspace().join("behaviors"), &dir).unwrap();
    dir
}

/// What the world looked like after one pass of the runner's loop.
#[derive(Debug, Clone, Copy)]
struct Seen {
    world_ms: u64,
    command: Actuation,
}

/// A simulated robot running the attacker HFSM, stepped as fast as it
/// goes on a thread; every pass reports the world's clock and what the
/// body was last told.
struct Rig {
    addr: SocketAddr,
    seen: Receiver<Seen>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
    dir: PathBuf,
}

impl Rig {
    fn start(tag: &str) -> Rig {
        let dir = behaviors(tag);
        let mut runner = SimRunner::new(SimRunConfig {
            seconds: f64::INFINITY,
            behaviors_dir: dir.clone(),
            strategy: LoadStrategy::Bytecode,
            watch: false,
            controller: ControllerConfig::default(),
            hfsm: Some(workspace().join("projects/attacker.hfsm.json")),
            listen: Some(SocketAddr::from(([127, 0, 0, 1], 0))),
            ..SimRunConfig::default()
        })
        .unwrap();
        let addr = runner.link_addr().unwrap();
        let (tx, seen) = channel();
        let stop = Arc::new(AtomicBool::new(false));
        let s = Arc::clone(&stop);
        let thread = std::thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                runner.try_step().unwrap();
                let w = runner.world();
                let seen = Seen {
                    world_ms: w.time_ms(),
                    command: w.robots[0].command,
                };
                if tx.send(seen).is_err() {
                    return;
                }
                // Five times real time: fast, and commands still get in.
                std::thread::sleep(Duration::from_millis(20));
            }
        });
        Rig {
            addr,
            seen,
            stop,
            thread: Some(thread),
            dir,
        }
    }

    /// The latest pass, after draining the older ones.
    fn latest(&self) -> Seen {
        let mut last = self.seen.recv_timeout(T).unwrap();
        while let Ok(s) = self.seen.try_recv() {
            last = s;
        }
        last
    }

    /// Wait until the world's clock reads `ms` (the runner reports after
    /// the physics of a cycle, a moment after the robot answered), then
    /// check it stays there.
    fn settles_at(&self, ms: u64) {
        let end = Instant::now() + T;
        while self.latest().world_ms != ms {
            assert!(Instant::now() < end, "the world never reached {ms} ms");
        }
        std::thread::sleep(Duration::from_millis(200));
        assert_eq!(self.latest().world_ms, ms, "the world ran on");
    }

    fn client(&self) -> Client {
        let mut c = Client::new(self.addr, None).unwrap();
        c.hello(T).unwrap();
        c
    }
}

impl Drop for Rig {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Poll the debugger until the robot pauses.
/// Wait until `cond` holds, with a deadline generous for a busy machine
/// (a fixed sleep would fail where the machine is slow).
fn eventually(what: &str, mut cond: impl FnMut() -> bool) {
    let end = Instant::now() + Duration::from_secs(60);
    while !cond() {
        assert!(Instant::now() < end, "{what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn until_paused(c: &mut Client, within: Duration) -> DebugState {
    let end = Instant::now() + within;
    loop {
        let s = c.debug(DebugCommand::Status, T).unwrap();
        if s.paused {
            return s;
        }
        assert!(Instant::now() < end, "the robot never paused: {s:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Replace the robot's breakpoints with these (each on, not once).
fn set_breakpoints(
    c: &mut Client,
    kinds: Vec<BreakpointKind>,
) -> Result<DebugState, studio::link::LinkError> {
    let breakpoints = kinds.into_iter().map(Breakpoint::new).collect();
    c.debug(DebugCommand::SetBreakpoints { breakpoints }, T)
}

/// A 2v2 match stepped on a thread (the world's clock shared), its
/// robots listening for studios.
struct MatchRig {
    addrs: Vec<SocketAddr>,
    clock: Arc<Mutex<u64>>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
    dir: PathBuf,
}

impl MatchRig {
    fn start(tag: &str) -> MatchRig {
        let dir = behaviors(tag);
        let mut config = MatchConfig::new(
            workspace().join("projects/fieldplayer.hfsm.json"),
            workspace().join("projects/fieldplayer.hfsm.json"),
            workspace().join("projects/goalie.hfsm.json"),
            dir.clone(),
        );
        config.players = 2;
        config.listen_base = Some(0);
        let mut m = Match::new(config).unwrap();
        let addrs = m.link_addrs();
        let clock = Arc::new(Mutex::new(0u64));
        let stop = Arc::new(AtomicBool::new(false));
        let (c2, s2) = (Arc::clone(&clock), Arc::clone(&stop));
        let thread = std::thread::spawn(move || {
            while !s2.load(Ordering::Relaxed) {
                m.step();
                *c2.lock().unwrap() = m.world.time_ms();
                std::thread::sleep(Duration::from_millis(10));
            }
        });
        MatchRig {
            addrs,
            clock,
            stop,
            thread: Some(thread),
            dir,
        }
    }

    /// A studio connected to the match's `i`-th robot.
    fn client(&self, i: usize) -> Client {
        let mut c = Client::new(self.addrs[i], None).unwrap();
        c.hello(T).unwrap();
        c
    }
}

impl Drop for MatchRig {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            t.join().unwrap();
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

#[test]
fn a_state_breakpoint_holds_robot_and_world_until_a_step_of_exactly_n_cycles() {
    let rig = Rig::start("state");
    let mut c = rig.client();
    set_breakpoints(
        &mut c,
        vec![BreakpointKind::State {
            path: "Attacker/GoToBall".into(),
        }],
    )
    .unwrap();
    let paused = until_paused(&mut c, Duration::from_secs(60));
    let reason = paused.reason.clone().unwrap();
    assert_eq!(reason.kind, "state");
    assert_eq!(reason.breakpoint, Some(0));
    assert_eq!(paused.hfsm_path.as_deref(), Some("Attacker/GoToBall"));
    assert_eq!(paused.breakpoints[0].hits, 1);
    // The body is told to stand still, and the world stands still with it.
    let first = rig.latest();
    std::thread::sleep(Duration::from_millis(400));
    let later = rig.latest();
    assert_eq!(
        first.world_ms, later.world_ms,
        "the world moved while paused"
    );
    assert_eq!(
        (later.command.vlin, later.command.vlat, later.command.vrot),
        (0.0, 0.0, 0.0)
    );
    assert!(later.command.kick.is_none());
    assert_eq!((paused.commanded.vlin, paused.commanded.vrot), (0.0, 0.0));
    // The paused robot still answers and keeps its place.
    let again = c.debug(DebugCommand::Status, T).unwrap();
    assert_eq!(again.cycle, paused.cycle);
    // Three cycles exactly, the world 300 ms on, then paused again.
    set_breakpoints(&mut c, Vec::new()).unwrap();
    let stepped = c.debug(DebugCommand::Step { cycles: 3 }, T).unwrap();
    assert!(stepped.paused);
    assert_eq!(stepped.reason.unwrap().kind, "step");
    assert_eq!(stepped.cycle, paused.cycle + 3);
    assert_eq!(stepped.t_ms, paused.t_ms + 300);
    rig.settles_at(later.world_ms + 300);
    let after = rig.latest();
    // Continue: the robot and its world run again.
    let running = c.debug(DebugCommand::Continue, T).unwrap();
    assert!(!running.paused);
    eventually("the world did not run again", || {
        rig.latest().world_ms > after.world_ms
    });
}

#[test]
fn transition_and_error_breakpoints_stop_where_they_say() {
    let rig = Rig::start("transition");
    let mut c = rig.client();
    // The root's first state tests BallAhead every cycle until it fires.
    set_breakpoints(
        &mut c,
        vec![BreakpointKind::Transition {
            transition: "Attacker/BallAhead".into(),
            when: TransitionWhen::Fired,
        }],
    )
    .unwrap();
    let fired = until_paused(&mut c, Duration::from_secs(60));
    let reason = fired.reason.unwrap();
    assert_eq!(reason.kind, "transition");
    assert!(
        reason.detail.starts_with("Attacker/BallAhead fired"),
        "{}",
        reason.detail
    );
    // A behavior that fails at run time stops the robot on the error.
    set_breakpoints(&mut c, vec![BreakpointKind::Error]).unwrap();
    c.push(
        ScriptKind::Behavior,
        "broken",
        "local n = nil\nreturn n.x\n",
        T,
    )
    .unwrap();
    c.run_behavior("broken", T).unwrap();
    c.debug(DebugCommand::Continue, T).unwrap();
    let failed = until_paused(&mut c, Duration::from_secs(20));
    let reason = failed.reason.unwrap();
    assert_eq!(reason.kind, "error");
    assert!(reason.detail.contains("broken"), "{}", reason.detail);
    assert_eq!(failed.behavior, "broken");
}

#[test]
fn bad_debug_commands_are_refused_with_a_reason() {
    let rig = Rig::start("refuse");
    let mut c = rig.client();
    let e = c
        .debug(DebugCommand::Step { cycles: 0 }, T)
        .unwrap_err()
        .to_string();
    assert!(e.contains("give 1 to"), "{e}");
    let e = set_breakpoints(
        &mut c,
        vec![BreakpointKind::Transition {
            transition: "NoMachine".into(),
            when: TransitionWhen::Fired,
        }],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("MACHINE/NAME"), "{e}");
    // Nothing was set, and the robot runs on.
    let s = c.debug(DebugCommand::Status, T).unwrap();
    assert!(s.breakpoints.is_empty() && !s.paused);
}

#[test]
fn a_match_waits_as_a_whole_while_one_robot_is_paused() {
    let m = MatchRig::start("match");
    let clock = &m.clock;
    let (mut first, mut other) = (m.client(0), m.client(3));
    std::thread::sleep(Duration::from_millis(300));
    let paused = first.debug(DebugCommand::Pause, T).unwrap();
    assert!(paused.paused);
    let held = *clock.lock().unwrap();
    let other_before = other.debug(DebugCommand::Status, T).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(
        *clock.lock().unwrap(),
        held,
        "the match ran while a robot was paused"
    );
    let other_still = other.debug(DebugCommand::Status, T).unwrap();
    assert_eq!(other_still.cycle, other_before.cycle);
    assert!(!other_still.paused, "only the first robot is paused");
    // Stepping the paused robot steps the whole match.
    let stepped = first.debug(DebugCommand::Step { cycles: 2 }, T).unwrap();
    assert_eq!(stepped.cycle, paused.cycle + 2);
    // The other robot's two cycles may be counted a moment after the
    // paused robot's answer: wait for them, then check that no more come.
    let end = Instant::now() + T;
    while other.debug(DebugCommand::Status, T).unwrap().cycle != other_before.cycle + 2 {
        assert!(Instant::now() < end, "the other robot did not step twice");
        std::thread::sleep(Duration::from_millis(5));
    }
    let end = Instant::now() + T;
    while *clock.lock().unwrap() != held + 200 {
        assert!(Instant::now() < end, "the match did not step 200 ms");
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(*clock.lock().unwrap(), held + 200, "the match ran on");
    let other_after = other.debug(DebugCommand::Status, T).unwrap();
    assert_eq!(
        other_after.cycle,
        other_before.cycle + 2,
        "the other robot ran on"
    );
    first.debug(DebugCommand::Continue, T).unwrap();
    drop(m);
}

#[test]
fn a_conditional_breakpoint_stops_in_perception_space_and_watches_come_with_the_state() {
    let rig = Rig::start("when");
    let mut c = rig.client();
    let rho = "chaos.lps_getLpo(BALL).rho";
    c.debug(
        DebugCommand::Watch {
            expressions: vec![rho.into(), "gsGetMyPos().quality >= 0".into()],
        },
        T,
    )
    .unwrap();
    set_breakpoints(
        &mut c,
        vec![BreakpointKind::When {
            expr: format!("{rho} < 600"),
            state: Some("Attacker".into()),
        }],
    )
    .unwrap();
    let paused = until_paused(&mut c, Duration::from_secs(60));
    assert_eq!(paused.reason.as_ref().unwrap().kind, "when");
    let seen = paused.watch[rho].as_f64().unwrap();
    assert!(seen < 600.0, "paused with the ball at {seen} mm");
    assert_eq!(paused.watch["gsGetMyPos().quality >= 0"], true);
    // What the snapshot's LPS says agrees with the watch, to the wire's
    // decimal.
    assert!((paused.lps["BALL"].rho - seen).abs() < 0.1);
    // A statement, or a write, is refused when it is set.
    for bad in ["x = 1", "chaos.lps_getLpo(BALL"] {
        let e = c
            .debug(
                DebugCommand::Watch {
                    expressions: vec![bad.into()],
                },
                T,
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("not an expression"), "{e}");
    }
    let writes = c
        .debug(
            DebugCommand::Watch {
                expressions: vec!["chaos.setVlin(100)".into()],
            },
            T,
        )
        .unwrap();
    assert!(writes.watch.is_empty(), "values come after the next cycle");
    let stepped = c.debug(DebugCommand::Step { cycles: 1 }, T).unwrap();
    let refused = stepped.watch["chaos.setVlin(100)"]["error"]
        .as_str()
        .unwrap()
        .to_owned();
    assert!(refused.contains("read-only"), "{refused}");
}

#[test]
fn eval_answers_now_running_or_paused_and_refuses_what_is_not_a_read() {
    let rig = Rig::start("eval");
    let mut c = rig.client();
    let eval = |c: &mut Client, e: &str| {
        c.debug(DebugCommand::Eval { expr: e.into() }, T)
            .map(|s| (s.eval.unwrap(), s.cycle))
    };
    assert_eq!(eval(&mut c, "2 * 21").unwrap().0, 42);
    let (rho, _) = eval(&mut c, "chaos.lps_getLpo(BALL).rho").unwrap();
    assert!(rho.is_number(), "{rho}");
    // Paused: the answer comes without a cycle, from the paused cycle's inputs.
    let paused = c.debug(DebugCommand::Pause, T).unwrap();
    let (quality, cycle) = eval(&mut c, "gsGetMyPos().quality").unwrap();
    assert_eq!(cycle, paused.cycle);
    assert!((quality.as_f64().unwrap() - paused.gs.quality).abs() < 0.01);
    assert_eq!(
        c.debug(DebugCommand::Status, T).unwrap().cycle,
        paused.cycle
    );
    // Writes and statements are refused, with where for the statement.
    let e = eval(&mut c, "chaos.setVlin(100)").unwrap_err().to_string();
    assert!(e.contains("read-only"), "{e}");
    let e = eval(&mut c, "x = 1").unwrap_err().to_string();
    assert!(e.contains("not an expression: 1:"), "{e}");
    let e = eval(&mut c, "(function() y = 2 end)()")
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot assign y"), "{e}");
    c.debug(DebugCommand::Continue, T).unwrap();
}

#[test]
fn telemetry_carries_the_rule_truths_and_the_watch_values() {
    use protocol::studio_to_robot::Include;
    use studio::link::Event;
    let rig = Rig::start("rules");
    let mut c = rig.client();
    c.debug(
        DebugCommand::Watch {
            expressions: vec!["chaos.lps_getLpo(BALL).anchoring".into()],
        },
        T,
    )
    .unwrap();
    let end = Instant::now() + Duration::from_secs(30);
    let mut renewed: Option<Instant> = None;
    loop {
        assert!(Instant::now() < end, "no frame with rules and watches");
        if renewed.is_none_or(|r| r.elapsed() > Duration::from_secs(2)) {
            c.subscribe(10.0, Include::default()).unwrap();
            renewed = Some(Instant::now());
        }
        let Some(Event::Telemetry { frame, .. }) =
            c.next_event(Duration::from_millis(100)).unwrap()
        else {
            continue;
        };
        if frame.rules.is_empty() || frame.watch.is_empty() {
            continue;
        }
        // Every rule belongs to a behavior of the frame's tree, is numbered
        // from 1, fires a term of a control variable, with a truth in [0, 1].
        let tree = frame.tree.as_ref().unwrap();
        for (behavior, rule, output, term, truth) in &frame.rules {
            assert!(
                tree.0 == *behavior || tree.2.iter().any(|c| c.0 == *behavior),
                "{behavior} is not in the tree"
            );
            assert!(*rule >= 1);
            assert!(
                ["GO", "STRAFE", "TURN"].contains(&output.as_str()),
                "{output}"
            );
            assert!(!term.is_empty());
            assert!((0.0..=1.0).contains(truth), "{truth}");
        }
        let (expr, value) = &frame.watch[0];
        assert_eq!(expr, "chaos.lps_getLpo(BALL).anchoring");
        let anchoring = value.as_f64().unwrap();
        assert!(
            (anchoring - frame.lps[0][2]).abs() < 0.06,
            "{anchoring} vs {}",
            frame.lps[0][2]
        );
        return;
    }
}

#[test]
fn line_breakpoints_pause_inside_a_behavior_and_inside_state_code_with_the_call_stack() {
    use protocol::debug::LineStep;
    let rig = Rig::start("line");
    let mut c = rig.client();
    // go2ball.lua line 6 runs after the ball, its bearing and distance are read.
    set_breakpoints(
        &mut c,
        vec![BreakpointKind::Line {
            script: "go2ball".into(),
            line: 6,
        }],
    )
    .unwrap();
    let paused = until_paused(&mut c, Duration::from_secs(60));
    let reason = paused.reason.clone().unwrap();
    assert_eq!((reason.kind.as_str(), reason.breakpoint), ("line", Some(0)));
    let top = &paused.stack[0];
    assert_eq!(
        (top.source.as_str(), top.line, top.function.as_str()),
        ("go2ball.lua", Some(6), "main chunk")
    );
    let rho = top.locals["rho"].as_f64().unwrap();
    assert_eq!(top.locals["ball"]["rho"].as_f64(), Some(rho));
    assert!(top.locals["th"].is_number());
    assert!(!top.locals.contains_key("known"), "declared on line 6");
    // Stopped mid-cycle: the body stands and the world waits.
    let first = rig.latest();
    std::thread::sleep(Duration::from_millis(300));
    let held = rig.latest();
    assert_eq!(
        first.world_ms, held.world_ms,
        "the world moved while paused"
    );
    assert_eq!(
        (held.command.vlin, held.command.vlat, held.command.vrot),
        (0.0, 0.0, 0.0)
    );
    assert!(held.command.kick.is_none());
    // Over line 6: `known` is a truth value now.
    let over = c
        .debug(
            DebugCommand::StepLine {
                step: LineStep::Over,
            },
            T,
        )
        .unwrap();
    assert_eq!(over.reason.unwrap().kind, "step_line");
    assert_eq!(over.stack[0].line, Some(7));
    let known = over.stack[0].locals["known"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&known), "{known}");
    assert_eq!(rig.latest().world_ms, held.world_ms);
    // Continue: the cycle ends and the next one stops on the same line.
    c.debug(DebugCommand::Continue, T).unwrap();
    let again = until_paused(&mut c, T);
    assert_eq!(again.cycle, paused.cycle + 1);
    assert_eq!(again.breakpoints[0].hits, 2);
    rig.settles_at(held.world_ms + 100);
    // State code: GoToBall's line 7 (after net1 and net2 are read), at its
    // line in the generated attacker.lua.
    let path = workspace().join("projects/attacker.hfsm.json");
    let project = runtime::hfsm::Project::load(&path).unwrap();
    let (_, fragments) =
        runtime::hfsm::codegen::generate_mapped(&project, "attacker.hfsm.json").unwrap();
    let line = fragments
        .iter()
        .find(|f| f.json_path == "machines[0].states[1].code")
        .and_then(|f| f.generated_line(7))
        .unwrap();
    set_breakpoints(
        &mut c,
        vec![BreakpointKind::Line {
            script: "attacker".into(),
            line,
        }],
    )
    .unwrap();
    c.debug(DebugCommand::Continue, T).unwrap();
    let in_state = until_paused(&mut c, Duration::from_secs(30));
    let top = &in_state.stack[0];
    assert_eq!(
        (top.source.as_str(), top.line),
        ("attacker.lua", Some(line))
    );
    assert!(top.locals["net1"]["age"].is_number(), "{top:?}");
    assert!(
        in_state.stack.len() >= 2,
        "called by the engine: {:?}",
        in_state.stack
    );
    // Cleared and let go, the robot and its world run on.
    set_breakpoints(&mut c, Vec::new()).unwrap();
    c.debug(DebugCommand::Continue, T).unwrap();
    let before = rig.latest().world_ms;
    eventually("the world did not run again", || {
        rig.latest().world_ms > before
    });
}

#[test]
fn a_match_holds_every_robot_and_the_world_while_one_is_paused_inside_its_script() {
    use protocol::debug::LineStep;
    let m = MatchRig::start("match-line");
    let clock = &m.clock;
    let (mut first, mut other) = (m.client(0), m.client(3));
    std::thread::sleep(Duration::from_millis(300));
    // The first line the goalkeeper's generated HFSM runs every cycle.
    let text = std::fs::read_to_string(workspace().join("projects/goalie.hfsm.json")).unwrap();
    let project = runtime::hfsm::Project::from_json(&text, "goalie.hfsm.json").unwrap();
    let lua = runtime::hfsm::codegen::generate(&project, "goalie.hfsm.json").unwrap();
    let line = 1 + lua
        .lines()
        .position(|l| l.starts_with("local PROJECT"))
        .unwrap() as u32;
    set_breakpoints(
        &mut first,
        vec![BreakpointKind::Line {
            script: "goalie".into(),
            line,
        }],
    )
    .unwrap();
    let paused = until_paused(&mut first, T);
    assert_eq!(paused.stack[0].line, Some(line));
    std::thread::sleep(Duration::from_millis(100));
    let held = *clock.lock().unwrap();
    let other_held = other.debug(DebugCommand::Status, T).unwrap();
    let over = first
        .debug(
            DebugCommand::StepLine {
                step: LineStep::Over,
            },
            T,
        )
        .unwrap();
    assert_eq!(over.stack[0].line, Some(line + 1));
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(*clock.lock().unwrap(), held, "the world moved mid-cycle");
    let still = other.debug(DebugCommand::Status, T).unwrap();
    assert_eq!(still.cycle, other_held.cycle, "another robot ran a cycle");
    // The paused cycle ends: the step it belongs to completes, the world
    // moves exactly one period, and the robot pauses at the boundary.
    set_breakpoints(&mut first, Vec::new()).unwrap();
    let stepped = first.debug(DebugCommand::Step { cycles: 1 }, T).unwrap();
    assert_eq!(stepped.reason.unwrap().kind, "step");
    let end = Instant::now() + T;
    while *clock.lock().unwrap() != held + 100 {
        assert!(Instant::now() < end, "the match did not complete its step");
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(*clock.lock().unwrap(), held + 100, "the match ran on");
    assert_eq!(
        other.debug(DebugCommand::Status, T).unwrap().cycle,
        other_held.cycle,
        "the other robots had run this step's cycle already"
    );
    first.debug(DebugCommand::Continue, T).unwrap();
    eventually("the match did not run again", || {
        *clock.lock().unwrap() > held + 100
    });
    drop(m);
}
