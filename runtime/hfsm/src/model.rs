//! The `hfsm-project/1` file format (projects/README.md): machines of states and
//! transitions; a state runs code or is a meta-state (an instance of a
//! machine). Unknown fields are kept through load and save; files are
//! written deterministically and atomically.

use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use tc_base::fsutil::write_atomic;

pub const FORMAT: &str = "hfsm-project/1";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Project {
    pub format: String,
    pub name: String,
    pub root: String,
    pub machines: Vec<Machine>,
    #[serde(flatten)]
    pub extra: Map<String, Value>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Machine {
    pub name: String,
    pub initial: String,
    #[serde(default)]
    pub states: Vec<State>,
    #[serde(default)]
    pub transitions: Vec<Transition>,
    #[serde(flatten)]
    pub extra: Map<String, Value>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub name: String,
    /// Lua run every cycle while this (plain) state is active.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub code: Option<String>,
    /// The machine this meta-state instantiates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub machine: Option<String>,
    /// Editor layout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pos: Option<[f64; 2]>,
    #[serde(flatten)]
    pub extra: Map<String, Value>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    pub name: String,
    pub from: String,
    pub to: String,
    /// Smaller is checked first; ties in file order.
    #[serde(default)]
    pub priority: i64,
    /// A Lua function body that returns true to fire.
    pub code: String,
    #[serde(flatten)]
    pub extra: Map<String, Value>,
}

/// A malformed or unreadable project file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}{}", path.as_deref().map(|p| format!(" (at {p})")).unwrap_or_default())]
pub struct ProjectError {
    pub file: String,
    pub line: usize,
    pub column: usize,
    /// JSON path of the offending value, e.g. `machines[0].states[2].code`.
    pub path: Option<String>,
    pub message: String,
}

impl Project {
    /// An empty project with one machine holding one state.
    pub fn new(name: &str) -> Self {
        Project {
            format: FORMAT.to_owned(),
            name: name.to_owned(),
            root: "Main".to_owned(),
            machines: vec![Machine {
                name: "Main".to_owned(),
                initial: "Start".to_owned(),
                states: vec![State {
                    name: "Start".to_owned(),
                    code: Some("chaos.setBehavior(\"lookball\")".to_owned()),
                    machine: None,
                    pos: Some([0.0, 0.0]),
                    extra: Map::new(),
                }],
                transitions: Vec::new(),
                extra: Map::new(),
            }],
            extra: Map::new(),
        }
    }

    /// Parse project JSON; `file` names the source in errors.
    pub fn from_json(text: &str, file: &str) -> Result<Project, ProjectError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let project: Project = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.inner();
            ProjectError {
                file: file.to_owned(),
                line: inner.line(),
                column: inner.column(),
                path: (path != ".").then_some(path),
                message: inner
                    .to_string()
                    .split(" at line ")
                    .next()
                    .unwrap_or_default()
                    .to_owned(),
            }
        })?;
        // Exactly one JSON value: anything after it (a second object, a
        // stray brace of a bad merge) is refused, not ignored.
        de.end().map_err(|e| ProjectError {
            file: file.to_owned(),
            line: e.line(),
            column: e.column(),
            path: None,
            message: "text after the end of the project; remove it (a bad merge?)".to_owned(),
        })?;
        if project.format != FORMAT {
            return Err(ProjectError {
                file: file.to_owned(),
                line: 1,
                column: 1,
                path: Some("format".to_owned()),
                message: format!(
                    "format is \"{}\", this tool reads \"{FORMAT}\"",
                    project.format
                ),
            });
        }
        Ok(project)
    }

    pub fn load(path: &Path) -> Result<Project, ProjectError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ProjectError {
            file: file.clone(),
            line: 0,
            column: 0,
            path: None,
            message: format!("cannot read: {e}"),
        })?;
        Self::from_json(&text, &file)
    }

    /// The file content: stable order, 2-space indent, trailing newline.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }

    /// Save atomically (temp file + rename).
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        write_atomic(path, self.to_json().as_bytes())
    }

    pub fn machine(&self, name: &str) -> Option<&Machine> {
        self.machines.iter().find(|m| m.name == name)
    }
}

impl Machine {
    pub fn state(&self, name: &str) -> Option<&State> {
        self.states.iter().find(|s| s.name == name)
    }

    /// Transitions leaving `state` in checking order: priority, then file order.
    pub fn transitions_from(&self, state: &str) -> Vec<&Transition> {
        let mut ts: Vec<&Transition> = self
            .transitions
            .iter()
            .filter(|t| t.from == state)
            .collect();
        ts.sort_by_key(|t| t.priority); // stable: ties keep file order
        ts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE_PROJECT: &str = r#"{
  "format": "hfsm-project/1",
  "name": "attacker",
  "root": "Attacker",
  "machines": [
    { "name": "Attacker", "initial": "FaceBall",
      "states": [
        { "name": "FaceBall", "code": "chaos.setBehavior(\"faceball\")", "pos": [0, 0] },
        { "name": "Score", "machine": "Score", "pos": [300, 0] } ],
      "transitions": [
        { "name": "BallAhead", "from": "FaceBall", "to": "GoToBall",
          "priority": 1, "code": "return chaos.lps_getLpo(BALL).anchoring > 0.5" } ] }
  ]
}"#;

    #[test]
    fn the_spec_example_loads() {
        let p = Project::from_json(EXAMPLE_PROJECT, "x.json").unwrap();
        assert_eq!(p.root, "Attacker");
        assert_eq!(p.machines[0].states[1].machine.as_deref(), Some("Score"));
        assert_eq!(p.machines[0].transitions[0].priority, 1);
    }

    #[test]
    fn save_is_deterministic_and_keeps_unknown_fields() {
        let text = EXAMPLE_PROJECT
            .replace(
                "\"root\": \"Attacker\",",
                "\"root\": \"Attacker\", \"author\": \"team chaos\",",
            )
            .replace(
                "\"pos\": [300, 0] }",
                "\"pos\": [300, 0], \"colour\": \"blue\" }",
            );
        let p = Project::from_json(&text, "x.json").unwrap();
        let once = p.to_json();
        let again = Project::from_json(&once, "x.json").unwrap().to_json();
        assert_eq!(once, again, "same project, same bytes");
        assert!(once.contains("\"author\": \"team chaos\""));
        assert!(once.contains("\"colour\": \"blue\""));
        assert!(once.ends_with("}\n"));
        assert!(
            once.contains("\n  \"name\": \"attacker\""),
            "2-space indent"
        );
    }

    #[test]
    fn malformed_files_name_file_line_and_json_path() {
        let bad = EXAMPLE_PROJECT.replace("\"priority\": 1", "\"priority\": \"high\"");
        let e = Project::from_json(&bad, "p.json").unwrap_err();
        assert_eq!(
            e.path.as_deref(),
            Some("machines[0].transitions[0].priority"),
            "{e}"
        );
        assert_eq!(e.line, 12);
        assert!(e.to_string().starts_with("p.json:12:"), "{e}");
        let e = Project::from_json("{ \"format\": \"hfsm-project/1\", ", "p.json").unwrap_err();
        assert!(e.message.contains("EOF"), "{e}");
        let e = Project::from_json(
            &EXAMPLE_PROJECT.replace("hfsm-project/1", "hfsm-project/9"),
            "p.json",
        )
        .unwrap_err();
        assert!(e.message.contains("hfsm-project/9"), "{e}");
        let e = Project::from_json(
            &EXAMPLE_PROJECT.replace("\"initial\": \"FaceBall\",", ""),
            "p.json",
        )
        .unwrap_err();
        assert!(e.message.contains("initial"), "{e}");
    }

    #[test]
    fn transitions_in_checking_order() {
        let mut p = Project::from_json(EXAMPLE_PROJECT, "x.json").unwrap();
        let t = p.machines[0].transitions[0].clone();
        let mk = |name: &str, prio| Transition {
            name: name.into(),
            priority: prio,
            ..t.clone()
        };
        p.machines[0].transitions = vec![mk("a", 2), mk("b", 1), mk("c", 2), mk("d", 1)];
        let order: Vec<&str> = p.machines[0]
            .transitions_from("FaceBall")
            .iter()
            .map(|t| t.name.as_str())
            .collect();
        assert_eq!(order, ["b", "d", "a", "c"]);
    }
}
