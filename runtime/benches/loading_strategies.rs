//! The paper's Fig. 4 in one run: time per call of a high-level-sized
//! behavior under the three loading strategies (`reload`, `source`,
//! `bytecode`), side by side, and below them the floor: the same chunk in
//! a bare Lua state (`bare_mlua`).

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
    // Not a strategy: the floor. The same chunk in a plain Lua state (no
    // sandbox, no count hook, no budget) whose `chaos` calls are Lua stubs
    // returning tables of the same shape, so what the host adds around the
    // VM is the difference to `bytecode`.
    let lua = mlua::Lua::new();
    lua.load(BARE_CHAOS).exec().expect("stubs");
    let source = std::fs::read_to_string(fixture_dir().join("highlevel.lua")).expect("fixture");
    let chunk = lua.load(source).into_function().expect("fixture compiles");
    group.bench_function("bare_mlua", |b| {
        b.iter(|| chunk.call::<()>(()).expect("the fixture runs"));
    });
    group.finish();
}

/// What the fixture calls of `chaos`, as plain Lua.
const BARE_CHAOS: &str = r"
BALL, NET1 = 1, 2
local function lpo()
  return { rho = 480.0, theta = 12.0, anchoring = 0.6, seen = true, age = 0, x = 470.0, y = 100.0 }
end
local function pos()
  return { x = -1000.0, y = 200.0, theta = 10.0, quality = 0.7, sx = 50.0, sy = 50.0, stheta = 0.1 }
end
chaos = { lps_getLpo = lpo, gsGetMyPos = pos, setBehavior = function() end, setHfsmState = function() end }
";

criterion_group!(benches, bench);
criterion_main!(benches);
