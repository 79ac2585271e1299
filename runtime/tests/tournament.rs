//! Team folders and `robot tournament` through the binary: each side runs
//! its own folder's scripts, a seed's match is the same in any process, a
//! plan run through `xargs -P 2` merges into the in-process summary, the
//! progress is shown, and a team that cannot play is refused before any
//! match starts.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::robot;

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A copy of the repository's team in a fresh folder.
fn team(tag: &str) -> PathBuf {
    common::team_copy("tournament", tag)
}

/// A team whose every behavior stands still: same files, other scripts.
fn statues(tag: &str) -> PathBuf {
    let dir = team(tag);
    let stand = std::fs::read_to_string(dir.join("behaviors/stand.lua")).unwrap();
    for e in std::fs::read_dir(dir.join("behaviors")).unwrap() {
        let p = e.unwrap().path();
        let lua = p.extension().is_some_and(|x| x == "lua");
        if lua && p.file_name().unwrap() != "fuzzy_terms.lua" {
            std::fs::write(&p, &stand).unwrap();
        }
    }
    dir
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text.trim()).unwrap()
}

fn play(home: &Path, away: &Path, seed: &str) -> serde_json::Value {
    json(&ok(&robot(&[
        "match",
        "--home-team",
        home.to_str().unwrap(),
        "--away-team",
        away.to_str().unwrap(),
        "--seed",
        seed,
        "--minutes",
        "1",
        "--players",
        "2",
    ])))
}

#[test]
fn each_side_runs_its_own_team_folder_s_behaviors() {
    let players = team("players");
    let stills = statues("stills");
    for (home, away, still) in [(&players, &stills, "away"), (&stills, &players, "home")] {
        let s = play(home, away, "3");
        let moving = if still == "home" { "away" } else { "home" };
        assert_eq!(
            s["shots"][still].as_u64(),
            Some(0),
            "{still}: {}",
            s["shots"]
        );
        assert!(s["shots"][moving].as_u64().unwrap() > 0, "{}", s["shots"]);
        assert_eq!(
            s["teams"][still].as_str(),
            Some(stills.to_str().unwrap()),
            "the summary names the team folder"
        );
    }
    let _ = std::fs::remove_dir_all(players);
    let _ = std::fs::remove_dir_all(stills);
}

/// A summary without what depends on the machine's speed.
fn played(mut s: serde_json::Value) -> serde_json::Value {
    s.as_object_mut().unwrap().remove("wall_seconds");
    for r in s["robots"].as_array_mut().unwrap() {
        let r = r.as_object_mut().unwrap();
        r.remove("cycle_us_median");
        r.remove("cycle_us_max");
    }
    s
}

#[test]
fn a_seed_s_match_is_the_same_in_another_process() {
    let a = team("determinism");
    let first = played(play(&a, &a, "5"));
    let second = played(play(&a, &a, "5"));
    assert_eq!(first, second);
    assert_ne!(
        first,
        played(play(&a, &a, "6")),
        "another seed, another match"
    );
    let _ = std::fs::remove_dir_all(a);
}

#[test]
fn a_plan_run_through_xargs_merges_into_the_in_process_summary() {
    let home = team("plan-home");
    let away = statues("plan-away");
    let teams = [
        "--home-team",
        home.to_str().unwrap(),
        "--away-team",
        away.to_str().unwrap(),
        "--seeds",
        "1-4",
        "--minutes",
        "1",
        "--players",
        "2",
    ];
    let in_process = robot(&[&["tournament", "--json", "--jobs", "2"][..], &teams].concat());
    let summary = json(&ok(&in_process));
    let stderr = String::from_utf8_lossy(&in_process.stderr);
    assert!(stderr.contains("tournament: 4/4 matches"), "{stderr}");
    assert!(stderr.contains("ETA"), "{stderr}");
    assert_eq!(summary["matches"].as_u64(), Some(4));
    assert_eq!(summary["away_wins"].as_u64(), Some(0), "{summary}");

    let plan = ok(&robot(&[&["tournament", "--plan"][..], &teams].concat()));
    assert_eq!(plan.lines().count(), 4, "{plan}");
    let dir = home.join("results");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("plan.txt"), &plan).unwrap();
    // Each line is a whole command for a shell; two at a time.
    let results = Command::new("sh")
        .arg("-c")
        .arg("xargs -P 2 -I CMD sh -c CMD < plan.txt > results.jsonl")
        .current_dir(&dir)
        .status()
        .unwrap();
    assert!(results.success());
    let merged = robot(&[
        "tournament",
        "--merge",
        dir.join("results.jsonl").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(json(&ok(&merged)), summary);
    // The text report of the same.
    let report = ok(&robot(&[
        "tournament",
        "--merge",
        dir.join("results.jsonl").to_str().unwrap(),
    ]));
    assert!(report.contains("4 matches of 1 min"), "{report}");
    assert!(report.contains("95 % confidence interval"), "{report}");
    let _ = std::fs::remove_dir_all(home);
    let _ = std::fs::remove_dir_all(away);
}

#[test]
fn a_team_that_cannot_play_is_refused_before_any_match_with_the_file_named() {
    let good = team("good");
    let broken = team("broken");
    std::fs::write(broken.join("behaviors/dokick.lua"), "if x then\n").unwrap();
    let out = robot(&[
        "tournament",
        "--home-team",
        good.to_str().unwrap(),
        "--away-team",
        broken.to_str().unwrap(),
        "--seeds",
        "1-2",
        "--minutes",
        "1",
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("away team cannot play"), "{stderr}");
    assert!(stderr.contains("dokick.lua:2:"), "{stderr}");
    assert!(!stderr.contains("matches ("), "no match started: {stderr}");

    let missing = team("missing");
    std::fs::remove_file(missing.join("projects/fieldplayer.hfsm.json")).unwrap();
    for cmd in ["tournament", "match"] {
        let out = robot(&[
            cmd,
            "--home-team",
            missing.to_str().unwrap(),
            "--away-team",
            good.to_str().unwrap(),
            "--minutes",
            "1",
        ]);
        assert!(!out.status.success(), "{cmd}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("fieldplayer.hfsm.json"), "{cmd}: {stderr}");
    }
    for d in [good, broken, missing] {
        let _ = std::fs::remove_dir_all(d);
    }
}
