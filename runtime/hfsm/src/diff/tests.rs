use super::*;

fn attacker() -> Project {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../projects/attacker.hfsm.json");
    Project::load(&path).unwrap()
}

fn kinds(changes: &[Change]) -> Vec<String> {
    changes
        .iter()
        .map(|c| match &c.was {
            Some(w) => format!("{} {} {w}->{}", c.item, c.kind, c.name),
            None => format!("{} {} {}", c.item, c.kind, c.name),
        })
        .collect()
}

#[test]
fn equal_projects_have_no_differences_and_moved_nodes_count_only_when_asked() {
    let a = attacker();
    assert!(diff(&a, &a, DiffOptions::default()).is_empty());
    let mut b = a.clone();
    b.machines[0].states[0].pos = Some([999.0, 1.0]);
    assert!(diff(&a, &b, DiffOptions::default()).is_empty());
    let d = diff(&a, &b, DiffOptions { positions: true });
    assert_eq!(
        kinds(&d),
        ["state changed Attacker/FaceBall".replace("Attacker/", "")]
    );
    assert_eq!(d[0].fields[0].field, "pos");
}

#[test]
fn a_renamed_state_is_one_rename_and_its_transitions_follow_it() {
    let a = attacker();
    let mut b = a.clone();
    let m = &mut b.machines[0];
    m.states[1].name = "ChaseBall".into();
    for t in &mut m.transitions {
        if t.from == "GoToBall" {
            t.from = "ChaseBall".into();
        }
        if t.to == "GoToBall" {
            t.to = "ChaseBall".into();
        }
    }
    let d = diff(&a, &b, DiffOptions::default());
    assert_eq!(kinds(&d), ["state renamed GoToBall->ChaseBall"], "{d:?}");
    assert_eq!(d[0].machine.as_deref(), Some("Attacker"));
}

#[test]
fn changed_code_is_a_line_diff_with_the_behavior_it_now_selects() {
    let a = attacker();
    let mut b = a.clone();
    let code = b.machines[0].states[0].code.clone().unwrap();
    b.machines[0].states[0].code = Some(code.replace("\"searchball\"", "\"lookball\""));
    b.machines[0].transitions[0].priority = 3;
    b.machines[0].transitions[1].to = "FaceBall".into();
    let d = diff(&a, &b, DiffOptions::default());
    assert_eq!(
        kinds(&d),
        [
            "state changed FaceBall",
            "transition changed BallAhead",
            "transition changed BallClose"
        ]
    );
    let code = &d[0].fields[0];
    assert_eq!(code.field, "code");
    assert!(
        code.diff
            .contains(&"-  chaos.setBehavior(\"searchball\")".to_owned()),
        "{code:?}"
    );
    assert!(
        code.diff
            .contains(&"+  chaos.setBehavior(\"lookball\")".to_owned())
    );
    assert!(code.diff.iter().filter(|l| l.starts_with(' ')).count() >= 3);
    let beh = &d[0].fields[1];
    assert_eq!(beh.field, "behavior");
    assert_eq!(beh.old.as_deref(), Some("faceball, searchball"));
    assert_eq!(beh.new.as_deref(), Some("faceball, lookball"));
    assert_eq!(d[1].fields[0].field, "priority");
    assert_eq!(d[1].fields[0].new.as_deref(), Some("3"));
    assert_eq!(d[2].fields[0].field, "target");
    let text = render(&d);
    assert!(
        text.contains("transition Attacker/BallAhead changed\n  priority: 1 -> 3"),
        "{text}"
    );
}

#[test]
fn added_removed_and_renamed_machines_and_transitions() {
    let a = attacker();
    let mut b = a.clone();
    // Score becomes Scoring (the meta-state follows), a transition goes,
    // another comes.
    b.machines[1].name = "Scoring".into();
    b.machines[0].states[2].machine = Some("Scoring".into());
    let gone = b.machines[0].transitions.remove(4);
    let mut new = gone.clone();
    new.name = "BallVeryFar".into();
    new.code = "return chaos.lps_getLpo(BALL).rho > 1500".into();
    b.machines[0].transitions.push(new);
    let d = diff(&a, &b, DiffOptions::default());
    assert_eq!(
        kinds(&d),
        // Machine by machine, in B's order.
        [
            "transition removed BallFar",
            "transition added BallVeryFar",
            "machine renamed Score->Scoring"
        ],
        "{d:?}"
    );
}

#[test]
fn the_line_diff_is_a_longest_common_subsequence() {
    assert_eq!(line_diff("a\nb\nc", "a\nc\nd"), [" a", "-b", " c", "+d"]);
    assert_eq!(line_diff("", "x"), ["+x"]);
    assert!(line_diff("same", "same").iter().all(|l| l.starts_with(' ')));
    assert_eq!(
        behaviors_of("chaos.setBehavior( 'a' ) setBehavior(\"b\")"),
        ["a", "b"]
    );
}
