//! A cycle's record as a telemetry frame and log lines.

use protocol::robot_to_studio::{LogLevel, LogLine};
use protocol::telemetry::{TelemetryFrame, TreeNode, round1, round2};

use crate::cycle::CycleRecord;
use crate::hbm::HbmNode;

fn tree(n: &HbmNode) -> TreeNode {
    TreeNode(
        n.behavior.clone(),
        round2(n.activation),
        n.children.iter().map(tree).collect(),
    )
}

/// The rules of the behaviors that ran, top behavior first (so a frame
/// that must shrink loses the deepest behaviors' rules first).
fn rules(top: &HbmNode) -> Vec<(String, u32, String, String, f64)> {
    let mut out = Vec::new();
    let mut queue = std::collections::VecDeque::from([top]);
    while let Some(n) = queue.pop_front() {
        if !n.ran {
            continue;
        }
        for (i, r) in n.rules.iter().enumerate() {
            out.push((
                n.behavior.clone(),
                i as u32 + 1,
                r.var.name().to_owned(),
                r.term.clone(),
                round2(r.truth),
            ));
        }
        queue.extend(n.children.iter());
    }
    out
}

/// The frame for `record` (sequence and send time are set by the link).
pub fn frame(
    record: &CycleRecord,
    robot: u32,
    script_errors: u64,
    stopped: bool,
) -> TelemetryFrame {
    let g = &record.gs;
    TelemetryFrame {
        seq: record.cycle,
        sent: 0,
        robot,
        cycle: record.cycle,
        t: record.t_ms,
        beh: record.behavior.clone(),
        path: record.hfsm_path.clone(),
        tested: record
            .hfsm_transitions
            .iter()
            .map(|t| (t.level, t.name.clone(), t.result))
            .collect(),
        state: record.game_state.name().to_owned(),
        role: record.role.name().to_owned(),
        book: record
            .team
            .as_ref()
            .map_or((false, None), |t| (t.ball_holder.is_some(), t.ball_holder)),
        lps: record
            .lps
            .iter()
            .map(|e| {
                let v = &e.view;
                [
                    round1(v.rho),
                    round1(v.theta),
                    round2(v.anchoring),
                    f64::from(u8::from(v.seen)),
                    v.age as f64,
                    round2(e.need),
                ]
            })
            .collect(),
        fix: record.fixation.map(|o| o.name().to_owned()),
        scan: record.scanning,
        pan: round1(record.head_pan),
        pose: [
            round1(g.x),
            round1(g.y),
            round1(g.theta),
            round2(g.quality),
            round1(g.sx),
            round1(g.sy),
            round1(g.stheta),
        ],
        ball: [
            round1(record.ball.x),
            round1(record.ball.y),
            round2(record.ball.quality),
        ],
        bsrc: record.ball.source.name().to_owned(),
        bvel: [round1(record.ball_vel.vx), round1(record.ball_vel.vy)],
        mates: record
            .team
            .as_ref()
            .map(|t| t.mates.clone())
            .unwrap_or_default(),
        sp: [
            round1(record.setpoints.vlin),
            round1(record.setpoints.vlat),
            round1(record.setpoints.vrot),
        ],
        app: [
            round1(record.applied.vlin),
            round1(record.applied.vlat),
            round1(record.applied.vrot),
        ],
        kick: record
            .applied
            .kick
            .or(record.setpoints.kick)
            .map(|k| k.name().to_owned()),
        tree: record.hbm.as_ref().map(tree),
        rules: record.hbm.as_ref().map(rules).unwrap_or_default(),
        watch: Vec::new(),
        globals: Vec::new(),
        globals_n: 0,
        who: None,
        cyc_us: record.cycle_us,
        errs: script_errors,
        lua: record.lua_instructions,
        stopped,
        paused: None,
        drops: 0,
        truth: None,
        body: record
            .body
            .as_ref()
            .map(|b| protocol::telemetry::BodyReport {
                halted: b.halted.clone(),
                dropped: b.dropped,
                last_dropped: b.last_dropped.clone(),
            }),
    }
}

/// Log lines of a cycle: prints, script errors, script events.
pub fn log_lines(record: &CycleRecord) -> Vec<LogLine> {
    let mut out = Vec::new();
    let behavior = (!record.behavior.is_empty()).then(|| record.behavior.clone());
    for text in &record.log {
        out.push(LogLine {
            t_ms: record.t_ms,
            level: LogLevel::Print,
            behavior: behavior.clone(),
            text: text.clone(),
        });
    }
    for e in &record.errors {
        out.push(LogLine {
            t_ms: record.t_ms,
            level: LogLevel::Error,
            behavior: Some(e.behavior.clone()),
            text: e.to_string(),
        });
    }
    for ev in &record.script_events {
        out.push(LogLine {
            t_ms: record.t_ms,
            level: if ev.is_error() {
                LogLevel::Error
            } else {
                LogLevel::Info
            },
            behavior: None,
            text: ev.text(),
        });
    }
    out
}
