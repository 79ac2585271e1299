//! What the code editor offers to insert: the behaviors of the project's
//! behaviors directory (with the first comment line of each file as its
//! doc), the behaviors the selected robot has, and the `chaos` functions.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BehaviorEntry {
    pub name: String,
    pub doc: String,
    /// Only on the robot (not in the behaviors directory).
    pub robot_only: bool,
}

pub struct Catalog {
    dir: PathBuf,
    disk: Option<Vec<(String, String)>>,
    robot: Vec<String>,
    version: u64,
    checked: Instant,
}

const REFRESH: Duration = Duration::from_secs(2);

impl Catalog {
    pub fn new(dir: PathBuf) -> Self {
        let disk = read_dir(&dir);
        Self {
            dir,
            disk,
            robot: Vec::new(),
            version: 1,
            checked: Instant::now(),
        }
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Changes whenever the known names change (validation keys on it).
    pub fn version(&self) -> u64 {
        self.version
    }

    /// Re-read the directory at the next refresh (after a save).
    pub fn invalidate(&mut self) {
        self.checked = Instant::now()
            .checked_sub(REFRESH)
            .unwrap_or_else(Instant::now);
    }

    /// The behavior files on disk: (name, first comment).
    pub fn files(&self) -> &[(String, String)] {
        self.disk.as_deref().unwrap_or(&[])
    }

    /// Re-read the directory now and then; take the robot's names.
    pub fn refresh(&mut self, robot: &[String]) {
        if robot != self.robot.as_slice() {
            self.robot = robot.to_vec();
            self.version += 1;
        }
        if self.checked.elapsed() < REFRESH {
            return;
        }
        self.checked = Instant::now();
        let disk = read_dir(&self.dir);
        if disk != self.disk {
            self.disk = disk;
            self.version += 1;
        }
    }

    /// The names validation checks `setBehavior` against (as `studio
    /// check` does: the directory), `None` when there is no directory.
    pub fn disk_names(&self) -> Option<BTreeSet<String>> {
        self.disk
            .as_ref()
            .map(|d| d.iter().map(|(n, _)| n.clone()).collect())
    }

    pub fn behaviors(&self) -> Vec<BehaviorEntry> {
        let mut out: Vec<BehaviorEntry> = self
            .disk
            .iter()
            .flatten()
            .map(|(name, doc)| BehaviorEntry {
                name: name.clone(),
                doc: doc.clone(),
                robot_only: false,
            })
            .collect();
        for r in &self.robot {
            if !out.iter().any(|b| b.name == *r) {
                out.push(BehaviorEntry {
                    name: r.clone(),
                    doc: "on the robot only".into(),
                    robot_only: true,
                });
            }
        }
        out.sort_by(|a, b| a.name.cmp(&b.name));
        out
    }
}

fn read_dir(dir: &Path) -> Option<Vec<(String, String)>> {
    let names = crate::check::behavior_names(dir)?;
    Some(
        names
            .into_iter()
            .map(|n| {
                let doc = first_comment(&dir.join(format!("{n}.lua")));
                let doc = doc
                    .strip_prefix(&format!("{n}:"))
                    .map_or(doc.clone(), |d| d.trim().to_owned());
                (n, doc)
            })
            .collect(),
    )
}

/// The first `--` comment line of a file (its one-line doc).
pub fn first_comment(path: &Path) -> String {
    let Ok(text) = std::fs::read_to_string(path) else {
        return String::new();
    };
    text.lines()
        .take(10)
        .map(str::trim)
        .find(|l| l.starts_with("--") && l.trim_start_matches('-').trim().len() > 2)
        .map(|l| l.trim_start_matches('-').trim().to_owned())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn behaviors_come_with_their_first_comment_and_robot_only_ones_are_marked() {
        let dir = std::env::temp_dir().join(format!("catalog-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("turn.lua"),
            "-- Turn on the spot.\nchaos.setVrot(10)\n",
        )
        .unwrap();
        std::fs::write(dir.join("plain.lua"), "chaos.setVrot(0)\n").unwrap();
        let mut c = Catalog::new(dir.clone());
        let v = c.version();
        c.refresh(&["turn".into(), "remote".into()]);
        assert!(c.version() > v);
        let b = c.behaviors();
        let names: Vec<&str> = b.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["plain", "remote", "turn"]);
        assert_eq!(b[2].doc, "Turn on the spot.");
        assert!(b[1].robot_only && !b[2].robot_only);
        assert_eq!(
            c.disk_names().unwrap().into_iter().collect::<Vec<_>>(),
            ["plain", "turn"]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
