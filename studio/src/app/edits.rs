//! The edits of a selection — delete, paste, group, inline, auto-layout —
//! applied to the project through `tc_hfsm::edit` (where they are pure and
//! tested), with what they did besides the obvious put in words.

use runtime::hfsm::Project;
use runtime::hfsm::edit::{self, EditReport};

use super::document::{EditError, StudioCommand};

/// Apply one of the selection commands.
pub(super) fn apply(p: &mut Project, cmd: &StudioCommand) -> Result<Vec<String>, EditError> {
    match cmd {
        StudioCommand::DeleteStates { machine, names } => delete_states(p, machine, names),
        StudioCommand::Paste {
            machine,
            fragment,
            offset,
            ..
        } => {
            let (_, report) = edit::paste(p, machine, fragment, *offset)?;
            Ok(notes(&report))
        }
        StudioCommand::Group {
            machine,
            states,
            new_machine,
            meta,
            initial,
        } => {
            let report = edit::group(p, machine, states, new_machine, meta, initial)?;
            Ok(notes(&report))
        }
        StudioCommand::Inline { machine, meta } => {
            let report = edit::inline(p, machine, meta)?;
            Ok(notes(&report))
        }
        StudioCommand::Layout { machine, moves } => {
            let m = p
                .machines
                .iter_mut()
                .find(|m| m.name == *machine)
                .ok_or_else(|| EditError::NoMachine(machine.clone()))?;
            for (state, pos) in moves {
                if let Some(s) = m.states.iter_mut().find(|s| s.name == *state) {
                    s.pos = Some(*pos);
                }
            }
            Ok(Vec::new())
        }
        StudioCommand::RenameBehavior { from, to } => {
            let sites = edit::rename_behavior(p, from, to);
            Ok(vec![format!(
                "{} setBehavior call(s) of {from} now name {to}",
                sites.len()
            )])
        }
        _ => unreachable!("document::apply sends only selection edits here"),
    }
}

fn delete_states(
    p: &mut Project,
    machine: &str,
    names: &[String],
) -> Result<Vec<String>, EditError> {
    let m = p
        .machines
        .iter_mut()
        .find(|m| m.name == machine)
        .ok_or_else(|| EditError::NoMachine(machine.to_owned()))?;
    if let Some(missing) = names.iter().find(|n| m.state(n).is_none()) {
        return Err(EditError::NoState(missing.clone()));
    }
    let gone = |s: &str| names.iter().any(|n| n == s);
    let dropped: Vec<String> = m
        .transitions
        .iter()
        .filter(|t| gone(&t.from) ^ gone(&t.to))
        .map(|t| t.name.clone())
        .collect();
    m.states.retain(|s| !gone(&s.name));
    m.transitions.retain(|t| !gone(&t.from) && !gone(&t.to));
    if gone(&m.initial)
        && let Some(first) = m.states.first()
    {
        m.initial.clone_from(&first.name);
    }
    Ok(if dropped.is_empty() {
        Vec::new()
    } else {
        vec![format!(
            "also deleted the transition(s) to or from the deleted states: {}",
            dropped.join(", ")
        )]
    })
}

/// A report in words, one line per kind.
pub fn notes(report: &EditReport) -> Vec<String> {
    let mut out = Vec::new();
    if !report.renamed.is_empty() {
        let list: Vec<String> = report
            .renamed
            .iter()
            .map(|(asked, given, what)| format!("{what} {asked} as {given}"))
            .collect();
        out.push(format!("names already taken, so: {}", list.join(", ")));
    }
    if !report.dropped.is_empty() {
        out.push(format!(
            "left out the transition(s) with one end outside the selection: {}",
            report.dropped.join(", ")
        ));
    }
    if !report.retargeted.is_empty() {
        out.push(format!(
            "these entered a grouped state other than the initial one and now enter the group at its initial state: {}",
            report.retargeted.join(", ")
        ));
    }
    out
}
