//! The paper's Fig. 4 in one run: time per call of a high-level-sized
//! behavior under the three loading strategies (`reload`, `source`,
//! `bytecode`), side by side.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use runtime::lua::chaos::ChaosInputs;
use runtime::lua::{LoadStrategy, LuaHost, LuaLimits, ScriptStore};

fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/fixtures")
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("loading_strategies");
    for strategy in LoadStrategy::ALL {
        let store = ScriptStore::new(fixture_dir(), strategy);
        let mut host = LuaHost::new(store, LuaLimits::default()).expect("host");
        group.bench_function(strategy.name(), |b| {
            b.iter(|| {
                host.begin_cycle(ChaosInputs::default());
                let (result, _) = host.run_script("highlevel", 1.0);
                result.expect("the fixture runs");
                host.take_outputs()
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
