//! Independent reference: the generated file of every shipped project runs
//! under stock Lua 5.4 (Debian's `lua5.4`, or the one `stocklua` builds) with a stub `chaos` table that
//! scripts perceptions step by step, and produces the expected sequence of
//! active paths and `setBehavior` calls. Also the golden file of the
//! attacker project (set `UPDATE_GOLDEN=1` to rewrite it after an intended
//! change of the generator).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::codegen::generate;
use crate::model::Project;

fn projects() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../projects")
}

const STUB: &str = r#"
-- Constants of the chaos library.
BALL, NET1, NET2, LM1, LM2, LM3, LM4 = 1, 2, 3, 4, 5, 6, 7
INITIAL, READY, SET, PLAYING, FINISHED, STANDBY, PENALIZED = 0, 1, 2, 3, 4, 5, 6
ROLE_GOALKEEPER, ROLE_ATTACKER, ROLE_DEFENDER, ROLE_SUPPORTER = 1, 2, 3, 4
-- Perception scripted per step by SCRIPT[step].
P = {}
chaos = {}
local function lpo(o)
  local t = P.lpo and P.lpo[o]
  if t then return t end
  return { rho = 1000, theta = 180, anchoring = 0, seen = false, age = 9000, x = -1000, y = 0 }
end
function chaos.lps_getLpo(o) return lpo(o) end
function chaos.gsGetMyPos() return { x = 0, y = 0, theta = 0, quality = P.quality or 0.9, sx = 0, sy = 0, stheta = 0 } end
function chaos.getGlobalBall() return { x = 0, y = 0, quality = 0, source = "none" } end
function chaos.getBehaviorInfo() return { timer = 0, isNew = 1 } end
function chaos.getCurrentState() return P.state or PLAYING end
function chaos.getRole() return { role = P.role or ROLE_ATTACKER, name = "", since = 0 } end
function chaos.trackLandMarks() end
function chaos.setNeeded(o, v) end
function chaos.setBehavior(b) OUT.behavior = b end
function chaos.setHfsmState(p, e) OUT.path = p end
function chaos.setHfsmTransitions(t) end
function chaos.bookBall() OUT.booked = true return true end
function chaos.releaseBookedBall() OUT.booked = false end
function chaos.haveBookedBall() return { booked = OUT.booked or false } end
"#;

/// Stock Lua on `args` (script first): its standard output, after success.
fn stock_lua(args: &[&Path]) -> Vec<u8> {
    let out = stocklua::lua()
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", stocklua::describe()));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// Run `steps` of the generated project under stock lua5.4; each step sets
/// `P` from the Lua expression given, and prints "path behavior".
fn run_stock(project: &str, steps: &[&str]) -> Vec<String> {
    let p = Project::load(&projects().join(format!("{project}.hfsm.json"))).unwrap();
    let code = generate(&p, &format!("{project}.hfsm.json")).unwrap();
    let dir = std::env::temp_dir().join(format!("stock-lua-{}-{project}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let generated = dir.join(format!("{project}.lua"));
    std::fs::write(&generated, code).unwrap();
    let mut driver = String::from(STUB);
    driver.push_str("local chunk = assert(loadfile(arg[1]))\n");
    for s in steps {
        let _ = writeln!(
            driver,
            "P = {s}\nOUT = {{}}\nchunk()\nprint(OUT.path .. ' ' .. tostring(OUT.behavior))"
        );
    }
    let drv = dir.join("driver.lua");
    std::fs::write(&drv, driver).unwrap();
    let out = stock_lua(&[&drv, &generated]);
    std::fs::remove_dir_all(&dir).unwrap();
    String::from_utf8_lossy(&out)
        .lines()
        .map(str::to_owned)
        .collect()
}

#[test]
fn attacker_under_stock_lua() {
    let lost = "{}";
    let ahead = "{ lpo = { [BALL] = { rho = 2000, theta = 5, anchoring = 1, seen = true, age = 0, x = 2000, y = 0 } } }";
    let close_misaligned = "{ lpo = { [BALL] = { rho = 450, theta = 0, anchoring = 1, seen = true, age = 0, x = 450, y = 0 }, [NET1] = { rho = 3000, theta = 60, anchoring = 1, seen = true, age = 0, x = 1500, y = 2600 } } }";
    let close_aligned = "{ lpo = { [BALL] = { rho = 450, theta = 0, anchoring = 1, seen = true, age = 0, x = 450, y = 0 }, [NET1] = { rho = 3000, theta = 4, anchoring = 1, seen = true, age = 0, x = 3000, y = 200 } } }";
    let got = run_stock(
        "attacker",
        &[
            lost,
            lost,
            ahead,
            close_misaligned,
            close_misaligned,
            close_aligned,
            lost,
        ],
    );
    assert_eq!(
        got,
        [
            "Attacker/FaceBall faceball",
            "Attacker/FaceBall faceball",
            "Attacker/GoToBall go2ball",
            "Attacker/Score/ApproachBall go2ball",
            "Attacker/Score/Align alignbnet1",
            "Attacker/Score/DoKick dokick",
            "Attacker/FaceBall faceball",
        ]
    );
}

#[test]
fn goalie_under_stock_lua() {
    let got = run_stock(
        "goalie",
        &[
            "{ state = INITIAL }",
            "{ state = PLAYING }",
            "{ state = PENALIZED }",
            "{ state = PLAYING }",
            "{ state = READY }",
        ],
    );
    assert_eq!(
        got,
        [
            "Goalie/Stand gkkeeparea",
            "Goalie/Play goalkeeper",
            "Goalie/Penalized stand",
            "Goalie/Play goalkeeper",
            "Goalie/Stand gkkeeparea",
        ]
    );
}

#[test]
fn fieldplayer_under_stock_lua() {
    let got = run_stock(
        "fieldplayer",
        &[
            "{ role = ROLE_ATTACKER }",
            "{ role = ROLE_DEFENDER }",
            "{ role = ROLE_SUPPORTER }",
            "{ role = ROLE_ATTACKER }",
            "{ role = ROLE_ATTACKER, state = READY }",
            "{ role = ROLE_DEFENDER, state = SET }",
            "{ role = ROLE_DEFENDER }",
        ],
    );
    assert_eq!(
        got,
        [
            "FieldPlayer/Attacker/FaceBall faceball",
            "FieldPlayer/Defender/Guard defendpos",
            "FieldPlayer/Supporter/Support supportpos",
            "FieldPlayer/Attacker/FaceBall faceball",
            "FieldPlayer/KickOff kickoffpos",
            "FieldPlayer/KickOff kickoffpos",
            "FieldPlayer/Defender/Guard defendpos",
        ]
    );
}

#[test]
fn the_attacker_generates_its_golden_file() {
    let p = Project::load(&projects().join("attacker.hfsm.json")).unwrap();
    let code = generate(&p, "attacker.hfsm.json").unwrap();
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("testdata/hfsm/attacker.lua");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        std::fs::write(&golden, &code).unwrap();
    }
    let want =
        std::fs::read_to_string(&golden).expect("golden file missing: run with UPDATE_GOLDEN=1");
    assert_eq!(
        code, want,
        "generated code changed; if intended, run with UPDATE_GOLDEN=1"
    );
}

#[test]
fn names_with_every_control_character_followed_by_digits_survive_stock_lua() {
    // Every control character, alone and followed by digits (where a
    // short decimal escape would swallow them), each as its own string.
    let mut names = Vec::new();
    for c in (0u8..0x20).chain([0x7f]) {
        for tail in ["", "0", "45", "999", "x"] {
            names.push(format!("S{}{tail}", c as char));
        }
    }
    let mut lua = String::new();
    for n in &names {
        let _ = writeln!(
            lua,
            "io.write({}, \"\\n--\\n\")",
            crate::codegen::lua_string(n)
        );
    }
    let dir = std::env::temp_dir().join(format!("stock-lua-escapes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("names.lua");
    std::fs::write(&file, &lua).unwrap();
    let out = stock_lua(&[&file]);
    std::fs::remove_dir_all(&dir).unwrap();
    let printed: Vec<String> = String::from_utf8(out)
        .unwrap()
        .split("\n--\n")
        .map(str::to_owned)
        .collect();
    assert_eq!(printed.len(), names.len() + 1);
    for (got, want) in printed.iter().zip(&names) {
        assert_eq!(got, want, "{:?}", crate::codegen::lua_string(want));
    }
}

/// The stepping engine's own file compiles under stock `luac -p` (it is
/// Lua text checked as such, not a string inside Rust), and a file with a
/// syntax error is refused by the same command (the check can fail).
#[test]
fn the_engine_file_compiles_under_stock_luac() {
    let engine = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/engine.lua");
    let ok = stocklua::luac_parse()
        .arg(&engine)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", stocklua::describe()));
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let broken = std::env::temp_dir().join(format!("engine-broken-{}.lua", std::process::id()));
    std::fs::write(&broken, "local = 1\n").unwrap();
    let bad = stocklua::luac_parse().arg(&broken).output().unwrap();
    std::fs::remove_file(&broken).unwrap();
    assert!(!bad.status.success());
}
