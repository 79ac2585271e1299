//! The `robot` command line: parses the arguments and runs the harness's
//! library (the single-robot runner, the ROS 2 robot, the match, the
//! scenarios, the fuzzy tools). The binary's own code, in the library
//! only so that a test can run the very command line in a child process
//! of its own: errors are `anyhow` here and typed everywhere else.

// The doc comments are the CLI help text, shown verbatim: no Markdown.
#![allow(clippy::doc_markdown)]

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};

use crate::cycle::ControllerConfig;
use crate::gamecontroller;
use crate::lua::LoadStrategy;
use crate::matchplay::TeamScripts;
use crate::runner::{SimRunConfig, SimRunner};
use crate::scenario;
use crate::tcm::TcmConfig;
use crate::tcm::udp::TeamSocket;

#[derive(Parser)]
#[command(
    name = "robot",
    version,
    about = "ThinkingCap robot runtime (simulated body)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// What every robot harness takes: the scripts, the studio link, the
/// referee, the team and the scripts' limits.
#[derive(clap::Args)]
struct RobotArgs {
    /// The low-level behavior to run (a file BEHAVIOR.lua in the behaviors
    /// directory); with --hfsm, the one run while the HFSM selects none.
    #[arg(long)]
    behavior: Option<String>,
    /// Run an HFSM (a project .hfsm.json or its generated .lua) as the
    /// high-level step each cycle, before the HBM.
    #[arg(long)]
    hfsm: Option<PathBuf>,
    /// The behaviors directory (default: ./behaviors, else the workspace's).
    #[arg(long)]
    behaviors: Option<PathBuf>,
    /// Serve studios on this UDP address (e.g. 127.0.0.1:7700).
    #[arg(long)]
    listen: Option<std::net::SocketAddr>,
    /// The team key (else the environment variable TCS_TEAM_KEY); without
    /// one, only studios on loopback are accepted.
    #[arg(long)]
    key_file: Option<PathBuf>,
    /// SPL team number (GameController packets that list neither team
    /// as this one are ignored).
    #[arg(long, default_value_t = 1)]
    team: u8,
    /// SPL player number (1 = goalkeeper).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=20))]
    player: u8,
    /// UDP port the GameController's packets arrive on (they set the
    /// game state and penalties; the status goes back to port 3939).
    #[arg(long, default_value_t = gamecontroller::GAMECONTROLLER_PORT)]
    gamecontroller_port: u16,
    /// Do not listen to a GameController.
    #[arg(long)]
    no_gamecontroller: bool,
    /// Talk to teammates (roles, ball booking, team ball) over UDP on this
    /// port; the flag alone takes 10000 + team, as in the SPL. Messages
    /// are broadcast on it unless --mate is given.
    #[arg(long, num_args = 0..=1, value_name = "PORT")]
    // clap's way to say "absent / given alone / given with a value".
    #[allow(clippy::option_option)]
    team_port: Option<Option<u16>>,
    /// A teammate's address (repeatable; implies --team-port): messages go
    /// to each instead of the broadcast address.
    #[arg(long = "mate")]
    mates: Vec<std::net::SocketAddr>,
    /// How behavior scripts are loaded (paper §3.2).
    #[arg(long, default_value_t = LoadStrategy::Bytecode)]
    script_cache: LoadStrategy,
    /// Do not echo Lua prints and script errors to stderr.
    #[arg(long)]
    quiet: bool,
    /// The scripts' limits as JSON (any of the fields of the README's
    /// table; the others keep their defaults).
    #[arg(long, value_name = "FILE.json")]
    lua_limits: Option<PathBuf>,
    /// The behavior that stands in for a disabled script ("" for none:
    /// the robot then stands still).
    #[arg(long, default_value = "stand")]
    fallback: String,
}

/// A harness's robot, as its flags say.
struct RobotSetup {
    dir: PathBuf,
    controller: ControllerConfig,
    key: Option<protocol::TeamKey>,
    gamecontroller: Option<gamecontroller::GcConfig>,
    /// Team communication: its config and socket, when asked for.
    team: Option<(TcmConfig, TeamSocket)>,
}

impl RobotArgs {
    /// Check the flags and build what they describe; `default_behavior`
    /// runs without --behavior and --hfsm.
    fn setup(&self, default_behavior: &str) -> anyhow::Result<RobotSetup> {
        let lua = match &self.lua_limits {
            Some(path) => read_limits(path)?,
            None => crate::lua::LuaLimits::default(),
        };
        let key = protocol::TeamKey::from_file_or_env(self.key_file.as_deref())?;
        let dir = self
            .behaviors
            .clone()
            .unwrap_or_else(scenario::default_behaviors_dir);
        let behavior = self.behavior.clone().unwrap_or_else(|| {
            if self.hfsm.is_some() {
                String::new()
            } else {
                default_behavior.to_owned()
            }
        });
        let path = dir.join(format!("{behavior}.lua"));
        anyhow::ensure!(
            behavior.is_empty() || path.is_file(),
            "behavior '{behavior}' not found: {} does not exist",
            path.display()
        );
        let team = if self.team_port.is_some() || !self.mates.is_empty() {
            let socket = mates_socket(self.team_port.flatten(), self.team, self.mates.clone())?;
            Some((TcmConfig::new(self.team, self.player), socket))
        } else {
            None
        };
        Ok(RobotSetup {
            controller: ControllerConfig {
                behavior,
                player: self.player,
                lua,
                fallback: (!self.fallback.is_empty()).then(|| self.fallback.clone()),
                ..ControllerConfig::default()
            },
            dir,
            key,
            gamecontroller: (!self.no_gamecontroller).then(|| gamecontroller::GcConfig {
                port: self.gamecontroller_port,
                ..gamecontroller::GcConfig::new(self.team, self.player)
            }),
            team,
        })
    }
}

#[derive(clap::Args)]
struct SimArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Simulated seconds to run (default 30; with --listen, until stopped).
    #[arg(long)]
    seconds: Option<f64>,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Run in real time instead of as fast as possible.
    #[arg(long)]
    realtime: bool,
    /// Write one JSON object per cycle to this file.
    #[arg(long)]
    trace: Option<PathBuf>,
    /// Record the run to this MCAP file: telemetry, the cycles' tapes
    /// (for studio replay-diff), the simulator's truth (for robot fork),
    /// the Foxglove scene, and the scripts.
    #[arg(long, value_name = "FILE.mcap")]
    record: Option<PathBuf>,
}

#[derive(clap::Args)]
struct Ros2Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// The body's configuration (TOML): topic names, frames, class ids,
    /// timeouts, interfaces; see the README's "On a real robot".
    #[arg(long, value_name = "ros2.toml")]
    config: Option<PathBuf>,
    /// The node's namespace (overrides the file's), e.g. /robot1.
    #[arg(long, value_name = "/NAME")]
    namespace: Option<String>,
    /// The DDS domain (overrides the file's; else ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    domain_id: Option<u16>,
    /// Use only the network interface with this address for DDS
    /// (repeatable; overrides the file's `interfaces`), e.g. 127.0.0.1.
    #[arg(long = "interface", value_name = "ADDR")]
    interfaces: Vec<std::net::IpAddr>,
    /// Stand in INITIAL until a GameController packet arrives, as at a
    /// competition (without it the robot plays until one does).
    #[arg(long)]
    wait_for_gamecontroller: bool,
    /// Seconds to run (default: until stopped).
    #[arg(long)]
    seconds: Option<f64>,
}

/// Read and check a `--lua-limits` file.
fn read_limits(path: &std::path::Path) -> anyhow::Result<crate::lua::LuaLimits> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read --lua-limits {}", path.display()))?;
    let mut de = serde_json::Deserializer::from_str(&text);
    let limits: crate::lua::LuaLimits = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    de.end()
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    limits
        .validate()
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(limits)
}

#[derive(clap::Args)]
struct ForkArgs {
    /// The recording (.mcap).
    recording: PathBuf,
    /// The moment, seconds from the start of the recording.
    #[arg(long)]
    at: f64,
    /// The robot whose scripts change, by its name in the recording
    /// (its id; default: the first).
    #[arg(long)]
    robot: Option<String>,
    /// Simulated seconds each arm runs.
    #[arg(long, default_value_t = 10.0)]
    seconds: f64,
    /// The fork arm's HFSM project (default: the recorded one).
    #[arg(long)]
    hfsm: Option<PathBuf>,
    /// The fork arm's behaviors directory (default: the recorded one).
    #[arg(long)]
    behaviors: Option<PathBuf>,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// One JSON line instead of words.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct MatchArgs {
    /// The home team's folder: its behaviors/ and its
    /// projects/fieldplayer.hfsm.json and projects/goalie.hfsm.json.
    #[arg(long, value_name = "DIR", conflicts_with = "home")]
    home_team: Option<PathBuf>,
    /// The away team's folder.
    #[arg(long, value_name = "DIR", conflicts_with = "away")]
    away_team: Option<PathBuf>,
    /// The home field players' HFSM project (with --behaviors and
    /// --goalie), instead of --home-team.
    #[arg(long)]
    home: Option<PathBuf>,
    /// The away field players' HFSM project, instead of --away-team.
    #[arg(long)]
    away: Option<PathBuf>,
    /// The goalkeepers' HFSM of a side given by its project (default:
    /// projects/goalie.hfsm.json).
    #[arg(long)]
    goalie: Option<PathBuf>,
    /// Robots per team, the goalkeeper included.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u8).range(1..=5))]
    players: u8,
    #[arg(long, default_value_t = 10.0)]
    minutes: f64,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[arg(long)]
    realtime: bool,
    /// Serve studios: robot k (home first) on 127.0.0.1:BASE+k.
    #[arg(long)]
    listen_base: Option<u16>,
    /// The behaviors of a side given by its project (default: ./behaviors).
    #[arg(long)]
    behaviors: Option<PathBuf>,
    /// Lose this share of the team messages (0..1, seeded).
    #[arg(long, default_value_t = 0.0)]
    loss: f64,
    #[command(flatten)]
    penalties: PenaltyArgs,
    /// Record the match to this MCAP file (every robot's telemetry and
    /// tapes, the simulator's truth, the Foxglove scene, the scripts).
    #[arg(long, value_name = "FILE.mcap")]
    record: Option<PathBuf>,
    /// Write every robot's role changes to this file, one JSON line each
    /// (time, team, player, from, to, game state, the ball and its speed).
    #[arg(long, value_name = "FILE.jsonl")]
    roles_log: Option<PathBuf>,
    /// Stop the match as void once it has taken this many seconds of wall
    /// time (default: 30 a simulated minute, at least 60; 0: no limit; a
    /// match in real time has none).
    #[arg(long, value_name = "SECS")]
    time_limit: Option<u64>,
}

/// The wall-clock limit of a simulated match: the one given (0: none),
/// else the default for its length.
fn time_limit(given: Option<u64>, minutes: f64) -> Option<std::time::Duration> {
    match given {
        Some(0) => None,
        Some(s) => Some(std::time::Duration::from_secs(s)),
        None => Some(crate::tournament::default_time_limit(minutes)),
    }
}

/// Whether the built-in referee calls penalties; the last flag given wins.
#[derive(clap::Args)]
struct PenaltyArgs {
    /// The built-in referee calls penalties (the default): illegal
    /// defender (a field player in its own goal area) and leaving the
    /// field, each a 30 s removal.
    #[arg(long, overrides_with = "no_penalties")]
    penalties: bool,
    /// The referee calls no penalties.
    #[arg(long, overrides_with = "penalties")]
    no_penalties: bool,
}

impl PenaltyArgs {
    fn called(&self) -> bool {
        !self.no_penalties
    }
}

#[derive(clap::Args)]
struct TournamentArgs {
    /// The home team's folder (behaviors/ and projects/).
    #[arg(long, value_name = "DIR", required_unless_present = "merge")]
    home_team: Option<PathBuf>,
    /// The away team's folder.
    #[arg(long, value_name = "DIR", required_unless_present = "merge")]
    away_team: Option<PathBuf>,
    /// The seeds, one match each: FIRST-LAST (inclusive) or one seed.
    #[arg(long, default_value = "1-20")]
    seeds: String,
    #[arg(long, default_value_t = 10.0)]
    minutes: f64,
    /// Robots per team, the goalkeeper included.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u8).range(1..=5))]
    players: u8,
    /// Matches played at once (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    #[command(flatten)]
    penalties: PenaltyArgs,
    /// Print the summary as one JSON line.
    #[arg(long)]
    json: bool,
    /// Print one self-contained `robot match` command line per seed and
    /// play nothing.
    #[arg(long, conflicts_with = "merge")]
    plan: bool,
    /// Summarise the JSON lines of matches (a file, or - for standard
    /// input) instead of playing.
    #[arg(long, value_name = "RESULTS.jsonl")]
    merge: Option<PathBuf>,
    /// A match that takes longer than this many seconds of wall time is
    /// stopped and void (default: 30 a simulated minute, at least 60; 0:
    /// no limit).
    #[arg(long, value_name = "SECS")]
    time_limit: Option<u64>,
}

#[derive(Subcommand)]
enum Command {
    /// Run one simulated robot headless and print a JSON summary line.
    Sim(Box<SimArgs>),
    /// Run one robot on a ROS 2 body (any robot that walks on a Twist and
    /// publishes odometry and detections), in real time until stopped,
    /// with the studio link, the GameController, team communication and
    /// hot reload. Prints a JSON summary line at the end.
    Ros2(Box<Ros2Args>),
    /// Play a simulated match: two teams of robot runtimes in one world,
    /// refereed through real GameController packets; prints a JSON summary.
    Match(Box<MatchArgs>),
    /// Play one match per seed between two team folders on several
    /// threads and print the summary (wins, draws, goals, the mean goal
    /// difference with its 95 % confidence interval, every match). With
    /// --plan, print one command line per match instead (to run with GNU
    /// parallel, a Slurm array, ...); with --merge, summarise the JSON
    /// lines those commands printed.
    Tournament(TournamentArgs),
    /// Fork the simulation from a recorded moment: put the world in its
    /// state (the simulator's truth, else the robots' estimates), then
    /// run two arms with the same seed — the recorded scripts and the
    /// given ones for one robot — and compare them. Closed loop: the world
    /// reacts.
    Fork(ForkArgs),
    /// Fuzzy-logic tools.
    Fuzzy {
        #[command(subcommand)]
        command: FuzzyCommand,
    },
    /// Run a named scenario, or a scenario file (NAME.scenario.json, made
    /// from a recording by `studio scenario-from`), for one or more seeds
    /// and print a JSON report (exit status 1 when a run failed).
    Scenario {
        /// One of: lookball, faceball, go2ball, alignbnet1, dokick, gm_lookball,
        /// gm_go2ball, shots, cdb, score; or a .scenario.json file.
        name: String,
        /// First seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Number of runs (seeds seed, seed+1, ...).
        #[arg(long, default_value_t = 1)]
        runs: u64,
        #[arg(long)]
        behaviors: Option<PathBuf>,
        /// The HFSM the scenario runs (score: default projects/attacker.hfsm.json).
        #[arg(long)]
        hfsm: Option<PathBuf>,
        /// Defend the net with the opponent's goalkeeper (score).
        #[arg(long)]
        goalie: bool,
        /// Where a scenario file's projects are found by name (default:
        /// ./projects, else the workspace's).
        #[arg(long)]
        projects: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum FuzzyCommand {
    /// Evaluate a Mamdani controller written in fuzzylite's FLL format and
    /// print {"outputs":{"name":value,...}} (null when no rule fired).
    Eval {
        /// The .fll file.
        file: PathBuf,
        /// One NAME=VALUE per input variable.
        #[arg(long = "input", value_name = "NAME=VALUE")]
        inputs: Vec<String>,
        /// Integrate exactly instead of with the file's Centroid resolution
        /// (the resolution gives fuzzylite's own numbers).
        #[arg(long)]
        exact: bool,
    },
}

fn fuzzy_eval(file: &std::path::Path, inputs: &[String], exact: bool) -> anyhow::Result<String> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))?;
    let engine = crate::hbm::fll::parse(&text).map_err(|e| match e.line {
        0 => anyhow::anyhow!("{}: {}", file.display(), e.message),
        line => anyhow::anyhow!("{}:{line}: {}", file.display(), e.message),
    })?;
    let mut values = std::collections::BTreeMap::new();
    for input in inputs {
        let (name, value) = input
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--input takes NAME=VALUE, got '{input}'"))?;
        let v: f64 = value
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("--input {name}: '{value}' is not a number"))?;
        anyhow::ensure!(
            values.insert(name.trim().to_owned(), v).is_none(),
            "--input {name} given twice"
        );
    }
    let outputs = engine
        .eval(&values, exact)
        .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    Ok(serde_json::to_string(
        &serde_json::json!({ "outputs": outputs }),
    )?)
}

/// `robot fork`.
fn fork_cmd(args: &ForkArgs) -> anyhow::Result<ExitCode> {
    let ForkArgs {
        recording,
        at,
        robot,
        seconds,
        hfsm,
        behaviors,
        seed,
        json,
    } = args;
    anyhow::ensure!(
        recording.is_file(),
        "{} does not exist",
        recording.display()
    );
    let options = crate::whatif::fork::ForkOptions {
        at_s: *at,
        robot: robot.clone(),
        seconds: *seconds,
        hfsm: hfsm.clone(),
        behaviors: behaviors.clone(),
        seed: *seed,
    };
    let report = crate::whatif::fork::fork(recording, &options)?;
    if *json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!("{}", fork_words(&report));
    }
    Ok(ExitCode::SUCCESS)
}

/// A fork's report in words.
fn fork_words(r: &crate::whatif::fork::ForkReport) -> String {
    let arm = |name: &str, a: &crate::whatif::fork::ArmSummary| {
        format!(
            "{name:>5}: goals {}:{}, ball seen {} cycles, first kick {}, {} script error(s), ends in {}",
            a.goals.home,
            a.goals.away,
            a.ball_seen_cycles,
            a.first_kick_s
                .map_or_else(|| "none".to_owned(), |s| format!("after {s:.1} s")),
            a.script_errors,
            a.hfsm_path.as_deref().unwrap_or("-")
        )
    };
    let diff = r.first_difference.as_ref().map_or_else(
        || "the arms never differ".to_owned(),
        |d| {
            format!(
                "they first differ {:.1} s in ({})",
                d.after_s,
                d.what.join(", ")
            )
        },
    );
    format!(
        "forked {} at {:.1} s for {} s (seed {}, started from {}; base scripts: {}):\n{}\n{}\n{diff}",
        r.robot,
        r.at_s,
        r.seconds,
        r.seed,
        if r.truth {
            "the simulator's truth"
        } else {
            "the robots' estimates"
        },
        r.base_scripts,
        arm("base", &r.base),
        arm("fork", &r.fork)
    )
}

/// Run the `robot` command line with `args` (the first is the program name).
pub fn main_with<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("robot: {}", crate::error_chain(e.as_ref()));
            ExitCode::from(2)
        }
    }
}

/// Success, or 130 when Ctrl+C ended the run early.
fn exit_code() -> ExitCode {
    if crate::interrupt::requested() {
        ExitCode::from(crate::interrupt::EXIT_CODE)
    } else {
        ExitCode::SUCCESS
    }
}

/// The SPL's team ports: 10000 + team number.
const TEAM_PORT_BASE: u16 = 10_000;

fn sim(args: SimArgs) -> anyhow::Result<ExitCode> {
    let SimArgs {
        robot,
        seconds,
        seed,
        realtime,
        trace,
        record,
    } = args;
    let seconds = seconds.unwrap_or(if robot.listen.is_some() {
        f64::INFINITY
    } else {
        30.0
    });
    anyhow::ensure!(
        seconds > 0.0 && !seconds.is_nan(),
        "--seconds must be a positive number"
    );
    let setup = robot.setup("go2ball")?;
    let config = SimRunConfig {
        seconds,
        seed,
        realtime,
        behaviors_dir: setup.dir.clone(),
        strategy: robot.script_cache,
        watch: true,
        controller: setup.controller,
        echo_log: !robot.quiet,
        hfsm: robot.hfsm.clone(),
        listen: robot.listen,
        gamecontroller: setup.gamecontroller,
        key: setup.key,
        ..SimRunConfig::default()
    };
    let mut runner = SimRunner::new(config).context("cannot start the simulated robot")?;
    if let Some((tcm, socket)) = setup.team {
        runner.enable_team(None, tcm, socket);
    }
    if let Some(t) = &trace {
        runner.trace_to(t)?;
    }
    if let Some(r) = &record {
        runner.record_to(r)?;
    }
    let summary = runner.run(|_, _| {});
    crate::interrupt::loop_ended();
    let summary = summary?;
    println!("{}", serde_json::to_string(&summary)?);
    Ok(exit_code())
}

/// `robot ros2`: one robot on a ROS 2 body until stopped.
fn ros2(args: Ros2Args) -> anyhow::Result<ExitCode> {
    let Ros2Args {
        robot,
        config,
        namespace,
        domain_id,
        interfaces,
        wait_for_gamecontroller,
        seconds,
    } = args;
    let seconds = seconds.unwrap_or(f64::INFINITY);
    anyhow::ensure!(
        seconds > 0.0 && !seconds.is_nan(),
        "--seconds must be a positive number"
    );
    let mut ros2 = match &config {
        Some(path) => tc_ros2::Ros2Config::read(path)?,
        None => tc_ros2::Ros2Config::default(),
    };
    if let Some(ns) = namespace {
        ros2.namespace = ns;
    }
    match domain_id {
        Some(d) => ros2.domain_id = d,
        None if config.is_none() => {
            if let Ok(v) = std::env::var("ROS_DOMAIN_ID") {
                ros2.domain_id = v
                    .trim()
                    .parse()
                    .with_context(|| format!("ROS_DOMAIN_ID={v} is not a domain id (0..=232)"))?;
            }
        }
        None => {}
    }
    if !interfaces.is_empty() {
        ros2.interfaces = interfaces;
    }
    ros2.validate().map_err(|e| {
        anyhow::anyhow!(
            "{}: {e}",
            config.as_ref().map_or_else(
                || "the command line".to_owned(),
                |p| p.display().to_string()
            )
        )
    })?;
    let setup = robot.setup("go2ball")?;
    let run = tc_ros2::Ros2RunConfig {
        ros2,
        behaviors_dir: setup.dir,
        strategy: robot.script_cache,
        controller: setup.controller,
        hfsm: robot.hfsm.clone(),
        listen: robot.listen,
        key: setup.key,
        gamecontroller: setup.gamecontroller,
        wait_for_gamecontroller,
        echo_log: !robot.quiet,
        seconds,
    };
    let mut runner = tc_ros2::Ros2Runner::new(run).context("cannot start the ROS 2 robot")?;
    if let Some((tcm, socket)) = setup.team {
        runner.set_team(tcm, socket);
    }
    eprintln!(
        "robot ros2: node {} on DDS domain {}{}",
        runner.body().node_name(),
        runner.body().config().domain_id,
        runner
            .link_addr()
            .map(|a| format!(", studios on {a}"))
            .unwrap_or_default()
    );
    let summary = runner.run(crate::interrupt::requested);
    crate::interrupt::loop_ended();
    println!("{}", serde_json::to_string(&summary)?);
    Ok(exit_code())
}

/// `robot sim --team-port/--mate`: the team socket, on the SPL port of the
/// team unless given, sending to the mates (or broadcasting).
fn mates_socket(
    port: Option<u16>,
    team: u8,
    mates: Vec<std::net::SocketAddr>,
) -> anyhow::Result<TeamSocket> {
    let port = port.unwrap_or(TEAM_PORT_BASE + u16::from(team));
    let listen = std::net::SocketAddr::from(([0, 0, 0, 0], port));
    let peers = if mates.is_empty() {
        vec![std::net::SocketAddr::from(([255, 255, 255, 255], port))]
    } else {
        mates
    };
    TeamSocket::bind(listen, peers).with_context(|| {
        format!("cannot listen for teammates on UDP port {port} (pass --team-port PORT)")
    })
}

/// `robot match`: one match of two teams, its JSON summary.
fn match_cmd(args: MatchArgs) -> anyhow::Result<ExitCode> {
    let MatchArgs {
        home_team,
        away_team,
        home,
        away,
        goalie,
        players,
        minutes,
        seed,
        realtime,
        listen_base,
        behaviors,
        loss,
        penalties,
        record,
        roles_log,
        time_limit: limit,
    } = args;
    anyhow::ensure!(
        minutes > 0.0 && minutes.is_finite(),
        "--minutes must be a positive number"
    );
    anyhow::ensure!(
        (0.0..1.0).contains(&loss),
        "--loss must be a share from 0 to below 1, e.g. 0.2"
    );
    let dir = behaviors.unwrap_or_else(scenario::default_behaviors_dir);
    let goalie =
        goalie.unwrap_or_else(|| scenario::default_projects_dir().join("goalie.hfsm.json"));
    let side =
        |folder: Option<PathBuf>, project: Option<PathBuf>, name: &str| match (folder, project) {
            (Some(f), _) => Ok(TeamScripts::folder(&f)),
            (None, Some(p)) => Ok(TeamScripts {
                behaviors: dir.clone(),
                field_player: p,
                goalie: goalie.clone(),
            }),
            (None, None) => Err(anyhow::anyhow!(
                "give the {name} team: --{name}-team DIR, or --{name} PROJECT.hfsm.json"
            )),
        };
    let home = side(home_team, home, "home")?;
    let away = side(away_team, away, "away")?;
    crate::tournament::check_teams(&home, &away)?;
    let mut config = crate::matchplay::MatchConfig::of_teams(home, away);
    config.players = players;
    config.minutes = minutes;
    config.seed = seed;
    config.realtime = realtime;
    config.listen_base = listen_base;
    config.loss = loss;
    config.penalties = penalties.called();
    config.time_limit = if realtime {
        None
    } else {
        time_limit(limit, minutes)
    };
    // The log's file is made before the match, so that a bad path costs
    // no match.
    let mut log = roles_log
        .as_ref()
        .map(|f| {
            std::fs::File::create(f)
                .map(std::io::BufWriter::new)
                .with_context(|| format!("cannot write the roles log {}", f.display()))
        })
        .transpose()?;
    let mut m = crate::matchplay::Match::new(config).context("cannot start the match")?;
    if let Some(r) = &record {
        m.record_to(r)?;
    }
    for (k, a) in m.link_addrs().iter().enumerate() {
        eprintln!("robot {k} serves studios on {a}");
    }
    let summary = m.run();
    crate::interrupt::loop_ended();
    m.finish_recording()?;
    if let (Some(out), Some(file)) = (&mut log, &roles_log) {
        let mut write = || -> std::io::Result<()> {
            for change in m.role_changes() {
                serde_json::to_writer(&mut *out, change)?;
                std::io::Write::write_all(out, b"\n")?;
            }
            std::io::Write::flush(out)
        };
        write().with_context(|| format!("cannot write the roles log {}", file.display()))?;
    }
    println!("{}", serde_json::to_string(&summary)?);
    Ok(exit_code())
}

/// `robot tournament`: play, plan or merge.
fn tournament(args: &TournamentArgs) -> anyhow::Result<ExitCode> {
    use crate::tournament as t;
    let summary = if let Some(file) = &args.merge {
        let (text, name) = if file.as_os_str() == "-" {
            let mut s = String::new();
            std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
                .context("cannot read the results from standard input")?;
            (s, "standard input".to_owned())
        } else {
            let s = std::fs::read_to_string(file)
                .with_context(|| format!("cannot read {}", file.display()))?;
            (s, file.display().to_string())
        };
        t::summarize(t::parse_results(&text, &name)?)?
    } else {
        anyhow::ensure!(
            args.minutes > 0.0 && args.minutes.is_finite(),
            "--minutes must be a positive number"
        );
        let (Some(home), Some(away)) = (&args.home_team, &args.away_team) else {
            anyhow::bail!("give both teams: --home-team DIR --away-team DIR");
        };
        let config = t::TournamentConfig {
            home: home.clone(),
            away: away.clone(),
            seeds: t::parse_seeds(&args.seeds).map_err(anyhow::Error::msg)?,
            minutes: args.minutes,
            players: args.players,
            penalties: args.penalties.called(),
            jobs: args
                .jobs
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
                .max(1),
            time_limit: time_limit(args.time_limit, args.minutes),
        };
        if args.plan {
            t::check_teams(&TeamScripts::folder(home), &TeamScripts::folder(away))?;
            let robot =
                std::env::current_exe().context("cannot tell where this robot binary is")?;
            for line in t::plan(&config, &robot) {
                println!("{line}");
            }
            return Ok(ExitCode::SUCCESS);
        }
        eprintln!(
            "tournament: {} matches on {} thread(s)",
            config.matches(),
            config.jobs
        );
        let played = t::run(&config, |p| eprintln!("{}", p.line()));
        crate::interrupt::loop_ended();
        played?
    };
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        print!("{}", t::report(&summary));
    }
    Ok(exit_code())
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Sim(args) => sim(*args),
        Command::Ros2(args) => ros2(*args),
        Command::Match(args) => match_cmd(*args),
        Command::Tournament(args) => tournament(&args),
        Command::Fork(args) => fork_cmd(&args),
        Command::Fuzzy {
            command:
                FuzzyCommand::Eval {
                    file,
                    inputs,
                    exact,
                },
        } => {
            println!("{}", fuzzy_eval(&file, &inputs, exact)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Scenario {
            name,
            seed,
            runs,
            behaviors,
            hfsm,
            goalie,
            projects,
        } => {
            anyhow::ensure!(runs >= 1, "--runs must be at least 1");
            let dir = behaviors.unwrap_or_else(scenario::default_behaviors_dir);
            let report = if scenario::file::is_file_name(&name) {
                let path = PathBuf::from(&name);
                let file = scenario::file::ScenarioFile::load(&path)?;
                let scripts = crate::whatif::moment::Scripts {
                    behaviors: dir,
                    projects: projects.unwrap_or_else(scenario::default_projects_dir),
                    project: hfsm,
                };
                file.run_many(&path, seed..seed + runs, &scripts)?
            } else {
                let options = scenario::ScenarioOptions { hfsm, goalie };
                scenario::run_many_with(&name, seed..seed + runs, &dir, &options)?
            };
            println!("{}", serde_json::to_string(&report)?);
            Ok(if report.successes == report.runs {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
    }
}
