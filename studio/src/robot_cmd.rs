//! The studio's robot commands: `push`, `pull`, `ls`, `run`, `hfsm`,
//! `stop`, `watch`, `record`. Part of the `studio` binary (errors are
//! `anyhow` here), on the library's link client, checks and recorder.

use std::io::Write;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use protocol::TeamKey;
use protocol::debug::{Breakpoint, BreakpointKind, DebugCommand, DebugState, TransitionWhen};
use protocol::studio_to_robot::{Include, ScriptKind};
use protocol::telemetry::TelemetryView;
use runtime::hfsm::Severity;

use studio::check::{behaviors_dir_for, check_lua, check_project};
use studio::link::{Client, Event, LinkError, now_ms, render_rejection};
use studio::terminal;

/// How long a command waits for the robot.
pub const TIMEOUT: Duration = Duration::from_secs(10);

/// `HOST:PORT` to an address.
pub fn resolve(robot: &str) -> anyhow::Result<SocketAddr> {
    studio::link::resolve(robot).with_context(|| format!("--robot {robot}"))
}

/// The team key from a file, else `TCS_TEAM_KEY`, else none.
pub fn team_key(file: Option<&Path>) -> anyhow::Result<Option<TeamKey>> {
    Ok(TeamKey::from_file_or_env(file)?)
}

pub fn connect(robot: &str, key: Option<TeamKey>) -> anyhow::Result<Client> {
    let addr = resolve(robot)?;
    let mut c =
        Client::new(addr, key).with_context(|| format!("cannot open a socket for {addr}"))?;
    c.hello(Duration::from_secs(3))?;
    Ok(c)
}

/// What a file pushes as: (kind, name, source). A project
/// (`*.hfsm.json`) is pushed as it is (the robot generates its Lua); a
/// behavior (`*.lua`) as its source. Anything else is refused, and so is a
/// name that is not a script name (`go2ball.backup.lua`).
pub fn script_of(
    path: &Path,
    behaviors: Option<&Path>,
) -> anyhow::Result<(ScriptKind, String, String)> {
    let file = path.display().to_string();
    let file_name = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (kind, name) = protocol::studio_to_robot::script_name(&file_name)
        .map_err(|e| anyhow::anyhow!("not pushed: {e}"))?;
    if kind == ScriptKind::Project {
        let findings = check_project(path, Some(&behaviors_dir_for(path, behaviors)));
        refuse_on_errors(&findings)?;
        let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {file}"))?;
        return Ok((ScriptKind::Project, name, text));
    }
    let findings = check_lua(path);
    refuse_on_errors(&findings)?;
    let source = std::fs::read_to_string(path).with_context(|| format!("cannot read {file}"))?;
    // A behavior and a generated HFSM file are both Lua scripts to the
    // robot.
    Ok((ScriptKind::Behavior, name, source))
}

fn refuse_on_errors(findings: &[studio::check::FileFinding]) -> anyhow::Result<()> {
    for f in findings {
        eprintln!("{}", f.render());
    }
    if findings.iter().any(|f| f.severity == Severity::Error) {
        bail!("not pushed: fix the errors above first (studio check)");
    }
    Ok(())
}

/// `studio push`: every file, in order; stops at the first rejection.
pub fn push(
    robot: &str,
    key: Option<TeamKey>,
    files: &[PathBuf],
    behaviors: Option<&Path>,
) -> anyhow::Result<()> {
    let scripts: Vec<_> = files
        .iter()
        .map(|f| script_of(f, behaviors))
        .collect::<anyhow::Result<_>>()?;
    let mut c = connect(robot, key)?;
    for (kind, name, source) in scripts {
        match c.push(kind, &name, &source, TIMEOUT) {
            Ok(msg) => println!("{name}: {}", terminal::line(&msg)),
            Err(LinkError::Rejected(r)) => {
                bail!("{name} rejected by the robot: {}", render_rejection(&r))
            }
            Err(e) => return Err(e.into()),
        }
    }
    Ok(())
}

/// `studio hfsm`: push an HFSM (project or generated Lua) and run it.
pub fn hfsm(
    robot: &str,
    key: Option<TeamKey>,
    file: &Path,
    behaviors: Option<&Path>,
) -> anyhow::Result<()> {
    let (kind, name, source) = script_of(file, behaviors)?;
    let mut c = connect(robot, key)?;
    match c.push(kind, &name, &source, TIMEOUT) {
        Ok(msg) => println!("{name}: {}", terminal::line(&msg)),
        Err(LinkError::Rejected(r)) => {
            bail!("{name} rejected by the robot: {}", render_rejection(&r))
        }
        Err(e) => return Err(e.into()),
    }
    println!("{}", terminal::line(&c.run_hfsm(&name, TIMEOUT)?));
    Ok(())
}

/// One line of `watch` output for a frame.
pub fn summary_line(v: &TelemetryView, latency_ms: i64) -> String {
    let b = &v.lps[0];
    let body = match &v.body {
        Some(r) => {
            let halted = r
                .halted
                .as_deref()
                .map(|why| format!(" HALTED ({})", terminal::line(why)))
                .unwrap_or_default();
            format!("{halted} dropped={}", r.dropped)
        }
        None => String::new(),
    };
    format!(
        "t={:.1}s {} {} {} sp=({:.0},{:.0},{:.0}) ball rho={:.0} theta={:.0} anch={:.2} pose=({:.0},{:.0},{:.0}) q={:.2} cycle={}us errors={}{}{body} latency={}ms",
        v.t_ms as f64 / 1000.0,
        if v.behavior.is_empty() {
            "-"
        } else {
            &v.behavior
        },
        v.hfsm_path.as_deref().unwrap_or("-"),
        v.game_state,
        v.setpoints.vlin,
        v.setpoints.vlat,
        v.setpoints.vrot,
        b.rho,
        b.theta,
        b.anchoring,
        v.pose.x,
        v.pose.y,
        v.pose.theta,
        v.pose.quality,
        v.cycle_us,
        v.script_errors,
        if v.stopped { " STOPPED" } else { "" },
        latency_ms
    )
}

/// `studio watch`: print telemetry (and log lines) for `seconds`.
pub fn watch(
    robot: &str,
    key: Option<TeamKey>,
    json: bool,
    seconds: Option<f64>,
    rate: f64,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let mut c = connect(robot, key)?;
    let end = seconds.map(|s| Instant::now() + Duration::from_secs_f64(s));
    let mut renew = Instant::now();
    c.subscribe(rate, Include::default())?;
    let mut frames = 0u64;
    while end.is_none_or(|e| Instant::now() < e) && !runtime::interrupt::requested() {
        if renew.elapsed() > Duration::from_secs(2) {
            c.subscribe(rate, Include::default())?;
            renew = Instant::now();
        }
        match c.next_event(Duration::from_millis(200))? {
            Some(Event::Telemetry { frame, received_ms }) => {
                frames += 1;
                let view = TelemetryView::from(frame.as_ref());
                let latency = received_ms as i64 - view.sent_ms as i64;
                let line = if json {
                    let mut v = serde_json::to_value(&view)?;
                    v["received_ms"] = serde_json::json!(received_ms);
                    v["latency_ms"] = serde_json::json!(latency);
                    v.to_string()
                } else {
                    summary_line(&view, latency)
                };
                // The reader went away (`| head`): a normal end.
                let line = terminal::line(&line);
                if writeln!(out, "{line}").and_then(|()| out.flush()).is_err() {
                    break;
                }
            }
            Some(Event::Log(lines)) => {
                for l in lines {
                    let who = l.behavior.as_deref().unwrap_or("robot");
                    eprintln!(
                        "[{:.1}s {} {:?}] {}",
                        l.t_ms as f64 / 1000.0,
                        terminal::line(who),
                        l.level,
                        terminal::line(&l.text)
                    );
                }
            }
            // `watch` does not ask for tapes.
            Some(Event::Tape { .. }) | None => {}
        }
    }
    let _ = c.unsubscribe();
    if frames == 0 {
        bail!("no telemetry from {robot}");
    }
    Ok(())
}

/// `studio record`: telemetry and log lines with receive timestamps to MCAP.
/// Record the telemetry and log lines of every robot in `robots` to one
/// MCAP file (a channel per robot).
pub fn record(
    robots: &[String],
    key: Option<&TeamKey>,
    path: &Path,
    seconds: Option<f64>,
    rate: f64,
) -> anyhow::Result<u64> {
    let mut clients = Vec::new();
    for r in robots {
        let c = connect(r, key.cloned())?;
        clients.push((c, None::<u32>));
    }
    let mut rec = studio::record::Recorder::create(path)?;
    let end = seconds.map(|s| Instant::now() + Duration::from_secs_f64(s));
    let mut renew = Instant::now();
    // The tapes make the recording re-runnable (`studio replay-diff`).
    let include = Include {
        tape: true,
        ..Include::default()
    };
    for (c, _) in &mut clients {
        c.subscribe(rate, include)?;
    }
    let wait = Duration::from_millis((100 / clients.len().max(1)) as u64);
    // Ctrl+C (when the binary installed the handler) ends the recording
    // cleanly: the file gets its summary.
    while end.is_none_or(|e| Instant::now() < e) && !runtime::interrupt::requested() {
        let again = renew.elapsed() > Duration::from_secs(2);
        if again {
            renew = Instant::now();
        }
        for (c, robot_id) in &mut clients {
            if again {
                c.subscribe(rate, include)?;
            }
            match c.next_event(wait)? {
                Some(Event::Telemetry { frame, received_ms }) => {
                    let view = TelemetryView::from(frame.as_ref());
                    *robot_id = Some(view.robot);
                    rec.telemetry(&c.robot().to_string(), &view, received_ms)?;
                }
                Some(Event::Log(lines)) => {
                    for l in &lines {
                        rec.log(&c.robot().to_string(), robot_id.unwrap_or(0), l, now_ms())?;
                    }
                }
                Some(Event::Tape { tape, received_ms }) => {
                    rec.tape(&c.robot().to_string(), &tape, received_ms)?;
                }
                None => {}
            }
        }
    }
    for (c, _) in &mut clients {
        let _ = c.unsubscribe();
    }
    let n = rec.messages;
    rec.finish()?;
    Ok(n)
}

/// `studio pull`: the robot's source of a script, to `output` exactly or
/// to the terminal with control characters escaped.
pub fn pull(
    robot: &str,
    key: Option<TeamKey>,
    name: &str,
    output: Option<&Path>,
) -> anyhow::Result<()> {
    let mut c = connect(robot, key)?;
    let source = c.pull(name, TIMEOUT)?;
    match output {
        Some(path) => std::fs::write(path, source)
            .with_context(|| format!("cannot write {}", path.display()))?,
        None => print!("{}", terminal::text(&source)),
    }
    Ok(())
}

/// The breakpoints of `studio debug`'s flags.
pub fn breakpoints_of(
    states: &[String],
    transitions: &[String],
    on_error: bool,
    once: bool,
) -> Vec<Breakpoint> {
    let with = |kind| Breakpoint {
        once,
        ..Breakpoint::new(kind)
    };
    states
        .iter()
        .map(|path| with(BreakpointKind::State { path: path.clone() }))
        .chain(transitions.iter().map(|t| {
            // MACHINE/NAME[:fired|tested|true|false]
            let (name, when) = match t.rsplit_once(':') {
                Some((n, "tested")) => (n, TransitionWhen::Tested),
                Some((n, "true")) => (n, TransitionWhen::True),
                Some((n, "false")) => (n, TransitionWhen::False),
                Some((n, "fired")) => (n, TransitionWhen::Fired),
                _ => (t.as_str(), TransitionWhen::Fired),
            };
            with(BreakpointKind::Transition {
                transition: name.to_owned(),
                when,
            })
        }))
        .chain(on_error.then(|| with(BreakpointKind::Error)))
        .collect()
}

/// The line breakpoints of `studio debug --break-line FILE:LINE` (FILE a
/// behavior or generated HFSM file: `go2ball.lua`, `behaviors/go2ball.lua`
/// or the script name `go2ball`).
pub fn line_breakpoints_of(lines: &[String], once: bool) -> anyhow::Result<Vec<Breakpoint>> {
    lines
        .iter()
        .map(|spec| {
            let (file, line) = spec.rsplit_once(':').ok_or_else(|| {
                anyhow::anyhow!("--break-line {spec}: give FILE:LINE, e.g. go2ball.lua:12")
            })?;
            let line: u32 = line.trim().parse().ok().filter(|l| *l > 0).ok_or_else(|| {
                anyhow::anyhow!("--break-line {spec}: '{line}' is not a line number (1 or more)")
            })?;
            let script = protocol::debug::script_name(file.trim());
            if script.is_empty() {
                bail!("--break-line {spec}: name the script file before the ':'");
            }
            Ok(Breakpoint {
                once,
                ..Breakpoint::new(BreakpointKind::Line {
                    script: script.to_owned(),
                    line,
                })
            })
        })
        .collect()
}

/// Print a debugger state: one JSON line, or a line for people.
pub fn print_state(state: &DebugState, json: bool) -> anyhow::Result<()> {
    if json {
        println!("{}", serde_json::to_string(state)?);
        return Ok(());
    }
    let what = match &state.reason {
        Some(r) => format!("paused ({}): {}", r.kind, r.detail),
        None if state.paused => "paused".to_owned(),
        None => "running".to_owned(),
    };
    println!(
        "{} at cycle {} (t {:.1} s), HFSM {}, behavior {}",
        terminal::line(&what),
        state.cycle,
        state.t_ms as f64 / 1000.0,
        terminal::line(state.hfsm_path.as_deref().unwrap_or("-")),
        terminal::line(if state.behavior.is_empty() {
            "-"
        } else {
            &state.behavior
        }),
    );
    for (i, f) in state.stack.iter().enumerate() {
        let at = f.line.map(|l| format!(":{l}")).unwrap_or_default();
        println!(
            "  #{i} {} ({}{at})",
            terminal::line(&f.function),
            terminal::line(&f.source)
        );
        for (name, value) in &f.locals {
            println!(
                "      local {} = {}",
                terminal::line(name),
                terminal::line(&value.to_string())
            );
        }
        for (name, value) in &f.upvalues {
            println!(
                "      upvalue {} = {}",
                terminal::line(name),
                terminal::line(&value.to_string())
            );
        }
    }
    for (expr, value) in &state.watch {
        println!(
            "  watch {} = {}",
            terminal::line(expr),
            terminal::line(&value.to_string())
        );
    }
    for (i, b) in state.breakpoints.iter().enumerate() {
        println!(
            "  breakpoint {}: {}{}{}, {} hit(s)",
            i + 1,
            terminal::line(&b.breakpoint.describe()),
            if b.breakpoint.once { ", once" } else { "" },
            if b.breakpoint.enabled { "" } else { " (off)" },
            b.hits
        );
    }
    Ok(())
}

/// `studio debug`: set the breakpoints, let the robot run, wait until it
/// pauses (an error after `timeout`), and print where it stopped.
pub fn debug(
    c: &mut Client,
    breakpoints: Vec<Breakpoint>,
    timeout: Duration,
    json: bool,
) -> anyhow::Result<()> {
    if breakpoints.is_empty() {
        bail!(
            "no breakpoint: give --break-state, --break-transition, --break-when, --break-line or --break-error"
        );
    }
    c.debug(DebugCommand::SetBreakpoints { breakpoints }, TIMEOUT)?;
    c.debug(DebugCommand::Continue, TIMEOUT)?;
    let until = Instant::now() + timeout;
    loop {
        let state = c.debug(DebugCommand::Status, TIMEOUT)?;
        if state.paused {
            return print_state(&state, json);
        }
        if Instant::now() >= until || runtime::interrupt::requested() {
            bail!(
                "no breakpoint hit within {:.0} s (the robot runs on, breakpoints set; `studio breakpoints --clear` removes them)",
                timeout.as_secs_f64()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// How long a step of `cycles` may take to be answered (100 ms cycles,
/// and room for a slow robot).
pub fn step_timeout(cycles: u32) -> Duration {
    TIMEOUT + Duration::from_millis(100) * cycles.saturating_mul(2)
}
