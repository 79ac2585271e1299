//! Step semantics of the generated code (projects/README.md), run on a plain Lua
//! state with a stub `chaos` table; guards read the global `T` (the step
//! number) and `F` (flags set by the test).

// The helpers take JSON literals by value to keep the tests short.
#![allow(clippy::needless_pass_by_value)]

use serde_json::json;

use crate::codegen::generate;
use crate::model::Project;
use crate::validate::{Context, Severity, validate};

const STUB: &str = r"
chaos = {}
F = F or {}
OUT = {}
function chaos.setHfsmState(p, e) OUT.path = p; OUT.entered = e end
function chaos.setHfsmTransitions(t) OUT.tested = t end
function chaos.setBehavior(b) OUT.behavior = b end
";

#[derive(Debug, Clone, PartialEq)]
struct Step {
    path: String,
    entered: bool,
    behavior: Option<String>,
    tested: Vec<(String, bool)>,
}

fn project(v: serde_json::Value) -> Project {
    Project::from_json(&v.to_string(), "test.json").unwrap()
}

fn state(name: &str, behavior: &str) -> serde_json::Value {
    json!({ "name": name, "code": format!("chaos.setBehavior(\"{behavior}\")") })
}

fn meta(name: &str, machine: &str) -> serde_json::Value {
    json!({ "name": name, "machine": machine })
}

fn tr(name: &str, from: &str, to: &str, priority: i64, code: &str) -> serde_json::Value {
    json!({ "name": name, "from": from, "to": to, "priority": priority, "code": code })
}

fn machine(
    name: &str,
    initial: &str,
    states: Vec<serde_json::Value>,
    transitions: Vec<serde_json::Value>,
) -> serde_json::Value {
    json!({ "name": name, "initial": initial, "states": states, "transitions": transitions })
}

fn doc(root: &str, machines: Vec<serde_json::Value>) -> serde_json::Value {
    json!({ "format": "hfsm-project/1", "name": "t", "root": root, "machines": machines })
}

struct Runner {
    lua: mlua::Lua,
    chunk: mlua::Function,
}

impl Runner {
    fn new(p: &Project) -> Self {
        let lua = mlua::Lua::new();
        lua.load(STUB).exec().unwrap();
        let code = generate(p, "test.json").unwrap();
        let chunk = lua.load(&code).set_name("@t.lua").into_function().unwrap();
        Self { lua, chunk }
    }

    fn reload(&mut self, p: &Project) {
        let code = generate(p, "test.json").unwrap();
        self.chunk = self
            .lua
            .load(&code)
            .set_name("@t.lua")
            .into_function()
            .unwrap();
    }

    fn step(&self, t: i64) -> Result<Step, String> {
        let g = self.lua.globals();
        g.set("T", t).unwrap();
        self.lua.load("OUT = {}").exec().unwrap();
        self.chunk.call::<()>(()).map_err(|e| e.to_string())?;
        let out: mlua::Table = g.get("OUT").unwrap();
        let tested: Vec<(String, bool)> = out
            .get::<Option<mlua::Table>>("tested")
            .unwrap()
            .map(|t| {
                t.sequence_values::<mlua::Table>()
                    .map(|r| {
                        let r = r.unwrap();
                        (
                            r.get::<String>("name").unwrap(),
                            r.get::<bool>("result").unwrap(),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        Ok(Step {
            path: out.get("path").unwrap(),
            entered: out.get::<Option<bool>>("entered").unwrap().unwrap_or(false),
            behavior: out.get("behavior").unwrap(),
            tested,
        })
    }

    fn set_flag(&self, name: &str, v: bool) {
        let f: mlua::Table = self.lua.globals().get("F").unwrap();
        f.set(name, v).unwrap();
    }
}

#[test]
fn first_step_enters_initial_states_down_to_a_plain_state() {
    let p = project(doc(
        "Root",
        vec![
            machine("Root", "A", vec![meta("A", "Sub"), state("B", "b")], vec![]),
            machine("Sub", "X", vec![state("X", "x")], vec![]),
        ],
    ));
    let r = Runner::new(&p);
    let s = r.step(1).unwrap();
    assert_eq!(s.path, "Root/A/X");
    assert!(s.entered);
    assert_eq!(s.behavior.as_deref(), Some("x"));
    let s = r.step(2).unwrap();
    assert!(!s.entered, "nothing entered on the second step");
}

#[test]
fn outer_transitions_are_tested_before_inner_ones() {
    let p = project(doc(
        "Root",
        vec![
            machine(
                "Root",
                "A",
                vec![meta("A", "Sub"), state("B", "b")],
                vec![tr("Out", "A", "B", 0, "return T >= 2")],
            ),
            machine(
                "Sub",
                "X",
                vec![state("X", "x"), state("Y", "y")],
                vec![tr("In", "X", "Y", 0, "return true")],
            ),
        ],
    ));
    let r = Runner::new(&p);
    // Step 1: Out is false, In fires.
    let s = r.step(1).unwrap();
    assert_eq!(
        s.tested,
        [("Out".to_owned(), false), ("In".to_owned(), true)]
    );
    assert_eq!(s.path, "Root/A/Y");
    // Step 2: Out fires; the inner level is not tested at all.
    let s = r.step(2).unwrap();
    assert_eq!(s.tested, [("Out".to_owned(), true)]);
    assert_eq!(s.path, "Root/B");
}

#[test]
fn priority_first_then_file_order() {
    let p = project(doc(
        "Root",
        vec![machine(
            "Root",
            "S",
            vec![
                state("S", "s"),
                state("P1", "p1"),
                state("P2", "p2"),
                state("P3", "p3"),
            ],
            vec![
                tr("Late", "S", "P1", 2, "return true"),
                tr("FirstOfTie", "S", "P2", 1, "return F.a == true"),
                tr("SecondOfTie", "S", "P3", 1, "return true"),
            ],
        )],
    ));
    let r = Runner::new(&p);
    let s = r.step(1).unwrap();
    assert_eq!(
        s.tested,
        [
            ("FirstOfTie".to_owned(), false),
            ("SecondOfTie".to_owned(), true)
        ]
    );
    assert_eq!(s.path, "Root/P3");
    let r = Runner::new(&p);
    r.set_flag("a", true);
    assert_eq!(r.step(1).unwrap().path, "Root/P2");
}

#[test]
fn at_most_one_transition_per_step() {
    let p = project(doc(
        "Root",
        vec![machine(
            "Root",
            "A",
            vec![state("A", "a"), state("B", "b"), state("C", "c")],
            vec![
                tr("AB", "A", "B", 0, "return true"),
                tr("BC", "B", "C", 0, "return true"),
            ],
        )],
    ));
    let r = Runner::new(&p);
    let paths: Vec<String> = (1..=3).map(|t| r.step(t).unwrap().path).collect();
    assert_eq!(paths, ["Root/B", "Root/C", "Root/C"]);
}

#[test]
fn every_entry_of_a_meta_state_starts_at_its_initial_state() {
    let p = project(doc(
        "Root",
        vec![
            machine(
                "Root",
                "P",
                vec![meta("P", "Sub"), state("Q", "q")],
                vec![
                    tr("Leave", "P", "Q", 0, "return F.leave == true"),
                    tr("Back", "Q", "P", 0, "return F.back == true"),
                ],
            ),
            machine(
                "Sub",
                "X",
                vec![state("X", "x"), state("Y", "y")],
                vec![tr("Go", "X", "Y", 0, "return true")],
            ),
        ],
    ));
    let r = Runner::new(&p);
    assert_eq!(r.step(1).unwrap().path, "Root/P/Y");
    r.set_flag("leave", true);
    assert_eq!(r.step(2).unwrap().path, "Root/Q");
    r.set_flag("leave", false);
    r.set_flag("back", true);
    let s = r.step(3).unwrap();
    assert_eq!(s.path, "Root/P/X", "re-entered at the initial state");
    assert!(s.entered);
}

#[test]
fn a_machine_reused_by_two_meta_states() {
    let p = project(doc(
        "Root",
        vec![
            machine(
                "Root",
                "P",
                vec![meta("P", "Sub"), meta("Q", "Sub")],
                vec![tr("PQ", "P", "Q", 0, "return T == 2")],
            ),
            machine("Sub", "X", vec![state("X", "x")], vec![]),
        ],
    ));
    let r = Runner::new(&p);
    assert_eq!(r.step(1).unwrap().path, "Root/P/X");
    let s = r.step(2).unwrap();
    assert_eq!(s.path, "Root/Q/X");
    assert!(s.entered);
}

#[test]
fn a_self_transition_re_enters() {
    let p = project(doc(
        "Root",
        vec![machine(
            "Root",
            "A",
            vec![state("A", "a")],
            vec![tr("Again", "A", "A", 0, "return T == 3")],
        )],
    ));
    let r = Runner::new(&p);
    let entered: Vec<bool> = (1..=4).map(|t| r.step(t).unwrap().entered).collect();
    assert_eq!(entered, [true, false, true, false]);
}

#[test]
fn a_reload_keeps_the_active_path_where_it_still_exists() {
    let v1 = doc(
        "Root",
        vec![
            machine("Root", "P", vec![meta("P", "Sub"), state("Q", "q")], vec![]),
            machine(
                "Sub",
                "X",
                vec![state("X", "x"), state("Y", "y")],
                vec![tr("Go", "X", "Y", 0, "return true")],
            ),
        ],
    );
    let mut r = Runner::new(&project(v1));
    assert_eq!(r.step(1).unwrap().path, "Root/P/Y");
    // v2 adds a state: Y survives.
    let v2 = doc(
        "Root",
        vec![
            machine(
                "Root",
                "P",
                vec![meta("P", "Sub"), state("Q", "q"), state("R", "r")],
                vec![],
            ),
            machine(
                "Sub",
                "X",
                vec![state("X", "x"), state("Y", "y2")],
                vec![tr("Go", "X", "Y", 0, "return true")],
            ),
        ],
    );
    r.reload(&project(v2));
    let s = r.step(2).unwrap();
    assert_eq!(s.path, "Root/P/Y");
    assert_eq!(s.behavior.as_deref(), Some("y2"), "the new code runs");
    assert!(!s.entered);
    // v3 removes Y: back to Sub's initial state.
    let v3 = doc(
        "Root",
        vec![
            machine("Root", "P", vec![meta("P", "Sub"), state("Q", "q")], vec![]),
            machine("Sub", "X", vec![state("X", "x")], vec![]),
        ],
    );
    r.reload(&project(v3));
    let s = r.step(3).unwrap();
    assert_eq!(s.path, "Root/P/X");
    assert!(s.entered);
}

#[test]
fn runtime_errors_name_the_fragment_and_its_line() {
    let p = project(doc(
        "Root",
        vec![machine(
            "Root",
            "A",
            vec![
                json!({ "name": "A", "code": "local ok = 1\nlocal t = nil\nreturn t.x" }),
                state("B", "b"),
            ],
            vec![tr("Bad", "A", "B", 0, "return T > 1 and nil + 1")],
        )],
    ));
    let r = Runner::new(&p);
    let e = r.step(1).unwrap_err();
    // The generated file's position stays in front (the robot maps it to
    // the project file), then the fragment and the line inside it.
    assert!(
        e.contains("t.lua:") && e.contains(": t: state Root/A, line 3: attempt to index"),
        "{e}"
    );
    let e = r.step(2).unwrap_err();
    assert!(
        e.contains(": t: transition Root/Bad (from Root/A), line 1: attempt to perform arithmetic"),
        "{e}"
    );
}

#[test]
fn generation_is_deterministic_and_comments_every_element() {
    let p = project(doc(
        "Root",
        vec![
            machine("Root", "A", vec![meta("A", "Sub")], vec![]),
            machine(
                "Sub",
                "X",
                vec![state("X", "x"), state("Y", "y")],
                vec![tr("XY", "X", "Y", 3, "return true")],
            ),
        ],
    ));
    let a = generate(&p, "test.json").unwrap();
    assert_eq!(a, generate(&p, "test.json").unwrap());
    for needle in [
        "-- Machine Root",
        "-- Machine Sub",
        "-- Meta-state Root/A: an instance of machine Sub",
        "-- State Sub/X",
        "-- Transition Sub/XY: X -> Y (priority 3)",
    ] {
        assert!(a.contains(needle), "missing {needle}");
    }
}

#[test]
fn a_containment_cycle_is_rejected() {
    let p = project(doc(
        "Root",
        vec![
            machine("Root", "A", vec![meta("A", "Sub")], vec![]),
            machine("Sub", "B", vec![meta("B", "Root")], vec![]),
        ],
    ));
    let f = validate(&p, &Context::default());
    let cycle = f
        .iter()
        .find(|f| f.message.contains("contains itself"))
        .expect("cycle found");
    assert_eq!(cycle.severity, Severity::Error);
    assert!(
        cycle.message.contains("Root → Sub → Root") || cycle.message.contains("Sub → Root → Sub"),
        "{}",
        cycle.message
    );
    assert!(generate(&p, "test.json").is_err());
}
