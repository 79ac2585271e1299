//! `studio check PATH...`: findings of projects (`*.json`) and behavior
//! files (`*.lua`) as `file:line:col: severity: message`, or as JSON.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use runtime::hfsm::locate::JsonMap;
use runtime::hfsm::{Context, Project, Severity, validate};
use runtime::lua::syntax;
use serde::Serialize;

/// One finding, located in a file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileFinding {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub severity: Severity,
    pub message: String,
    /// Machine, state, transition and line:column inside code (projects).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub location: Option<runtime::hfsm::Location>,
}

impl FileFinding {
    pub fn render(&self) -> String {
        format!(
            "{}:{}:{}: {}: {}",
            self.file,
            self.line,
            self.column,
            self.severity.name(),
            self.message
        )
    }
}

/// The behavior names of a directory (for `setBehavior` checks).
pub fn behavior_names(dir: &Path) -> Option<BTreeSet<String>> {
    if !dir.is_dir() {
        return None;
    }
    let store = runtime::lua::ScriptStore::new(dir, runtime::lua::LoadStrategy::Bytecode);
    Some(store.names_on_disk().into_iter().collect())
}

/// The behaviors directory for a project: `--behaviors`, else
/// `behaviors/` beside the project's folder, else `./behaviors`.
pub fn behaviors_dir_for(project: &Path, given: Option<&Path>) -> PathBuf {
    if let Some(d) = given {
        return d.to_path_buf();
    }
    let beside = project
        .parent()
        .and_then(Path::parent)
        .map(|p| p.join("behaviors"))
        .filter(|p| p.is_dir());
    beside.unwrap_or_else(runtime::scenario::default_behaviors_dir)
}

/// Check a project file.
pub fn check_project(path: &Path, behaviors: Option<&Path>) -> Vec<FileFinding> {
    let file = path.display().to_string();
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            return vec![FileFinding {
                file,
                line: 1,
                column: 1,
                severity: Severity::Error,
                message: format!("cannot read: {e}"),
                location: None,
            }];
        }
    };
    let project = match Project::from_json(&text, &file) {
        Ok(p) => p,
        Err(e) => {
            let at = e
                .path
                .as_deref()
                .map(|p| format!(" (at {p})"))
                .unwrap_or_default();
            return vec![FileFinding {
                file,
                line: e.line.max(1),
                column: e.column.max(1),
                severity: Severity::Error,
                message: format!("{}{at}", e.message),
                location: None,
            }];
        }
    };
    let ctx = Context {
        behaviors: behavior_names(&behaviors_dir_for(path, behaviors)),
    };
    let map = JsonMap::new(&text);
    validate(&project, &ctx)
        .into_iter()
        .map(|f| {
            let (line, column) = f.file_position(&project, &map);
            FileFinding {
                file: file.clone(),
                line,
                column,
                severity: f.severity,
                message: format!("{}: {}", f.location.describe(), f.message),
                location: Some(f.location),
            }
        })
        .collect()
}

/// Check a Lua file's syntax (by compiling it).
pub fn check_lua(path: &Path) -> Vec<FileFinding> {
    let file = path.display().to_string();
    // Bytes, as `luac` reads them: Lua source need not be UTF-8.
    match std::fs::read(path) {
        Err(e) => vec![FileFinding {
            file,
            line: 1,
            column: 1,
            severity: Severity::Error,
            message: format!("cannot read: {e}"),
            location: None,
        }],
        Ok(src) => match syntax::check_file(&src) {
            Ok(()) => Vec::new(),
            Err(e) => vec![FileFinding {
                file,
                line: e.line as usize,
                column: e.column as usize,
                severity: Severity::Error,
                message: e.message,
                location: None,
            }],
        },
    }
}

/// Check every path; directories are searched for `*.hfsm.json` and `*.lua`.
pub fn check_paths(paths: &[PathBuf], behaviors: Option<&Path>) -> Vec<FileFinding> {
    let mut out = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(path)
                .into_iter()
                .flatten()
                .flatten()
                .map(|e| e.path())
                .filter(|p| {
                    let n = p.to_string_lossy();
                    n.ends_with(".json") || n.ends_with(".lua")
                })
                .collect();
            entries.sort();
            out.extend(check_paths(&entries, behaviors));
        } else if path.extension().is_some_and(|e| e == "json") {
            out.extend(check_project(path, behaviors));
        } else {
            out.extend(check_lua(path));
        }
    }
    out
}
