//! The moments of a recording worth jumping to, found in its telemetry
//! and log: script errors, HFSM transitions, breakpoint hits, goals,
//! kick-offs, two attackers of one team at once, and two robots of one
//! team each holding the ball booking. Each is marked where it begins
//! (a run of cycles with two attackers is one mark).

use std::collections::BTreeMap;

use protocol::robot_to_studio::LogLevel;

use crate::history::{LogEntry, Sample};

/// What a mark is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Mark {
    ScriptError,
    Transition,
    /// The robot's debugger paused it.
    Breakpoint,
    /// The game went from playing to ready: a goal was scored.
    Goal,
    /// The game went from set to playing.
    KickOff,
    /// Two robots of one team were attackers at once.
    TwoAttackers,
    /// Two robots of one team each held the ball booking.
    BookingOverlap,
    /// A moment a user named.
    Bookmark,
    /// Where a replay with the user's edits starts to decide otherwise
    /// than the recording.
    Divergence,
}

impl Mark {
    pub const ALL: [Mark; 9] = [
        Mark::ScriptError,
        Mark::Transition,
        Mark::Breakpoint,
        Mark::Goal,
        Mark::KickOff,
        Mark::TwoAttackers,
        Mark::BookingOverlap,
        Mark::Bookmark,
        Mark::Divergence,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Mark::ScriptError => "script error",
            Mark::Transition => "HFSM transition",
            Mark::Breakpoint => "breakpoint hit",
            Mark::Goal => "goal",
            Mark::KickOff => "kick-off",
            Mark::TwoAttackers => "two attackers",
            Mark::BookingOverlap => "booking overlap",
            Mark::Bookmark => "bookmark",
            Mark::Divergence => "divergence of my edits",
        }
    }
}

/// (time, robot, what) of every mark, in time order.
pub fn detect(robots: &BTreeMap<u32, Vec<Sample>>, logs: &[LogEntry]) -> Vec<(u64, u32, Mark)> {
    let mut marks: Vec<(u64, u32, Mark)> = logs
        .iter()
        .filter(|l| l.line.level == LogLevel::Error)
        .map(|l| (l.received_ms, l.robot, Mark::ScriptError))
        .collect();
    for (id, frames) in robots {
        for w in frames.windows(2) {
            let (a, b) = (&w[0].frame, &w[1].frame);
            let at = w[1].received_ms;
            if a.hfsm_path != b.hfsm_path {
                marks.push((at, *id, Mark::Transition));
            }
            if a.paused.is_none() && b.paused.is_some() {
                marks.push((at, *id, Mark::Breakpoint));
            }
            match (a.game_state.as_str(), b.game_state.as_str()) {
                ("PLAYING", "READY") => marks.push((at, *id, Mark::Goal)),
                ("SET", "PLAYING") => marks.push((at, *id, Mark::KickOff)),
                _ => {}
            }
        }
    }
    // Goals and kick-offs are the game's: once, whichever robot saw them.
    dedupe_game_marks(&mut marks);
    marks.extend(team_conflicts(robots));
    marks.sort_unstable_by_key(|m| (m.0, m.1, m.2));
    marks
}

/// Keep one goal (kick-off) mark per second: every robot sees the same one.
fn dedupe_game_marks(marks: &mut Vec<(u64, u32, Mark)>) {
    marks.sort_unstable_by_key(|m| (m.2, m.0));
    let mut last: Option<(Mark, u64)> = None;
    marks.retain(|&(t, _, kind)| {
        if !matches!(kind, Mark::Goal | Mark::KickOff) {
            return true;
        }
        let keep = !matches!(last, Some((k, at)) if k == kind && t < at + 1000);
        if keep {
            last = Some((kind, t));
        }
        keep
    });
}

/// Two attackers, and two holders of the booking, within one team: at
/// each frame of a robot, the teammates' frames of that moment are looked
/// at; a mark where a conflict begins.
fn team_conflicts(robots: &BTreeMap<u32, Vec<Sample>>) -> Vec<(u64, u32, Mark)> {
    let mut marks = Vec::new();
    let side_of = |frames: &[Sample]| frames.iter().find_map(|s| s.frame.side.clone());
    let sides: BTreeMap<u32, Option<String>> =
        robots.iter().map(|(id, f)| (*id, side_of(f))).collect();
    let frame_at = |id: u32, t: u64| {
        let f = robots.get(&id)?;
        let i = f.partition_point(|s| s.received_ms <= t);
        // Only a frame of the last half second counts as "at that moment".
        f.get(i.checked_sub(1)?)
            .filter(|s| s.received_ms + 500 >= t)
    };
    for (id, frames) in robots {
        let Some(side) = &sides[id] else { continue };
        let mates: Vec<u32> = sides
            .iter()
            .filter(|(other, s)| *other > id && s.as_ref() == Some(side))
            .map(|(other, _)| *other)
            .collect();
        if mates.is_empty() {
            continue;
        }
        let (mut attackers, mut booked) = (false, false);
        for s in frames {
            let me = &s.frame;
            let (mut two_attackers, mut two_booked) = (false, false);
            for mate in &mates {
                let Some(other) = frame_at(*mate, s.received_ms) else {
                    continue;
                };
                let o = &other.frame;
                if me.game_state == "PLAYING" && me.role == "attacker" && o.role == "attacker" {
                    two_attackers = true;
                }
                let holds = |f: &protocol::telemetry::TelemetryView| {
                    f.ball_booked
                        && f.ball_owner.is_some()
                        && f.ball_owner == f.player.map(u32::from)
                };
                if holds(me) && holds(o) {
                    two_booked = true;
                }
            }
            if two_attackers && !attackers {
                marks.push((s.received_ms, *id, Mark::TwoAttackers));
            }
            if two_booked && !booked {
                marks.push((s.received_ms, *id, Mark::BookingOverlap));
            }
            (attackers, booked) = (two_attackers, two_booked);
        }
    }
    marks
}

#[cfg(test)]
mod tests {
    use super::*;
    use protocol::telemetry::{TelemetryFrame, TelemetryView};
    use std::sync::Arc;

    struct F {
        state: &'static str,
        role: &'static str,
        holder: Option<u32>,
        paused: bool,
    }

    fn frames(player: u8, side: &str, script: &[F]) -> Vec<Sample> {
        script
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let t = TelemetryFrame {
                    state: f.state.into(),
                    role: f.role.into(),
                    book: (f.holder.is_some(), f.holder),
                    paused: f.paused.then(|| "paused by the studio".into()),
                    who: Some((side.into(), player)),
                    ..TelemetryFrame::default()
                };
                Sample {
                    received_ms: 1000 + 100 * i as u64,
                    frame: Arc::new(TelemetryView::from(&t)),
                }
            })
            .collect()
    }

    #[test]
    fn game_moments_and_team_conflicts_are_marked_where_they_begin() {
        let f = |state, role, holder, paused| F {
            state,
            role,
            holder,
            paused,
        };
        // Robot 2 (home, player 2) and robot 3 (home, player 3); robot 9
        // plays for the other side and is always an attacker.
        let two = frames(
            2,
            "home",
            &[
                f("SET", "attacker", None, false),
                f("PLAYING", "attacker", None, false),
                f("PLAYING", "attacker", Some(2), false),
                f("PLAYING", "attacker", Some(2), true),
                f("READY", "attacker", None, true),
            ],
        );
        let three = frames(
            3,
            "home",
            &[
                f("SET", "supporter", None, false),
                f("PLAYING", "attacker", None, false),
                f("PLAYING", "attacker", Some(3), false),
                f("PLAYING", "supporter", Some(3), false),
                f("READY", "supporter", None, false),
            ],
        );
        let nine = frames(
            9,
            "away",
            &[
                f("SET", "attacker", Some(9), false),
                f("PLAYING", "attacker", Some(9), false),
                f("PLAYING", "attacker", Some(9), false),
                f("PLAYING", "attacker", Some(9), false),
                f("READY", "attacker", Some(9), false),
            ],
        );
        let robots = BTreeMap::from([(2, two), (3, three), (9, nine)]);
        let marks = detect(&robots, &[]);
        let of = |kind: Mark| -> Vec<(u64, u32)> {
            marks
                .iter()
                .filter(|m| m.2 == kind)
                .map(|m| (m.0, m.1))
                .collect()
        };
        // Once per game event, whichever robots saw it.
        assert_eq!(of(Mark::KickOff).len(), 1);
        assert_eq!(of(Mark::KickOff)[0].0, 1100);
        assert_eq!(of(Mark::Goal).len(), 1);
        assert_eq!(of(Mark::Goal)[0].0, 1400);
        // Two home attackers from 1100 to 1200: one mark; the away
        // attacker is no conflict.
        assert_eq!(of(Mark::TwoAttackers), [(1100, 2)]);
        // Both home robots hold the booking at 1200 and 1300: one mark.
        assert_eq!(of(Mark::BookingOverlap), [(1200, 2)]);
        assert_eq!(of(Mark::Breakpoint), [(1300, 2)]);
    }
}
