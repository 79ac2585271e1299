//! `studio fmt`: project files in canonical form
//! ([`runtime::hfsm::canonical`]). Exit status: 0 when every file is (or
//! now is) canonical; with `--check`, 1 when one is not (named, nothing
//! written); 2 when a file cannot be read or is not a project.

// The doc comments are the CLI help text, shown verbatim: no Markdown.
#![allow(clippy::doc_markdown)]

use std::path::PathBuf;
use std::process::ExitCode;

use runtime::hfsm::Project;

#[derive(clap::Args)]
pub struct FmtArgs {
    /// Project files (.hfsm.json).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Write nothing: name the files that are not in canonical form and
    /// exit with 1 if there is one.
    #[arg(long)]
    check: bool,
}

pub fn fmt(args: &FmtArgs) -> ExitCode {
    let mut failed = false;
    let mut not_canonical = Vec::new();
    for path in &args.files {
        let file = path.display().to_string();
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("studio fmt: cannot read {file}: {e}");
                failed = true;
                continue;
            }
        };
        let project = match Project::from_json(&text, &file) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("studio fmt: {e}");
                failed = true;
                continue;
            }
        };
        let canonical = project.to_json();
        if canonical == text {
            continue;
        }
        if args.check {
            println!("{file}");
            not_canonical.push(file);
            continue;
        }
        match runtime::fsutil::write_atomic(path, canonical.as_bytes()) {
            Ok(()) => println!("{file}"),
            Err(e) => {
                eprintln!("studio fmt: cannot write {file}: {e}");
                failed = true;
            }
        }
    }
    if failed {
        return ExitCode::from(2);
    }
    if !not_canonical.is_empty() {
        eprintln!(
            "studio fmt --check: {} file(s) not in canonical form; run `studio fmt` on them",
            not_canonical.len()
        );
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}
