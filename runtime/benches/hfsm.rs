//! HFSM costs, side by side in one run:
//! * validation and code generation of a synthetic project of 500 states
//!   in 10 nested machines (10 levels deep), and of a chain of 5000
//!   machines each nested in the one before (5000 levels deep);
//! * the editor's search over the 500-state project and its auto-layout
//!   of a 100-state machine;
//! * one HFSM step of `projects/attacker.hfsm.json` on the robot's Lua host
//!   under the three loading strategies (the paper's Fig. 4 for a
//!   high-level behavior).

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use runtime::hfsm::codegen::generate;
use runtime::hfsm::{Context, Machine, Project, State, Transition, validate};
use runtime::lua::chaos::ChaosInputs;
use runtime::lua::{LoadStrategy, LuaHost, LuaLimits, ScriptStore};
use serde_json::Map;

/// `depth` machines, each with a meta-state of the next and a plain state.
fn chain(depth: usize) -> Project {
    let state = |name: &str, code: Option<String>, machine: Option<String>| State {
        name: name.into(),
        code,
        machine,
        pos: None,
        extra: Map::new(),
    };
    let machines = (0..depth)
        .map(|k| {
            let inner = if k + 1 < depth {
                state("In", None, Some(format!("M{}", k + 1)))
            } else {
                state("In", Some("chaos.setBehavior(\"stand\")".into()), None)
            };
            let transitions = ["In", "Out"]
                .iter()
                .zip(["Out", "In"])
                .map(|(from, to)| Transition {
                    name: format!("{from}{to}"),
                    from: (*from).into(),
                    to: to.into(),
                    priority: 0,
                    code: "return chaos.lps_getLpo(BALL).rho < 300".into(),
                    extra: Map::new(),
                })
                .collect();
            Machine {
                name: format!("M{k}"),
                initial: "In".into(),
                states: vec![
                    inner,
                    state("Out", Some("chaos.setBehavior(\"stand\")".into()), None),
                ],
                transitions,
                extra: Map::new(),
            }
        })
        .collect();
    let mut p = Project::new("deep");
    p.root = "M0".into();
    p.machines = machines;
    p
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("hfsm");
    // 10 machines of 50 states, 10 levels deep, 3 transitions a state.
    let project = runtime::hfsm::synthetic::project(&[50; 10]);
    let states: usize = project.machines.iter().map(|m| m.states.len()).sum();
    assert_eq!(states, 500);
    let findings = validate(&project, &Context::default());
    assert!(
        !runtime::hfsm::validate::has_errors(&findings),
        "{findings:?}"
    );
    group.sample_size(20);
    group.bench_function("validate_500_states", |b| {
        b.iter(|| validate(&project, &Context::default()));
    });
    group.bench_function("generate_500_states", |b| {
        b.iter(|| generate(&project, "synthetic.hfsm.json").expect("valid"));
    });
    // The editor's search over it: a word in every state's code (the
    // hits are capped), and a name found once.
    group.bench_function("search_500_states_common_word", |b| {
        b.iter(|| runtime::hfsm::search::search(&project, "go2ball"));
    });
    group.bench_function("search_500_states_one_name", |b| {
        b.iter(|| runtime::hfsm::search::search(&project, "Jump42"));
    });
    // The editor's auto-layout of a 100-state machine (300 transitions).
    let hundred = runtime::hfsm::synthetic::project(&[100]);
    group.bench_function("layout_100_states", |b| {
        b.iter(|| runtime::hfsm::layout::layered(&hundred.machines[0]));
    });
    let deep = chain(5000);
    group.sample_size(10);
    group.bench_function("validate_chain_5000_deep", |b| {
        b.iter(|| validate(&deep, &Context::default()));
    });
    group.bench_function("generate_chain_5000_deep", |b| {
        b.iter(|| generate(&deep, "deep.hfsm.json").expect("valid"));
    });

    let dir = std::env::temp_dir().join(format!("hfsm-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let attacker = Project::load(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../projects/attacker.hfsm.json"),
    )
    .expect("attacker");
    std::fs::write(
        dir.join("attacker.lua"),
        generate(&attacker, "attacker.hfsm.json").expect("generates"),
    )
    .expect("write");
    group.sample_size(100);
    for strategy in LoadStrategy::ALL {
        let mut host =
            LuaHost::new(ScriptStore::new(&dir, strategy), LuaLimits::default()).expect("host");
        group.bench_function(format!("attacker_step_{}", strategy.name()), |b| {
            b.iter(|| {
                host.begin_cycle(ChaosInputs::default());
                let (r, _) = host.run_hfsm("attacker");
                r.expect("steps");
                host.take_outputs()
            });
        });
    }
    group.finish();
    let _ = std::fs::remove_dir_all(dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
