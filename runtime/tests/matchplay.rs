//! `robot match` end to end: two teams of runtimes in one world, the
//! built-in referee's `GameController` packets, team messages over UDP.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::path::Path;
use std::process::Command;

fn play(args: &[&str]) -> serde_json::Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let project = root.join("projects/fieldplayer.hfsm.json");
    let out = Command::new(env!("CARGO_BIN_EXE_robot"))
        .arg("match")
        .args(args)
        .arg("--home")
        .arg(&project)
        .arg("--away")
        .arg(&project)
        .arg("--behaviors")
        .arg(root.join("behaviors"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(String::from_utf8_lossy(&out.stdout).trim()).unwrap()
}

/// A 4 v 4 match of `minutes` on `seed`, with `extra` options.
fn four_a_side(minutes: &str, seed: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["--players", "4", "--minutes", minutes, "--seed", seed];
    args.extend_from_slice(extra);
    play(&args)
}

#[test]
fn a_short_match_plays_within_the_rules_and_reports_its_summary() {
    let s = play(&["--players", "3", "--minutes", "1", "--seed", "4"]);
    // Two halves of 30 s of play, each opened by a kick-off (3 s READY,
    // 2 s SET), a 5 s break, and a kick-off after every goal.
    assert_eq!(s["playing_seconds"].as_f64(), Some(60.0));
    let goals = s["score"]["home"].as_u64().unwrap() + s["score"]["away"].as_u64().unwrap();
    assert_eq!(s["kick_offs"].as_u64(), Some(2 + goals));
    let sim = s["sim_seconds"].as_f64().unwrap();
    let expected = 60.0 + 5.0 + 5.0 * (2 + goals) as f64;
    assert!(
        (sim - expected).abs() < 0.5,
        "{sim} s simulated, {expected} expected"
    );
    assert_eq!(s["robots"].as_array().unwrap().len(), 6);
    // The referee spoke through the GameController: 2 packets/s to 6 robots.
    let packets = s["gamecontroller_packets"].as_u64().unwrap();
    let want = (sim * 2.0).ceil() as u64 * 6;
    assert!(
        packets.abs_diff(want) <= 6,
        "{packets} packets, {want} expected"
    );
    for side in ["home", "away"] {
        let sent = s["messages"][side].as_u64().unwrap();
        assert!(sent > 50, "{side} sent {sent} team messages");
        assert!(s["budget_used"][side].as_f64().unwrap() <= 1.0);
        assert_eq!(s["booking_conflicts"][side].as_u64(), Some(0), "{side}");
        let conflicts = s["attacker_conflicts"][side].as_f64().unwrap();
        assert!(
            conflicts < 0.05,
            "{side}: zero or two attackers {conflicts}"
        );
        let possession = s["possession"][side].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&possession));
    }
    for r in s["robots"].as_array().unwrap() {
        assert_eq!(r["script_errors"].as_u64(), Some(0), "{r}");
        assert!(r["cycle_us_median"].as_u64().unwrap() > 0);
    }
    // Errors are named.
    let out = Command::new(env!("CARGO_BIN_EXE_robot"))
        .args([
            "match",
            "--home",
            "nope.hfsm.json",
            "--away",
            "nope.hfsm.json",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope.hfsm.json"));
}

/// The 4v4 checks on one match of 3 minutes: one attacker per side
/// (zero or two under 5% of the playing time), localisation (median pose
/// error under 150 mm, lost rarely), the team ball (near the truth, and
/// used when a robot does not see the ball itself).
#[test]
fn a_4v4_match_keeps_one_attacker_localises_and_shares_the_ball() {
    let log = std::env::temp_dir().join(format!("tcs-roles-{}.jsonl", std::process::id()));
    let s = four_a_side("3", "2", &["--roles-log", log.to_str().unwrap()]);
    // The roles log has every change the summary counts, in time order,
    // each a real change of a field player.
    let text = std::fs::read_to_string(&log).unwrap();
    let _ = std::fs::remove_file(&log);
    let changes: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for side in ["home", "away"] {
        let logged = changes.iter().filter(|c| c["team"] == side).count() as u64;
        assert_eq!(Some(logged), s["role_switches"][side].as_u64(), "{side}");
    }
    assert!(!changes.is_empty(), "no role changed in three minutes");
    assert!(
        changes
            .windows(2)
            .all(|w| w[0]["time_ms"].as_u64() <= w[1]["time_ms"].as_u64())
    );
    for c in &changes {
        assert_ne!(c["from"], c["to"], "{c}");
        assert_ne!(c["player"], 1, "the keeper keeps its role: {c}");
        assert!(c["ball_speed"].as_f64().unwrap() >= 0.0, "{c}");
        // The whole team at that moment: four robots, the one that
        // changed already in its new role, each on the carpet.
        let team = c["team_now"].as_array().unwrap();
        let players: Vec<u64> = team.iter().map(|m| m["player"].as_u64().unwrap()).collect();
        assert_eq!(players, [1, 2, 3, 4], "{c}");
        let me = &team[c["player"].as_u64().unwrap() as usize - 1];
        assert_eq!(me["role"], c["to"], "{c}");
        assert_eq!(team[0]["role"], "goalkeeper", "{c}");
        for m in team {
            assert!(m["x"].as_f64().unwrap().abs() < 3500.0, "{c}");
            assert!(m["y"].as_f64().unwrap().abs() < 2500.0, "{c}");
        }
    }
    for side in ["home", "away"] {
        let conflicts = s["attacker_conflicts"][side].as_f64().unwrap();
        assert!(
            conflicts < 0.05,
            "{side}: zero or two attackers {conflicts}"
        );
        assert_eq!(s["booking_conflicts"][side].as_u64(), Some(0), "{side}");
    }
    let err = s["pose_error_mm_median"].as_f64().unwrap();
    assert!(err < 150.0, "median pose error {err} mm");
    let lost = s["lost_share"].as_f64().unwrap();
    assert!(
        lost < 0.15,
        "more than 500 mm off {:.0}% of the time",
        lost * 100.0
    );
    let ball = s["ball_error_mm_median"].as_f64().unwrap();
    assert!(ball < 300.0, "median global ball error {ball} mm");
    let team_ball: f64 = s["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["team_ball_share"].as_f64().unwrap())
        .sum();
    assert!(
        team_ball > 0.1,
        "the team ball was hardly used: {team_ball}"
    );
}

/// Ball booking over a lossy network: with 20% of the team messages lost,
/// two robots of a side never both hold the ball for longer than one
/// message period (500 ms: a 3-minute match leaves the budget unstretched).
#[test]
fn with_a_fifth_of_the_messages_lost_the_ball_is_never_held_twice_for_long() {
    let s = four_a_side("3", "5", &["--loss", "0.2"]);
    for side in ["home", "away"] {
        let booked = s["booked_cycles"][side].as_u64().unwrap();
        assert!(
            booked > 50,
            "{side}: the ball was booked for {booked} cycles only"
        );
        let overlap = s["booking_overlap_max_ms"][side].as_u64().unwrap();
        assert!(overlap <= 500, "{side}: two holders for {overlap} ms");
        // Roles too stay consistent: zero or two attackers rarely and
        // never for long.
        let share = s["attacker_conflicts"][side].as_f64().unwrap();
        assert!(share < 0.05, "{side}: zero or two attackers {share}");
        let longest = s["attacker_conflict_max_ms"][side].as_u64().unwrap();
        assert!(
            longest <= 5000,
            "{side}: zero or two attackers for {longest} ms"
        );
    }
}

/// By default the built-in referee calls penalties: the summary counts
/// them per side, per rule and per robot, and they add up (a call itself
/// is tested in `matchplay::tests`, with a robot held in its goal area).
#[test]
fn the_referee_s_penalties_are_counted_per_side_rule_and_robot() {
    let s = four_a_side("2", "1", &[]);
    assert_eq!(s["referee_penalties"], true);
    for side in ["home", "away"] {
        let n = s["penalties"][side].as_u64().unwrap();
        let rules = s["illegal_defender"][side].as_u64().unwrap()
            + s["leaving_the_field"][side].as_u64().unwrap();
        assert_eq!(n, rules, "{side}");
        let robots: u64 = s["robots"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["team"] == side)
            .map(|r| r["penalties"].as_u64().unwrap())
            .sum();
        assert_eq!(n, robots, "{side}");
    }
    // With --no-penalties nobody is called (and --penalties, kept for old
    // command lines, changes nothing).
    let quiet = four_a_side("2", "1", &["--no-penalties"]);
    assert_eq!(quiet["referee_penalties"], false);
    assert_eq!(quiet["penalties"]["home"].as_u64(), Some(0));
    assert_eq!(quiet["penalties"]["away"].as_u64(), Some(0));
}
