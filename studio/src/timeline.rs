//! Timelines: what a robot was doing over time, as lanes of segments —
//! the HFSM's active state at each level, the behavior, the role and the
//! ball booking — built from its telemetry frames (live from the history,
//! or a whole recording). No UI here: the window draws them.

use crate::history::Sample;

/// A stretch of time with one value, `[from_ms, to_ms)`, receive time.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Segment {
    pub from_ms: u64,
    pub to_ms: u64,
    pub value: String,
}

/// One lane of a robot's timeline.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Lane {
    pub name: String,
    pub segments: Vec<Segment>,
}

/// A gap between two frames longer than this ends a segment (no data).
pub const GAP_MS: u64 = 1000;
/// How long the last frame's value is drawn for, ms (one cycle).
const LAST_MS: u64 = 100;
/// HFSM levels shown at most.
pub const MAX_LEVELS: usize = 4;

/// What a frame says on each lane: HFSM levels 1.., behavior, role,
/// booking.
fn values(f: &protocol::telemetry::TelemetryView, levels: usize) -> Vec<String> {
    let path: Vec<&str> = f
        .hfsm_path
        .as_deref()
        .map(|p| p.split('/').skip(1).collect())
        .unwrap_or_default();
    let mut out: Vec<String> = (0..levels)
        .map(|i| path.get(i).copied().unwrap_or_default().to_owned())
        .collect();
    out.push(f.behavior.clone());
    out.push(f.role.clone());
    let booking = match (f.ball_booked, f.ball_owner, f.player) {
        (true, Some(owner), Some(me)) if owner == u32::from(me) => "holds the ball".to_owned(),
        (true, Some(owner), _) => format!("booked by {owner}"),
        _ => String::new(),
    };
    out.push(booking);
    out
}

/// The lanes of a robot's frames (in receive-time order).
pub fn lanes<'a>(frames: impl Iterator<Item = &'a Sample> + Clone) -> Vec<Lane> {
    // As many HFSM lanes as the deepest path has levels (at most MAX_LEVELS).
    let levels = frames
        .clone()
        .filter_map(|s| s.frame.hfsm_path.as_deref())
        .map(|p| p.split('/').count().saturating_sub(1))
        .max()
        .unwrap_or(0)
        .min(MAX_LEVELS);
    let mut names: Vec<String> = (1..=levels).map(|l| format!("HFSM {l}")).collect();
    names.extend(["behavior", "role", "booking"].map(str::to_owned));
    let mut lanes: Vec<Lane> = names
        .into_iter()
        .map(|name| Lane {
            name,
            segments: Vec::new(),
        })
        .collect();
    let mut last_at: Option<u64> = None;
    for s in frames {
        let at = s.received_ms;
        let gap = last_at.is_some_and(|l| at > l + GAP_MS);
        for (lane, value) in lanes.iter_mut().zip(values(&s.frame, levels)) {
            extend(lane, at, gap, value);
        }
        last_at = Some(at);
    }
    drop_empty(&mut lanes);
    lanes
}

/// The lane goes on with `value` at `at` (after a gap in the data, a
/// segment ends where the data did).
pub fn extend(lane: &mut Lane, at: u64, gap: bool, value: String) {
    match lane.segments.last_mut() {
        Some(seg) if !gap && seg.value == value => seg.to_ms = at + LAST_MS,
        Some(seg) => {
            if !gap {
                seg.to_ms = at;
            }
            lane.segments.push(Segment {
                from_ms: at,
                to_ms: at + LAST_MS,
                value,
            });
        }
        None => lane.segments.push(Segment {
            from_ms: at,
            to_ms: at + LAST_MS,
            value,
        }),
    }
}

/// Empty values (no state at that level, no booking) are not drawn.
pub fn drop_empty(lanes: &mut [Lane]) {
    for lane in lanes {
        lane.segments.retain(|s| !s.value.is_empty());
    }
}

/// The segment of `lane` at `t_ms`, if any.
pub fn at(lane: &Lane, t_ms: u64) -> Option<&Segment> {
    let i = lane.segments.partition_point(|s| s.from_ms <= t_ms);
    lane.segments
        .get(i.checked_sub(1)?)
        .filter(|s| t_ms < s.to_ms)
}

#[cfg(test)]
mod tests {
    use super::*;
    use protocol::telemetry::{TelemetryFrame, TelemetryView};
    use std::sync::Arc;

    fn sample(at: u64, path: &str, behavior: &str, role: &str, holder: Option<u32>) -> Sample {
        let f = TelemetryFrame {
            path: Some(path.to_owned()),
            beh: behavior.to_owned(),
            role: role.to_owned(),
            book: (holder.is_some(), holder),
            who: Some(("home".into(), 2)),
            ..TelemetryFrame::default()
        };
        Sample {
            received_ms: at,
            frame: Arc::new(TelemetryView::from(&f)),
        }
    }

    #[test]
    fn lanes_run_length_encode_the_frames_and_break_at_gaps() {
        let frames = [
            sample(0, "Attacker/FaceBall", "faceball", "attacker", None),
            sample(100, "Attacker/FaceBall", "faceball", "attacker", Some(2)),
            sample(
                200,
                "Attacker/Score/Align",
                "alignbnet1",
                "attacker",
                Some(2),
            ),
            sample(
                300,
                "Attacker/Score/Align",
                "alignbnet1",
                "attacker",
                Some(3),
            ),
            // A gap of 5 s: the robot was not heard.
            sample(
                5300,
                "Attacker/Score/Align",
                "alignbnet1",
                "supporter",
                None,
            ),
        ];
        let lanes = lanes(frames.iter());
        let names: Vec<&str> = lanes.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, ["HFSM 1", "HFSM 2", "behavior", "role", "booking"]);
        let level1: Vec<(u64, u64, &str)> = lanes[0]
            .segments
            .iter()
            .map(|s| (s.from_ms, s.to_ms, s.value.as_str()))
            .collect();
        assert_eq!(
            level1,
            [
                (0, 200, "FaceBall"),
                (200, 400, "Score"),
                (5300, 5400, "Score")
            ]
        );
        assert_eq!(lanes[1].segments[0].value, "Align");
        assert_eq!(lanes[1].segments[0].from_ms, 200);
        let booking: Vec<&str> = lanes[4].segments.iter().map(|s| s.value.as_str()).collect();
        assert_eq!(booking, ["holds the ball", "booked by 3"]);
        assert_eq!(
            at(&lanes[3], 5350).map(|s| s.value.as_str()),
            Some("supporter")
        );
        assert!(at(&lanes[3], 2000).is_none(), "nothing in the gap");
    }
}
