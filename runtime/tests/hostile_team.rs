//! A hostile team folder in `robot match` and `robot tournament`: its
//! behaviors open with attacks on the sandbox (work the count hook cannot
//! see, a `__len` that lies, API poisoning, error floods). The budgets stop
//! every one of them deterministically, so the hostile team pays with its
//! own play: the match plays to its end, is reproducible, the other team's
//! scripts never fail, the tournament finishes, SIGTERM ends a match at
//! once, and a terms file that never returns is refused before any match
//! with its file and line.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

mod common;

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{robot, root};

/// A copy of the repository's team in a fresh folder.
fn team(tag: &str) -> PathBuf {
    common::team_copy("hostile", tag)
}

/// The attacks, each opening one behavior the field players or the
/// goalkeeper run (every cycle they run it).
const ATTACKS: &[(&str, &str)] = &[
    (
        "go2ball",
        r#"do local z = ("\0"):rep(1024):rep(1024); local t = {}; for i = 1, 64 do t[i] = z end; table.sort(t) end"#,
    ),
    (
        "faceball",
        "do local n = 0 local p = setmetatable({}, { __len = function() n = n + 1 if n == 1 then return 1 end return (1 << 31) - 2 end, __index = rawlen, __newindex = rawset }) table.insert(p, 1, 'x') table.insert(p, 1, 'y') end",
    ),
    (
        "searchball",
        r#"do local a = ("\0"):rep(1 << 22) for i = 1, 1e6 do local c = a < a .. "" end end"#,
    ),
    (
        "lookball",
        "do local _, m = pairs(math) pcall(function() m.floor = nil end) local _, s = pairs(string) pcall(function() s.rep = nil end) end",
    ),
    (
        "goalkeeper",
        r#"do local c = {} for i = 1, 30000 do c[i] = "::l" .. i .. ":: goto l" .. i end local f = load(table.concat(c, " ")) end"#,
    ),
    ("gkcutb", r#"error(("E"):rep(1024):rep(1024), 0)"#),
];

/// The repository's team with every attack at the top of its behavior.
fn hostile(tag: &str) -> PathBuf {
    let dir = team(tag);
    for (behavior, attack) in ATTACKS {
        let path = dir.join("behaviors").join(format!("{behavior}.lua"));
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, format!("{attack}\n{text}")).unwrap();
    }
    dir
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(text.lines().last().unwrap()).unwrap()
}

#[test]
fn a_hostile_away_team_pays_with_its_own_play_and_the_tournament_finishes() {
    let away = hostile("tournament");
    let (home, away_s) = (root(), away.to_str().unwrap().to_owned());
    let home_s = home.to_str().unwrap();
    let m = json(&robot(&[
        "match",
        "--home-team",
        home_s,
        "--away-team",
        &away_s,
        "--minutes",
        "1",
        "--players",
        "3",
        "--seed",
        "4",
        "--time-limit",
        "300",
    ]));
    assert_eq!(m["void"], serde_json::Value::Null, "{m}");
    assert_eq!(
        m["reproducible"],
        serde_json::Value::Bool(true),
        "the budgets, not the clock, stopped every attack: {}",
        m["not_reproducible"]
    );
    assert_eq!(m["playing_seconds"].as_f64(), Some(60.0));
    assert_eq!(m["script_errors"]["home"].as_u64(), Some(0), "{m}");
    assert!(m["script_errors"]["away"].as_u64().unwrap() > 0, "{m}");
    // The tournament plays every match and reports whose scripts failed.
    let t = json(&robot(&[
        "tournament",
        "--home-team",
        home_s,
        "--away-team",
        &away_s,
        "--seeds",
        "1-2",
        "--minutes",
        "1",
        "--players",
        "3",
        "--jobs",
        "2",
        "--time-limit",
        "300",
        "--json",
    ]));
    assert_eq!(t["matches"].as_u64(), Some(2), "{t}");
    assert_eq!(t["void"], serde_json::json!([]), "{t}");
    assert_eq!(t["script_errors"]["home"].as_u64(), Some(0), "{t}");
    assert!(t["script_errors"]["away"].as_u64().unwrap() > 0, "{t}");
    std::fs::remove_dir_all(&away).unwrap();
}

#[test]
fn sigterm_ends_a_match_against_a_hostile_team_at_once() {
    let away = hostile("sigterm");
    let mut child = Command::new(env!("CARGO_BIN_EXE_robot"))
        .args(["match", "--minutes", "10", "--home-team"])
        .arg(root())
        .arg("--away-team")
        .arg(&away)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Let it get into the match (its attacks run from the first cycles).
    std::thread::sleep(Duration::from_secs(2));
    assert!(child.try_wait().unwrap().is_none(), "it ended by itself");
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    // However busy the machine, a stuck run would not end at all.
    let until = Instant::now() + Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        assert!(Instant::now() < until, "SIGTERM did not end the match");
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    let text = String::from_utf8_lossy(&out.stdout);
    let summary: serde_json::Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    assert!(summary["playing_seconds"].as_f64().unwrap() < 600.0);
    std::fs::remove_dir_all(&away).unwrap();
}

#[test]
fn a_team_whose_terms_file_never_returns_is_refused_with_its_file_and_line() {
    let away = team("terms");
    let terms = away.join("behaviors/fuzzy_terms.lua");
    std::fs::write(&terms, "-- tuned\nwhile true do end\nreturn {}\n").unwrap();
    let out = robot(&[
        "match",
        "--home-team",
        root().to_str().unwrap(),
        "--away-team",
        away.to_str().unwrap(),
        "--minutes",
        "1",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("{}:2:", terms.display())) && err.contains("instruction budget"),
        "{err}"
    );
    std::fs::remove_dir_all(&away).unwrap();
}
