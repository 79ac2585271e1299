//! One test per finding kind listed in projects/README.md.

use std::collections::BTreeSet;

use serde_json::json;

use crate::model::Project;
use crate::validate::{Context, Finding, Severity, validate};

fn base() -> serde_json::Value {
    json!({
        "format": "hfsm-project/1", "name": "v", "root": "Root",
        "machines": [
            { "name": "Root", "initial": "A",
              "states": [
                { "name": "A", "code": "chaos.setBehavior(\"go2ball\")" },
                { "name": "B", "machine": "Sub" } ],
              "transitions": [
                { "name": "AB", "from": "A", "to": "B", "priority": 1, "code": "return chaos.lps_getLpo(BALL).rho < 600" },
                { "name": "BA", "from": "B", "to": "A", "priority": 1, "code": "return chaos.lps_getLpo(BALL).rho > 900" } ] },
            { "name": "Sub", "initial": "X",
              "states": [
                { "name": "X", "code": "chaos.setBehavior(\"dokick\")" },
                { "name": "Y", "code": "chaos.setBehavior(\"go2ball\")" } ],
              "transitions": [
                { "name": "XY", "from": "X", "to": "Y", "code": "return true" },
                { "name": "YX", "from": "Y", "to": "X", "code": "return false" } ] }
        ]
    })
}

fn findings(edit: impl FnOnce(&mut serde_json::Value)) -> Vec<Finding> {
    let mut v = base();
    edit(&mut v);
    let p = Project::from_json(&v.to_string(), "v.json").unwrap();
    let ctx = Context {
        behaviors: Some(BTreeSet::from(["go2ball".to_owned(), "dokick".to_owned()])),
    };
    validate(&p, &ctx)
}

fn only(f: &[Finding], severity: Severity, needle: &str) -> Finding {
    let hits: Vec<&Finding> = f
        .iter()
        .filter(|x| x.severity == severity && x.message.contains(needle))
        .collect();
    assert_eq!(hits.len(), 1, "expected one '{needle}' finding, got {f:#?}");
    hits[0].clone()
}

#[test]
fn the_base_project_is_clean() {
    let f = findings(|_| {});
    assert!(f.is_empty(), "{f:#?}");
}

#[test]
fn unknown_root() {
    let f = findings(|v| v["root"] = json!("Nope"));
    only(&f, Severity::Error, "root machine Nope does not exist");
}

#[test]
fn unknown_initial() {
    let f = findings(|v| v["machines"][1]["initial"] = json!("Z"));
    let e = only(&f, Severity::Error, "initial state Z");
    assert_eq!(e.location.machine.as_deref(), Some("Sub"));
}

#[test]
fn unknown_target_and_source() {
    let f = findings(|v| v["machines"][0]["transitions"][0]["to"] = json!("Gone"));
    let e = only(&f, Severity::Error, "unknown state Gone");
    assert_eq!(e.location.transition.as_deref(), Some("AB"));
    let f = findings(|v| v["machines"][0]["transitions"][0]["from"] = json!("Nowhere"));
    only(&f, Severity::Error, "leaves unknown state Nowhere");
}

#[test]
fn unknown_machine_of_a_meta_state() {
    let f = findings(|v| v["machines"][0]["states"][1]["machine"] = json!("Ghost"));
    let e = only(&f, Severity::Error, "unknown machine Ghost");
    assert_eq!(e.location.state.as_deref(), Some("B"));
}

#[test]
fn duplicate_names() {
    let f = findings(|v| v["machines"][1]["name"] = json!("Root"));
    assert!(f.iter().any(
        |x| x.severity == Severity::Error && x.message.contains("two machines are called Root")
    ));
    // Each of the states sharing a name is reported once, at its place.
    let f = findings(|v| v["machines"][1]["states"][1]["name"] = json!("X"));
    let dup: Vec<&Finding> = f
        .iter()
        .filter(|x| x.message.contains("2 states are called X"))
        .collect();
    assert_eq!(dup.len(), 2, "{f:?}");
    let at: BTreeSet<Option<usize>> = dup.iter().map(|x| x.location.index).collect();
    assert_eq!(at, BTreeSet::from([Some(0), Some(1)]));
    assert!(dup[0].message.contains("the 1st") && dup[1].message.contains("the 2nd"));
    // Transitions likewise, and neither is said to shadow the other or to
    // share its priority with itself.
    let f = findings(|v| {
        v["machines"][1]["transitions"][1] =
            json!({ "name": "XY", "from": "X", "to": "Y", "code": "return true" });
    });
    let dup: Vec<&Finding> = f
        .iter()
        .filter(|x| x.message.contains("2 transitions are called XY"))
        .collect();
    assert_eq!(dup.len(), 2, "{f:?}");
    assert!(
        !f.iter()
            .any(|x| x.message.contains("never fires") || x.message.contains("same priority")),
        "{f:?}"
    );
    // The file position follows the index: the second one's own line.
    let text = serde_json::to_string_pretty(&{
        let mut v = base();
        v["machines"][1]["states"][1]["name"] = json!("X");
        v
    })
    .unwrap();
    let p = Project::from_json(&text, "v.hfsm.json").unwrap();
    let map = crate::locate::JsonMap::new(&text);
    let f = validate(&p, &Context::default());
    let lines: BTreeSet<usize> = f
        .iter()
        .filter(|x| x.message.contains("2 states are called X"))
        .map(|x| x.file_position(&p, &map).0)
        .collect();
    assert_eq!(lines.len(), 2, "two lines: {lines:?}");
}

#[test]
fn containment_cycle() {
    let f = findings(|v| v["machines"][1]["states"][1] = json!({ "name": "Y", "machine": "Root" }));
    let e = only(&f, Severity::Error, "contains itself");
    assert!(e.message.contains('→'), "{}", e.message);
}

#[test]
fn empty_transition_code() {
    let f = findings(|v| v["machines"][0]["transitions"][0]["code"] = json!("  "));
    let e = only(&f, Severity::Error, "no code");
    assert_eq!(e.location.transition.as_deref(), Some("AB"));
}

#[test]
fn a_syntax_error_is_located_at_line_and_column_inside_a_transition() {
    let f = findings(|v| {
        v["machines"][0]["transitions"][1]["code"] =
            json!("local b = chaos.lps_getLpo(BALL)\nreturn b.rho > > 900");
    });
    let e = only(
        &f,
        Severity::Error,
        "Lua syntax error in the transition code",
    );
    assert_eq!(e.location.transition.as_deref(), Some("BA"));
    assert_eq!(
        (e.location.line, e.location.column),
        (Some(2), Some(16)),
        "{e:?}"
    );
}

#[test]
fn a_syntax_error_in_state_code() {
    let f =
        findings(|v| v["machines"][1]["states"][0]["code"] = json!("chaos.setBehavior(\"dokick\""));
    let e = only(&f, Severity::Error, "Lua syntax error in the state code");
    assert_eq!(e.location.state.as_deref(), Some("X"));
    assert_eq!(e.location.line, Some(1));
}

#[test]
fn a_behavior_that_does_not_exist() {
    let f = findings(|v| {
        v["machines"][0]["states"][0]["code"] = json!("local x = 1\nchaos.setBehavior('go2bal')");
    });
    let e = only(&f, Severity::Error, "no behavior go2bal.lua");
    assert_eq!((e.location.line, e.location.column), (Some(2), Some(19)));
    assert!(
        e.message.contains("go2ball"),
        "lists what exists: {}",
        e.message
    );
}

#[test]
fn a_state_with_both_or_neither() {
    let f = findings(|v| v["machines"][1]["states"][0]["machine"] = json!("Root"));
    assert!(f.iter().any(|x| x.message.contains("not both")));
    let f = findings(|v| v["machines"][1]["states"][0] = json!({ "name": "X" }));
    only(&f, Severity::Error, "neither code nor a machine");
}

#[test]
fn unreachable_state_warning() {
    let f = findings(|v| {
        v["machines"][1]["states"]
            .as_array_mut()
            .unwrap()
            .push(json!({ "name": "Lonely", "code": "chaos.setBehavior(\"go2ball\")" }));
    });
    let w = only(&f, Severity::Warning, "unreachable");
    assert_eq!(w.location.state.as_deref(), Some("Lonely"));
}

#[test]
fn dead_end_in_a_non_root_machine_warning() {
    let f = findings(|v| {
        v["machines"][1]["transitions"]
            .as_array_mut()
            .unwrap()
            .truncate(1);
    });
    let w = only(&f, Severity::Warning, "no transition leaves this state");
    assert_eq!(w.location.state.as_deref(), Some("Y"));
}

#[test]
fn shadowed_transition_warning() {
    let f = findings(|v| {
        v["machines"][0]["transitions"]
            .as_array_mut()
            .unwrap()
            .push(json!({ "name": "AB2", "from": "A", "to": "A", "priority": 5, "code": "return  chaos.lps_getLpo(BALL).rho < 600 " }));
    });
    let w = only(&f, Severity::Warning, "never fires");
    assert_eq!(w.location.transition.as_deref(), Some("AB2"));
    assert!(w.message.contains("AB"));
}

#[test]
fn unused_machine_warning() {
    let f = findings(|v| {
        v["machines"]
            .as_array_mut()
            .unwrap()
            .push(json!({ "name": "Spare", "initial": "S", "states": [ { "name": "S", "code": "chaos.setBehavior(\"go2ball\")" } ] }));
    });
    only(&f, Severity::Warning, "not used from the root");
}

/// A chain of `depth` machines, each holding the next in a meta-state; the
/// last holds a plain state, or (`closed`) the first machine again.
fn chain(depth: usize, closed: bool) -> Project {
    let machines: Vec<serde_json::Value> = (0..depth)
        .map(|i| {
            let inner = if i + 1 < depth {
                json!({ "name": "In", "machine": format!("M{}", i + 1) })
            } else if closed {
                json!({ "name": "In", "machine": "M0" })
            } else {
                json!({ "name": "In", "code": "chaos.setBehavior(\"stand\")" })
            };
            json!({ "name": format!("M{i}"), "initial": "In", "states": [inner],
                    "transitions": [ { "name": "Again", "from": "In", "to": "In", "code": "return false" } ] })
        })
        .collect();
    let doc =
        json!({ "format": "hfsm-project/1", "name": "deep", "root": "M0", "machines": machines });
    Project::from_json(&doc.to_string(), "deep.hfsm.json").unwrap()
}

#[test]
fn a_machine_nested_5000_deep_validates_and_generates() {
    let p = chain(5000, false);
    let f = validate(&p, &Context::default());
    assert!(f.iter().all(|x| x.severity == Severity::Warning), "{f:?}");
    let lua = crate::codegen::generate(&p, "deep.hfsm.json").unwrap();
    assert_eq!(lua.matches("-- Meta-state").count(), 4999);
}

#[test]
fn a_containment_cycle_5000_long_is_reported_once_with_its_whole_chain() {
    let p = chain(5000, true);
    let f = validate(&p, &Context::default());
    let cycles: Vec<&Finding> = f
        .iter()
        .filter(|x| x.message.contains("contains itself"))
        .collect();
    assert_eq!(cycles.len(), 1);
    assert_eq!(cycles[0].message.matches('→').count(), 5000);
    assert!(
        cycles[0]
            .message
            .starts_with("machine contains itself: M0 → M1 → ")
    );
    // Two cycles sharing a machine are two findings; a machine that holds
    // itself twice is one.
    let mut p = chain(3, true);
    let template = p.machines[1].states[0].clone();
    for name in ["Back", "Back2"] {
        p.machines[1].states.push(crate::State {
            name: name.into(),
            machine: Some("M1".into()),
            ..template.clone()
        });
    }
    let f = validate(&p, &Context::default());
    let n = f
        .iter()
        .filter(|x| x.message.contains("contains itself"))
        .count();
    assert_eq!(n, 2, "{f:?}");
}

#[test]
fn set_points_in_hfsm_code_are_a_warning_at_their_line_but_not_in_comments_or_strings() {
    let f = findings(|v| {
        v["machines"][0]["states"][0]["code"] = json!(
            "-- chaos.setVlin(100) in a comment is fine\nlocal s = 'setVrot(1)'\nchaos.setBehavior(\"go2ball\")\n  chaos.setVlin(200)"
        );
    });
    let w = only(&f, Severity::Warning, "setVlin has no effect");
    assert_eq!(
        (w.location.line, w.location.column),
        (Some(4), Some(9)),
        "{w:?}"
    );
    assert!(!f.iter().any(|x| x.message.contains("setVrot")), "{f:#?}");
    assert!(w.message.contains("call it in a behavior"));
    // In a guard too; setKick is honoured at the high level.
    let f = findings(|v| {
        v["machines"][0]["transitions"][0]["code"] =
            json!("chaos.setKick(KICK_FORWARD) chaos.setVlat(5)\nreturn true");
    });
    only(&f, Severity::Warning, "setVlat has no effect");
    assert!(!f.iter().any(|x| x.message.contains("setKick")), "{f:#?}");
}

#[test]
fn a_guard_without_return_never_fires_and_says_so() {
    let f = findings(|v| {
        v["machines"][0]["transitions"][0]["code"] = json!(
            "chaos.lps_getLpo(BALL).rho < 600 -- return is only in this comment\n--[[ return ]] local x = [[return]]"
        );
    });
    let w = only(&f, Severity::Warning, "never returns a value");
    assert!(w.message.contains("exactly true"), "{w:?}");
    // A return inside a nested block counts.
    let f = findings(|v| {
        v["machines"][0]["transitions"][0]["code"] =
            json!("if chaos.lps_getLpo(BALL).rho < 600 then\n  return true\nend");
    });
    assert!(
        !f.iter().any(|x| x.message.contains("never returns")),
        "{f:#?}"
    );
}

#[test]
fn equal_priorities_leaving_a_state_are_a_warning_that_names_the_order() {
    let f = findings(|v| {
        v["machines"][0]["transitions"]
            .as_array_mut()
            .unwrap()
            .push(json!({ "name": "AB2", "from": "A", "to": "B", "priority": 1, "code": "return false" }));
    });
    let w = only(&f, Severity::Warning, "same priority");
    assert!(w.message.contains("AB is checked first"), "{w:?}");
    assert_eq!(w.location.transition.as_deref(), Some("AB2"));
}
