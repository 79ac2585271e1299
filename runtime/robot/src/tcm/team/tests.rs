//! The team view over seeded lossy channels: booking, roles, budget.

use super::*;
use crate::rng::Rng;

const CYCLE: u64 = 100;

/// Robots exchanging messages over a channel that loses `loss` of them.
struct Net {
    robots: Vec<TeamState>,
    own: Vec<OwnState>,
    rng: Rng,
    loss: f64,
    now: u64,
}

impl Net {
    fn new(players: &[u8], loss: f64, seed: u64) -> Net {
        Net {
            robots: players
                .iter()
                .map(|&p| TeamState::new(TcmConfig::new(5, p)))
                .collect(),
            own: players
                .iter()
                .map(|&p| OwnState {
                    x: -1000.0 * f64::from(p),
                    ball: Some((0.0, 0.0, 0, 1.0)),
                    ball_distance: Some(1000.0 * f64::from(p)),
                    pose_quality: 1.0,
                    ..OwnState::default()
                })
                .collect(),
            rng: Rng::new(seed),
            loss,
            now: 0,
        }
    }

    /// One cycle: every robot updates, then sends what is due.
    fn cycle(&mut self) {
        self.now += CYCLE;
        for (r, own) in self.robots.iter_mut().zip(&self.own) {
            r.update(self.now, own);
        }
        let mut out = Vec::new();
        for (i, (r, own)) in self.robots.iter_mut().zip(&self.own).enumerate() {
            if let Some(m) = r.outgoing(self.now, own) {
                out.push((i, m));
            }
        }
        for (from, m) in out {
            for to in 0..self.robots.len() {
                if to != from && !self.rng.chance(self.loss) {
                    self.robots[to].receive(m, self.now);
                }
            }
        }
    }

    fn holders(&self) -> usize {
        self.robots
            .iter()
            .filter(|r| r.booking() == BookingState::Holding)
            .count()
    }

    fn attackers(&self) -> usize {
        self.robots
            .iter()
            .filter(|r| r.role() == Role::Attacker)
            .count()
    }
}

#[test]
fn with_a_fifth_of_the_messages_lost_two_robots_never_hold_for_more_than_one_period() {
    let period = TcmConfig::new(5, 2).period_ms;
    let mut worst_overlap = 0;
    let mut grants = 0;
    for seed in 1..=10 {
        let mut net = Net::new(&[2, 3, 4], 0.2, seed);
        let mut held_for = [0u64; 3];
        let mut overlap = 0;
        for _ in 0..3000 {
            // Each robot asks now and then, keeps the ball 1–3 s, releases.
            for (i, held) in held_for.iter_mut().enumerate() {
                match net.robots[i].booking() {
                    BookingState::Idle if net.rng.chance(0.05) => net.robots[i].book(net.now),
                    BookingState::Holding => {
                        *held += CYCLE;
                        if *held >= 1000 + 1000 * (net.rng.index(3) as u64) && net.rng.chance(0.3) {
                            net.robots[i].release();
                            *held = 0;
                            grants += 1;
                        }
                    }
                    _ => {}
                }
            }
            net.cycle();
            if net.holders() > 1 {
                overlap += CYCLE;
                worst_overlap = worst_overlap.max(overlap);
            } else {
                overlap = 0;
            }
        }
    }
    eprintln!(
        "booking, 20% loss, 10 seeds x 300 s: {grants} holds, worst overlap {worst_overlap} ms"
    );
    assert!(grants > 100, "the ball changed hands only {grants} times");
    assert!(
        worst_overlap <= period,
        "two holders for {worst_overlap} ms (period {period} ms)"
    );
}

#[test]
fn concurrent_requests_agree_on_one_winner_and_releases_propagate() {
    let mut net = Net::new(&[2, 3, 4], 0.0, 1);
    for _ in 0..10 {
        net.cycle();
    }
    // 3 and 4 ask in the same cycle: the tie goes to the lower number.
    net.robots[1].book(net.now);
    net.robots[2].book(net.now);
    for _ in 0..15 {
        net.cycle();
    }
    assert_eq!(net.robots[1].booking(), BookingState::Holding);
    assert_eq!(net.robots[2].booking(), BookingState::Requesting);
    for r in &net.robots {
        assert_eq!(r.holder(net.now), Some(3));
    }
    // Released: 4 gets it, and everyone learns.
    net.robots[1].release();
    for _ in 0..15 {
        net.cycle();
    }
    assert_eq!(net.robots[2].booking(), BookingState::Holding);
    for r in &net.robots {
        assert_eq!(r.holder(net.now), Some(4));
    }
    // The holder falls silent: after the timeout its hold lapses.
    let silent = net.robots.remove(2);
    net.own.remove(2);
    assert_eq!(silent.booking(), BookingState::Holding);
    net.robots[0].book(net.now);
    let asked = net.now;
    while net.robots[0].booking() != BookingState::Holding {
        net.cycle();
        assert!(
            net.now - asked < 5000,
            "never granted after the holder went silent"
        );
    }
    assert!(net.now - asked >= TcmConfig::new(5, 2).mate_timeout_ms - 500);
}

#[test]
fn roles_stay_unique_with_a_fifth_of_the_messages_lost() {
    let mut bad = 0;
    let mut total = 0;
    let mut switches = 0;
    for seed in 1..=5 {
        let mut net = Net::new(&[1, 2, 3, 4], 0.2, seed);
        for k in 0..3000 {
            // The field players wander; their distances to the ball cross.
            for p in 1..4 {
                let d = net.own[p].ball_distance.unwrap_or(0.0);
                let step = net.rng.normal(0.0, 60.0);
                net.own[p].ball_distance = Some((d + step).clamp(100.0, 5000.0));
            }
            net.cycle();
            if k > 20 {
                total += 1;
                if net.attackers() != 1 {
                    bad += 1;
                }
            }
            assert_eq!(net.robots[0].role(), Role::Goalkeeper);
        }
        switches += net
            .robots
            .iter()
            .map(|r| r.stats.role_switches)
            .sum::<u64>();
    }
    let share = f64::from(bad) / f64::from(total);
    eprintln!(
        "roles, 20% loss, 5 seeds x 300 s: {switches} switches, zero or two attackers {:.2}% of cycles",
        share * 100.0
    );
    assert!(switches > 20, "roles never changed ({switches})");
    assert!(
        share < 0.05,
        "zero or two attackers {:.1}% of the time",
        share * 100.0
    );
}

#[test]
fn a_spent_budget_keeps_the_silent_team_and_grants_no_new_booking() {
    let own = OwnState::default();
    let mut t = TeamState::new(TcmConfig::new(5, 2));
    let holder = TeamMessage {
        booking: BookingState::Holding,
        ..mate(3, Role::Supporter, 2000, 0)
    };
    t.receive(holder, 0);
    // The budget is gone: nobody may send any more.
    t.set_budget(0, 200);
    t.book(1000);
    for k in 0..600u64 {
        t.update(1000 + k * CYCLE, &own);
    }
    // A minute later the silent holder still counts, so we never hold.
    assert_eq!(t.mates(61_000).count(), 1, "the mate is silent, not gone");
    assert_eq!(t.booking(), BookingState::Requesting);
    // With a budget the silent mate lapses and the ball is ours.
    t.set_budget(500, 200);
    for k in 0..100u64 {
        t.update(61_000 + k * CYCLE, &own);
    }
    assert_eq!(t.booking(), BookingState::Holding);
}

#[test]
fn the_budget_stretches_the_period_and_a_spent_budget_stops_sending() {
    let own = OwnState::default();
    let mut t = TeamState::new(TcmConfig::new(5, 2));
    // 100 messages left for 2 robots (us and one mate) over 100 s:
    // 80 planned (a fifth is headroom for early messages), one every
    // 2.5 s each.
    t.receive(mate(3, Role::Supporter, 2000, 0), 0);
    t.set_budget(100, 100);
    let sent = (0..200u64)
        .filter(|k| t.outgoing(k * CYCLE, &own).is_some())
        .count();
    assert_eq!(sent, 8, "20 s at one message per 2.5 s");
    // A spent budget, or the last few messages kept in reserve
    // (two a robot): silence.
    for left in [0, 4] {
        t.set_budget(left, 100);
        assert!((0..50u64).all(|k| t.outgoing(30_000 + k * CYCLE, &own).is_none()));
    }
    t.set_budget(5, 1);
    assert!((0..50u64).any(|k| t.outgoing(40_000 + k * CYCLE, &own).is_some()));
    // Other teams' messages and our own echo are not teammates.
    t.receive(
        TeamMessage {
            team: 6,
            player: 4,
            ..TeamMessage::default()
        },
        0,
    );
    t.receive(
        TeamMessage {
            team: 5,
            player: 2,
            ..TeamMessage::default()
        },
        0,
    );
    assert_eq!(t.stats.ignored, 2);
}

#[test]
fn a_teammate_whose_own_sighting_is_old_still_counts_by_its_distance() {
    // Three field players all claim the attacker; the nearest keeps it
    // even when the others saw the ball long ago themselves.
    let mut t = TeamState::new(TcmConfig::new(5, 3));
    let own = OwnState {
        ball_distance: Some(411.0),
        ball: Some((0.0, 0.0, 90_000, 1.0)),
        ..OwnState::default()
    };
    t.role = Role::Attacker;
    let sent = t.outgoing(0, &own).unwrap();
    assert_eq!(sent.ball_age_ms, BALL_UNKNOWN - 1, "old, not unknown");
    for (p, d) in [(1u8, 3700u16), (2, 400), (4, 410)] {
        t.receive(
            TeamMessage {
                team: 5,
                player: p,
                role: Some(if p == 1 {
                    Role::Goalkeeper
                } else {
                    Role::Attacker
                }),
                ball_distance: d,
                ball_age_ms: BALL_UNKNOWN - 1,
                ..TeamMessage::default()
            },
            100,
        );
    }
    t.update(200, &own);
    assert_ne!(t.role(), Role::Attacker, "player 2 is nearer");
}

fn mate(player: u8, role: Role, ball_distance: u16, x: i16) -> TeamMessage {
    TeamMessage {
        team: 5,
        player,
        role: Some(role),
        ball_distance,
        x,
        ball_age_ms: 0,
        ..TeamMessage::default()
    }
}

/// Player 2 of a team whose budget allows one message every 4 s each
/// (1200 messages over 1200 s for 4 robots), having heard player 3
/// attack 2 m from the ball and player 4 support 2.5 m from it, and sent
/// its first message as `own`.
fn sparse_team(own: &OwnState) -> TeamState {
    let mut t = TeamState::new(TcmConfig::new(5, 2));
    t.set_budget(1200, 1200);
    hear_the_others(&mut t, 0);
    t.update(0, own);
    assert!(t.outgoing(0, own).is_some());
    t
}

/// Players 3 and 4 of `sparse_team` say the same again at `now`.
fn hear_the_others(t: &mut TeamState, now: u64) {
    t.receive(mate(3, Role::Attacker, 2000, 0), now);
    t.receive(mate(4, Role::Supporter, 2500, 0), now);
}

#[test]
fn gaining_or_losing_the_attacker_goes_out_at_once_and_twice() {
    let mut own = OwnState {
        ball_distance: Some(3000.0),
        ..OwnState::default()
    };
    let mut t = sparse_team(&own);
    assert_ne!(t.role(), Role::Attacker);
    // Settle: regular messages only.
    for k in 1..50u64 {
        t.update(k * CYCLE, &own);
        t.outgoing(k * CYCLE, &own);
    }
    // Now we are far nearer the ball: once the team has been told, and
    // the takeover time has passed, we attack, and say so at once, and
    // again.
    own.ball_distance = Some(300.0);
    let mut sent = Vec::new();
    for k in 50..150u64 {
        let now = k * CYCLE;
        hear_the_others(&mut t, now);
        t.update(now, &own);
        if t.outgoing(now, &own).is_some() {
            sent.push(now);
        }
    }
    assert_eq!(t.role(), Role::Attacker);
    let gaps: Vec<u64> = sent.windows(2).map(|w| w[1] - w[0]).collect();
    // The message that tells the new distance, early (our figures moved by
    // more than the margin: half the budget's period after the last); the
    // change once the team has known it for the takeover time; its repeat
    // 300 ms after that; then the budget's period.
    let takeover = t.config.takeover_ms;
    assert!(sent[0] <= 50 * CYCLE + 2000, "sent at {sent:?}");
    assert_eq!(gaps[..2], [takeover + CYCLE, 300], "sent at {sent:?}");
    assert!(gaps[2] >= 2000, "sent at {sent:?}");
}

#[test]
fn two_robots_level_with_each_other_do_not_swap_the_defender() {
    let mut t = TeamState::new(TcmConfig::new(5, 3));
    let mut own = OwnState {
        ball_distance: Some(2000.0),
        x: -1500.0,
        ..OwnState::default()
    };
    t.receive(mate(2, Role::Attacker, 300, 0), 0);
    t.receive(mate(4, Role::Supporter, 2100, -1400), 0);
    t.update(0, &own);
    assert_eq!(t.role(), Role::Defender, "furthest back");
    let mut switches = 0;
    for k in 1..100u64 {
        // The two wander 300 mm either side of each other.
        own.x = -1500.0 + if k % 2 == 0 { 150.0 } else { -150.0 };
        t.told = Some(own);
        t.receive(mate(2, Role::Attacker, 300, 0), k * CYCLE);
        t.receive(mate(4, Role::Supporter, 2100, -1400), k * CYCLE);
        let before = t.role();
        t.update(k * CYCLE, &own);
        switches += u32::from(t.role() != before);
    }
    assert_eq!(switches, 0);
    // Further back by more than the defender's margin: the other defends.
    t.receive(mate(4, Role::Supporter, 2100, -2800), 10_000);
    own.x = -1500.0;
    t.told = Some(own);
    t.update(10_000, &own);
    assert_eq!(t.role(), Role::Supporter);
}

#[test]
fn the_defender_keeps_its_role_unless_another_is_far_further_back() {
    let mut t = TeamState::new(TcmConfig::new(5, 3));
    let mut own = OwnState {
        ball_distance: Some(2000.0),
        x: -1500.0,
        ..OwnState::default()
    };
    t.receive(mate(2, Role::Attacker, 300, 0), 0);
    t.receive(mate(4, Role::Supporter, 2100, -1400), 0);
    t.update(0, &own);
    assert_eq!(t.role(), Role::Defender, "furthest back");
    // (Player 3 starts as the supporter: taking the defender is a switch.)
    assert_eq!(t.stats.defender_supporter_switches, 1);
    // The supporter drops a metre behind us and comes back, again and
    // again: the back line stays as it is (a 400 mm margin swapped here).
    let mut switches = 0;
    for k in 1..100u64 {
        let x = if k % 2 == 0 { -2500 } else { -1400 };
        t.told = Some(own);
        t.receive(mate(2, Role::Attacker, 300, 0), k * CYCLE);
        t.receive(mate(4, Role::Supporter, 2100, x), k * CYCLE);
        let before = t.role();
        t.update(k * CYCLE, &own);
        switches += u32::from(t.role() != before);
    }
    assert_eq!(switches, 0);
    assert_eq!(t.stats.defender_supporter_switches, 1);
    // Further back by more than the defender's margin: it defends.
    own.x = -1000.0;
    t.told = Some(own);
    t.receive(mate(4, Role::Supporter, 2100, -2300), 10_000);
    t.update(10_000, &own);
    assert_eq!(t.role(), Role::Supporter);
    assert_eq!(t.stats.defender_supporter_switches, 2);
}

#[test]
fn the_attacker_keeps_its_role_unless_another_is_nearer_by_the_margin() {
    let margin = TcmConfig::new(5, 2).role_hysteresis_mm;
    let mut t = TeamState::new(TcmConfig::new(5, 2));
    let mut own = OwnState {
        ball_distance: Some(1000.0),
        x: 0.0,
        ..OwnState::default()
    };
    t.receive(mate(3, Role::Supporter, 1500, -500), 0);
    t.receive(mate(4, Role::Defender, 2500, -2000), 0);
    t.told = Some(own);
    t.update(0, &own);
    assert_eq!(t.role(), Role::Attacker, "nearest the ball");
    // The supporter closes in and falls back, up to just inside the
    // margin nearer than we are: we keep attacking all along.
    let inside = 1000.0 - margin + 50.0;
    let mut switches = 0;
    for k in 1..100u64 {
        let d = if k % 2 == 0 { inside } else { 1300.0 };
        t.told = Some(own);
        t.receive(mate(3, Role::Supporter, d as u16, -500), k * CYCLE);
        t.receive(mate(4, Role::Defender, 2500, -2000), k * CYCLE);
        let before = t.role();
        t.update(k * CYCLE, &own);
        switches += u32::from(t.role() != before);
    }
    assert_eq!(switches, 0, "inside the margin of {margin} mm");
    assert_eq!(t.role(), Role::Attacker);
    // Nearer by more than the margin, but not for the takeover time (it
    // falls back inside the margin once): we keep attacking.
    let takeover = t.config.takeover_ms;
    let beyond = 1000.0 - margin - 50.0;
    let mut now = 10_000;
    let at = |t: &mut TeamState, now: u64, d: f64| {
        t.receive(mate(3, Role::Supporter, d as u16, -500), now);
        t.receive(mate(4, Role::Defender, 2500, -2000), now);
        t.update(now, &own);
        t.role()
    };
    while now < 10_000 + takeover - CYCLE {
        assert_eq!(at(&mut t, now, beyond), Role::Attacker, "at {now} ms");
        now += CYCLE;
    }
    assert_eq!(at(&mut t, now, inside), Role::Attacker);
    now += CYCLE;
    // Then nearer by more than the margin for the takeover time: the
    // supporter takes over, and we keep the role it left.
    let from = now;
    while now < from + takeover {
        assert_eq!(at(&mut t, now, beyond), Role::Attacker, "at {now} ms");
        now += CYCLE;
    }
    assert_eq!(at(&mut t, now, beyond), Role::Supporter, "at {now} ms");
    // And the new attacker keeps it in turn: we come back a little
    // nearer than it is, but not by the margin.
    own.ball_distance = Some(beyond - margin + 50.0);
    t.told = Some(own);
    now += CYCLE;
    t.receive(mate(3, Role::Attacker, beyond as u16, -500), now);
    t.update(now, &own);
    assert_eq!(t.role(), Role::Supporter);
}

#[test]
fn a_robot_whose_figures_moved_tells_the_team_before_it_changes_role() {
    // We tell the team we are 300 mm from the ball, then the ball is
    // kicked 3 m away. On what we told, we would take the attacker over
    // once the takeover time is up — and hand it back as soon as our next
    // message said 3 m. Messages are sparse: one every 4 s by the budget.
    let near = OwnState {
        ball_distance: Some(300.0),
        ..OwnState::default()
    };
    let far = OwnState {
        ball_distance: Some(3300.0),
        ..near
    };
    let mut t = sparse_team(&near);
    let mut told_far = None;
    for k in 1..60u64 {
        let now = k * CYCLE;
        hear_the_others(&mut t, now);
        t.update(now, &far);
        assert_ne!(t.role(), Role::Attacker, "at {now} ms");
        if let Some(m) = t.outgoing(now, &far)
            && told_far.is_none()
        {
            assert_eq!(m.ball_distance, 3300);
            told_far = Some(now);
        }
    }
    assert_eq!(t.stats.role_switches, 0);
    // Early: half the budget's period, not the whole of it.
    assert!(told_far.is_some_and(|at| at <= 2000), "{told_far:?}");
}

#[test]
fn the_roles_hold_while_the_game_stands_for_a_kick_off() {
    let mut t = TeamState::new(TcmConfig::new(5, 2));
    let mut own = OwnState {
        ball_distance: Some(3000.0),
        x: -1000.0,
        stopped: true,
        ..OwnState::default()
    };
    t.told = Some(own);
    // Player 2 defends from the start; in READY the others say it is
    // furthest from the ball and not the furthest back.
    for k in 0..50u64 {
        t.receive(mate(3, Role::Supporter, 500, -2500), k * CYCLE);
        t.receive(mate(4, Role::Attacker, 400, 0), k * CYCLE);
        t.update(k * CYCLE, &own);
        assert_eq!(t.role(), Role::Defender, "{k}");
    }
    assert_eq!(t.stats.role_switches, 0);
    // Play: the roles follow the allocation again.
    own.stopped = false;
    t.receive(mate(3, Role::Supporter, 500, -2500), 5_000);
    t.receive(mate(4, Role::Attacker, 400, 0), 5_000);
    t.update(5_000, &own);
    assert_eq!(t.role(), Role::Supporter);
}

#[test]
fn a_team_starts_from_its_numbers_roles_with_one_attacker_from_the_first_cycle() {
    let mut net = Net::new(&[1, 2, 3, 4], 0.0, 1);
    // Player 4 nearest the ball, player 2 furthest back: the allocation
    // agrees with the starting roles.
    for (own, p) in net.own.iter_mut().zip(1..=4u8) {
        own.x = -1000.0 * f64::from(6 - p);
        own.ball_distance = Some(1000.0 * f64::from(6 - p));
    }
    for k in 0..50 {
        net.cycle();
        assert_eq!(net.attackers(), 1, "cycle {k}");
        let roles: Vec<Role> = net.robots.iter().map(TeamState::role).collect();
        assert_eq!(
            roles,
            [
                Role::Goalkeeper,
                Role::Defender,
                Role::Supporter,
                Role::Attacker
            ],
            "cycle {k}"
        );
    }
    let switches: u64 = net.robots.iter().map(|r| r.stats.role_switches).sum();
    assert_eq!(switches, 0, "starting roles are not switches");
}

#[test]
fn a_robot_that_never_hears_its_team_attacks_once_the_mates_would_have_timed_out() {
    let config = TcmConfig::new(5, 2);
    let mut t = TeamState::new(config);
    let own = OwnState {
        ball_distance: Some(1500.0),
        ..OwnState::default()
    };
    let start = 7_000;
    t.update(start, &own);
    assert_eq!(t.role(), Role::Defender, "player 2 starts as the defender");
    t.update(start + config.mate_timeout_ms - CYCLE, &own);
    assert_eq!(t.role(), Role::Defender, "still waiting for the team");
    t.update(start + config.mate_timeout_ms, &own);
    assert_eq!(t.role(), Role::Attacker, "alone: it attacks");
    assert_eq!(t.stats.role_switches, 1);
}

/// A message that claims a player number the team does not have (0, a
/// number past the team's size, our own) is no teammate's.
#[test]
fn messages_only_count_from_the_team_s_own_player_numbers() {
    let mut t = TeamState::new(TcmConfig {
        players: 4,
        ..TcmConfig::new(5, 2)
    });
    for forged in [0u8, 2, 5, 200] {
        t.receive(mate(forged, Role::Attacker, 500, 0), 0);
    }
    assert_eq!(t.mates(0).count(), 0);
    assert_eq!(t.stats.ignored, 4);
    for real in [1u8, 3, 4] {
        t.receive(mate(real, Role::Supporter, 1500, 0), 0);
    }
    let heard: Vec<u8> = t.mates(0).map(|m| m.msg.player).collect();
    assert_eq!(heard, [1, 3, 4]);
}
