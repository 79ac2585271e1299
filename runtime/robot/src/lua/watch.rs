//! Watching the behaviors directory: a change of `<name>.lua` on disk is
//! read (after a short quiet period, so a file being written is not read
//! half-way) on a background thread and handed to the control loop through
//! a channel; the loop never touches the disk for it. A changed HFSM
//! project is validated and generated here too, off the control loop and
//! off the script thread.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::Duration;

use notify::{EventKind, RecursiveMode, Watcher};

/// A behavior file changed on disk.
#[derive(Debug, Clone, PartialEq)]
pub struct FileChange {
    pub name: String,
    /// The new Lua source (for a project, the generated Lua), or why the
    /// file cannot be used; `None` when it was removed or unreadable.
    pub content: Option<Result<crate::lua::scripts::Script, crate::lua::ScriptError>>,
}

/// Keeps the OS watcher alive; changes arrive on [`ScriptWatcher::changes`].
pub struct ScriptWatcher {
    _watcher: notify::RecommendedWatcher,
    changes: Receiver<FileChange>,
}

/// The behavior name of a path, if it is a `.lua` file (not a temp file).
pub fn behavior_name(path: &Path) -> Option<String> {
    if path.extension()? != "lua" {
        return None;
    }
    let stem = path.file_stem()?.to_str()?;
    (!stem.starts_with('.')).then(|| stem.to_owned())
}

const QUIET: Duration = Duration::from_millis(30);

impl ScriptWatcher {
    /// Watch `dir` for `<name>.lua` files, and each external file for the
    /// script name it stands for.
    pub fn start(
        dir: &Path,
        externals: &[(PathBuf, String)],
        max_bytes: usize,
    ) -> notify::Result<Self> {
        let (raw_tx, raw_rx) = mpsc::channel::<PathBuf>();
        let mut watcher =
            notify::recommended_watcher(move |res: notify::Result<notify::Event>| {
                if let Ok(event) = res
                    && matches!(
                        event.kind,
                        EventKind::Create(_)
                            | EventKind::Modify(_)
                            | EventKind::Remove(_)
                            | EventKind::Any
                    )
                {
                    for p in event.paths {
                        let _ = raw_tx.send(p);
                    }
                }
            })?;
        watcher.watch(dir, RecursiveMode::NonRecursive)?;
        let mut watched = vec![dir.to_path_buf()];
        let mut by_file: Vec<(PathBuf, String)> = Vec::new();
        for (path, name) in externals {
            let parent = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let parent = parent
                .canonicalize()
                .unwrap_or_else(|_| parent.to_path_buf());
            if !watched.contains(&parent) {
                watcher.watch(&parent, RecursiveMode::NonRecursive)?;
                watched.push(parent.clone());
            }
            if let Some(file) = path.file_name() {
                by_file.push((parent.join(file), name.clone()));
            }
        }
        let dir_abs = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
        let canonical = |p: &Path| -> PathBuf {
            match (p.parent(), p.file_name()) {
                (Some(d), Some(f)) => d.canonicalize().unwrap_or_else(|_| d.to_path_buf()).join(f),
                _ => p.to_path_buf(),
            }
        };
        let (tx, changes) = mpsc::channel();
        std::thread::Builder::new()
            .name("script-watch".into())
            .spawn(move || {
                let mut pending = BTreeSet::new();
                loop {
                    match raw_rx.recv_timeout(QUIET) {
                        Ok(p) => {
                            pending.insert(p);
                        }
                        Err(RecvTimeoutError::Timeout) => {
                            for p in std::mem::take(&mut pending) {
                                let p = canonical(&p);
                                let external = by_file
                                    .iter()
                                    .find(|(f, _)| *f == p)
                                    .map(|(_, n)| n.clone());
                                let in_dir = p.parent().is_some_and(|d| d == dir_abs);
                                let name = external
                                    .or_else(|| if in_dir { behavior_name(&p) } else { None });
                                if let Some(name) = name {
                                    let content =
                                        crate::lua::scripts::read_script(&name, &p, max_bytes);
                                    if tx.send(FileChange { name, content }).is_err() {
                                        return;
                                    }
                                }
                            }
                        }
                        Err(RecvTimeoutError::Disconnected) => return,
                    }
                }
            })
            .map_err(|e| notify::Error::generic(&e.to_string()))?;
        Ok(Self {
            _watcher: watcher,
            changes,
        })
    }

    /// Changes that arrived since the last call, without blocking.
    pub fn drain(&self) -> Vec<FileChange> {
        self.changes.try_iter().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_behavior_files() {
        assert_eq!(
            behavior_name(Path::new("/x/lookball.lua")),
            Some("lookball".into())
        );
        assert_eq!(behavior_name(Path::new("/x/.lookball.lua.tmp1")), None);
        assert_eq!(behavior_name(Path::new("/x/.hidden.lua")), None);
        assert_eq!(behavior_name(Path::new("/x/README.md")), None);
    }
}
