//! What the `robot` binary's end-to-end tests share: the workspace, the
//! binary, and team folders copied to play with.

#![allow(dead_code)] // each test file uses its own part
#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace (the repository's team: `behaviors/`, `projects/`).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Run the `robot` binary with `args`.
pub fn robot(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robot"))
        .args(args)
        .output()
        .unwrap()
}

/// A copy of the repository's team (behaviors and projects) in a fresh
/// folder under the temporary directory, named by `kind` and `tag`.
pub fn team_copy(kind: &str, tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tc-{kind}-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for sub in ["behaviors", "projects"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        for e in std::fs::read_dir(root().join(sub)).unwrap() {
            let p = e.unwrap().path();
            if p.is_file() {
                std::fs::copy(&p, dir.join(sub).join(p.file_name().unwrap())).unwrap();
            }
        }
    }
    dir
}
