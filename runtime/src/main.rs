//! `robot` — the ThinkingCap robot runtime on the simulated field.

// The doc comments are the CLI help text, shown verbatim: no Markdown.
#![allow(clippy::doc_markdown)]

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};

use runtime::cycle::ControllerConfig;
use runtime::lua::LoadStrategy;
use runtime::runner::{SimRunConfig, SimRunner};
use runtime::scenario;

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

#[derive(Subcommand)]
enum Command {
    /// Run one simulated robot headless and print a JSON summary line.
    Sim {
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
        /// Simulated seconds to run.
        #[arg(long, default_value_t = 30.0)]
        seconds: f64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Run in real time instead of as fast as possible.
        #[arg(long)]
        realtime: bool,
        /// How behavior scripts are loaded (paper §3.2).
        #[arg(long, default_value_t = LoadStrategy::Bytecode)]
        script_cache: LoadStrategy,
        /// Write one JSON object per cycle to this file.
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Do not echo Lua prints and script errors to stderr.
        #[arg(long)]
        quiet: bool,
    },
    /// Fuzzy-logic tools.
    Fuzzy {
        #[command(subcommand)]
        command: FuzzyCommand,
    },
    /// Run a named scenario for one or more seeds and print a JSON report.
    Scenario {
        /// One of: lookball, faceball, go2ball, alignbnet1, dokick, gm_lookball,
        /// gm_go2ball, shots, cdb, score.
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
    let engine = runtime::hbm::fll::parse(&text).map_err(|e| match e.line {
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

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("robot: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Sim {
            behavior,
            hfsm,
            behaviors,
            seconds,
            seed,
            realtime,
            script_cache,
            trace,
            quiet,
        } => {
            anyhow::ensure!(
                seconds.is_finite() && seconds > 0.0,
                "--seconds must be a positive number"
            );
            let dir = behaviors.unwrap_or_else(scenario::default_behaviors_dir);
            let behavior = behavior.unwrap_or_else(|| {
                if hfsm.is_some() {
                    String::new()
                } else {
                    "go2ball".to_owned()
                }
            });
            let config = SimRunConfig {
                seconds,
                seed,
                realtime,
                behaviors_dir: dir.clone(),
                strategy: script_cache,
                watch: true,
                controller: ControllerConfig {
                    behavior: behavior.clone(),
                    ..ControllerConfig::default()
                },
                echo_log: !quiet,
                hfsm,
                ..SimRunConfig::default()
            };
            let path = dir.join(format!("{behavior}.lua"));
            anyhow::ensure!(
                behavior.is_empty() || path.is_file(),
                "behavior '{behavior}' not found: {} does not exist",
                path.display()
            );
            let mut runner = SimRunner::new(config).context("cannot start the simulated robot")?;
            if let Some(t) = &trace {
                runner.trace_to(t)?;
            }
            let summary = runner.run(|_, _| {})?;
            println!("{}", serde_json::to_string(&summary)?);
            Ok(ExitCode::SUCCESS)
        }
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
        } => {
            anyhow::ensure!(runs >= 1, "--runs must be at least 1");
            let dir = behaviors.unwrap_or_else(scenario::default_behaviors_dir);
            let options = scenario::ScenarioOptions { hfsm, goalie };
            let report = scenario::run_many_with(&name, seed..seed + runs, &dir, &options)?;
            println!("{}", serde_json::to_string(&report)?);
            Ok(if report.successes == report.runs {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
    }
}
