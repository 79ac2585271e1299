//! The document: the project being edited, where it is saved, and its undo
//! history. Every edit is a [`StudioCommand`] applied here; panels never
//! change the project directly.

use std::path::{Path, PathBuf};

use runtime::hfsm::{Machine, Project, State, Transition};
use serde_json::Map;

/// What an edit changes (the label is shown in the Edit menu).
#[derive(Debug, Clone, PartialEq)]
pub enum StudioCommand {
    AddMachine {
        name: String,
    },
    RenameMachine {
        from: String,
        to: String,
    },
    DeleteMachine {
        name: String,
    },
    SetRoot {
        machine: String,
    },
    AddState {
        machine: String,
        name: String,
        pos: [f64; 2],
        meta: Option<String>,
    },
    RenameState {
        machine: String,
        from: String,
        to: String,
    },
    DeleteState {
        machine: String,
        name: String,
    },
    SetInitial {
        machine: String,
        state: String,
    },
    MoveState {
        machine: String,
        state: String,
        pos: [f64; 2],
    },
    /// Several nodes dragged together (one undo step).
    MoveStates {
        machine: String,
        moves: Vec<(String, [f64; 2])>,
    },
    SetStateCode {
        machine: String,
        state: String,
        code: String,
    },
    SetStateMachine {
        machine: String,
        state: String,
        target: Option<String>,
    },
    AddTransition {
        machine: String,
        name: String,
        from: String,
        to: String,
    },
    RenameTransition {
        machine: String,
        from: String,
        to: String,
    },
    DeleteTransition {
        machine: String,
        name: String,
    },
    SetTransitionCode {
        machine: String,
        name: String,
        code: String,
    },
    SetTransitionTarget {
        machine: String,
        name: String,
        to: String,
    },
    SetTransitionPriority {
        machine: String,
        name: String,
        priority: i64,
    },
}

impl StudioCommand {
    pub fn label(&self) -> String {
        match self {
            StudioCommand::AddMachine { name } => format!("add machine {name}"),
            StudioCommand::RenameMachine { from, to } => format!("rename machine {from} to {to}"),
            StudioCommand::DeleteMachine { name } => format!("delete machine {name}"),
            StudioCommand::SetRoot { machine } => format!("make {machine} the root"),
            StudioCommand::AddState { name, .. } => format!("add state {name}"),
            StudioCommand::RenameState { from, to, .. } => format!("rename state {from} to {to}"),
            StudioCommand::DeleteState { name, .. } => format!("delete state {name}"),
            StudioCommand::SetInitial { state, .. } => format!("make {state} initial"),
            StudioCommand::MoveState { state, .. } => format!("move {state}"),
            StudioCommand::MoveStates { moves, .. } => match moves.as_slice() {
                [(one, _)] => format!("move {one}"),
                many => format!("move {} states", many.len()),
            },
            StudioCommand::SetStateCode { state, .. } => format!("edit the code of {state}"),
            StudioCommand::SetStateMachine { state, .. } => {
                format!("change the machine of {state}")
            }
            StudioCommand::AddTransition { name, .. } => format!("add transition {name}"),
            StudioCommand::RenameTransition { from, to, .. } => {
                format!("rename transition {from} to {to}")
            }
            StudioCommand::DeleteTransition { name, .. } => format!("delete transition {name}"),
            StudioCommand::SetTransitionCode { name, .. } => format!("edit the code of {name}"),
            StudioCommand::SetTransitionTarget { name, to, .. } => format!("point {name} at {to}"),
            StudioCommand::SetTransitionPriority { name, priority, .. } => {
                format!("set the priority of {name} to {priority}")
            }
        }
    }

    /// Edits of the same code that follow each other make one undo step.
    fn merges_with(&self, other: &StudioCommand) -> bool {
        match (self, other) {
            (
                StudioCommand::SetStateCode {
                    machine: a,
                    state: b,
                    ..
                },
                StudioCommand::SetStateCode {
                    machine: c,
                    state: d,
                    ..
                },
            )
            | (
                StudioCommand::SetTransitionCode {
                    machine: a,
                    name: b,
                    ..
                },
                StudioCommand::SetTransitionCode {
                    machine: c,
                    name: d,
                    ..
                },
            )
            | (
                StudioCommand::MoveState {
                    machine: a,
                    state: b,
                    ..
                },
                StudioCommand::MoveState {
                    machine: c,
                    state: d,
                    ..
                },
            ) => a == c && b == d,
            _ => false,
        }
    }
}

/// Why an edit was refused.
pub type EditError = String;

fn machine_mut<'a>(p: &'a mut Project, name: &str) -> Result<&'a mut Machine, EditError> {
    p.machines
        .iter_mut()
        .find(|m| m.name == name)
        .ok_or_else(|| format!("there is no machine {name}"))
}

fn check_name(name: &str) -> Result<(), EditError> {
    if name.trim().is_empty() || name.contains('/') {
        return Err(format!(
            "'{name}' is not a name: use letters, digits and spaces, no '/'"
        ));
    }
    Ok(())
}

/// A name not used yet: `base`, `base2`, `base3`, …
pub fn fresh_name(taken: impl Fn(&str) -> bool, base: &str) -> String {
    if !taken(base) {
        return base.to_owned();
    }
    (2..100_000)
        .map(|k| format!("{base}{k}"))
        .find(|n| !taken(n))
        .unwrap_or_else(|| base.to_owned())
}

/// Apply `cmd` to `p`.
#[allow(clippy::too_many_lines)] // one arm per command, each short
pub fn apply(p: &mut Project, cmd: &StudioCommand) -> Result<(), EditError> {
    match cmd {
        StudioCommand::AddMachine { name } => {
            check_name(name)?;
            if p.machine(name).is_some() {
                return Err(format!("a machine {name} exists already"));
            }
            p.machines.push(Machine {
                name: name.clone(),
                initial: "Start".into(),
                states: vec![State {
                    name: "Start".into(),
                    code: Some("chaos.setBehavior(\"lookball\")".into()),
                    machine: None,
                    pos: Some([0.0, 0.0]),
                    extra: Map::new(),
                }],
                transitions: Vec::new(),
                extra: Map::new(),
            });
        }
        StudioCommand::RenameMachine { from, to } => {
            check_name(to)?;
            if p.machine(to).is_some() {
                return Err(format!("a machine {to} exists already"));
            }
            machine_mut(p, from)?.name.clone_from(to);
            if p.root == *from {
                p.root.clone_from(to);
            }
            for m in &mut p.machines {
                for s in &mut m.states {
                    if s.machine.as_deref() == Some(from) {
                        s.machine = Some(to.clone());
                    }
                }
            }
        }
        StudioCommand::DeleteMachine { name } => {
            if p.root == *name {
                return Err(format!(
                    "{name} is the root machine; make another machine the root first"
                ));
            }
            let before = p.machines.len();
            p.machines.retain(|m| m.name != *name);
            if p.machines.len() == before {
                return Err(format!("there is no machine {name}"));
            }
        }
        StudioCommand::SetRoot { machine } => {
            if p.machine(machine).is_none() {
                return Err(format!("there is no machine {machine}"));
            }
            p.root.clone_from(machine);
        }
        StudioCommand::AddState {
            machine,
            name,
            pos,
            meta,
        } => {
            check_name(name)?;
            let m = machine_mut(p, machine)?;
            if m.state(name).is_some() {
                return Err(format!("{machine} has a state {name} already"));
            }
            m.states.push(State {
                name: name.clone(),
                code: meta
                    .is_none()
                    .then(|| "chaos.setBehavior(\"lookball\")".to_owned()),
                machine: meta.clone(),
                pos: Some(*pos),
                extra: Map::new(),
            });
            if m.states.len() == 1 {
                m.initial.clone_from(name);
            }
        }
        StudioCommand::RenameState { machine, from, to } => {
            check_name(to)?;
            let m = machine_mut(p, machine)?;
            if m.state(to).is_some() {
                return Err(format!("{machine} has a state {to} already"));
            }
            let s = m
                .states
                .iter_mut()
                .find(|s| s.name == *from)
                .ok_or_else(|| format!("there is no state {from}"))?;
            s.name.clone_from(to);
            if m.initial == *from {
                m.initial.clone_from(to);
            }
            for t in &mut m.transitions {
                if t.from == *from {
                    t.from.clone_from(to);
                }
                if t.to == *from {
                    t.to.clone_from(to);
                }
            }
        }
        StudioCommand::DeleteState { machine, name } => {
            let m = machine_mut(p, machine)?;
            let before = m.states.len();
            m.states.retain(|s| s.name != *name);
            if m.states.len() == before {
                return Err(format!("there is no state {name}"));
            }
            m.transitions.retain(|t| t.from != *name && t.to != *name);
            if m.initial == *name
                && let Some(first) = m.states.first()
            {
                m.initial.clone_from(&first.name);
            }
        }
        StudioCommand::SetInitial { machine, state } => {
            let m = machine_mut(p, machine)?;
            if m.state(state).is_none() {
                return Err(format!("there is no state {state}"));
            }
            m.initial.clone_from(state);
        }
        StudioCommand::MoveState {
            machine,
            state,
            pos,
        } => {
            let m = machine_mut(p, machine)?;
            let s = m
                .states
                .iter_mut()
                .find(|s| s.name == *state)
                .ok_or_else(|| format!("there is no state {state}"))?;
            s.pos = Some(*pos);
        }
        StudioCommand::MoveStates { machine, moves } => {
            let m = machine_mut(p, machine)?;
            for (state, pos) in moves {
                let s = m
                    .states
                    .iter_mut()
                    .find(|s| s.name == *state)
                    .ok_or_else(|| format!("there is no state {state}"))?;
                s.pos = Some(*pos);
            }
        }
        StudioCommand::SetStateCode {
            machine,
            state,
            code,
        } => {
            let m = machine_mut(p, machine)?;
            let s = m
                .states
                .iter_mut()
                .find(|s| s.name == *state)
                .ok_or_else(|| format!("there is no state {state}"))?;
            s.code = Some(code.clone());
            s.machine = None;
        }
        StudioCommand::SetStateMachine {
            machine,
            state,
            target,
        } => {
            let m = machine_mut(p, machine)?;
            let s = m
                .states
                .iter_mut()
                .find(|s| s.name == *state)
                .ok_or_else(|| format!("there is no state {state}"))?;
            match target {
                Some(t) => {
                    s.machine = Some(t.clone());
                    s.code = None;
                }
                None => {
                    s.machine = None;
                    s.code = Some("chaos.setBehavior(\"lookball\")".into());
                }
            }
        }
        StudioCommand::AddTransition {
            machine,
            name,
            from,
            to,
        } => {
            check_name(name)?;
            let m = machine_mut(p, machine)?;
            if m.transitions.iter().any(|t| t.name == *name) {
                return Err(format!("{machine} has a transition {name} already"));
            }
            if m.state(from).is_none() || m.state(to).is_none() {
                return Err("a transition links two states of the same machine".into());
            }
            let priority = m
                .transitions
                .iter()
                .filter(|t| t.from == *from)
                .map(|t| t.priority)
                .max()
                .map_or(1, |p| p + 1);
            m.transitions.push(Transition {
                name: name.clone(),
                from: from.clone(),
                to: to.clone(),
                priority,
                code: "return false".into(),
                extra: Map::new(),
            });
        }
        StudioCommand::RenameTransition { machine, from, to } => {
            check_name(to)?;
            let m = machine_mut(p, machine)?;
            if m.transitions.iter().any(|t| t.name == *to) {
                return Err(format!("{machine} has a transition {to} already"));
            }
            let t = m
                .transitions
                .iter_mut()
                .find(|t| t.name == *from)
                .ok_or_else(|| format!("there is no transition {from}"))?;
            t.name.clone_from(to);
        }
        StudioCommand::DeleteTransition { machine, name } => {
            let m = machine_mut(p, machine)?;
            let before = m.transitions.len();
            m.transitions.retain(|t| t.name != *name);
            if m.transitions.len() == before {
                return Err(format!("there is no transition {name}"));
            }
        }
        StudioCommand::SetTransitionCode {
            machine,
            name,
            code,
        } => {
            let m = machine_mut(p, machine)?;
            let t = m
                .transitions
                .iter_mut()
                .find(|t| t.name == *name)
                .ok_or_else(|| format!("there is no transition {name}"))?;
            t.code.clone_from(code);
        }
        StudioCommand::SetTransitionTarget { machine, name, to } => {
            let m = machine_mut(p, machine)?;
            if m.state(to).is_none() {
                return Err(format!("there is no state {to}"));
            }
            let t = m
                .transitions
                .iter_mut()
                .find(|t| t.name == *name)
                .ok_or_else(|| format!("there is no transition {name}"))?;
            t.to.clone_from(to);
        }
        StudioCommand::SetTransitionPriority {
            machine,
            name,
            priority,
        } => {
            let m = machine_mut(p, machine)?;
            let t = m
                .transitions
                .iter_mut()
                .find(|t| t.name == *name)
                .ok_or_else(|| format!("there is no transition {name}"))?;
            t.priority = *priority;
        }
    }
    Ok(())
}

const UNDO_DEPTH: usize = 200;

/// The project being edited, with undo and redo.
pub struct Document {
    pub project: Project,
    pub path: Option<PathBuf>,
    /// The project as last saved (or loaded).
    saved: Project,
    undo: Vec<(Project, StudioCommand)>,
    redo: Vec<(Project, StudioCommand)>,
    /// Increases with every change (caches key on it).
    pub version: u64,
}

impl Document {
    pub fn new(project: Project, path: Option<PathBuf>) -> Self {
        Self {
            saved: project.clone(),
            project,
            path,
            undo: Vec::new(),
            redo: Vec::new(),
            version: 1,
        }
    }

    pub fn open(path: &Path) -> Result<Self, runtime::hfsm::ProjectError> {
        Ok(Self::new(Project::load(path)?, Some(path.to_path_buf())))
    }

    /// Replace the project with recovered edits (not saved yet, so dirty).
    pub fn recover(&mut self, project: Project) {
        self.project = project;
        self.undo.clear();
        self.redo.clear();
        self.version += 1;
    }

    pub fn dirty(&self) -> bool {
        self.project != self.saved
    }

    /// Apply an edit; on success it can be undone.
    pub fn apply(&mut self, cmd: StudioCommand) -> Result<(), EditError> {
        let before = self.project.clone();
        apply(&mut self.project, &cmd)?;
        if self.project == before {
            return Ok(());
        }
        let merge = self
            .undo
            .last()
            .is_some_and(|(_, last)| last.merges_with(&cmd));
        if merge {
            if let Some(last) = self.undo.last_mut() {
                last.1 = cmd;
            }
        } else {
            self.undo.push((before, cmd));
            if self.undo.len() > UNDO_DEPTH {
                self.undo.remove(0);
            }
        }
        self.redo.clear();
        self.version += 1;
        Ok(())
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    pub fn undo_label(&self) -> Option<String> {
        self.undo.last().map(|(_, c)| c.label())
    }

    pub fn redo_label(&self) -> Option<String> {
        self.redo.last().map(|(_, c)| c.label())
    }

    pub fn undo(&mut self) {
        if let Some((before, cmd)) = self.undo.pop() {
            let now = std::mem::replace(&mut self.project, before);
            self.redo.push((now, cmd));
            self.version += 1;
        }
    }

    pub fn redo(&mut self) {
        if let Some((after, cmd)) = self.redo.pop() {
            let now = std::mem::replace(&mut self.project, after);
            self.undo.push((now, cmd));
            self.version += 1;
        }
    }

    /// Save to `path` (atomically) and remember it as the file.
    pub fn save_as(&mut self, path: &Path) -> std::io::Result<()> {
        self.project.save(path)?;
        self.path = Some(path.to_path_buf());
        self.saved = self.project.clone();
        let _ = std::fs::remove_file(autosave_path(path));
        Ok(())
    }

    /// Write the autosave file next to the project (not the project itself).
    pub fn autosave(&self) -> std::io::Result<()> {
        match &self.path {
            Some(p) if self.dirty() => self.project.save(&autosave_path(p)),
            _ => Ok(()),
        }
    }
}

/// `projects/attacker.hfsm.json` → `projects/.attacker.hfsm.json.autosave`.
pub fn autosave_path(project: &Path) -> PathBuf {
    let name = project
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    project.with_file_name(format!(".{name}.autosave"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Document {
        Document::new(Project::new("t"), None)
    }

    #[test]
    fn renaming_a_state_follows_transitions_and_the_initial_state() {
        let mut d = doc();
        d.apply(StudioCommand::AddState {
            machine: "Main".into(),
            name: "B".into(),
            pos: [1.0, 2.0],
            meta: None,
        })
        .unwrap();
        d.apply(StudioCommand::AddTransition {
            machine: "Main".into(),
            name: "Go".into(),
            from: "Start".into(),
            to: "B".into(),
        })
        .unwrap();
        d.apply(StudioCommand::RenameState {
            machine: "Main".into(),
            from: "Start".into(),
            to: "First".into(),
        })
        .unwrap();
        let m = d.project.machine("Main").unwrap();
        assert_eq!(m.initial, "First");
        assert_eq!(m.transitions[0].from, "First");
        assert!(
            d.apply(StudioCommand::RenameState {
                machine: "Main".into(),
                from: "B".into(),
                to: "First".into()
            })
            .is_err()
        );
    }

    #[test]
    fn undo_and_redo_restore_documents_and_code_edits_merge() {
        let mut d = doc();
        let original = d.project.clone();
        d.apply(StudioCommand::AddState {
            machine: "Main".into(),
            name: "B".into(),
            pos: [0.0, 0.0],
            meta: None,
        })
        .unwrap();
        let with_b = d.project.clone();
        for code in ["r", "re", "ret", "return 1"] {
            d.apply(StudioCommand::SetStateCode {
                machine: "Main".into(),
                state: "B".into(),
                code: code.into(),
            })
            .unwrap();
        }
        assert!(d.dirty());
        d.undo();
        assert_eq!(d.project, with_b, "typing is one undo step");
        d.undo();
        assert_eq!(d.project, original);
        assert!(!d.dirty());
        d.redo();
        assert_eq!(d.project, with_b);
        d.redo();
        assert_eq!(
            d.project
                .machine("Main")
                .unwrap()
                .state("B")
                .unwrap()
                .code
                .as_deref(),
            Some("return 1")
        );
        assert!(!d.can_redo());
    }

    #[test]
    fn deleting_a_state_drops_its_transitions_and_renaming_a_machine_follows_references() {
        let mut d = doc();
        d.apply(StudioCommand::AddMachine { name: "Sub".into() })
            .unwrap();
        d.apply(StudioCommand::AddState {
            machine: "Main".into(),
            name: "M".into(),
            pos: [0.0, 0.0],
            meta: Some("Sub".into()),
        })
        .unwrap();
        d.apply(StudioCommand::AddTransition {
            machine: "Main".into(),
            name: "T".into(),
            from: "Start".into(),
            to: "M".into(),
        })
        .unwrap();
        d.apply(StudioCommand::RenameMachine {
            from: "Sub".into(),
            to: "Score".into(),
        })
        .unwrap();
        assert_eq!(
            d.project
                .machine("Main")
                .unwrap()
                .state("M")
                .unwrap()
                .machine
                .as_deref(),
            Some("Score")
        );
        d.apply(StudioCommand::DeleteState {
            machine: "Main".into(),
            name: "M".into(),
        })
        .unwrap();
        assert!(d.project.machine("Main").unwrap().transitions.is_empty());
        assert!(
            d.apply(StudioCommand::DeleteMachine {
                name: "Main".into()
            })
            .is_err(),
            "the root stays"
        );
    }

    #[test]
    fn fresh_names() {
        assert_eq!(
            fresh_name(|n| n == "State" || n == "State2", "State"),
            "State3"
        );
        assert_eq!(fresh_name(|_| false, "T"), "T");
    }
}
