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
