//! What the code editors show of the debugger: the line breakpoints and
//! the line a paused robot's script is about to run, in the lines of the
//! text being edited.
//!
//! A behavior's lines are its file's. A state's or transition's code runs
//! inside the project's generated Lua file, so its breakpoints are set at
//! the generated file's lines: [`CodeDebug`] keeps where generation put
//! each piece of code (the open project's fragments) and maps both ways.

use std::collections::BTreeMap;

use protocol::debug::{Breakpoint, BreakpointKind, DebugState};
use runtime::hfsm::Project;
use runtime::hfsm::codegen::{Fragment, code_line, generate_mapped};

use super::Selection;
use super::lua_text::LineMarks;

/// The debugger as the code editors see it, rebuilt by the app each frame.
#[derive(Debug, Default, Clone)]
pub struct CodeDebug {
    /// Line breakpoints: script name → lines of its file.
    pub lines: BTreeMap<String, Vec<u32>>,
    /// Where the selected robot's scripts are paused: script and line.
    pub paused: Option<(String, u32)>,
    /// The open project's script name on the robot.
    pub hfsm_script: String,
    /// Where generation put the open project's code (None: the project
    /// has errors and generates nothing).
    pub fragments: Option<Vec<Fragment>>,
}

impl CodeDebug {
    pub fn new(
        breakpoints: &[Breakpoint],
        robot: Option<&DebugState>,
        hfsm_script: String,
        fragments: Option<Vec<Fragment>>,
    ) -> Self {
        let mut lines: BTreeMap<String, Vec<u32>> = BTreeMap::new();
        for b in breakpoints.iter().filter(|b| b.enabled) {
            if let BreakpointKind::Line { script, line } = &b.kind {
                lines.entry(script.clone()).or_default().push(*line);
            }
        }
        let paused = robot
            .filter(|d| d.paused)
            .and_then(|d| d.stack.first())
            .and_then(|f| {
                let line = f.line?;
                let script = protocol::debug::script_name(&f.source).to_owned();
                Some((script, line))
            });
        Self {
            lines,
            paused,
            hfsm_script,
            fragments,
        }
    }

    /// The marks of a behavior file's editor.
    pub fn behavior_marks(&self, script: &str) -> LineMarks {
        LineMarks {
            breakpoints: self.lines.get(script).cloned().unwrap_or_default(),
            paused: self
                .paused
                .as_ref()
                .filter(|(s, _)| s == script)
                .map(|(_, l)| *l),
            clickable: true,
        }
    }

    fn fragment(&self, json_path: &str) -> Option<&Fragment> {
        self.fragments
            .as_ref()?
            .iter()
            .find(|f| f.json_path == json_path)
    }

    /// The marks of a state's or transition's code (at `json_path`).
    pub fn code_marks(&self, json_path: &str) -> LineMarks {
        let Some(f) = self.fragment(json_path) else {
            return LineMarks::default();
        };
        let to_code = |g: u32| (f.first..=f.last).contains(&g).then(|| g - f.first + 1);
        LineMarks {
            breakpoints: self
                .lines
                .get(&self.hfsm_script)
                .map(|ls| ls.iter().filter_map(|g| to_code(*g)).collect())
                .unwrap_or_default(),
            paused: self
                .paused
                .as_ref()
                .filter(|(s, _)| *s == self.hfsm_script)
                .and_then(|(_, g)| to_code(*g)),
            clickable: true,
        }
    }

    /// The breakpoint for line `line` of the code at `json_path`.
    pub fn code_breakpoint(&self, json_path: &str, line: u32) -> Option<BreakpointKind> {
        let generated = self.fragment(json_path)?.generated_line(line)?;
        Some(BreakpointKind::Line {
            script: self.hfsm_script.clone(),
            line: generated,
        })
    }

    /// Which state's or transition's code a line of the generated file is
    /// in, and the line within it.
    pub fn locate(&self, generated: u32) -> Option<(String, u32)> {
        let (f, line) = code_line(self.fragments.as_ref()?, generated)?;
        Some((f.json_path.clone(), line))
    }
}

/// Where generation puts the project's code (None: it has errors).
pub fn fragments(project: &Project) -> Option<Vec<Fragment>> {
    generate_mapped(project, "project").ok().map(|(_, f)| f)
}

/// The JSON path of the code of a selected state or transition.
pub fn json_path(project: &Project, sel: &Selection) -> Option<String> {
    match sel {
        Selection::State { machine, state } => {
            let (mi, m) = project
                .machines
                .iter()
                .enumerate()
                .find(|(_, m)| m.name == *machine)?;
            let si = m.states.iter().position(|s| s.name == *state)?;
            Some(format!("machines[{mi}].states[{si}].code"))
        }
        Selection::Transition { machine, name } => {
            let (mi, m) = project
                .machines
                .iter()
                .enumerate()
                .find(|(_, m)| m.name == *machine)?;
            let ti = m.transitions.iter().position(|t| t.name == *name)?;
            Some(format!("machines[{mi}].transitions[{ti}].code"))
        }
        _ => None,
    }
}

/// The selection a JSON path of code names.
pub fn selection_of(project: &Project, json_path: &str) -> Option<Selection> {
    let rest = json_path.strip_prefix("machines[")?;
    let (mi, rest) = rest.split_once("].")?;
    let m = project.machines.get(mi.parse::<usize>().ok()?)?;
    if let Some(rest) = rest.strip_prefix("states[") {
        let si: usize = rest.split_once(']')?.0.parse().ok()?;
        return Some(Selection::State {
            machine: m.name.clone(),
            state: m.states.get(si)?.name.clone(),
        });
    }
    let rest = rest.strip_prefix("transitions[")?;
    let ti: usize = rest.split_once(']')?.0.parse().ok()?;
    Some(Selection::Transition {
        machine: m.name.clone(),
        name: m.transitions.get(ti)?.name.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project() -> Project {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../projects/attacker.hfsm.json");
        Project::load(&path).expect("the attacker project")
    }

    #[test]
    fn code_lines_map_to_generated_lines_and_back() {
        let p = project();
        let sel = Selection::State {
            machine: "Attacker".into(),
            state: "GoToBall".into(),
        };
        let path = json_path(&p, &sel).expect("a path");
        assert_eq!(path, "machines[0].states[1].code");
        assert_eq!(selection_of(&p, &path), Some(sel));
        let mut d = CodeDebug {
            hfsm_script: "attacker".into(),
            fragments: fragments(&p),
            ..CodeDebug::default()
        };
        let Some(BreakpointKind::Line { script, line }) = d.code_breakpoint(&path, 3) else {
            panic!("line 3 of GoToBall is code");
        };
        assert_eq!(script, "attacker");
        assert_eq!(d.locate(line), Some((path.clone(), 3)));
        // The generated file's line 3 of the state is what the generator
        // wrote there.
        let (lua, _) = generate_mapped(&p, "project").expect("generates");
        let text = lua.lines().nth(line as usize - 1).expect("the line");
        assert!(text.contains("quality < 0.6"), "{text}");
        d.lines.insert("attacker".into(), vec![line]);
        d.paused = Some(("attacker".into(), line));
        let marks = d.code_marks(&path);
        assert_eq!((marks.breakpoints, marks.paused), (vec![3], Some(3)));
        // Past the end of the code there is no line to stop at.
        assert!(d.code_breakpoint(&path, 99).is_none());
        assert_eq!(
            d.behavior_marks("go2ball"),
            LineMarks {
                clickable: true,
                ..LineMarks::default()
            }
        );
    }
}
