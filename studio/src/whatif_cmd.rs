//! `studio replay-diff` and `studio scenario-from`: the what-if tools of
//! the runtime ([`runtime::whatif`]) on the command line. Exit status 0
//! when the tool ran (a divergence is a result, not a failure), 2 when
//! it could not (the message says why and what to do).

// The doc comments are the CLI help text, shown verbatim: no Markdown.
#![allow(clippy::doc_markdown)]

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use runtime::whatif::replay::{ReplayOptions, ReplayReport, replay_file};

#[derive(clap::Args)]
pub struct ReplayDiffArgs {
    /// The recording (.mcap, from `studio record`, the window's Record
    /// or `robot sim|match --record`).
    recording: PathBuf,
    /// The HFSM project to run (.hfsm.json).
    #[arg(long)]
    hfsm: PathBuf,
    /// The behaviors directory (default: ./behaviors, else the workspace's).
    #[arg(long)]
    behaviors: Option<PathBuf>,
    /// The robot, by its name in the recording (its id; default: the first).
    #[arg(long)]
    robot: Option<String>,
    /// Seconds from the start of the recording.
    #[arg(long)]
    from: Option<f64>,
    #[arg(long)]
    to: Option<f64>,
    /// One JSON line instead of words.
    #[arg(long)]
    json: bool,
}

fn fail(tool: &str, e: &dyn std::fmt::Display) -> ExitCode {
    eprintln!("studio {tool}: {e}");
    ExitCode::from(2)
}

/// What counts as success in a scenario made from a moment.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum SuccessKind {
    /// The robot's side scores.
    Goal,
    /// The robot's side concedes no goal.
    NoGoalAgainst,
    /// The ball gets out of the robot's own half.
    BallLeavesOwnHalf,
    /// The robot kicks within --kick-seconds (default: the whole run).
    Kick,
}

#[derive(clap::Args)]
pub struct ScenarioFromArgs {
    /// The recording (.mcap).
    recording: PathBuf,
    /// The moment, seconds from the start of the recording.
    #[arg(long)]
    at: f64,
    /// The robot the scenario is about, by its name in the recording
    /// (its id; default: the first).
    #[arg(long)]
    robot: Option<String>,
    /// Simulated seconds each run lasts.
    #[arg(long, default_value_t = 15.0)]
    seconds: f64,
    /// What counts as success (default: a keeper concedes no goal; with
    /// the ball in its own half a player gets it out; else it scores).
    #[arg(long, value_enum)]
    success: Option<SuccessKind>,
    #[arg(long)]
    kick_seconds: Option<f64>,
    /// The scenario's name (default: the file's).
    #[arg(long)]
    name: Option<String>,
    /// The scenario file to write (NAME.scenario.json).
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
}

pub fn scenario_from(args: &ScenarioFromArgs) -> ExitCode {
    use runtime::game::Team;
    use runtime::scenario::file::{ScenarioFile, Success, default_success};
    if !args.recording.is_file() {
        return fail(
            "scenario-from",
            &format!("{} does not exist", args.recording.display()),
        );
    }
    if !(args.seconds > 0.0 && args.seconds <= 600.0) {
        return fail(
            "scenario-from",
            &"--seconds must be above 0 and at most 600",
        );
    }
    let file = match runtime::whatif::moment::open_at(&args.recording, args.at) {
        Ok(f) => f,
        Err(e) => return fail("scenario-from", &e),
    };
    let mut moment = match runtime::whatif::moment::moment_at(&file, args.at, args.robot.as_deref())
    {
        Ok(m) => m,
        Err(e) => return fail("scenario-from", &e),
    };
    // Where it came from, for people: the file's name (the scenario does
    // not need the recording to run).
    moment.recording = args
        .recording
        .file_name()
        .map_or_else(String::new, |f| f.to_string_lossy().into_owned());
    let side = moment
        .robots
        .iter()
        .find(|r| r.name == moment.subject)
        .map_or(Team::Home, |r| r.side);
    let success = match args.success {
        None => default_success(&moment),
        Some(SuccessKind::Goal) => Success::Goal { side },
        Some(SuccessKind::NoGoalAgainst) => Success::NoGoalAgainst { side },
        Some(SuccessKind::BallLeavesOwnHalf) => Success::BallLeavesOwnHalf { side },
        Some(SuccessKind::Kick) => Success::KickWithin {
            seconds: args.kick_seconds.unwrap_or(args.seconds),
        },
    };
    let name = args.name.clone().unwrap_or_else(|| {
        let file = args
            .output
            .file_name()
            .map_or_else(String::new, |f| f.to_string_lossy().into_owned());
        file.strip_suffix(".scenario.json")
            .or_else(|| file.strip_suffix(".json"))
            .unwrap_or(&file)
            .to_owned()
    });
    let description = format!(
        "From {} at {:.1} s, robot {} ({}): {} within {} s.",
        args.recording
            .file_name()
            .map_or_else(String::new, |f| f.to_string_lossy().into_owned()),
        moment.at_s,
        moment.subject,
        if moment.truth {
            "the simulator's truth"
        } else {
            "the robots' own estimates"
        },
        success.describe(),
        args.seconds
    );
    let robots = moment.robots.len();
    let truth = moment.truth;
    let scenario = ScenarioFile {
        name,
        description,
        seconds: args.seconds,
        success,
        test_seeds: vec![1, 2, 3],
        moment,
    };
    if let Err(e) = scenario.save(&args.output) {
        return fail("scenario-from", &e);
    }
    println!(
        "{}",
        serde_json::json!({
            "written": args.output.display().to_string(),
            "name": scenario.name,
            "success": scenario.success.describe(),
            "robots": robots,
            "truth": truth,
            "at_s": scenario.moment.at_s,
        })
    );
    ExitCode::SUCCESS
}

/// The report in words.
fn words(r: &ReplayReport) -> String {
    let mut out = format!(
        "replayed {} cycle(s) of robot {} ({}, {:.0} cycles/s): {} diverged",
        r.cycles, r.robot, r.mode, r.cycles_per_second, r.diverged_cycles
    );
    if let Some(d) = &r.first_divergence {
        let show = |v: &runtime::whatif::replay::DecisionView| {
            format!(
                "{} {} [{:.1}, {:.1}, {:.1}]{}",
                v.hfsm_path.as_deref().unwrap_or("-"),
                if v.behavior.is_empty() {
                    "-"
                } else {
                    &v.behavior
                },
                v.setpoints[0],
                v.setpoints[1],
                v.setpoints[2],
                v.kick
                    .as_deref()
                    .map(|k| format!(" kick {k}"))
                    .unwrap_or_default()
            )
        };
        let _ = write!(
            out,
            "\nfirst at cycle {} ({:.1} s into the recording), in {}:\n  recorded {}\n  replayed {}",
            d.cycle,
            d.at_s,
            d.fields.join(", "),
            show(&d.recorded),
            show(&d.replayed)
        );
        let counts: Vec<String> = r
            .fields
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(f, n)| format!("{f} {n}"))
            .collect();
        let _ = write!(out, "\ncycles differing per field: {}", counts.join(", "));
    }
    if r.gaps > 0 {
        let _ = write!(
            out,
            "\n{} gap(s) in the recording: the replay started again from the recorded state after each",
            r.gaps
        );
    }
    out
}

pub fn replay_diff(args: &ReplayDiffArgs) -> ExitCode {
    let ReplayDiffArgs {
        recording,
        hfsm,
        behaviors,
        robot,
        from,
        to,
        json,
    } = args;
    let options = ReplayOptions {
        hfsm: Some(hfsm.clone()),
        behaviors: behaviors
            .clone()
            .unwrap_or_else(runtime::scenario::default_behaviors_dir),
        robot: robot.clone(),
        from_s: *from,
        to_s: *to,
    };
    if !recording.is_file() {
        return fail(
            "replay-diff",
            &format!("{} does not exist", recording.display()),
        );
    }
    match replay_file(recording, &options) {
        Ok(report) => {
            if *json {
                match serde_json::to_string(&report) {
                    Ok(line) => println!("{line}"),
                    Err(e) => return fail("replay-diff", &e),
                }
            } else {
                println!("{}", words(&report));
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail("replay-diff", &e),
    }
}
