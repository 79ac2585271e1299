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
    /// The key order of the file it was read from (see
    /// [`crate::canonical`]).
    #[serde(skip)]
    pub layout: crate::canonical::Layout,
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
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "canonical_pos"
    )]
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

/// Positions as the canonical form writes them: whole numbers without a
/// fraction (`340`, not `340.0`), others as they are.
// serde's `serialize_with` passes the field by reference.
#[allow(clippy::ref_option, clippy::trivially_copy_pass_by_ref)]
fn canonical_pos<S: serde::Serializer>(pos: &Option<[f64; 2]>, s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let Some(p) = pos else {
        return s.serialize_none();
    };
    let mut seq = s.serialize_seq(Some(2))?;
    for v in p {
        if v.fract() == 0.0 && v.abs() < 9.0e15 {
            seq.serialize_element(&(*v as i64))?;
        } else {
            seq.serialize_element(v)?;
        }
    }
    seq.end()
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
            layout: crate::canonical::Layout::default(),
        }
    }

    /// Parse project JSON; `file` names the source in errors.
    pub fn from_json(text: &str, file: &str) -> Result<Project, ProjectError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let mut project: Project = serde_path_to_error::deserialize(&mut de).map_err(|e| {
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
        project.layout = crate::canonical::Layout::of(text);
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

    /// Whether `text` is this project's canonical form (what
    /// [`Project::to_json`] writes): loading and saving it changes
    /// nothing.
    pub fn is_canonical(text: &str, file: &str) -> Result<bool, ProjectError> {
        Ok(Self::from_json(text, file)?.to_json() == text)
    }

    /// The file content in canonical form ([`crate::canonical`]): the
    /// file's key order, 2-space indent, trailing newline.
    pub fn to_json(&self) -> String {
        match serde_json::to_value(self) {
            Ok(v) => crate::canonical::write(&v, &self.layout),
            Err(_) => String::new(),
        }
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

#[cfg(test)]
mod canonical_tests {
    use super::*;

    #[test]
    fn the_shipped_projects_are_in_canonical_form() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../projects");
        let mut n = 0;
        for e in std::fs::read_dir(&dir).unwrap() {
            let path = e.unwrap().path();
            if !path.to_string_lossy().ends_with(".hfsm.json") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let file = path.display().to_string();
            let again = Project::from_json(&text, &file).unwrap().to_json();
            assert!(
                again == text,
                "{file} is not canonical: run `studio fmt {file}`"
            );
            n += 1;
        }
        assert!(n >= 3);
    }

    #[test]
    fn positions_are_written_as_whole_numbers_when_they_are() {
        let mut p = Project::new("x");
        p.machines[0].states[0].pos = Some([340.0, -0.5]);
        let text = p.to_json();
        assert!(text.contains("340,") && text.contains("-0.5"), "{text}");
        assert!(Project::is_canonical(&text, "x").unwrap());
        let loaded = Project::from_json(&text, "x").unwrap();
        assert_eq!(loaded.machines[0].states[0].pos, Some([340.0, -0.5]));
        // The same content with a fraction written out is not canonical.
        let other = text.replace("340,", "340.0,");
        assert!(!Project::is_canonical(&other, "x").unwrap());
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;

    const ODD: &str = r#"{
  "name": "odd",
  "format": "hfsm-project/1",
  "x-team": {
    "owner": "b-team",
    "tags": [
      "kick",
      "2026"
    ]
  },
  "root": "Main",
  "machines": [
    {
      "initial": "B",
      "name": "Main",
      "transitions": [],
      "states": [
        {
          "pos": [
            1.5,
            2
          ],
          "name": "A",
          "note": "keep me here",
          "code": "chaos.setBehavior(\"stand\")"
        },
        {
          "name": "B",
          "code": "chaos.setBehavior(\"lookball\")"
        }
      ]
    }
  ]
}
"#;

    #[test]
    fn unknown_fields_and_the_file_s_order_survive_a_load_and_a_save() {
        let p = Project::from_json(ODD, "odd.json").unwrap();
        assert_eq!(p.to_json(), ODD);
        assert!(Project::is_canonical(ODD, "odd.json").unwrap());
        // An edit keeps everything else where it was; a new state takes
        // the format's order; a moved state keeps its own order.
        let mut q = p.clone();
        q.machines[0].states.swap(0, 1);
        q.machines[0].states[1].code = Some("chaos.setBehavior(\"go2ball\")".into());
        q.machines[0].states.push(State {
            name: "C".into(),
            code: Some("chaos.setBehavior(\"stand\")".into()),
            machine: None,
            pos: Some([3.0, 4.0]),
            extra: Map::new(),
        });
        let text = q.to_json();
        let a = text.find("\"pos\": [\n            1.5").unwrap();
        let note = text.find("\"note\": \"keep me here\"").unwrap();
        assert!(a < note, "{text}");
        let c = text.find("\"name\": \"C\"").unwrap();
        let c_code = text[c..].find("\"code\"").unwrap();
        let c_pos = text[c..].find("\"pos\"").unwrap();
        assert!(c_code < c_pos, "{text}");
        assert!(text.find("\"x-team\"").unwrap() < text.find("\"root\"").unwrap());
        assert_eq!(Project::from_json(&text, "odd.json").unwrap(), q);
    }
}
