//! What if, end to end: recordings of the simulator re-run with the same
//! and with edited scripts (`replay`), forked (`fork`), and made into
//! scenario files (`moment`).

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::path::{Path, PathBuf};

use runtime::matchplay::{Match, MatchConfig};
use runtime::recording::read::TapeFile;
use runtime::runner::{SimRunConfig, SimRunner};
use runtime::whatif::replay::{ReplayOptions, replay_diff};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whatif-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// 30 s of the attacker HFSM in the simulator, recorded.
fn record_attacker(path: &Path, seed: u64) {
    let mut sim = SimRunner::new(SimRunConfig {
        seconds: 30.0,
        seed,
        behaviors_dir: root().join("behaviors"),
        watch: false,
        controller: runtime::cycle::ControllerConfig {
            behavior: String::new(),
            ..Default::default()
        },
        hfsm: Some(root().join("projects/attacker.hfsm.json")),
        ..SimRunConfig::default()
    })
    .unwrap();
    sim.record_to(path).unwrap();
    sim.run(|_, _| {}).unwrap();
}

fn options(hfsm: &Path) -> ReplayOptions {
    ReplayOptions {
        hfsm: Some(hfsm.to_path_buf()),
        behaviors: root().join("behaviors"),
        ..ReplayOptions::default()
    }
}

#[test]
fn an_unchanged_rerun_of_a_single_robot_decides_exactly_as_recorded() {
    let dir = temp("single");
    let rec = dir.join("attacker.mcap");
    record_attacker(&rec, 3);
    let file = TapeFile::open(&rec, |_| true).unwrap();
    assert_eq!(file.robots.len(), 1);
    assert_eq!(file.robots["0"].tapes.len(), 300);
    let project = root().join("projects/attacker.hfsm.json");
    let report = replay_diff(&file, &options(&project), |_| {}).unwrap();
    assert_eq!(report.cycles, 300);
    assert_eq!(report.diverged_cycles, 0, "{report:?}");
    assert!(report.first_divergence.is_none());
    assert_eq!(report.gaps, 0);
    // Started in the middle, from the recorded state (HFSM path,
    // activations, globals): still exact.
    for from in [7.3, 15.0, 22.9] {
        let report = replay_diff(
            &file,
            &ReplayOptions {
                from_s: Some(from),
                to_s: Some(from + 5.0),
                ..options(&project)
            },
            |_| {},
        )
        .unwrap();
        assert!((49..=51).contains(&report.cycles), "{report:?}");
        assert_eq!(report.diverged_cycles, 0, "from {from}: {report:?}");
    }
}

#[test]
fn a_changed_threshold_diverges_first_where_the_recorded_inputs_say_it_must() {
    let dir = temp("threshold");
    let rec = dir.join("attacker.mcap");
    record_attacker(&rec, 5);
    let original = root().join("projects/attacker.hfsm.json");
    let text = std::fs::read_to_string(&original).unwrap();
    let needle = "math.abs(ball.theta) < 20";
    assert!(text.contains(needle), "the fixture's guard moved");
    let edited = dir.join("attacker.hfsm.json");
    std::fs::write(&edited, text.replace(needle, "math.abs(ball.theta) < 35")).unwrap();
    let file = TapeFile::open(&rec, |_| true).unwrap();
    // Independently of the replay: the first cycle in which the recorded
    // step tested BallAhead (so FaceBall was active) and the recorded
    // ball would pass the new guard but not the old one.
    let expected = file.robots["0"]
        .tapes
        .iter()
        .map(|(_, t)| t)
        .find(|t| {
            let ball = t.inputs.lps[0];
            let (anchoring, theta) = (ball[2], ball[1].abs());
            t.out
                .tested
                .iter()
                .any(|(_, name, fired)| name == "Attacker/BallAhead" && !fired)
                && anchoring > 0.5
                && (20.0..35.0).contains(&theta)
        })
        .map(|t| t.cycle)
        .expect(
            "the recording never had the ball between 20° and 35° in FaceBall; pick another seed",
        );
    let mut replayed = Vec::new();
    let report = replay_diff(&file, &options(&edited), |c| replayed.push(c)).unwrap();
    let first = report.first_divergence.expect("the edit changed nothing");
    assert_eq!(first.cycle, expected, "{first:?}");
    assert!(first.fields.contains(&"hfsm_path".to_owned()), "{first:?}");
    assert_eq!(
        first.recorded.hfsm_path.as_deref(),
        Some("Attacker/FaceBall")
    );
    assert_eq!(
        first.replayed.hfsm_path.as_deref(),
        Some("Attacker/GoToBall")
    );
    assert!(report.fields["transitions"] >= 1);
    // The lane of replayed cycles agrees with the report.
    assert_eq!(replayed.len() as u64, report.cycles);
    assert_eq!(
        replayed.iter().filter(|c| !c.differs.is_empty()).count() as u64,
        report.diverged_cycles
    );
    // The original project still replays exactly.
    let same = replay_diff(&file, &options(&original), |_| {}).unwrap();
    assert_eq!(same.diverged_cycles, 0);
}

#[test]
fn every_robot_of_a_recorded_match_reruns_exactly() {
    let dir = temp("match");
    let rec = dir.join("match.mcap");
    let projects = root().join("projects");
    let mut config = MatchConfig::new(
        projects.join("fieldplayer.hfsm.json"),
        projects.join("fieldplayer.hfsm.json"),
        projects.join("goalie.hfsm.json"),
        root().join("behaviors"),
    );
    config.players = 2;
    config.minutes = 0.5;
    config.seed = 2;
    let mut m = Match::new(config).unwrap();
    m.record_to(&rec).unwrap();
    m.run();
    m.finish_recording().unwrap();
    let file = TapeFile::open(&rec, |_| true).unwrap();
    assert_eq!(file.robots.len(), 4, "{:?}", file.robots.keys());
    assert_eq!(file.infos.len(), 4);
    assert!(!file.world.is_empty());
    assert!(
        file.attachments
            .contains_key("projects/fieldplayer.hfsm.json")
    );
    assert!(file.attachments.contains_key("behaviors/go2ball.lua"));
    for info in &file.infos {
        let project = projects.join(info.project.as_deref().unwrap());
        let report = replay_diff(
            &file,
            &ReplayOptions {
                robot: Some(info.name.clone()),
                ..options(&project)
            },
            |_| {},
        )
        .unwrap();
        assert!(report.cycles > 300, "{report:?}");
        assert_eq!(
            report.diverged_cycles, 0,
            "robot {} ({} player {}): {report:?}",
            info.name, info.side, info.player
        );
    }
}
