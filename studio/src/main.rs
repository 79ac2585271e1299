//! `studio` — ThinkingCap Studio's command line.

// The doc comments are the CLI help text, shown verbatim: no Markdown.
#![allow(clippy::doc_markdown)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use protocol::debug::DebugCommand;

use robot_cmd::{TIMEOUT, connect, team_key};
use studio::check::check_paths;
use studio::gen_cmd::{GenOutcome, gen_project};
use studio::terminal;

mod diff_cmd;
mod fmt_cmd;
mod robot_cmd;
mod whatif_cmd;

#[derive(Parser)]
#[command(
    name = "studio",
    version,
    about = "ThinkingCap Studio: the HFSM editor (run without a command) and its headless twins",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    gui: GuiArgs,
}

/// Opening the studio's window.
#[derive(clap::Args)]
struct GuiArgs {
    /// The project to open (default: the last one, else projects/attacker.hfsm.json).
    project: Option<PathBuf>,
    /// Do not start the embedded simulated robot.
    #[arg(long)]
    no_robot: bool,
    /// How many simulated attackers to start (each on its own field).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=8))]
    simulated: u8,
    /// Open this recording (.mcap) in the monitor's replay.
    #[arg(long, value_name = "FILE.mcap")]
    replay: Option<PathBuf>,
    /// Behaviors directory (default: behaviors/ beside the project's folder).
    #[arg(long)]
    behaviors: Option<PathBuf>,
    /// The team key for robots you add (else the environment variable TCS_TEAM_KEY).
    #[arg(long)]
    key_file: Option<PathBuf>,
    /// Print the time to the first frame and to the robot's first
    /// telemetry on screen, then quit (for measuring cold start).
    #[arg(long, hide = true)]
    exit_after_first_frame: bool,
}

/// The workspace folder: where `projects/` and `behaviors/` are. The
/// current directory when it has them, else the source tree's.
fn workspace_dir() -> PathBuf {
    let here = PathBuf::from(".");
    if here.join("projects").is_dir() && here.join("behaviors").is_dir() {
        return here;
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn run_gui(args: GuiArgs, process_start: std::time::Instant) -> ExitCode {
    let key = match team_key(args.key_file.as_deref()) {
        Ok(k) => k,
        Err(e) => {
            eprintln!("studio: {}", runtime::error_chain(e.as_ref()));
            return ExitCode::from(2);
        }
    };
    if let Some(p) = &args.project
        && !p.is_file()
    {
        eprintln!(
            "studio: {} does not exist (studio PROJECT.hfsm.json)",
            p.display()
        );
        return ExitCode::from(2);
    }
    let mut options = studio::app::StartOptions::new(&workspace_dir());
    options.project = args.project;
    options.embedded_robot = !args.no_robot;
    options.simulated = usize::from(args.simulated);
    let replay = args.replay;
    options.behaviors = args.behaviors;
    options.key = key;
    let exit_after_first_frame = args.exit_after_first_frame;
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_app_id("thinkingcap-studio")
            .with_inner_size([1600.0, 950.0])
            .with_min_inner_size([900.0, 600.0]),
        renderer: eframe::Renderer::Glow,
        ..eframe::NativeOptions::default()
    };
    let result = eframe::run_native(
        "ThinkingCap Studio",
        native,
        Box::new(move |cc| {
            let mut app = studio::app::StudioApp::new(cc, options);
            if let Some(r) = &replay {
                app.open_recording(r);
            }
            if exit_after_first_frame {
                return Ok(Box::new(FirstFrame {
                    app,
                    process_start,
                    painted: false,
                    reported: false,
                    first_ms: None,
                }));
            }
            Ok(Box::new(app))
        }),
    );
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!(
                "studio: cannot open the window: {e} (no display? the headless commands are listed by studio --help)"
            );
            ExitCode::from(1)
        }
    }
}

/// The studio that quits once its first frame is on screen, printing how
/// long that took from process start (cold start) and from the app's
/// construction.
struct FirstFrame {
    app: studio::app::StudioApp,
    process_start: std::time::Instant,
    /// The first frame has been laid out; it is painted before the next
    /// `ui` call, which is where the time is taken.
    painted: bool,
    reported: bool,
    first_ms: Option<f64>,
}

impl eframe::App for FirstFrame {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if self.reported {
            return;
        }
        if self.painted && self.first_ms.is_none() {
            let app_ms = self
                .app
                .first_frame
                .map_or(0.0, |t| t.as_secs_f64() * 1000.0);
            let ms = self.process_start.elapsed().as_secs_f64() * 1000.0;
            println!(
                "first frame on screen after {ms:.0} ms from process start ({app_ms:.0} ms from app construction to its layout)"
            );
            self.first_ms = Some(ms);
        }
        if let Some(first) = self.first_ms {
            // Then the first live telemetry of the embedded robot, if any.
            let live = self
                .app
                .robots
                .selected()
                .is_none_or(|c| c.status().telemetry().is_some());
            if live {
                self.reported = true;
                if self.app.robots.selected().is_some() {
                    let ms = self.process_start.elapsed().as_secs_f64() * 1000.0;
                    println!(
                        "first robot telemetry on screen after {ms:.0} ms from process start ({:.0} ms after the window's first frame)",
                        ms - first
                    );
                }
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
                return;
            }
        }
        eframe::App::ui(&mut self.app, ui, frame);
        if self.app.first_frame.is_some() {
            self.painted = true;
            ui.ctx().request_repaint();
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Generate the single Lua file of an HFSM project (refused while it has errors).
    Gen {
        /// The project (.hfsm.json).
        project: PathBuf,
        /// Output file (default: next to the project, .hfsm.json -> .lua).
        #[arg(short = 'o', long = "output")]
        output: Option<PathBuf>,
        /// Behaviors directory for setBehavior checks (default: behaviors/ beside the project's folder).
        #[arg(long)]
        behaviors: Option<PathBuf>,
    },
    /// Check projects (.json) and behavior files (.lua); exit status 1 on errors.
    Check {
        /// Files or directories.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Print the findings as a JSON array.
        #[arg(long)]
        json: bool,
        /// Behaviors directory for setBehavior checks.
        #[arg(long)]
        behaviors: Option<PathBuf>,
    },
    /// Push behaviors, generated HFSM files or HFSM projects to a robot (checked here first).
    Push {
        #[command(flatten)]
        robot: RobotArgs,
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Behaviors directory for the checks of projects.
        #[arg(long)]
        behaviors: Option<PathBuf>,
    },
    /// Print the robot's current source of a script (control characters
    /// escaped for the terminal; `-o FILE` writes it exactly).
    Pull {
        #[command(flatten)]
        robot: RobotArgs,
        name: String,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// List the robot's scripts with their content hashes.
    Ls {
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Run one behavior alone on the robot.
    Run {
        #[command(flatten)]
        robot: RobotArgs,
        behavior: String,
    },
    /// Push an HFSM (project or generated Lua) and run it.
    Hfsm {
        #[command(flatten)]
        robot: RobotArgs,
        file: PathBuf,
        #[arg(long)]
        behaviors: Option<PathBuf>,
    },
    /// Stop the robot: zero set-points until a run command.
    Stop {
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Print the robot's telemetry (and its log on stderr).
    Watch {
        #[command(flatten)]
        robot: RobotArgs,
        /// One JSON object per frame.
        #[arg(long)]
        json: bool,
        /// Stop after this many seconds.
        #[arg(long)]
        seconds: Option<f64>,
        /// Frames per second asked for.
        #[arg(long, default_value_t = 10.0)]
        rate: f64,
    },
    /// Set breakpoints, let the robot run until one stops it, and print
    /// where it stopped (exit status 1 when none does within --timeout).
    Debug {
        #[command(flatten)]
        robot: RobotArgs,
        /// Stop on entering a state: a path or a prefix of whole segments
        /// (Attacker/Score stops in Attacker/Score/Align).
        #[arg(long = "break-state", value_name = "PATH")]
        states: Vec<String>,
        /// Stop on a transition, MACHINE/NAME; add :tested, :true or
        /// :false to stop when it is tested (default: when it fires).
        #[arg(long = "break-transition", value_name = "MACHINE/NAME[:WHEN]")]
        transitions: Vec<String>,
        /// Stop on a script error.
        #[arg(long)]
        break_error: bool,
        /// Stop when a read-only Lua expression is true after a cycle,
        /// e.g. 'chaos.lps_getLpo(BALL).rho < 300'.
        #[arg(long = "break-when", value_name = "LUA_EXPR")]
        when: Vec<String>,
        /// Pause inside a script when this line is about to run:
        /// FILE:LINE of a behavior or generated HFSM file (go2ball.lua:12);
        /// the snapshot then has the call stack with locals.
        #[arg(long = "break-line", value_name = "FILE:LINE")]
        lines: Vec<String>,
        /// Only while the HFSM is at or below this state (for --break-when).
        #[arg(long = "when-in", value_name = "PATH")]
        when_in: Option<String>,
        /// Watch a read-only Lua expression: its value comes with the
        /// snapshot (repeat for several).
        #[arg(long = "watch", value_name = "LUA_EXPR")]
        watch: Vec<String>,
        /// Each breakpoint stops the robot once, then turns itself off.
        #[arg(long)]
        once: bool,
        /// Seconds to wait for a stop.
        #[arg(long, default_value_t = 30.0)]
        timeout: f64,
        #[arg(long)]
        json: bool,
    },
    /// Run a paused (or running) robot exactly N cycles, then pause it and
    /// print where it is (a simulation's world steps with it).
    Step {
        #[command(flatten)]
        robot: RobotArgs,
        #[arg(long, default_value_t = 1)]
        cycles: u32,
        /// Paused inside a script: to its next line (calls run through).
        #[arg(long, conflicts_with_all = ["into", "out", "cycles"])]
        over: bool,
        /// Paused inside a script: to the next line that runs, into calls.
        #[arg(long, conflicts_with_all = ["over", "out", "cycles"])]
        into: bool,
        /// Paused inside a script: until the function returns.
        #[arg(long, conflicts_with_all = ["over", "into", "cycles"])]
        out: bool,
        #[arg(long)]
        json: bool,
    },
    /// Let a paused robot run on (until a breakpoint).
    Continue {
        #[command(flatten)]
        robot: RobotArgs,
        #[arg(long)]
        json: bool,
    },
    /// Pause the robot at its next cycle boundary (zero walk, no kick)
    /// and print where it is.
    Pause {
        #[command(flatten)]
        robot: RobotArgs,
        #[arg(long)]
        json: bool,
    },
    /// Evaluate a read-only Lua expression on the robot, now, and print
    /// its value as JSON (exit status 1 when it does not compile, writes,
    /// or fails).
    Eval {
        #[command(flatten)]
        robot: RobotArgs,
        /// E.g. 'chaos.lps_getLpo(BALL).rho'.
        expr: String,
    },
    /// List the robot's breakpoints with their hit counts, or clear them.
    Breakpoints {
        #[command(flatten)]
        robot: RobotArgs,
        #[arg(long)]
        clear: bool,
        #[arg(long)]
        json: bool,
    },
    /// Record the telemetry of one or more robots to one MCAP file.
    Record {
        /// A robot, HOST:PORT (repeat for several; one file, a channel each).
        #[arg(long = "robot", required = true)]
        robots: Vec<String>,
        /// The team key (else the environment variable TCS_TEAM_KEY).
        #[arg(long)]
        key_file: Option<PathBuf>,
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        #[arg(long)]
        seconds: Option<f64>,
        #[arg(long, default_value_t = 10.0)]
        rate: f64,
    },
    /// Re-run an HFSM project and behaviors (e.g. your edited working
    /// copy) on a recording's inputs, cycle by cycle, and compare their
    /// decisions with the recorded ones. Open loop: the recorded world
    /// does not react to the new decisions.
    ReplayDiff(whatif_cmd::ReplayDiffArgs),
    /// Turn a recorded moment into a scenario file (the world, game state,
    /// robots with their scripts' state, a duration and a success
    /// condition) that `robot scenario FILE --runs K --seed N` runs.
    ScenarioFrom(whatif_cmd::ScenarioFromArgs),
    /// Rewrite project files in canonical form (the form the studio saves:
    /// loading and saving changes nothing); --check names the files that
    /// are not and exits with 1.
    Fmt(fmt_cmd::FmtArgs),
    /// Compare two projects: machines, states and transitions added,
    /// removed, renamed or changed (code as a line diff); exit 0 when
    /// equal, 1 when different, 2 on error.
    Diff(diff_cmd::DiffArgs),
}

#[derive(clap::Args)]
struct RobotArgs {
    /// The robot, HOST:PORT.
    #[arg(long)]
    robot: String,
    /// The team key (else the environment variable TCS_TEAM_KEY).
    #[arg(long)]
    key_file: Option<PathBuf>,
}

fn robot_command(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Push {
            robot,
            files,
            behaviors,
        } => robot_cmd::push(
            &robot.robot,
            team_key(robot.key_file.as_deref())?,
            &files,
            behaviors.as_deref(),
        ),
        Command::Pull {
            robot,
            name,
            output,
        } => robot_cmd::pull(
            &robot.robot,
            team_key(robot.key_file.as_deref())?,
            &name,
            output.as_deref(),
        ),
        Command::Ls { robot } => {
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            for s in c.list(TIMEOUT)? {
                println!(
                    "{}\t{}\t{} bytes",
                    terminal::line(&s.name),
                    terminal::line(&s.hash),
                    s.bytes
                );
            }
            Ok(())
        }
        Command::Run { robot, behavior } => {
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            println!("{}", terminal::line(&c.run_behavior(&behavior, TIMEOUT)?));
            Ok(())
        }
        Command::Hfsm {
            robot,
            file,
            behaviors,
        } => robot_cmd::hfsm(
            &robot.robot,
            team_key(robot.key_file.as_deref())?,
            &file,
            behaviors.as_deref(),
        ),
        Command::Stop { robot } => {
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            println!("{}", terminal::line(&c.stop(TIMEOUT)?));
            Ok(())
        }
        Command::Watch {
            robot,
            json,
            seconds,
            rate,
        } => {
            let key = team_key(robot.key_file.as_deref())?;
            // Ctrl+C unsubscribes before it ends the watch.
            if let Err(e) = runtime::interrupt::install() {
                eprintln!(
                    "studio: cannot catch Ctrl+C ({e}); it would end the watch without unsubscribing (the robot stops sending after about 10 s)"
                );
            }
            robot_cmd::watch(
                &robot.robot,
                key,
                json,
                seconds,
                rate,
                &mut std::io::stdout().lock(),
            )
        }
        Command::Record {
            robots,
            key_file,
            output,
            seconds,
            rate,
        } => {
            let key = team_key(key_file.as_deref())?;
            // Ctrl+C ends the recording with its summary written.
            if let Err(e) = runtime::interrupt::install() {
                eprintln!(
                    "studio: cannot catch Ctrl+C ({e}); it would leave {} without its summary",
                    output.display()
                );
            }
            let n = robot_cmd::record(&robots, key.as_ref(), &output, seconds, rate)?;
            eprintln!("{n} messages recorded to {}", output.display());
            Ok(())
        }
        c @ (Command::Debug { .. }
        | Command::Step { .. }
        | Command::Continue { .. }
        | Command::Pause { .. }
        | Command::Breakpoints { .. }
        | Command::Eval { .. }) => debug_command(c),
        // Not robot commands: `main` runs them.
        _ => Ok(()),
    }
}

/// The debugger's commands: `debug`, `step`, `continue`, `pause`,
/// `breakpoints`.
fn debug_command(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Debug {
            robot,
            states,
            transitions,
            break_error,
            when,
            lines,
            when_in,
            watch,
            once,
            timeout,
            json,
        } => {
            if !(timeout > 0.0 && timeout.is_finite()) {
                anyhow::bail!("--timeout must be a positive number of seconds");
            }
            let mut breakpoints =
                robot_cmd::breakpoints_of(&states, &transitions, break_error, once);
            breakpoints.extend(robot_cmd::line_breakpoints_of(&lines, once)?);
            breakpoints.extend(when.into_iter().map(|expr| protocol::debug::Breakpoint {
                once,
                ..protocol::debug::Breakpoint::new(protocol::debug::BreakpointKind::When {
                    expr,
                    state: when_in.clone(),
                })
            }));
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            if let Err(e) = runtime::interrupt::install() {
                eprintln!("studio: cannot catch Ctrl+C ({e}); it ends the wait at once");
            }
            c.debug(DebugCommand::Watch { expressions: watch }, TIMEOUT)?;
            robot_cmd::debug(
                &mut c,
                breakpoints,
                std::time::Duration::from_secs_f64(timeout),
                json,
            )
        }
        Command::Step {
            robot,
            cycles,
            over,
            into,
            out,
            json,
        } => {
            use protocol::debug::LineStep;
            let line_step = [
                (over, LineStep::Over),
                (into, LineStep::Into),
                (out, LineStep::Out),
            ]
            .into_iter()
            .find_map(|(on, step)| on.then_some(step));
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            let state = match line_step {
                Some(step) => c.debug(DebugCommand::StepLine { step }, TIMEOUT)?,
                None => c.debug(
                    DebugCommand::Step { cycles },
                    robot_cmd::step_timeout(cycles),
                )?,
            };
            robot_cmd::print_state(&state, json)
        }
        Command::Continue { robot, json } => {
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            robot_cmd::print_state(&c.debug(DebugCommand::Continue, TIMEOUT)?, json)
        }
        Command::Pause { robot, json } => {
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            robot_cmd::print_state(&c.debug(DebugCommand::Pause, TIMEOUT)?, json)
        }
        Command::Eval { robot, expr } => {
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            let state = c.debug(DebugCommand::Eval { expr }, TIMEOUT)?;
            let value = state.eval.unwrap_or(serde_json::Value::Null);
            println!("{}", terminal::line(&value.to_string()));
            Ok(())
        }
        Command::Breakpoints { robot, clear, json } => {
            let mut c = connect(&robot.robot, team_key(robot.key_file.as_deref())?)?;
            let command = if clear {
                DebugCommand::SetBreakpoints {
                    breakpoints: Vec::new(),
                }
            } else {
                DebugCommand::Status
            };
            robot_cmd::print_state(&c.debug(command, TIMEOUT)?, json)
        }
        _ => Ok(()),
    }
}

fn main() -> ExitCode {
    let process_start = std::time::Instant::now();
    let cli = Cli::parse();
    let Some(command) = cli.command else {
        return run_gui(cli.gui, process_start);
    };
    match command {
        c @ (Command::Push { .. }
        | Command::Pull { .. }
        | Command::Ls { .. }
        | Command::Run { .. }
        | Command::Hfsm { .. }
        | Command::Stop { .. }
        | Command::Watch { .. }
        | Command::Debug { .. }
        | Command::Step { .. }
        | Command::Continue { .. }
        | Command::Pause { .. }
        | Command::Breakpoints { .. }
        | Command::Eval { .. }
        | Command::Record { .. }) => match robot_command(c) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                // Errors may carry a robot's words.
                eprintln!(
                    "studio: {}",
                    terminal::text(&runtime::error_chain(e.as_ref()))
                );
                ExitCode::from(1)
            }
        },
        Command::Gen {
            project,
            output,
            behaviors,
        } => match gen_project(&project, output.as_deref(), behaviors.as_deref()) {
            Ok(GenOutcome::Written { path, warnings }) => {
                for w in &warnings {
                    eprintln!("{}", w.render());
                }
                println!("{}", path.display());
                ExitCode::SUCCESS
            }
            Ok(GenOutcome::Refused(findings)) => {
                for f in &findings {
                    eprintln!("{}", f.render());
                }
                eprintln!(
                    "studio gen: {} not generated: fix the errors above",
                    project.display()
                );
                ExitCode::from(1)
            }
            Err(e) => {
                eprintln!("studio gen: {}: {e}", project.display());
                ExitCode::from(2)
            }
        },
        Command::ReplayDiff(args) => whatif_cmd::replay_diff(&args),
        Command::ScenarioFrom(args) => whatif_cmd::scenario_from(&args),
        Command::Fmt(args) => fmt_cmd::fmt(&args),
        Command::Diff(args) => diff_cmd::run(&args),
        Command::Check {
            paths,
            json,
            behaviors,
        } => {
            for p in &paths {
                if !p.exists() {
                    eprintln!("studio check: {} does not exist", p.display());
                    return ExitCode::from(2);
                }
            }
            let findings = check_paths(&paths, behaviors.as_deref());
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&findings).unwrap_or_default()
                );
            } else {
                for f in &findings {
                    println!("{}", f.render());
                }
            }
            if findings
                .iter()
                .any(|f| f.severity == runtime::hfsm::Severity::Error)
            {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}
