//! The `GameController` link end to end: real `RGme` v18 datagrams sent over
//! loopback to a simulated robot reach `chaos.getCurrentState()`, the
//! cycle record (what telemetry carries) and the robot answers with `RGrt`.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::time::Duration;

use runtime::cycle::ControllerConfig;
use runtime::game::{GameState, RobotState};
use runtime::gamecontroller::{GameControlData, GcConfig, ReturnData};
use runtime::runner::{SimRunConfig, SimRunner};

fn behaviors_with_probe() -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../behaviors");
    let dir = std::env::temp_dir().join(format!("gc-probe-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
    }
    std::fs::write(
        dir.join("gcprobe.lua"),
        "print(\"state \" .. chaos.getCurrentState())\n",
    )
    .unwrap();
    dir
}

fn packet(state: GameState, team: u8, penalised: Option<u8>) -> [u8; 118] {
    let mut d = GameControlData {
        state,
        ..GameControlData::default()
    };
    d.teams[0].team_number = 40;
    d.teams[1].team_number = team;
    d.teams[1].score = 3;
    if let Some(p) = penalised {
        d.teams[1].players[usize::from(p) - 1].penalty = 2;
    }
    d.encode()
}

/// Send `bytes` and run cycles until the probe prints `want`.
fn until_state(runner: &mut SimRunner, gc: &UdpSocket, bytes: &[u8], want: &str) -> RobotState {
    gc.send(bytes).unwrap();
    // However long a busy machine takes to deliver it.
    let deadline = std::time::Instant::now() + Duration::from_secs(30);
    while std::time::Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
        let (record, _) = runner.step().unwrap();
        if record.log.iter().any(|l| l.contains(want)) {
            return record.game_state;
        }
    }
    panic!("the robot never printed {want}");
}

#[test]
fn gamecontroller_packets_set_the_state_the_behavior_sees() {
    let dir = behaviors_with_probe();
    let status = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut runner = SimRunner::new(SimRunConfig {
        behaviors_dir: dir.clone(),
        watch: false,
        controller: ControllerConfig {
            behavior: "gcprobe".into(),
            player: 3,
            ..ControllerConfig::default()
        },
        gamecontroller: Some(GcConfig {
            port: 0,
            return_port: status.local_addr().unwrap().port(),
            ..GcConfig::new(7, 3)
        }),
        ..SimRunConfig::default()
    })
    .unwrap();
    let port = runner.gamecontroller().unwrap().local_port();
    let gc = UdpSocket::bind("127.0.0.1:0").unwrap();
    gc.connect(("127.0.0.1", port)).unwrap();

    assert_eq!(
        until_state(
            &mut runner,
            &gc,
            &packet(GameState::Ready, 7, None),
            "state 1"
        ),
        RobotState::Ready
    );
    assert_eq!(
        until_state(
            &mut runner,
            &gc,
            &packet(GameState::Playing, 7, None),
            "state 3"
        ),
        RobotState::Playing
    );
    // Our player 3 penalised: PENALIZED (6) overrides the game state.
    assert_eq!(
        until_state(
            &mut runner,
            &gc,
            &packet(GameState::Playing, 7, Some(3)),
            "state 6"
        ),
        RobotState::Penalized
    );
    // Another team's packet, a bad size, a wrong version: ignored, counted.
    let mut v17 = packet(GameState::Finished, 7, None);
    v17[4] = 17;
    gc.send(&packet(GameState::Finished, 99, None)).unwrap();
    gc.send(&v17[..]).unwrap();
    gc.send(&v17[..100]).unwrap();
    std::thread::sleep(Duration::from_millis(20));
    for _ in 0..5 {
        let (record, _) = runner.step().unwrap();
        assert_eq!(record.game_state, RobotState::Penalized);
    }
    let stats = runner.gamecontroller().unwrap().stats;
    assert_eq!((stats.other_teams, stats.malformed), (1, 2));
    assert_eq!(runner.controller().referee().home_score, 3);
    // The robot's status came back as RGrt v4.
    status
        .set_read_timeout(Some(Duration::from_secs(2)))
        .unwrap();
    let mut buf = [0u8; 64];
    let n = status.recv(&mut buf).unwrap();
    let r = ReturnData::decode(&buf[..n]).unwrap();
    assert_eq!((r.team_num, r.player_num), (7, 3));
    assert!(r.pose[0].is_finite() && r.pose[2].abs() <= std::f32::consts::PI + 1e-3);
    let _ = std::fs::remove_dir_all(dir);
}
