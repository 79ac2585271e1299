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
        /// The low-level behavior to run (a file BEHAVIOR.lua in the behaviors directory).
        #[arg(long, default_value = "go2ball")]
        behavior: String,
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
    /// Run a named scenario for one or more seeds and print a JSON report.
    Scenario {
        /// One of: lookball, faceball, go2ball, alignbnet1, dokick, gm_lookball, gm_go2ball.
        name: String,
        /// First seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Number of runs (seeds seed, seed+1, ...).
        #[arg(long, default_value_t = 1)]
        runs: u64,
        #[arg(long)]
        behaviors: Option<PathBuf>,
    },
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
                ..SimRunConfig::default()
            };
            let path = dir.join(format!("{behavior}.lua"));
            anyhow::ensure!(
                path.is_file(),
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
        Command::Scenario {
            name,
            seed,
            runs,
            behaviors,
        } => {
            anyhow::ensure!(runs >= 1, "--runs must be at least 1");
            let dir = behaviors.unwrap_or_else(scenario::default_behaviors_dir);
            let report = scenario::run_many(&name, seed..seed + runs, &dir)?;
            println!("{}", serde_json::to_string(&report)?);
            Ok(if report.successes == report.runs {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
    }
}
