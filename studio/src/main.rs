//! `studio` — ThinkingCap Studio's command line.

// The doc comments are the CLI help text, shown verbatim: no Markdown.
#![allow(clippy::doc_markdown)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use studio::check::check_paths;
use studio::gen_cmd::{GenOutcome, gen_project};

#[derive(Parser)]
#[command(
    name = "studio",
    version,
    about = "ThinkingCap Studio: headless tools for HFSM projects and behaviors"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
}

fn main() -> ExitCode {
    match Cli::parse().command {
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
