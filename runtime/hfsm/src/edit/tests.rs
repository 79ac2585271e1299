use super::*;
use crate::validate::{Context, Severity, validate};

fn load(name: &str) -> Project {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../projects/{name}.hfsm.json"));
    Project::load(&path).unwrap()
}

fn errors(p: &Project) -> Vec<String> {
    validate(p, &Context::default())
        .into_iter()
        .filter(|f| f.severity == Severity::Error)
        .map(|f| format!("{}: {}", f.location.describe(), f.message))
        .collect()
}

fn names(m: &Machine) -> Vec<&str> {
    m.states.iter().map(|s| s.name.as_str()).collect()
}

fn transition<'a>(m: &'a Machine, name: &str) -> &'a Transition {
    m.transitions.iter().find(|t| t.name == name).unwrap()
}

#[test]
fn a_copy_takes_the_transitions_among_the_states_and_names_the_dropped_ones() {
    let p = load("attacker");
    let (f, report) = copy(&p, "Attacker", &["GoToBall".into(), "Score".into()]).unwrap();
    assert_eq!(f.states.len(), 2);
    let ts: Vec<&str> = f.transitions.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(ts, ["BallClose", "BallFar"]);
    assert_eq!(
        report.dropped,
        ["BallAhead", "BallLost", "BallLostWhileScoring"]
    );
    // The meta-state's machine comes along.
    assert_eq!(f.machines.len(), 1);
    assert_eq!(f.machines[0].name, "Score");
    // Through the clipboard's text and back.
    let back = Fragment::from_text(&f.to_text()).unwrap();
    assert_eq!(back, f);
    assert!(Fragment::from_text("{\"format\": \"hfsm-project/1\"}").is_err());
    assert!(Fragment::from_text("hello").is_err());
    let mut wrong = f.clone();
    wrong.format = "x".into();
    assert!(
        Fragment::from_text(&wrong.to_text())
            .unwrap_err()
            .to_string()
            .contains("\"x\"")
    );
    assert_eq!(copy(&p, "Attacker", &[]).unwrap_err(), EditError::Empty);
    assert!(copy(&p, "Attacker", &["Nope".into()]).is_err());
}

#[test]
fn a_paste_into_the_same_machine_suffixes_names_and_keeps_references() {
    let mut p = load("attacker");
    let (f, _) = copy(&p, "Attacker", &["GoToBall".into(), "Score".into()]).unwrap();
    let (pasted, report) = paste(&mut p, "Attacker", &f, [0.0, 300.0]).unwrap();
    assert_eq!(pasted, ["GoToBall_2", "Score_2"]);
    assert!(
        report
            .renamed
            .contains(&("GoToBall".into(), "GoToBall_2".into(), "state".into()))
    );
    let m = p.machine("Attacker").unwrap();
    let t = transition(m, "BallClose_2");
    assert_eq!((t.from.as_str(), t.to.as_str()), ("GoToBall_2", "Score_2"));
    // The machine Score is the same: used as it is, not copied.
    assert_eq!(p.machines.len(), 2);
    assert_eq!(
        m.state("Score_2").unwrap().machine.as_deref(),
        Some("Score")
    );
    let [x, y] = m.state("GoToBall_2").unwrap().pos.unwrap();
    let [x0, y0] = m.state("GoToBall").unwrap().pos.unwrap();
    assert_eq!((x, y), (x0, y0 + 300.0));
    assert!(errors(&p).is_empty(), "{:?}", errors(&p));
}

#[test]
fn a_paste_into_another_project_brings_the_machines_it_needs() {
    let attacker = load("attacker");
    let (f, _) = copy(&attacker, "Attacker", &["Score".into()]).unwrap();
    let mut goalie = load("goalie");
    let root = goalie.root.clone();
    paste(&mut goalie, &root, &f, [0.0, 0.0]).unwrap();
    assert!(goalie.machine("Score").is_some());
    // Again: the machine is there with the same content now.
    let (pasted, _) = paste(&mut goalie, &root, &f, [0.0, 0.0]).unwrap();
    assert_eq!(pasted, ["Score_2"]);
    assert_eq!(
        goalie
            .machines
            .iter()
            .filter(|m| m.name.starts_with("Score"))
            .count(),
        1
    );
    // A different machine of that name is pasted under another one.
    let mut other = load("goalie");
    other.machines.push(Machine {
        name: "Score".into(),
        initial: "Z".into(),
        states: vec![State {
            name: "Z".into(),
            code: Some("chaos.setBehavior(\"stand\")".into()),
            machine: None,
            pos: None,
            extra: Map::new(),
        }],
        transitions: vec![],
        extra: Map::new(),
    });
    let (_, report) = paste(&mut other, &root, &f, [0.0, 0.0]).unwrap();
    assert!(
        report
            .renamed
            .contains(&("Score".into(), "Score_2".into(), "machine".into()))
    );
    let pasted = other.machine(&root).unwrap().state("Score").unwrap();
    assert_eq!(pasted.machine.as_deref(), Some("Score_2"));
    assert!(errors(&other).is_empty(), "{:?}", errors(&other));
}

#[test]
fn grouping_rewires_entering_and_leaving_transitions_and_inlining_undoes_it() {
    let mut p = load("attacker");
    let report = group(
        &mut p,
        "Attacker",
        &["GoToBall".into(), "Score".into()],
        "Chase",
        "Chase",
        "GoToBall",
    )
    .unwrap();
    assert!(report.retargeted.is_empty());
    let parent = p.machine("Attacker").unwrap();
    assert_eq!(names(parent), ["FaceBall", "Chase"]);
    let t = transition(parent, "BallAhead");
    assert_eq!((t.from.as_str(), t.to.as_str()), ("FaceBall", "Chase"));
    for name in ["BallLost", "BallLostWhileScoring"] {
        let t = transition(parent, name);
        assert_eq!(
            (t.from.as_str(), t.to.as_str()),
            ("Chase", "FaceBall"),
            "{name}"
        );
    }
    let chase = p.machine("Chase").unwrap();
    assert_eq!(chase.initial, "GoToBall");
    assert_eq!(names(chase), ["GoToBall", "Score"]);
    let inner: Vec<&str> = chase.transitions.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(inner, ["BallClose", "BallFar"]);
    assert!(errors(&p).is_empty(), "{:?}", errors(&p));
    // Inline it again: the states are back, entering goes to the initial
    // one, leaving leaves from each (checked before the inner ones).
    inline(&mut p, "Attacker", "Chase").unwrap();
    assert!(p.machine("Chase").is_none());
    let parent = p.machine("Attacker").unwrap();
    assert_eq!(names(parent), ["FaceBall", "GoToBall", "Score"]);
    assert_eq!(transition(parent, "BallAhead").to, "GoToBall");
    let lost = transition(parent, "BallLost_Score");
    assert_eq!(
        (lost.from.as_str(), lost.to.as_str()),
        ("Score", "FaceBall")
    );
    let leaving = transition(parent, "BallLostWhileScoring_GoToBall").priority;
    assert!(transition(parent, "BallClose").priority > leaving);
    assert!(errors(&p).is_empty(), "{:?}", errors(&p));
}

#[test]
fn a_group_entered_elsewhere_than_its_initial_state_says_so_and_bad_groups_are_refused() {
    let mut p = load("attacker");
    let report = group(
        &mut p,
        "Attacker",
        &["GoToBall".into()],
        "G",
        "G",
        "GoToBall",
    )
    .unwrap();
    assert!(report.retargeted.is_empty());
    let mut p = load("attacker");
    let report = group(
        &mut p,
        "Attacker",
        &["GoToBall".into(), "Score".into()],
        "G",
        "G",
        "Score",
    )
    .unwrap();
    assert_eq!(report.retargeted, ["BallAhead"]);
    let mut p = load("attacker");
    let e = group(
        &mut p,
        "Attacker",
        &["GoToBall".into()],
        "G",
        "G",
        "FaceBall",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("not among the grouped states"),
        "{e}"
    );
    let e = group(
        &mut p,
        "Attacker",
        &["GoToBall".into()],
        "Score",
        "G",
        "GoToBall",
    )
    .unwrap_err();
    assert!(e.to_string().contains("already called Score"), "{e}");
    let e = group(
        &mut p,
        "Attacker",
        &["GoToBall".into()],
        "G",
        "FaceBall",
        "GoToBall",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("already has a state FaceBall"),
        "{e}"
    );
    // A machine used by two meta-states stays.
    let mut p = load("attacker");
    let (f, _) = copy(&p, "Attacker", &["Score".into()]).unwrap();
    paste(&mut p, "Attacker", &f, [0.0, 0.0]).unwrap();
    let e = inline(&mut p, "Attacker", "Score").unwrap_err();
    assert!(e.to_string().contains("used by 2 meta-states"), "{e}");
    assert!(inline(&mut p, "Attacker", "FaceBall").is_err());
}
