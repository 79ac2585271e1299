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
    /// Several states deleted together, with their transitions.
    DeleteStates {
        machine: String,
        names: Vec<String>,
    },
    /// A fragment of states pasted into a machine (`label`: "paste" or
    /// "duplicate"), moved by `offset`.
    Paste {
        machine: String,
        fragment: runtime::hfsm::edit::Fragment,
        offset: [f64; 2],
        label: String,
    },
    /// States grouped into a new machine run by a new meta-state.
    Group {
        machine: String,
        states: Vec<String>,
        new_machine: String,
        meta: String,
        initial: String,
    },
    /// A meta-state replaced by its machine's states (a machine used once).
    Inline {
        machine: String,
        meta: String,
    },
    /// New positions from the auto-layout.
    Layout {
        machine: String,
        moves: Vec<(String, [f64; 2])>,
    },
    /// A new machine, run by `state` of `machine` (made a meta-state of it,
    /// or added at `pos` when there is no such state yet).
    NewMachineState {
        machine: String,
        state: String,
        new_machine: String,
        pos: [f64; 2],
    },
    /// A state that runs a behavior (one dragged onto the graph).
    AddBehaviorState {
        machine: String,
        name: String,
        pos: [f64; 2],
        behavior: String,
    },
    /// A behavior renamed: every `setBehavior` of it in the project.
    RenameBehavior {
        from: String,
        to: String,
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
            StudioCommand::DeleteStates { names, .. } => match names.as_slice() {
                [one] => format!("delete state {one}"),
                many => format!("delete {} states", many.len()),
            },
            StudioCommand::Paste {
                fragment, label, ..
            } => match fragment.states.as_slice() {
                [one] => format!("{label} {}", one.name),
                many => format!("{label} {} states", many.len()),
            },
            StudioCommand::Group { meta, states, .. } => {
                format!("group {} states into {meta}", states.len())
            }
            StudioCommand::Inline { meta, .. } => format!("inline {meta}"),
            StudioCommand::Layout { machine, .. } => format!("auto-layout of {machine}"),
            StudioCommand::RenameBehavior { from, to } => {
                format!("rename behavior {from} to {to}")
            }
            StudioCommand::AddBehaviorState { name, behavior, .. } => {
                format!("add state {name} running {behavior}")
            }
            StudioCommand::NewMachineState {
                state, new_machine, ..
            } => format!("new machine {new_machine} run by {state}"),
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
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EditError {
    #[error("'{0}' is not a name: use letters, digits and spaces, no '/'")]
    BadName(String),
    #[error("there is no machine {0}")]
    NoMachine(String),
    #[error("a machine {0} exists already")]
    MachineExists(String),
    #[error("{0} is the root machine; make another machine the root first")]
    DeleteRoot(String),
    #[error("there is no state {0}")]
    NoState(String),
    #[error("{machine} has a state {name} already")]
    StateExists { machine: String, name: String },
    #[error("there is no transition {0}")]
    NoTransition(String),
    #[error("{machine} has a transition {name} already")]
    TransitionExists { machine: String, name: String },
    #[error("a transition links two states of the same machine")]
    ForeignState,
    #[error("{0}")]
    Selection(#[from] runtime::hfsm::edit::EditError),
}

/// The code a new state runs.
const NEW_STATE_CODE: &str = "chaos.setBehavior(\"lookball\")";

fn machine_mut<'a>(p: &'a mut Project, name: &str) -> Result<&'a mut Machine, EditError> {
    p.machines
        .iter_mut()
        .find(|m| m.name == name)
        .ok_or_else(|| EditError::NoMachine(name.to_owned()))
}

fn state_mut<'a>(m: &'a mut Machine, name: &str) -> Result<&'a mut State, EditError> {
    m.states
        .iter_mut()
        .find(|s| s.name == name)
        .ok_or_else(|| EditError::NoState(name.to_owned()))
}

fn transition_mut<'a>(m: &'a mut Machine, name: &str) -> Result<&'a mut Transition, EditError> {
    m.transitions
        .iter_mut()
        .find(|t| t.name == name)
        .ok_or_else(|| EditError::NoTransition(name.to_owned()))
}

fn check_name(name: &str) -> Result<(), EditError> {
    if name.trim().is_empty() || name.contains('/') {
        return Err(EditError::BadName(name.to_owned()));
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

/// Apply `cmd` to `p`: machine, state and transition edits each have
/// their own function.
pub fn apply(p: &mut Project, cmd: &StudioCommand) -> Result<(), EditError> {
    apply_noted(p, cmd).map(drop)
}

/// Apply `cmd` to `p`; what the user should know besides (names given in
/// place of taken ones, transitions dropped).
pub fn apply_noted(p: &mut Project, cmd: &StudioCommand) -> Result<Vec<String>, EditError> {
    match cmd {
        StudioCommand::DeleteStates { .. }
        | StudioCommand::Paste { .. }
        | StudioCommand::Group { .. }
        | StudioCommand::Inline { .. }
        | StudioCommand::Layout { .. }
        | StudioCommand::RenameBehavior { .. } => return super::edits::apply(p, cmd),
        StudioCommand::NewMachineState {
            machine,
            state,
            new_machine,
            pos,
        } => {
            apply_machine(
                p,
                &StudioCommand::AddMachine {
                    name: new_machine.clone(),
                },
            )?;
            let m = machine_mut(p, machine)?;
            match m.states.iter_mut().find(|s| s.name == *state) {
                Some(s) => {
                    s.code = None;
                    s.machine = Some(new_machine.clone());
                }
                None => add_state(m, state, *pos, Some(new_machine))?,
            }
            return Ok(Vec::new());
        }
        StudioCommand::AddBehaviorState {
            machine,
            name,
            pos,
            behavior,
        } => {
            let m = machine_mut(p, machine)?;
            add_state(m, name, *pos, None)?;
            if let Some(s) = m.states.iter_mut().find(|s| s.name == *name) {
                s.code = Some(format!("chaos.setBehavior(\"{behavior}\")"));
            }
            return Ok(Vec::new());
        }
        _ => {}
    }
    apply_one(p, cmd).map(|()| Vec::new())
}

fn apply_one(p: &mut Project, cmd: &StudioCommand) -> Result<(), EditError> {
    match cmd {
        StudioCommand::AddMachine { .. }
        | StudioCommand::RenameMachine { .. }
        | StudioCommand::DeleteMachine { .. }
        | StudioCommand::SetRoot { .. } => apply_machine(p, cmd),
        StudioCommand::AddTransition { .. }
        | StudioCommand::RenameTransition { .. }
        | StudioCommand::DeleteTransition { .. }
        | StudioCommand::SetTransitionCode { .. }
        | StudioCommand::SetTransitionTarget { .. }
        | StudioCommand::SetTransitionPriority { .. } => apply_transition(p, cmd),
        _ => apply_state(p, cmd),
    }
}

fn apply_machine(p: &mut Project, cmd: &StudioCommand) -> Result<(), EditError> {
    match cmd {
        StudioCommand::AddMachine { name } => {
            check_name(name)?;
            if p.machine(name).is_some() {
                return Err(EditError::MachineExists(name.clone()));
            }
            p.machines.push(Machine {
                name: name.clone(),
                initial: "Start".into(),
                states: vec![State {
                    name: "Start".into(),
                    code: Some(NEW_STATE_CODE.into()),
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
                return Err(EditError::MachineExists(to.clone()));
            }
            machine_mut(p, from)?.name.clone_from(to);
            if p.root == *from {
                p.root.clone_from(to);
            }
            for s in p.machines.iter_mut().flat_map(|m| &mut m.states) {
                if s.machine.as_deref() == Some(from) {
                    s.machine = Some(to.clone());
                }
            }
        }
        StudioCommand::DeleteMachine { name } => {
            if p.root == *name {
                return Err(EditError::DeleteRoot(name.clone()));
            }
            let before = p.machines.len();
            p.machines.retain(|m| m.name != *name);
            if p.machines.len() == before {
                return Err(EditError::NoMachine(name.clone()));
            }
        }
        StudioCommand::SetRoot { machine } => {
            if p.machine(machine).is_none() {
                return Err(EditError::NoMachine(machine.clone()));
            }
            p.root.clone_from(machine);
        }
        _ => unreachable!("apply sends only machine edits here"),
    }
    Ok(())
}

fn apply_state(p: &mut Project, cmd: &StudioCommand) -> Result<(), EditError> {
    match cmd {
        StudioCommand::AddState {
            machine,
            name,
            pos,
            meta,
        } => add_state(machine_mut(p, machine)?, name, *pos, meta.as_ref())?,
        StudioCommand::RenameState { machine, from, to } => {
            check_name(to)?;
            let m = machine_mut(p, machine)?;
            if m.state(to).is_some() {
                return Err(EditError::StateExists {
                    machine: machine.clone(),
                    name: to.clone(),
                });
            }
            state_mut(m, from)?.name.clone_from(to);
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
                return Err(EditError::NoState(name.clone()));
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
                return Err(EditError::NoState(state.clone()));
            }
            m.initial.clone_from(state);
        }
        StudioCommand::MoveState {
            machine,
            state,
            pos,
        } => state_mut(machine_mut(p, machine)?, state)?.pos = Some(*pos),
        StudioCommand::MoveStates { machine, moves } => {
            let m = machine_mut(p, machine)?;
            for (state, pos) in moves {
                state_mut(m, state)?.pos = Some(*pos);
            }
        }
        StudioCommand::SetStateCode {
            machine,
            state,
            code,
        } => {
            let s = state_mut(machine_mut(p, machine)?, state)?;
            s.code = Some(code.clone());
            s.machine = None;
        }
        StudioCommand::SetStateMachine {
            machine,
            state,
            target,
        } => {
            let s = state_mut(machine_mut(p, machine)?, state)?;
            s.code = target.is_none().then(|| NEW_STATE_CODE.to_owned());
            s.machine.clone_from(target);
        }
        _ => unreachable!("apply sends only state edits here"),
    }
    Ok(())
}

fn add_state(
    m: &mut Machine,
    name: &str,
    pos: [f64; 2],
    meta: Option<&String>,
) -> Result<(), EditError> {
    check_name(name)?;
    if m.state(name).is_some() {
        return Err(EditError::StateExists {
            machine: m.name.clone(),
            name: name.to_owned(),
        });
    }
    m.states.push(State {
        name: name.to_owned(),
        code: meta.is_none().then(|| NEW_STATE_CODE.to_owned()),
        machine: meta.cloned(),
        pos: Some(pos),
        extra: Map::new(),
    });
    if m.states.len() == 1 {
        name.clone_into(&mut m.initial);
    }
    Ok(())
}

fn apply_transition(p: &mut Project, cmd: &StudioCommand) -> Result<(), EditError> {
    match cmd {
        StudioCommand::AddTransition {
            machine,
            name,
            from,
            to,
        } => {
            check_name(name)?;
            let m = machine_mut(p, machine)?;
            if m.transitions.iter().any(|t| t.name == *name) {
                return Err(EditError::TransitionExists {
                    machine: machine.clone(),
                    name: name.clone(),
                });
            }
            if m.state(from).is_none() || m.state(to).is_none() {
                return Err(EditError::ForeignState);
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
                return Err(EditError::TransitionExists {
                    machine: machine.clone(),
                    name: to.clone(),
                });
            }
            transition_mut(m, from)?.name.clone_from(to);
        }
        StudioCommand::DeleteTransition { machine, name } => {
            let m = machine_mut(p, machine)?;
            let before = m.transitions.len();
            m.transitions.retain(|t| t.name != *name);
            if m.transitions.len() == before {
                return Err(EditError::NoTransition(name.clone()));
            }
        }
        StudioCommand::SetTransitionCode {
            machine,
            name,
            code,
        } => transition_mut(machine_mut(p, machine)?, name)?
            .code
            .clone_from(code),
        StudioCommand::SetTransitionTarget { machine, name, to } => {
            let m = machine_mut(p, machine)?;
            if m.state(to).is_none() {
                return Err(EditError::NoState(to.clone()));
            }
            transition_mut(m, name)?.to.clone_from(to);
        }
        StudioCommand::SetTransitionPriority {
            machine,
            name,
            priority,
        } => transition_mut(machine_mut(p, machine)?, name)?.priority = *priority,
        _ => unreachable!("apply sends only transition edits here"),
    }
    Ok(())
}

const UNDO_DEPTH: usize = 200;

/// The project being edited, with undo and redo.
pub struct Document {
    project: Project,
    path: Option<PathBuf>,
    /// The project as last saved (or loaded).
    saved: Project,
    undo: Vec<(Project, StudioCommand)>,
    redo: Vec<(Project, StudioCommand)>,
    /// Increases with every change (caches key on it).
    version: u64,
}

/// Versions are unique across documents: a project opened in place of
/// another never shares a version with it (a cache keyed on the version
/// would keep the other's findings or graph).
fn next_version() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl Document {
    pub fn new(project: Project, path: Option<PathBuf>) -> Self {
        Self {
            saved: project.clone(),
            project,
            path,
            undo: Vec::new(),
            redo: Vec::new(),
            version: next_version(),
        }
    }

    pub fn open(path: &Path) -> Result<Self, runtime::hfsm::ProjectError> {
        Ok(Self::new(Project::load(path)?, Some(path.to_path_buf())))
    }

    /// The project as edited.
    pub fn project(&self) -> &Project {
        &self.project
    }

    /// The file it was opened from or saved to.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Increases with every change (caches key on it).
    pub fn version(&self) -> u64 {
        self.version
    }

    /// Replace the project with recovered edits (not saved yet, so dirty).
    pub fn recover(&mut self, project: Project) {
        self.project = project;
        self.undo.clear();
        self.redo.clear();
        self.version = next_version();
    }

    pub fn dirty(&self) -> bool {
        self.project != self.saved
    }

    /// Apply an edit; on success it can be undone. What the user should
    /// know besides comes back (see [`apply_noted`]).
    pub fn apply(&mut self, cmd: StudioCommand) -> Result<Vec<String>, EditError> {
        let before = self.project.clone();
        let mut work = self.project.clone();
        // Applied to a copy: an edit refused half-way leaves nothing.
        let notes = apply_noted(&mut work, &cmd)?;
        self.project = work;
        if self.project == before {
            return Ok(notes);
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
        self.version = next_version();
        Ok(notes)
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
            self.version = next_version();
        }
    }

    pub fn redo(&mut self) {
        if let Some((after, cmd)) = self.redo.pop() {
            let now = std::mem::replace(&mut self.project, after);
            self.undo.push((now, cmd));
            self.version = next_version();
        }
    }

    /// Save to `path` (atomically) and remember it as the file.
    pub fn save_as(&mut self, path: &Path) -> std::io::Result<()> {
        self.project.save(path)?;
        // Saved under another name, the old file's autosave holds nothing
        // the new file lacks: it must not be offered back on the old one.
        if let Some(old) = self.path.as_deref().filter(|o| *o != path) {
            let _ = std::fs::remove_file(autosave_path(old));
        }
        self.path = Some(path.to_path_buf());
        self.saved = self.project.clone();
        // The autosave held edits that are now saved. The project is
        // saved either way; an autosave that cannot be deleted is offered
        // back on the next open, where the user sees it and can discard it.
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
    fn save_as_takes_the_old_file_s_autosave_away_with_it() {
        let dir = std::env::temp_dir().join(format!("tc-doc-saveas-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let old = dir.join("old.hfsm.json");
        let new = dir.join("new.hfsm.json");
        let mut d = Document::new(Project::new("t"), None);
        d.save_as(&old).unwrap();
        d.apply(StudioCommand::AddState {
            machine: "Main".into(),
            name: "B".into(),
            pos: [1.0, 2.0],
            meta: None,
        })
        .unwrap();
        d.autosave().unwrap();
        assert!(autosave_path(&old).is_file());
        d.save_as(&new).unwrap();
        assert!(
            !autosave_path(&old).exists(),
            "the old autosave would be offered back"
        );
        assert!(!autosave_path(&new).exists());
        assert!(
            Project::load(&new).unwrap().machines[0]
                .state("B")
                .is_some()
        );
        let _ = std::fs::remove_dir_all(dir);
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
