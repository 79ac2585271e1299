//! The HFSM editor driven through its UI with `egui_kittest` (no GPU): the
//! widgets are found by their labels, clicked and typed into, and the
//! document, the files written and the robot are checked.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

mod common;

use common::workspace;
use std::path::Path;
use std::time::{Duration, Instant};

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable};
use runtime::hfsm::Project;
use studio::app::{Persisted, StartOptions, StudioApp};

fn options(ws: &Path, project: &Path, robot: bool) -> StartOptions {
    StartOptions {
        project: Some(project.to_path_buf()),
        embedded_robot: robot,
        ..StartOptions::new(ws)
    }
}

fn harness(opts: StartOptions) -> Harness<'static, StudioApp> {
    Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .with_step_dt(1.0 / 60.0)
        .with_max_steps(120)
        .build_eframe(move |cc| StudioApp::with_state(&cc.egui_ctx, opts, Persisted::default()))
}

fn shortcut(h: &mut Harness<'_, StudioApp>, mods: Modifiers, key: Key) {
    h.key_press_modifiers(mods, key);
    h.run();
}

fn click(h: &mut Harness<'_, StudioApp>, label: &str) {
    h.get_by_label(label).click();
    h.run();
}

/// Replace the text of the field labelled `label` (a final newline: leave
/// the field with Enter).
fn retype(h: &mut Harness<'_, StudioApp>, label: &str, text: &str) {
    h.get_by_label(label).click();
    h.run();
    shortcut(h, Modifiers::COMMAND, Key::A);
    let (text, enter) = text.strip_suffix('\n').map_or((text, false), |t| (t, true));
    h.get_by_label(label).type_text(text);
    h.run();
    if enter {
        h.key_press(Key::Enter);
        h.run();
    }
}

fn machine(h: &Harness<'_, StudioApp>, name: &str) -> runtime::hfsm::Machine {
    h.state()
        .doc
        .project()
        .machine(name)
        .cloned()
        .unwrap_or_else(|| panic!("no machine {name}"))
}

#[test]
fn a_machine_built_through_the_ui_generates_what_studio_gen_generates() {
    let ws = workspace("build");
    let project = ws.join("projects/drill.hfsm.json");
    Project::new("drill").save(&project).unwrap();
    let mut h = harness(options(&ws, &project, false));
    h.run();

    // Main's state is renamed so that the new machine's Start is the only one.
    click(&mut h, "▶ Start");
    retype(&mut h, "Name", "Idle\n");
    assert_eq!(machine(&h, "Main").initial, "Idle");

    click(&mut h, "+ Machine");
    assert_eq!(h.state().current_machine(), Some("Machine"));
    click(&mut h, "Add state");
    click(&mut h, "▣ Machine");
    click(&mut h, "Add state");
    let m = machine(&h, "Machine");
    let names: Vec<&str> = m.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["Start", "State", "State2"]);

    click(&mut h, "▶ Start");
    click(&mut h, "Add transition");
    click(&mut h, "○ State");
    click(&mut h, "Add transition");
    let m = machine(&h, "Machine");
    let t: Vec<(&str, &str, &str)> = m
        .transitions
        .iter()
        .map(|t| (t.name.as_str(), t.from.as_str(), t.to.as_str()))
        .collect();
    assert_eq!(
        t,
        [
            ("ToState", "Start", "State"),
            ("ToState2", "State", "State2")
        ]
    );

    // The last transition is selected: break its code, see the finding.
    retype(&mut h, "Code", "return (");
    assert!(
        h.query_by_label_contains("error: transition Machine/ToState2 line 1")
            .is_some(),
        "the syntax error is listed"
    );
    assert_eq!(
        h.query_all_by_label_contains("line 1:").count(),
        2,
        "and shown under the editor"
    );
    retype(&mut h, "Code", "return chaos.lps_getLpo(BALL).rho < 600");
    assert!(h.query_by_label_contains("error:").is_none(), "fixed");

    shortcut(&mut h, Modifiers::COMMAND, Key::S);
    assert!(!h.state().doc.dirty());
    shortcut(&mut h, Modifiers::COMMAND | Modifiers::SHIFT, Key::G);
    let generated = std::fs::read_to_string(ws.join("projects/drill.lua"))
        .expect("generated next to the project");

    let reference = ws.join("reference.lua");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_studio"))
        .args([
            "gen",
            project.to_str().unwrap(),
            "-o",
            reference.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(generated, std::fs::read_to_string(&reference).unwrap());
    let saved = Project::load(&project).unwrap();
    let t = &saved.machine("Machine").unwrap().transitions[1];
    assert_eq!(t.code, "return chaos.lps_getLpo(BALL).rho < 600");
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn undo_and_redo_restore_the_document() {
    let ws = workspace("undo");
    let project = ws.join("projects/attacker.hfsm.json");
    let mut h = harness(options(&ws, &project, false));
    h.run();
    let original = h.state().doc.project().clone();
    click(&mut h, "▣ Score");
    click(&mut h, "Add state");
    retype(&mut h, "Name", "Celebrate\n");
    let edited = h.state().doc.project().clone();
    assert!(machine(&h, "Score").state("Celebrate").is_some());
    assert!(h.state().doc.dirty());

    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert!(
        machine(&h, "Score").state("State").is_some(),
        "the rename is undone first"
    );
    shortcut(&mut h, Modifiers::COMMAND, Key::Z);
    assert_eq!(*h.state().doc.project(), original);
    assert!(!h.state().doc.dirty());
    shortcut(&mut h, Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    shortcut(&mut h, Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    assert_eq!(*h.state().doc.project(), edited);
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn a_meta_state_opens_its_machine_and_the_breadcrumb_goes_back() {
    let ws = workspace("meta");
    let project = ws.join("projects/attacker.hfsm.json");
    let mut h = harness(options(&ws, &project, false));
    h.run();
    assert_eq!(h.state().path, ["Attacker"]);
    // A double click on the graph node's title. The graph is drawn in a
    // zoomed and panned layer and AccessKit gives untransformed rects, so
    // the pointer goes where the layer puts the title on screen.
    let local = h.get_by_label("⊞ Score").rect().center();
    let layer = h.state().graph_layer();
    let to_screen = h
        .ctx
        .layer_transform_to_global(layer)
        .expect("the graph layer is transformed");
    let at = to_screen * local;
    h.event(egui::Event::PointerMoved(at));
    for _ in 0..2 {
        for pressed in [true, false] {
            h.event(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: Modifiers::NONE,
            });
        }
    }
    h.run();
    assert_eq!(h.state().path, ["Attacker", "Score"]);
    assert!(
        h.query_by_label("Align").is_some(),
        "the Score machine's nodes are shown"
    );
    click(&mut h, "Attacker");
    assert_eq!(h.state().path, ["Attacker"]);
    assert!(h.query_by_label("⊞ Score").is_some());
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn an_unsaved_document_is_autosaved_and_offered_back() {
    let ws = workspace("autosave");
    let project = ws.join("projects/attacker.hfsm.json");
    {
        let mut h = harness(options(&ws, &project, false));
        h.run();
        click(&mut h, "▣ Score");
        click(&mut h, "Add state");
        // Autosave waits a second after the last change (however long the
        // machine takes to get there).
        let deadline = Instant::now() + Duration::from_secs(30);
        while !studio::app::autosave_path(&project).is_file() {
            assert!(Instant::now() < deadline, "never autosaved");
            std::thread::sleep(Duration::from_millis(100));
            h.run();
        }
        // Killed here: the harness is dropped without saving.
    }
    assert!(
        Project::load(&project)
            .unwrap()
            .machine("Score")
            .unwrap()
            .state("State")
            .is_none()
    );
    let mut h = harness(options(&ws, &project, false));
    h.run();
    click(&mut h, "Recover");
    assert!(machine(&h, "Score").state("State").is_some());
    assert!(h.state().doc.dirty(), "recovered, not saved yet");
    shortcut(&mut h, Modifiers::COMMAND, Key::S);
    assert!(
        !studio::app::autosave_path(&project).exists(),
        "saving removes the autosave"
    );
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn pushing_from_the_editor_runs_the_new_hfsm_on_the_embedded_robot() {
    let ws = workspace("push");
    let project = ws.join("projects/attacker.hfsm.json");
    let mut h = harness(options(&ws, &project, true));
    h.run();
    // A change the robot can show: the root machine gets a new name.
    click(&mut h, "▣ Attacker (root)");
    retype(&mut h, "Name", "Striker\n");
    assert_eq!(h.state().doc.project().root, "Striker");
    shortcut(&mut h, Modifiers::COMMAND, Key::S);
    shortcut(&mut h, Modifiers::COMMAND, Key::Enter);
    let deadline = Instant::now() + Duration::from_secs(30);
    let path = loop {
        h.step();
        let path = h
            .state()
            .robots
            .selected()
            .and_then(|c| c.status().telemetry().and_then(|t| t.hfsm_path.clone()));
        if let Some(p) = path.filter(|p| p.starts_with("Striker/")) {
            break p;
        }
        assert!(
            Instant::now() < deadline,
            "the robot never reported the new HFSM; messages: {:?}",
            h.state().messages
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(path.starts_with("Striker/"), "{path}");
    h.run();
    assert!(
        h.query_by_label_contains("accepted: attacker").is_some(),
        "the acceptance is shown"
    );

    // While errors remain, the push is refused with the reason.
    click(&mut h, "↪ BallAhead [1] ➡ GoToBall");
    retype(&mut h, "Code", "return (");
    shortcut(&mut h, Modifiers::COMMAND, Key::Enter);
    let last = h
        .state()
        .messages
        .last()
        .map(|m| m.text.clone())
        .unwrap_or_default();
    assert!(last.starts_with("not pushed: 1 error(s) remain"), "{last}");
    let _ = std::fs::remove_dir_all(&ws);
}

#[test]
fn the_last_project_is_remembered_by_its_absolute_path() {
    // The tests run in the studio crate's folder: a path relative to it.
    let relative = std::path::PathBuf::from("../projects/attacker.hfsm.json");
    assert!(relative.is_file());
    let ws = std::env::temp_dir().join(format!("studio-ui-abs-{}", std::process::id()));
    std::fs::create_dir_all(&ws).unwrap();
    let opts = StartOptions {
        project: Some(relative.clone()),
        embedded_robot: false,
        ..StartOptions::new(&ws)
    };
    let mut h = harness(opts);
    h.run();
    let remembered = h.state().persisted.last_project.clone().unwrap();
    assert!(remembered.is_absolute(), "{}", remembered.display());
    assert!(remembered.ends_with("projects/attacker.hfsm.json"));
    assert!(remembered.is_file());
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn a_problem_names_its_position_once() {
    let ws = workspace("problem-position");
    let project = ws.join("projects/attacker.hfsm.json");
    let text = std::fs::read_to_string(&project).unwrap();
    // A syntax error on line 2 of FaceBall's code.
    std::fs::write(
        &project,
        text.replace(
            "-- Face the ball; when it stays lost, go and look for it.\\n",
            "-- Face the ball; when it stays lost, go and look for it.\\nif then\\n",
        ),
    )
    .unwrap();
    let mut h = harness(options(&ws, &project, false));
    h.run();
    let node = h
        .query_by_label_contains("error: state Attacker/FaceBall line 2:")
        .expect("the syntax error in the Problems list");
    let label = node.accesskit_node().label().unwrap_or_default();
    assert_eq!(label.matches(" line ").count(), 1, "{label}");
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn the_behaviors_view_lists_and_opens_the_terms_file() {
    let ws = workspace("terms-file");
    let project = ws.join("projects/attacker.hfsm.json");
    let mut h = harness(options(&ws, &project, false));
    h.run();
    h.get_by_label("Behaviors").click();
    h.run();
    h.get_by_label("fuzzy_terms.lua").click();
    h.run();
    let tab = h.state().behaviors.current().unwrap();
    assert_eq!(tab.name, "fuzzy_terms");
    assert_eq!(
        tab.text,
        std::fs::read_to_string(ws.join("behaviors/fuzzy_terms.lua")).unwrap()
    );
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn opening_another_project_shows_its_problems_at_once() {
    use studio::app::Action;
    let ws = workspace("open-findings");
    let clean = ws.join("projects/attacker.hfsm.json");
    let broken = ws.join("projects/broken.hfsm.json");
    let text = std::fs::read_to_string(&clean).unwrap();
    std::fs::write(
        &broken,
        text.replace("\"initial\": \"FaceBall\"", "\"initial\": \"Nowhere\""),
    )
    .unwrap();
    let mut h = harness(options(&ws, &clean, false));
    h.run();
    assert!(h.query_by_label_contains("Problems: 0 error(s)").is_some());
    h.state_mut().queue(Action::OpenPath(broken));
    h.run();
    assert!(
        h.query_by_label_contains("Problems: 1 error(s)").is_some(),
        "the opened project's error is listed before any edit"
    );
    assert!(h.query_all_by_label_contains("Nowhere").next().is_some());
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn opening_a_project_with_the_same_root_name_leaves_no_ghost_nodes() {
    use studio::app::Action;
    let ws = workspace("open-ghosts");
    let first = ws.join("projects/attacker.hfsm.json");
    let second = ws.join("projects/other.hfsm.json");
    let text = std::fs::read_to_string(&first).unwrap();
    // The same root machine name, another state in it.
    std::fs::write(&second, text.replace("GoToBall", "ChaseBall")).unwrap();
    let mut h = harness(options(&ws, &first, false));
    h.run();
    assert!(h.query_all_by_label_contains("GoToBall").next().is_some());
    h.state_mut().queue(Action::OpenPath(second));
    h.run();
    assert!(
        h.query_all_by_label_contains("GoToBall").next().is_none(),
        "a node of the first project is still drawn"
    );
    assert!(h.query_all_by_label_contains("ChaseBall").next().is_some());
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn with_nothing_selected_the_inspector_shows_the_project() {
    let ws = workspace("summary");
    let project = ws.join("projects/attacker.hfsm.json");
    let mut h = harness(options(&ws, &project, false));
    h.run();
    h.state_mut().selection = studio::app::Selection::None;
    h.run();
    assert!(
        h.query_by_label("2 machine(s), 6 state(s), 9 transition(s); root Attacker")
            .is_some()
    );
    assert!(h.query_by_label("0 error(s), 0 warning(s)").is_some());
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn the_theme_switches_from_the_view_menu_and_is_remembered() {
    use studio::app::Theme;
    let ws = workspace("theme");
    let project = ws.join("projects/attacker.hfsm.json");
    let mut h = harness(options(&ws, &project, false));
    h.run();
    assert!(h.ctx.global_style().visuals.dark_mode);
    click(&mut h, "View");
    click(&mut h, "Light theme");
    assert_eq!(h.state().persisted.theme, Theme::Light);
    assert!(!h.ctx.global_style().visuals.dark_mode);
    // Remembered: a window started with the saved state is light at once.
    let saved = h.state().persisted.clone();
    let text = serde_json::to_string(&saved).unwrap();
    let back: studio::app::Persisted = serde_json::from_str(&text).unwrap();
    let opts = options(&ws, &project, false);
    let mut again = Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .build_eframe(move |cc| StudioApp::with_state(&cc.egui_ctx, opts, back));
    again.run();
    assert!(!again.ctx.global_style().visuals.dark_mode);
    click(&mut h, "View");
    click(&mut h, "Dark theme");
    assert!(h.ctx.global_style().visuals.dark_mode);
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn the_monitor_view_shows_the_studio_s_messages() {
    use studio::app::{Action, View};
    let ws = workspace("monitor-messages");
    let project = ws.join("projects/attacker.hfsm.json");
    let mut h = harness(options(&ws, &project, false));
    h.run();
    h.state_mut().queue(Action::View(View::Monitor));
    h.state_mut().queue(Action::CloseReplay);
    h.run();
    assert!(h.query_by_label("Messages").is_some());
    assert!(h.query_by_label("back to live telemetry").is_some());
    let _ = std::fs::remove_dir_all(ws);
}

#[test]
fn the_editor_says_when_the_robot_runs_another_project() {
    let ws = workspace("other-project");
    let project = ws.join("projects/goalie.hfsm.json");
    let mut h = harness(options(&ws, &project, true));
    // The embedded robot plays the attacker; the goalkeeper is open.
    let started = Instant::now();
    let note = "the selected robot runs attacker, not this project";
    while h.query_by_label_contains(note).is_none() {
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "never said; messages: {:?}",
            h.state().messages
        );
        h.run();
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = std::fs::remove_dir_all(&ws);
}
