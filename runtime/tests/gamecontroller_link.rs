//! The simulator's `GameController` sender and the robot's receiver, over
//! loopback UDP: what the built-in referee says is what robots of both
//! sides read.

use std::net::SocketAddr;
use std::time::Duration;

use runtime::game::{GameState, Team};
use runtime::gamecontroller::{GcConfig, GcReceiver};
use runtime::sim::gc_sender::{GcSender, Sides};
use runtime::sim::referee::{Referee, RefereeConfig};

#[test]
fn robots_of_both_sides_read_the_built_in_referee_as_it_is() {
    let sides = Sides {
        home_team: 21,
        away_team: 34,
        players_per_team: 4,
    };
    let bind = |team, player| {
        GcReceiver::bind(GcConfig {
            port: 0,
            ..GcConfig::new(team, player)
        })
        .unwrap()
    };
    let mut home = bind(21, 2);
    let mut away = bind(34, 3);
    let targets = [&home, &away]
        .iter()
        .map(|r| SocketAddr::from(([127, 0, 0, 1], r.local_port())))
        .collect();
    let mut gc = GcSender::new(targets, sides).unwrap();
    let mut referee = Referee::new(RefereeConfig::default());
    assert!(referee.goal(Team::Away));
    referee.state = GameState::Set;
    let leaving = runtime::sim::gc_sender::PENALTY_LEAVING_THE_FIELD;
    assert_eq!(gc.send(&referee, &[(Team::Away, 3, 25, leaving)]), 2);
    let now = 0;
    for _ in 0..200 {
        home.poll(now);
        away.poll(now);
        if home.stats.received > 0 && away.stats.received > 0 {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let h = home.referee(now, Team::Home).unwrap();
    assert_eq!(h, referee.info(), "home sees the referee's state");
    let a = away.referee(now, Team::Away).unwrap();
    assert!(a.penalized, "away player 3 is penalised");
    assert_eq!(
        (a.state, a.home_score, a.away_score),
        (GameState::Set, 0, 1)
    );
    let d = home.current(now).unwrap();
    assert_eq!(d.kicking_team, 21);
    assert_eq!(d.players_per_team, 4);
    assert_eq!(
        d.teams_for(34)
            .unwrap()
            .0
            .player(3)
            .unwrap()
            .secs_till_unpenalised,
        25
    );
    // The SPL code of the call: leaving the field is 6.
    let code = d.teams_for(34).unwrap().0.player(3).unwrap().penalty;
    assert_eq!(code, 6);
}
