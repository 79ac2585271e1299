//! Team communication end to end: two robot runtimes (each its own Lua
//! state) in one simulated world exchange team messages over loopback UDP;
//! the booking, the roles and the mates reach their scripts.

#![allow(clippy::unwrap_used)] // test set-up: a failure is the test failing

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::time::Duration;

use runtime::cycle::ControllerConfig;
use runtime::geometry::Pose;
use runtime::role::Role;
use runtime::runner::{SimRunConfig, SimRunner};
use runtime::tcm::udp::TeamSocket;
use runtime::tcm::{BookingState, TcmConfig};

fn behaviors() -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../behaviors");
    let dir = std::env::temp_dir().join(format!("team-e2e-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
    }
    // Both robots want the ball; they report what the team decided.
    std::fs::write(
        dir.join("booker.lua"),
        r#"
local mine = chaos.bookBall()
local h = chaos.haveBookedBall()
print(string.format("mine=%s owner=%s role=%s mates=%d", tostring(mine),
  tostring(h.owner), chaos.getRole().name, #chaos.getMates()))
"#,
    )
    .unwrap();
    dir
}

fn socket() -> TeamSocket {
    TeamSocket::bind(SocketAddr::from(([127, 0, 0, 1], 0)), Vec::new()).unwrap()
}

#[test]
fn two_runtimes_agree_on_the_ball_and_the_roles_over_udp() {
    let dir = behaviors();
    let player = |p: u8| ControllerConfig {
        behavior: "booker".into(),
        player: p,
        ..ControllerConfig::default()
    };
    let mut runner = SimRunner::new(SimRunConfig {
        behaviors_dir: dir.clone(),
        watch: false,
        controller: player(2),
        // The main robot is near the ball, the other far.
        robot_start: Pose::new(-400.0, 0.0, 0.0),
        ..SimRunConfig::default()
    })
    .unwrap();
    let other = runner
        .add_robot(player(3), Pose::in_world(-2500.0, 800.0, 0.0), None)
        .unwrap();
    let (mut a, mut b) = (socket(), socket());
    let (addr_a, addr_b) = (a.local_addr().unwrap(), b.local_addr().unwrap());
    a.set_peers(vec![addr_b]);
    b.set_peers(vec![addr_a]);
    runner.enable_team(None, TcmConfig::new(9, 2), a);
    runner.enable_team(Some(other), TcmConfig::new(9, 3), b);
    let mut last = String::new();
    for _ in 0..60 {
        let (record, _) = runner.step().unwrap();
        if let Some(l) = record.log.last() {
            last.clone_from(l);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let main = runner.controller().team().unwrap();
    let mate = runner.other(other).unwrap().team().unwrap();
    let holders = [main.booking(), mate.booking()]
        .iter()
        .filter(|b| **b == BookingState::Holding)
        .count();
    assert_eq!(holders, 1, "exactly one robot holds the ball");
    let now = runner.controller().now_ms();
    assert_eq!(
        main.holder(now),
        mate.holder(now),
        "both agree who holds it"
    );
    // One attacker (the nearer one), the other defends.
    assert_eq!(main.role(), Role::Attacker);
    assert_eq!(mate.role(), Role::Defender);
    // The main robot's script saw it all.
    let owner = main.holder(now).unwrap();
    assert!(
        last.contains(&format!("owner={owner}"))
            && last.contains("role=attacker")
            && last.contains("mates=1"),
        "{last}"
    );
    assert_eq!(last.contains("mine=true"), owner == 2, "{last}");
    assert!(main.stats.received > 5 && mate.stats.received > 5);
    let _ = std::fs::remove_dir_all(dir);
}
