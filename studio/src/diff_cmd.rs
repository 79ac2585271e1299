//! `studio diff A B`: the semantic diff of two projects
//! ([`runtime::hfsm::diff`]). Exit status as `diff`'s: 0 equal, 1
//! different, 2 on error. Called by git as an external diff driver (seven
//! arguments: path, old file, hex, mode, new file, hex, mode) it compares
//! the old and new files, prints the path above, and exits 0 so that git
//! goes on.

// The doc comments are the CLI help text, shown verbatim: no Markdown.
#![allow(clippy::doc_markdown)]

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use runtime::hfsm::Project;
use runtime::hfsm::diff::{DiffOptions, diff, render};

#[derive(clap::Args)]
pub struct DiffArgs {
    /// The two projects (.hfsm.json); or the seven arguments git gives an
    /// external diff driver.
    #[arg(num_args = 2..=7, required = true)]
    files: Vec<PathBuf>,
    /// One JSON line: {"equal": …, "changes": […]}.
    #[arg(long)]
    json: bool,
    /// Report moved nodes too.
    #[arg(long)]
    positions: bool,
}

fn load(path: &Path) -> Result<Project, String> {
    // git passes /dev/null for a file that does not exist on one side.
    if path == Path::new("/dev/null") {
        let mut p = Project::new("");
        p.machines.clear();
        p.root.clear();
        return Ok(p);
    }
    Project::load(path).map_err(|e| e.to_string())
}

pub fn run(args: &DiffArgs) -> ExitCode {
    let (a, b, git) = match args.files.as_slice() {
        [a, b] => (a, b, None),
        [path, a, _, _, b, _, _] => (a, b, Some(path)),
        _ => {
            eprintln!(
                "studio diff: give two projects (or the seven arguments of a git diff driver), not {}",
                args.files.len()
            );
            return ExitCode::from(2);
        }
    };
    let (pa, pb) = match (load(a), load(b)) {
        (Ok(x), Ok(y)) => (x, y),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("studio diff: {e}");
            return ExitCode::from(2);
        }
    };
    let changes = diff(
        &pa,
        &pb,
        DiffOptions {
            positions: args.positions,
        },
    );
    if args.json {
        let line = serde_json::json!({ "equal": changes.is_empty(), "changes": changes });
        println!("{line}");
    } else {
        if let Some(path) = git {
            println!("studio diff {}", path.display());
        }
        print!("{}", render(&changes));
    }
    if changes.is_empty() || git.is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
