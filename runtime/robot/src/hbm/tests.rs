//! The HBM through the real control cycle: Mamdani rules written in Lua,
//! context-dependent blending, needs and kicks with activation scaling,
//! recursion, introspection, crisp comparison mode, terms hot reload.

use crate::body::Kick;
use crate::hbm::BlendMode;
use crate::hbm::terms::{ControlVar, DEFAULT_TERMS_SOURCE};
use crate::lua::ScriptErrorKind;
use crate::objects::ObjectId;
use crate::testutil::{Rig, RigOptions};

fn rig(files: &[(&str, &str)], top: &str) -> Rig {
    Rig::new(RigOptions {
        files,
        behavior: top,
        ..RigOptions::default()
    })
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn mamdani_rules_written_in_lua_give_the_engines_centroid() {
    let script = r#"
fuzzy.rule(0.3, TURN, "left")
fuzzy.rule(0.8, TURN, "left_slow")
fuzzy.rule(0.5, TURN, "left")   -- same term: max of the two
fuzzy.rule(0.0, TURN, "right")  -- does not fire
fuzzy.rule(1.0, GO, "slow")
"#;
    let mut r = rig(&[("b.lua", script)], "b");
    let rec = r.cycle();
    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
    let lua = mlua::Lua::new();
    let terms = crate::lua::terms_table::term_set(
        &lua.load(DEFAULT_TERMS_SOURCE)
            .eval::<mlua::Table>()
            .unwrap(),
    )
    .unwrap();
    let turn = terms.var(ControlVar::Turn);
    let mut act = vec![0.0; turn.terms.len()];
    act[turn.find("left").unwrap()] = 0.5;
    act[turn.find("left_slow").unwrap()] = 0.8;
    let want = turn.defuzzify(&act).unwrap();
    assert!(
        close(rec.setpoints.vrot, want),
        "{} vs {want}",
        rec.setpoints.vrot
    );
    assert!(
        close(rec.setpoints.vlin, 100.0),
        "slow is symmetric around 100: {}",
        rec.setpoints.vlin
    );
    assert_eq!(rec.setpoints.vlat, 0.0, "no STRAFE rule fired: not set");
    let tree = rec.hbm.unwrap();
    assert_eq!(tree.rules.len(), 5);
    assert_eq!(tree.rules[1].term, "left_slow");
    assert_eq!(tree.rules[1].truth, 0.8);
    assert_eq!(tree.own.strafe, None);
}

#[test]
fn blending_is_the_weighted_mean_per_variable() {
    let files = [
        (
            "top.lua",
            "fuzzy.use(0.8, \"a\")\nfuzzy.use(0.2, \"b\")\nchaos.setVlat(50)",
        ),
        (
            "a.lua",
            "chaos.setVlin(100)\nchaos.setVrot(10)\nchaos.setVlat(150)",
        ),
        ("b.lua", "chaos.setVlin(300)"),
    ];
    let mut r = rig(&files, "top");
    let rec = r.cycle();
    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
    // GO: (0.8·100 + 0.2·300) / (0.8 + 0.2)
    assert!(close(rec.setpoints.vlin, 140.0), "{}", rec.setpoints.vlin);
    // TURN: only a sets it.
    assert!(close(rec.setpoints.vrot, 10.0), "{}", rec.setpoints.vrot);
    // STRAFE: own (weight 1) and a: (50 + 0.8·150) / 1.8
    assert!(
        close(rec.setpoints.vlat, (50.0 + 0.8 * 150.0) / 1.8),
        "{}",
        rec.setpoints.vlat
    );
    let tree = rec.hbm.unwrap();
    assert_eq!(tree.children.len(), 2);
    assert_eq!(
        (
            tree.children[0].behavior.as_str(),
            tree.children[0].activation
        ),
        ("a", 0.8)
    );
    assert_eq!(tree.children[1].output.turn, None);
}

#[test]
fn hierarchies_of_any_depth_blend_upwards() {
    let files = [
        ("l1.lua", "fuzzy.use(0.5, \"l2\")\nchaos.setVlin(0)"),
        ("l2.lua", "fuzzy.use(1.0, \"l3\")"),
        ("l3.lua", "fuzzy.use(0.25, \"l4\")\nchaos.setVlin(200)"),
        ("l4.lua", "chaos.setVlin(100)"),
    ];
    let mut r = rig(&files, "l1");
    let rec = r.cycle();
    // l3 = (200 + 0.25·100) / 1.25 = 180; l2 = 180; l1 = (0 + 0.5·180) / 1.5 = 60.
    assert!(close(rec.setpoints.vlin, 60.0), "{}", rec.setpoints.vlin);
    let depth = rec.hbm.unwrap().walk().len();
    assert_eq!(depth, 4);
}

#[test]
fn needs_are_scaled_by_the_chain_and_combined_by_max() {
    let files = [
        (
            "top.lua",
            "fuzzy.use(0.4, \"c\")\nfuzzy.use(0.7, \"s\")\nfuzzy.need(0.3, NET1)",
        ),
        ("c.lua", "fuzzy.need(0.9, BALL)\nfuzzy.use(0.9, \"g\")"),
        ("s.lua", "fuzzy.need(0.5, NET1)\nchaos.setNeeded(LM2, 1.0)"),
        ("g.lua", "fuzzy.need(1.0, LM1)"),
    ];
    let mut r = rig(&files, "top");
    let rec = r.cycle();
    let need = |o: ObjectId| rec.lps[o.index()].need;
    assert!(close(need(ObjectId::Ball), 0.4), "min(0.4, 0.9)");
    assert!(close(need(ObjectId::Net1), 0.5), "max(0.3, min(0.7, 0.5))");
    assert!(
        close(need(ObjectId::Lm1), 0.4),
        "min(0.4, 0.9, 1.0) along the chain"
    );
    assert!(close(need(ObjectId::Lm2), 0.7), "setNeeded is scaled too");
    let tree = rec.hbm.unwrap();
    assert_eq!(
        tree.children[0].needs[0].truth, 0.9,
        "the trace keeps the rule's own truth"
    );
}

#[test]
fn a_behavior_that_uses_itself_is_an_error_with_the_chain() {
    let files = [
        ("a.lua", "chaos.setVlin(100)\nfuzzy.use(1, \"b\")"),
        ("b.lua", "fuzzy.use(0.5, \"c\")"),
        ("c.lua", "\n\nfuzzy.use(0.5, \"a\")"),
        ("self.lua", "fuzzy.use(1, \"self\")"),
    ];
    let mut r = rig(&files, "a");
    let rec = r.cycle();
    let e = &rec.errors[0];
    assert_eq!(e.kind, ScriptErrorKind::Recursion);
    assert!(e.message.contains("a → b → c → a"), "{}", e.message);
    assert_eq!(e.behavior, "c");
    assert_eq!(e.line, Some(3));
    assert_eq!(rec.applied.vlin, 0.0, "the robot stops for that cycle");
    r.ctl.set_behavior("self");
    let e = &r.cycle().errors[0];
    assert!(e.message.contains("self → self"), "{}", e.message);
}

#[test]
fn the_most_applicable_kick_above_one_half_is_requested() {
    let cases: [(&str, Option<Kick>); 5] = [
        ("fuzzy.kick(0.4, KICK_FORWARD)", None),
        ("fuzzy.kick(0.5, KICK_FORWARD)", None),
        (
            "fuzzy.kick(0.6, KICK_HEAD)\nfuzzy.kick(0.7, KICK_ARMS)",
            Some(Kick::Arms),
        ),
        ("fuzzy.use(0.55, \"k\")", Some(Kick::Left)),
        ("fuzzy.use(0.45, \"k\")", None),
    ];
    for (code, want) in cases {
        let mut r = rig(
            &[("b.lua", code), ("k.lua", "fuzzy.kick(0.9, KICK_LEFT)")],
            "b",
        );
        let rec = r.cycle();
        assert!(rec.errors.is_empty(), "{code}: {:?}", rec.errors);
        assert_eq!(rec.setpoints.kick, want, "{code}");
    }
}

#[test]
fn inactive_sub_behaviors_appear_in_the_tree_without_running() {
    let files = [
        ("top.lua", "fuzzy.use(0, \"idle\")\nfuzzy.use(1, \"busy\")"),
        ("idle.lua", "chaos.log('idle ran')"),
        ("busy.lua", "chaos.log('busy ran')"),
    ];
    let mut r = rig(&files, "top");
    let rec = r.cycle();
    assert_eq!(rec.log, vec!["busy ran".to_owned()]);
    let tree = rec.hbm.unwrap();
    assert!(!tree.children[0].ran && tree.children[0].activation == 0.0);
    assert!(tree.children[1].ran);
}

#[test]
fn crisp_mode_rounds_the_meta_rules() {
    let files = [
        ("top.lua", "fuzzy.use(0.7, \"a\")\nfuzzy.use(0.4, \"b\")"),
        ("a.lua", "chaos.setVrot(30)"),
        ("b.lua", "chaos.setVrot(-90)"),
    ];
    let run = |blend| {
        let mut r = Rig::new(RigOptions {
            files: &files,
            behavior: "top",
            config: crate::cycle::ControllerConfig {
                hbm: crate::hbm::HbmConfig { blend },
                ..crate::cycle::ControllerConfig::default()
            },
            ..RigOptions::default()
        });
        r.cycle().setpoints.vrot
    };
    assert!(close(run(BlendMode::Cdb), (0.7 * 30.0 - 0.4 * 90.0) / 1.1));
    assert!(close(run(BlendMode::Crisp), 30.0));
}

#[test]
fn a_sub_behavior_is_new_when_it_becomes_active() {
    let files = [
        (
            "top.lua",
            "local t = chaos.getBehaviorInfo().timer\nfuzzy.use((t >= 200 and t < 400) and 1 or 0, \"sub\")",
        ),
        (
            "sub.lua",
            "local i = chaos.getBehaviorInfo()\nchaos.log(i.isNew, i.timer)",
        ),
    ];
    let mut r = rig(&files, "top");
    let logs: Vec<String> = r.cycles(6).into_iter().map(|c| c.log.join(",")).collect();
    assert_eq!(logs, ["", "", "1\t0", "0\t100", "", ""]);
}

#[test]
fn unknown_terms_and_variables_are_errors_listing_what_exists() {
    let mut r = rig(&[("b.lua", "fuzzy.rule(1, TURN, \"sideways\")")], "b");
    let e = &r.cycle().errors[0];
    assert!(
        e.message.contains("no term \"sideways\"") && e.message.contains("left_slow"),
        "{}",
        e.message
    );
    assert_eq!(e.line, Some(1));
    let mut r = rig(&[("b.lua", "fuzzy.rule(1, 9, \"left\")")], "b");
    assert!(r.cycle().errors[0].message.contains("GO, STRAFE or TURN"));
    let mut r = rig(&[("b.lua", "fuzzy.rule('yes', GO, 'fast')")], "b");
    assert!(
        r.cycle().errors[0]
            .message
            .contains("truth must be a number")
    );
}

/// Every recording function refuses bad arguments with a message naming
/// the function and what it wants, at the script's line, and a `pcall`
/// that catches one leaves the library working for the rest of the run.
#[test]
fn the_recording_functions_name_the_bad_argument_at_the_scripts_line() {
    let long = "x".repeat(65);
    let cases = [
        (
            "fuzzy.rule(1, 9, 'left')".to_owned(),
            "fuzzy.rule: unknown control variable 9 (use GO, STRAFE or TURN)",
        ),
        (
            "fuzzy.rule(1, 'GO', 'left')".to_owned(),
            "fuzzy.rule: unknown control variable (a string) (use GO, STRAFE or TURN)",
        ),
        (
            "fuzzy.rule(1, TURN, 7)".to_owned(),
            "fuzzy.rule: the term must be a name, got number",
        ),
        (
            format!("fuzzy.rule(1, TURN, '{long}')"),
            "fuzzy.rule: a term name is at most 64 characters",
        ),
        (
            "fuzzy.rule({}, TURN, 'left')".to_owned(),
            "fuzzy.rule: the truth must be a number in [0, 1], got table",
        ),
        (
            "fuzzy.use(1, 'no such')".to_owned(),
            "fuzzy.use: 'no such' is not a behavior name",
        ),
        (
            "fuzzy.use(1, nil)".to_owned(),
            "fuzzy.use: expected a behavior name, got nil",
        ),
        (
            "fuzzy.need(1, 99)".to_owned(),
            "fuzzy.need: unknown object 99 (use BALL, NET1, NET2, LM1, LM2, LM3 or LM4)",
        ),
        (
            "fuzzy.need(1, 1.5)".to_owned(),
            "fuzzy.need: unknown object 1.5 (use BALL",
        ),
        (
            "fuzzy.kick(1, 0)".to_owned(),
            "fuzzy.kick: unknown kick (use KICK_FORWARD",
        ),
        (
            "chaos.lps_getLpo('ball')".to_owned(),
            "lps_getLpo: unknown object (a string) (use BALL",
        ),
    ];
    for (call, message) in &cases {
        let code = format!("local x = 1\n{call}\n");
        let mut r = rig(&[("b.lua", &code)], "b");
        let rec = r.cycle();
        let e = rec
            .errors
            .first()
            .unwrap_or_else(|| panic!("{call}: no error"));
        assert!(e.message.starts_with(message), "{call}: {}", e.message);
        assert_eq!(e.line, Some(2), "{call}: {}", e.message);
    }
    let code = "local ok, e = pcall(fuzzy.rule, 1, TURN, 'sideways')\n\
                chaos.log(ok, e:match('no term') ~= nil)\n\
                fuzzy.rule(1, GO, 'slow')\n\
                fuzzy.need(0.25, BALL)\n\
                local b = chaos.lps_getLpo(BALL)\n\
                chaos.log(math.type(b.age), type(b.seen), type(chaos.getGlobalBall().source))";
    let mut r = rig(&[("b.lua", code)], "b");
    let rec = r.cycle();
    assert!(rec.errors.is_empty(), "{:?}", rec.errors);
    assert_eq!(rec.log, ["false\ttrue", "integer\tboolean\tstring"]);
    assert!(close(rec.setpoints.vlin, 100.0), "{}", rec.setpoints.vlin);
    assert_eq!(rec.hbm.unwrap().rules.len(), 1);
}

#[test]
fn membership_helpers_from_lua() {
    let code = "chaos.log(fuzzy.tri(5, 0, 10, 20), fuzzy.trap(15, 0, 5, 10, 20), fuzzy.up(3, 2, 4), fuzzy.down(3, 2, 4), fuzzy.AND(0.2, 0.9), fuzzy.OR(0.2, 0.9), fuzzy.NOT(0.25), fuzzy.ALWAYS)";
    let mut r = rig(&[("b.lua", code)], "b");
    assert_eq!(
        r.cycle().log,
        vec!["0.5\t0.5\t0.5\t0.5\t0.2\t0.9\t0.75\t1.0".to_owned()]
    );
}

#[test]
fn the_terms_file_is_hot_reloaded() {
    let terms = DEFAULT_TERMS_SOURCE;
    let mut r = Rig::new(RigOptions {
        files: &[
            ("fuzzy_terms.lua", terms),
            ("b.lua", "fuzzy.rule(1, GO, \"slow\")"),
        ],
        behavior: "b",
        watch: true,
        ..RigOptions::default()
    });
    assert!(close(r.cycle().setpoints.vlin, 100.0));
    r.dir.write(
        "fuzzy_terms.lua",
        &terms.replace(
            "slow   = { \"tri\", 0, 100, 200 }",
            "slow   = { \"tri\", 0, 150, 300 }",
        ),
    );
    let start = std::time::Instant::now();
    loop {
        let v = r.cycle().setpoints.vlin;
        if close(v, 150.0) {
            break;
        }
        assert!(start.elapsed().as_secs() < 60, "terms not reloaded: {v}");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // A broken terms file is rejected and the old terms stay.
    r.dir.write("fuzzy_terms.lua", "return { GO = 1 }");
    let start = std::time::Instant::now();
    loop {
        let rec = r.cycle();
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
    assert!(close(r.cycle().setpoints.vlin, 150.0));
}

/// Walk the goalkeeper hierarchy through the introspection API: run each
/// behavior alone for a cycle, count its own rules, follow its meta-rules.
#[test]
fn the_goalkeeper_hierarchy_has_the_papers_rule_counts() {
    let dir = crate::testutil::behaviors_dir();
    let files = crate::testutil::lua_files(&dir);
    let files = crate::testutil::borrowed(&files);
    let mut queue = vec!["goalkeeper".to_owned()];
    let mut seen = std::collections::BTreeSet::new();
    let (mut mamdani, mut meta, mut kicks, mut perceptual) = (0, 0, 0, 0);
    while let Some(name) = queue.pop() {
        if !seen.insert(name.clone()) {
            continue;
        }
        let mut r = Rig::new(RigOptions {
            files: &files,
            behavior: &name,
            player_one: true,
            ..RigOptions::default()
        });
        let rec = r.cycle();
        assert!(rec.errors.is_empty(), "{name}: {:?}", rec.errors);
        let node = rec.hbm.unwrap();
        mamdani += node.rules.len();
        meta += node.children.len();
        kicks += node.kicks.len();
        perceptual += node.own_perceptual_rule_count();
        if name == "gktracklms" {
            // As in the paper, gktracklms asks trackLandMarks() for its
            // needs (direct assertions on landmarks, not fuzzy.need rules).
            assert!(
                !node.needs.is_empty()
                    && node
                        .needs
                        .iter()
                        .all(|n| !n.rule && n.object != ObjectId::Ball),
                "gktracklms: {:?}",
                node.needs
            );
        }
        queue.extend(node.children.iter().map(|c| c.behavior.clone()));
    }
    let expected = [
        "goalkeeper",
        "gkscanobj",
        "gklocalize",
        "gkclearb",
        "lookball",
        "go2ball",
        "dokick",
        "alignbnet1",
        "gktracklms",
        "gkkeepout",
        "gkkeeparea",
        "gkkeepbarea",
        "gkcutb",
    ];
    for b in expected {
        assert!(seen.contains(b), "{b} is not in the hierarchy: {seen:?}");
    }
    assert!(mamdani >= 70, "{mamdani} Mamdani rules");
    assert!(perceptual >= 8, "{perceptual} perceptual rules");
    assert!(
        meta >= 12 && kicks >= 2,
        "{meta} meta-rules, {kicks} kick rules"
    );
    eprintln!(
        "goalkeeper hierarchy: {} behaviors, {mamdani} Mamdani rules, {meta} meta-rules, {kicks} kick rules, {perceptual} perceptual rules",
        seen.len()
    );
}

/// The keeper's ball need for one HBM step of the shipped `goalkeeper`:
/// at (−2450, 0) facing the far goal, the ball last seen 1.5 s ago at
/// `rho` mm straight ahead (10° left), with `mates` reporting.
fn keeper_ball_need(rho: f64, mates: Vec<crate::lua::chaos::MateView>) -> f64 {
    use crate::lua::chaos::ChaosInputs;
    use crate::lua::{LoadStrategy, LuaHost, LuaLimits, ScriptStore};
    use crate::pam::LpoView;
    let store = ScriptStore::new(crate::testutil::behaviors_dir(), LoadStrategy::Bytecode);
    let mut host = LuaHost::new(store, LuaLimits::default()).unwrap();
    let mut inputs = ChaosInputs {
        now_ms: 20_000,
        mates,
        ..ChaosInputs::default()
    };
    let (s, c) = 10f64.to_radians().sin_cos();
    inputs.lps[ObjectId::Ball.index()] = LpoView {
        rho,
        theta: 10.0,
        anchoring: 0.5,
        seen: false,
        age: 1500,
        x: rho * c,
        y: rho * s,
    };
    inputs.expected = [true; ObjectId::COUNT];
    inputs.gs.x = -2450.0;
    inputs.gs.quality = 0.9;
    host.begin_cycle(inputs);
    let mut events = Vec::new();
    crate::hbm::step::run(
        &mut host,
        "goalkeeper",
        crate::hbm::HbmConfig::default(),
        &mut events,
    )
    .unwrap();
    host.take_outputs().needs.get(ObjectId::Ball)
}

fn mate_seeing_the_ball_at(x: f64, y: f64) -> crate::lua::chaos::MateView {
    crate::lua::chaos::MateView {
        id: 2,
        x: 0.0,
        y: 0.0,
        theta: 0.0,
        role: 2,
        ball_x: x,
        ball_y: y,
        age: 300,
    }
}

#[test]
fn the_keeper_looks_for_a_ball_beyond_its_camera_that_no_teammate_vouches_for() {
    // 3.5 m ahead, 10° left: about (997, 608) on the field.
    let far = 3500.0;
    assert_eq!(keeper_ball_need(far, Vec::new()), 0.0, "alone: look for it");
    assert_eq!(
        keeper_ball_need(far, vec![mate_seeing_the_ball_at(-500.0, -1200.0)]),
        0.0,
        "a teammate sees the ball elsewhere: look for it"
    );
    assert!(
        keeper_ball_need(far, vec![mate_seeing_the_ball_at(1300.0, 400.0)]) > 0.5,
        "a teammate sees it there: keep watching"
    );
    // Within the camera's reach the keeper keeps looking where it was
    // (the LPS's negative evidence tells soon enough if it is gone).
    assert!(keeper_ball_need(2000.0, Vec::new()) > 0.5);
}
