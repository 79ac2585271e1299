//! A team as a folder: its `behaviors/` and `projects/` (the field
//! players' and the goalkeeper's HFSM), so two versions of a team — each
//! with its own behaviors — can play each other. Every robot of a side
//! loads its scripts from that side's folder.
//!
//! A folder is checked whole before a match starts ([`TeamScripts::check`]):
//! every behavior compiles, its terms file (if any) gives terms within a
//! cycle's budget, both projects load and validate without errors against
//! the folder's behaviors. What is wrong names the file, its line and
//! column.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use tc_hfsm::locate::JsonMap;
use tc_hfsm::{Context, Project, Severity};

/// The default project files of a team folder.
pub const FIELD_PLAYER_PROJECT: &str = "projects/fieldplayer.hfsm.json";
pub const GOALIE_PROJECT: &str = "projects/goalie.hfsm.json";

/// One side's scripts.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TeamScripts {
    /// The folder the robots load behaviors from (and pushes write to).
    pub behaviors: PathBuf,
    /// The field players' HFSM project.
    pub field_player: PathBuf,
    /// The goalkeeper's HFSM project.
    pub goalie: PathBuf,
}

/// Why a team cannot play: the file, and what is wrong at which line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}")]
pub struct TeamError {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl TeamError {
    fn at_file(file: &Path, message: impl Into<String>) -> Self {
        TeamError {
            file: file.display().to_string(),
            line: 1,
            column: 1,
            message: message.into(),
        }
    }
}

impl TeamScripts {
    /// The team in folder `dir`: `dir/behaviors`, and
    /// `dir/projects/fieldplayer.hfsm.json` and `dir/projects/goalie.hfsm.json`.
    /// Nothing is read yet (see [`TeamScripts::check`]). The folder is
    /// made absolute, so the team has one name wherever it is given from.
    pub fn folder(dir: &Path) -> Self {
        let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        TeamScripts {
            behaviors: dir.join("behaviors"),
            field_player: dir.join(FIELD_PLAYER_PROJECT),
            goalie: dir.join(GOALIE_PROJECT),
        }
    }

    /// The team folder these scripts are the default layout of, if they are.
    pub fn folder_of(&self) -> Option<PathBuf> {
        let dir = self.behaviors.parent()?;
        (*self == TeamScripts::folder(dir)).then(|| dir.to_path_buf())
    }

    /// How a summary names the team: its folder, else its field players'
    /// project.
    pub fn describe(&self) -> String {
        self.folder_of()
            .unwrap_or_else(|| self.field_player.clone())
            .display()
            .to_string()
    }

    /// What the team's scripts are, as one hash: SHA-256 over every
    /// `.lua` file of its behaviors folder (by name, in name order) and
    /// its two projects — two results with the same hash were played by
    /// the same scripts. Files that cannot be read count by their name.
    pub fn content_hash(&self) -> String {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        let mut files: Vec<PathBuf> = std::fs::read_dir(&self.behaviors)
            .map(|d| {
                d.filter_map(Result::ok)
                    .map(|e| e.path())
                    .filter(|p| p.extension().is_some_and(|x| x == "lua"))
                    .collect()
            })
            .unwrap_or_default();
        files.sort();
        let named = files
            .iter()
            .map(|p| (p.file_name().map(|n| n.to_string_lossy().into_owned()), p))
            .chain([
                (Some("field player project".to_owned()), &self.field_player),
                (Some("goalkeeper project".to_owned()), &self.goalie),
            ]);
        for (name, path) in named {
            let name = name.unwrap_or_default();
            let bytes = std::fs::read(path).unwrap_or_default();
            h.update((name.len() as u64).to_le_bytes());
            h.update(name.as_bytes());
            h.update((bytes.len() as u64).to_le_bytes());
            h.update(&bytes);
        }
        let digest = h.finalize();
        digest.iter().take(8).fold(String::new(), |mut s, b| {
            use std::fmt::Write;
            let _ = write!(s, "{b:02x}");
            s
        })
    }

    /// Check that the team can play: the behaviors folder exists, every
    /// `.lua` file in it compiles, and both projects load and have no
    /// errors (an unknown behavior is one). The first problem found.
    pub fn check(&self) -> Result<(), TeamError> {
        if !self.behaviors.is_dir() {
            return Err(TeamError::at_file(
                &self.behaviors,
                "no behaviors folder here: a team folder holds behaviors/ and projects/",
            ));
        }
        let names = check_behaviors(&self.behaviors)?;
        check_terms(&self.behaviors)?;
        for project in [&self.field_player, &self.goalie] {
            check_project(project, &names)?;
        }
        Ok(())
    }
}

/// Compile every behavior of `dir`, and check that each behavior it runs
/// with `fuzzy.use` is there too; their names.
fn check_behaviors(dir: &Path) -> Result<BTreeSet<String>, TeamError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| TeamError::at_file(dir, format!("cannot list the behaviors: {e}")))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "lua"))
        .collect();
    files.sort();
    let mut names = BTreeSet::new();
    let mut texts = Vec::with_capacity(files.len());
    for path in files {
        let bytes = std::fs::read(&path)
            .map_err(|e| TeamError::at_file(&path, format!("cannot read: {e}")))?;
        if let Err(issue) = tc_hfsm::syntax::check_file(&bytes) {
            return Err(TeamError {
                file: path.display().to_string(),
                line: issue.line as usize,
                column: issue.column as usize,
                message: issue.message,
            });
        }
        if let Some(stem) = path.file_stem() {
            names.insert(stem.to_string_lossy().into_owned());
        }
        texts.push((path, String::from_utf8_lossy(&bytes).into_owned()));
    }
    // A behavior that runs one the team does not have fails in every
    // cycle that activates it: refused here instead.
    for (path, text) in &texts {
        for (name, line, column) in tc_hfsm::edit::use_calls(text) {
            if !names.contains(&name) {
                return Err(TeamError {
                    file: path.display().to_string(),
                    line,
                    column,
                    message: format!(
                        "fuzzy.use runs behavior \"{name}\", which this team does not have ({})",
                        dir.join(format!("{name}.lua")).display()
                    ),
                });
            }
        }
    }
    Ok(names)
}

/// The folder's terms file, if it has one, evaluated as a robot would
/// (a state of its own, a cycle's budget): a file that loops, runs out of
/// memory or gives no terms is the team's to fix, before any match.
fn check_terms(dir: &Path) -> Result<(), TeamError> {
    let path = dir.join(format!("{}.lua", crate::lua::TERMS_FILE_NAME));
    if !path.is_file() {
        return Ok(());
    }
    let source = std::fs::read_to_string(&path)
        .map_err(|e| TeamError::at_file(&path, format!("cannot read: {e}")))?;
    let label = path.display().to_string();
    tc_robot::lua::host::evaluate_terms(&source, &label, crate::lua::LuaLimits::default())
        .map(|_| ())
        .map_err(|e| TeamError {
            file: label,
            line: e.line.map_or(1, |l| l as usize),
            column: e.column.map_or(1, |c| c as usize),
            message: e.message,
        })
}

/// Load and validate a project against the team's behaviors.
fn check_project(path: &Path, behaviors: &BTreeSet<String>) -> Result<(), TeamError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        TeamError::at_file(
            path,
            format!("cannot read the project ({e}); a team folder holds {FIELD_PLAYER_PROJECT} and {GOALIE_PROJECT}"),
        )
    })?;
    let project = Project::from_json(&text, &file).map_err(|e| TeamError {
        file: file.clone(),
        line: e.line.max(1),
        column: e.column.max(1),
        message: match e.path {
            Some(p) => format!("{} (at {p})", e.message),
            None => e.message,
        },
    })?;
    let ctx = Context {
        behaviors: Some(behaviors.clone()),
    };
    let findings = tc_hfsm::validate(&project, &ctx);
    if let Some(f) = findings.iter().find(|f| f.severity == Severity::Error) {
        let (line, column) = f.file_position(&project, &JsonMap::new(&text));
        return Err(TeamError {
            file,
            line,
            column,
            message: format!("{}: {}", f.location.describe(), f.message),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // a failure is the test failing
    use super::*;

    fn root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    /// A copy of the repository's team in a fresh folder.
    fn team_copy(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tc-team-{tag}-{}", std::process::id()));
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

    /// A digest of every file of a folder (names and contents, sorted).
    fn digest(dir: &Path) -> u64 {
        let mut files = Vec::new();
        for sub in ["behaviors", "projects"] {
            for e in std::fs::read_dir(dir.join(sub)).unwrap() {
                let p = e.unwrap().path();
                files.push((
                    format!("{sub}/{}", p.file_name().unwrap().to_string_lossy()),
                    p,
                ));
            }
        }
        files.sort();
        let mut all = String::new();
        for (name, p) in files {
            all.push_str(&name);
            all.push('\0');
            all.push_str(&std::fs::read_to_string(p).unwrap());
            all.push('\0');
        }
        tc_hfsm::syntax::content_hash(&all)
    }

    /// The reference opponent never changes (teams/README.md): a change to
    /// any of its files, or a file added or taken away, fails here.
    #[test]
    fn the_baseline_team_is_frozen_and_can_play() {
        let baseline = root().join("teams/baseline");
        assert_eq!(
            digest(&baseline),
            BASELINE_DIGEST,
            "teams/baseline changed: it is the frozen reference opponent; put a new team in a folder of its own"
        );
        TeamScripts::folder(&baseline).check().unwrap();
    }

    const BASELINE_DIGEST: u64 = 923_567_602_043_300_294;

    #[test]
    fn the_repository_is_a_team_folder_that_can_play() {
        TeamScripts::folder(&root()).check().unwrap();
    }

    #[test]
    fn a_behavior_that_does_not_compile_is_named_with_its_line() {
        let dir = team_copy("broken-behavior");
        std::fs::write(
            dir.join("behaviors/go2ball.lua"),
            "local a = 1\nif a then\n",
        )
        .unwrap();
        let e = TeamScripts::folder(&dir).check().unwrap_err();
        assert!(e.file.ends_with("go2ball.lua"), "{e}");
        assert_eq!(e.line, 3, "{e}");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_missing_project_or_behavior_is_named() {
        let dir = team_copy("missing");
        std::fs::remove_file(dir.join(GOALIE_PROJECT)).unwrap();
        let e = TeamScripts::folder(&dir).check().unwrap_err();
        assert!(e.file.ends_with("goalie.hfsm.json"), "{e}");
        assert!(e.message.contains("cannot read the project"), "{e}");

        // A project that runs a behavior the team does not have.
        let dir2 = team_copy("unknown-behavior");
        std::fs::remove_file(dir2.join("behaviors/kickoffpos.lua")).unwrap();
        let e = TeamScripts::folder(&dir2).check().unwrap_err();
        assert!(e.file.ends_with("fieldplayer.hfsm.json"), "{e}");
        assert!(e.message.contains("kickoffpos"), "{e}");
        // A behavior that runs one the team does not have.
        std::fs::remove_file(dir2.join("behaviors/gkcutb.lua")).unwrap();
        let e = TeamScripts::folder(&dir2).check().unwrap_err();
        assert!(e.file.ends_with("gkclearb.lua"), "{e}");
        assert!(e.message.contains("\"gkcutb\""), "{e}");

        let e = TeamScripts::folder(&dir.join("nowhere"))
            .check()
            .unwrap_err();
        assert!(e.message.contains("no behaviors folder"), "{e}");
        let _ = std::fs::remove_dir_all(dir);
        let _ = std::fs::remove_dir_all(dir2);
    }
}
