//! The commit the binaries are built from, for the summaries' `run_with`
//! (`TC_BUILD_COMMIT`: a short hash, `+ changes` when the work tree
//! differed from it, `unknown commit` outside a git checkout).

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
}

fn main() {
    let commit = match git(&["rev-parse", "--short=10", "HEAD"]) {
        Some(hash) => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("commit {hash} + changes")
            } else {
                format!("commit {hash}")
            }
        }
        None => "unknown commit".to_owned(),
    };
    println!("cargo:rustc-env=TC_BUILD_COMMIT={commit}");
    // Built again when the checked-out commit moves (and, as for any
    // build script without other directives, when this package changes).
    let git_dir = Path::new("../.git");
    if let Ok(head) = std::fs::read_to_string(git_dir.join("HEAD")) {
        println!("cargo:rerun-if-changed=../.git/HEAD");
        if let Some(r) = head.trim().strip_prefix("ref: ") {
            println!("cargo:rerun-if-changed=../.git/{r}");
        }
        println!("cargo:rerun-if-changed=../.git/packed-refs");
    }
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=build.rs");
}
