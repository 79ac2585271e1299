//! The HFSM on the robot: run as the high-level step through the real
//! control cycle.

use serde_json::json;

use crate::lua::ScriptErrorKind;
use crate::testutil::{Rig, RigOptions};

fn project(states: &serde_json::Value, transitions: &serde_json::Value) -> String {
    json!({
        "format": "hfsm-project/1", "name": "t", "root": "Root",
        "machines": [ { "name": "Root", "initial": "A", "states": states, "transitions": transitions } ]
    })
    .to_string()
}

/// A robot running project `p` (as `t.hfsm.json`) over a behavior `low`.
fn hfsm_rig(p: &str) -> Rig {
    Rig::new(RigOptions {
        files: &[("low.lua", "chaos.setVlin(100)")],
        behavior: "",
        hfsm: Some(("t.hfsm.json", p)),
        ..RigOptions::default()
    })
}

const LOG_INFO: &str = "local i = chaos.getBehaviorInfo()\nchaos.log('state', i.isNew, i.timer)\n";

#[test]
fn entering_a_state_restarts_behavior_info_for_the_state_and_its_behavior() {
    let p = project(
        &json!([
            { "name": "A", "code": format!("{LOG_INFO}chaos.setBehavior(\"low\")") },
            { "name": "B", "code": format!("{LOG_INFO}chaos.setBehavior(\"low\")") } ]),
        &json!([
            { "name": "AB", "from": "A", "to": "B", "code": "return chaos.getBehaviorInfo().timer >= 300" },
            { "name": "BA", "from": "B", "to": "A", "code": "return chaos.getBehaviorInfo().timer >= 200" } ]),
    );
    let low = "local i = chaos.getBehaviorInfo()\nchaos.log('low', i.isNew, i.timer)";
    let mut r = Rig::new(RigOptions {
        files: &[("low.lua", low)],
        behavior: "",
        hfsm: Some(("t.hfsm.json", &p)),
        ..RigOptions::default()
    });
    let recs = r.cycles(8);
    let logs: Vec<String> = recs
        .iter()
        .map(|c| {
            format!(
                "{} {}",
                c.hfsm_path.as_deref().unwrap_or("-"),
                c.log.join(" | ")
            )
        })
        .collect();
    assert!(
        recs.iter().all(|c| c.errors.is_empty()),
        "{:?}",
        recs[0].errors
    );
    assert_eq!(
        logs,
        [
            "Root/A state\t1\t0 | low\t1\t0",
            "Root/A state\t0\t100 | low\t0\t100",
            "Root/A state\t0\t200 | low\t0\t200",
            "Root/B state\t1\t0 | low\t1\t0",
            "Root/B state\t0\t100 | low\t0\t100",
            "Root/A state\t1\t0 | low\t1\t0",
            "Root/A state\t0\t100 | low\t0\t100",
            "Root/A state\t0\t200 | low\t0\t200",
        ]
    );
    // The guard explainer: what was tested, in order, with the result.
    let t = &recs[3].hfsm_transitions;
    assert_eq!((t.len(), t[0].name.as_str(), t[0].result), (1, "AB", true));
    assert!(!recs[1].hfsm_transitions[0].result);
}

#[test]
fn an_error_in_generated_code_names_project_fragment_and_line() {
    let p = project(
        &json!([ { "name": "A", "code": "chaos.setBehavior(\"low\")\nlocal x = nil\nreturn x.y" } ]),
        &json!([]),
    );
    let mut r = hfsm_rig(&p);
    let rec = r.cycle();
    let e = &rec.errors[0];
    assert_eq!(e.kind, ScriptErrorKind::Runtime);
    assert!(
        e.message
            .starts_with("t: state Root/A, line 3: attempt to index"),
        "{}",
        e.message
    );
    assert_eq!(
        rec.applied.vlin, 0.0,
        "a failed HFSM step stops the robot for the cycle"
    );
}

#[test]
fn replacing_the_project_while_running_keeps_the_active_path() {
    let v1 = project(
        &json!([
            { "name": "A", "code": "chaos.setBehavior(\"low\")" },
            { "name": "B", "code": "chaos.setBehavior(\"low\")" } ]),
        &json!([ { "name": "AB", "from": "A", "to": "B", "code": "return true" } ]),
    );
    let mut r = Rig::new(RigOptions {
        files: &[
            ("low.lua", "chaos.setVlin(100)"),
            ("other.lua", "chaos.setVlin(250)"),
        ],
        behavior: "",
        hfsm: Some(("t.hfsm.json", &v1)),
        watch: true,
        ..RigOptions::default()
    });
    assert_eq!(r.cycle().hfsm_path.as_deref(), Some("Root/B"));
    // v2: a new state, B runs another behavior, no transition leaves B any more.
    let v2 = project(
        &json!([
            { "name": "A", "code": "chaos.setBehavior(\"low\")" },
            { "name": "B", "code": "chaos.setBehavior(\"other\")" },
            { "name": "C", "code": "chaos.setBehavior(\"low\")" } ]),
        &json!([ { "name": "AB", "from": "A", "to": "B", "code": "return true" } ]),
    );
    r.dir.write("t.hfsm.json", &v2);
    let start = std::time::Instant::now();
    loop {
        let rec = r.cycle();
        assert_eq!(
            rec.hfsm_path.as_deref(),
            Some("Root/B"),
            "the active path survives the reload"
        );
        if rec.setpoints.vlin == 250.0 {
            break;
        }
        assert!(start.elapsed().as_secs() < 60, "the new project never ran");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // A broken project is rejected; the running one stays.
    r.dir.write(
        "t.hfsm.json",
        &v2.replace("\"initial\":\"A\"", "\"initial\":\"Nope\""),
    );
    let start = std::time::Instant::now();
    loop {
        let rec = r.cycle();
        assert_eq!(rec.setpoints.vlin, 250.0);
        if rec
            .script_events
            .iter()
            .any(|e| matches!(e, crate::lua::ScriptEvent::Rejected { .. }))
        {
            break;
        }
        assert!(start.elapsed().as_secs() < 60, "no rejection");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// The file (line, column) where `needle` starts in `text`.
fn find(text: &str, needle: &str) -> (u32, u32) {
    let at = text.find(needle).expect("in the file");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.chars().rev().take_while(|&c| c != '\n').count() + 1;
    (line as u32, col as u32)
}

#[test]
fn runtime_errors_point_into_the_project_file_with_the_state_path() {
    // A nested machine, written over several lines, with indented code.
    let doc = json!({
        "format": "hfsm-project/1", "name": "t", "root": "Root",
        "machines": [
            { "name": "Root", "initial": "P", "states": [ { "name": "P", "machine": "Sub" } ], "transitions": [] },
            { "name": "Sub", "initial": "X",
              "states": [
                { "name": "X", "code": "chaos.setBehavior(\"low\")\nif true then\n    local t = nil\n    return t.field\nend" },
                { "name": "Y", "code": "chaos.setBehavior(\"low\")" } ],
              "transitions": [
                { "name": "Never", "from": "Y", "to": "X", "code": "return false" },
                { "name": "XY", "from": "X", "to": "Y", "priority": 1, "code": "return chaos.getBehaviorInfo().timer >= 200 and\n  (nil) .. 1" } ] }
        ]
    });
    let p = serde_json::to_string_pretty(&doc).unwrap();
    let mut r = hfsm_rig(&p);
    let rec = r.cycle();
    let e = &rec.errors[0];
    assert_eq!(e.kind, ScriptErrorKind::Runtime);
    // Line 4 of X's code, at its first character after the indentation.
    let want = find(&p, "return t.field");
    assert_eq!((e.line, e.column), (Some(want.0), Some(want.1)), "{e}");
    assert!(
        e.file
            .as_deref()
            .is_some_and(|f| f.ends_with("t.hfsm.json")),
        "{e}"
    );
    assert!(
        e.message
            .starts_with("t: state Sub/X (at Root/P/X), line 4: attempt to index"),
        "{}",
        e.message
    );
    assert!(
        e.to_string()
            .contains(&format!("t.hfsm.json:{}:{}: t: state", want.0, want.1)),
        "{e}"
    );
    // The guard fails on its second line once the timer reaches 200 ms.
    let mut recs = r.cycles(3);
    let e = recs.pop().unwrap().errors.remove(0);
    let want = find(&p, "(nil) .. 1");
    assert_eq!((e.line, e.column), (Some(want.0), Some(want.1)), "{e}");
    assert!(
        e.message
            .starts_with("t: transition Sub/XY (from Root/P/X), line 2: attempt to concatenate"),
        "{}",
        e.message
    );
    // A pushed version (generated off the control loop, as the link does)
    // is mapped as well: the error moves with the code.
    let pushed = p.replace(
        "return chaos.getBehaviorInfo().timer >= 200 and",
        "local pad = 1\\nreturn chaos.getBehaviorInfo().timer >= 200 and",
    );
    assert_ne!(pushed, p);
    let script = crate::lua::scripts::generate_project("t", "t.hfsm.json", &pushed).unwrap();
    let project = crate::lua::scripts::PushedProject {
        json: pushed.clone(),
        map: script.map.unwrap(),
    };
    r.ctl.replace_project("t", &script.lua, &project).unwrap();
    // The guard still fails, now on its third line, further right.
    let e = r.cycle().errors.remove(0);
    let want = find(&pushed, "(nil) .. 1");
    assert_ne!(want, find(&p, "(nil) .. 1"));
    assert_eq!((e.line, e.column), (Some(want.0), Some(want.1)), "{e}");
    assert!(e.message.contains("line 3:"), "{e}");
}
