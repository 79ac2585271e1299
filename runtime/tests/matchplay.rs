//! `robot match` end to end: two teams of runtimes in one world, the
//! built-in referee's `GameController` packets, team messages over UDP.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::path::Path;
use std::process::Command;

#[test]
fn a_short_match_plays_within_the_rules_and_reports_its_summary() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let project = root.join("projects/fieldplayer.hfsm.json");
    let out = Command::new(env!("CARGO_BIN_EXE_robot"))
        .args(["match", "--players", "3", "--minutes", "1", "--seed", "4"])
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
    let s: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&out.stdout).trim()).unwrap();
    assert_eq!(s["sim_seconds"].as_f64(), Some(60.0));
    assert_eq!(s["robots"].as_array().unwrap().len(), 6);
    // The referee spoke through the GameController: 2 packets/s to 6 robots.
    assert_eq!(s["gamecontroller_packets"].as_u64(), Some(120 * 6));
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
