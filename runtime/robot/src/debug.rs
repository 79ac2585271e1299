//! The robot's debugger: breakpoints checked after every cycle, and
//! pause / step / continue at cycle granularity.
//!
//! [`Debugger`] is owned by the [`crate::robot::Robot`]; it sees each
//! cycle's record after the cycle and decides whether the robot goes on.
//! A paused robot runs no cycle: its harness holds the body still (zero
//! walk, no kick — a real robot must not keep walking on its last
//! set-point) and, in a simulation, holds the world too, so stepping is
//! exact. Checking costs nothing while no breakpoint is set and nothing
//! is stepping.

use protocol::debug::{
    Breakpoint, BreakpointKind, BreakpointStatus, DebugCommand, DebugState, GsSnapshot,
    LpoSnapshot, MAX_BREAKPOINTS, MAX_STEP, MAX_WATCH, PauseReason, SetpointSnapshot,
    TransitionWhen,
};
use protocol::telemetry::{SetPointsView, TelemetryFrame, TelemetryView};
use serde_json::Value as Json;

use crate::cycle::CycleRecord;
use crate::lua::line_debug::{LinePause, Resume};

/// Where the debugger is.
#[derive(Debug, Clone, PartialEq)]
enum Run {
    Running,
    /// `left` more cycles, then pause.
    Stepping {
        left: u32,
    },
    /// A step inside a script: until the next pause in it, or the end of
    /// the cycle's scripts.
    SteppingLine,
    Paused(PauseReason),
}

/// A debug command's outcome: answer now, or once the step has run.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    Now,
    AfterStep,
}

#[derive(Debug)]
pub struct Debugger {
    breakpoints: Vec<BreakpointStatus>,
    run: Run,
    /// The HFSM path of the cycle before (for "entered").
    previous_path: Option<String>,
    watch: Vec<String>,
    /// The watch expressions' values after the last cycle.
    watch_values: Vec<Json>,
    /// Paused inside a script: where, with its stack.
    in_script: Option<LinePause>,
    /// How the paused script is to go on (taken by the robot's next tick).
    resume: Option<Resume>,
    /// What the debugger did on its own and must tell the studios (a
    /// condition removed because it ran out of its budget).
    notices: Vec<String>,
}

impl Default for Debugger {
    fn default() -> Self {
        Self {
            breakpoints: Vec::new(),
            run: Run::Running,
            previous_path: None,
            watch: Vec::new(),
            watch_values: Vec::new(),
            in_script: None,
            resume: None,
            notices: Vec::new(),
        }
    }
}

/// `path` is `prefix` or below it, by whole segments.
fn path_under(path: &str, prefix: &str) -> bool {
    let prefix = prefix.trim_end_matches('/');
    path == prefix
        || path
            .strip_prefix(prefix)
            .is_some_and(|rest| rest.starts_with('/'))
}

impl Debugger {
    pub fn is_paused(&self) -> bool {
        matches!(self.run, Run::Paused(_))
    }

    /// Why it is paused, in words.
    pub fn pause_detail(&self) -> Option<&str> {
        match &self.run {
            Run::Paused(r) => Some(&r.detail),
            _ => None,
        }
    }

    /// Whether a step is under way (its answer is still owed).
    pub fn is_stepping(&self) -> bool {
        matches!(self.run, Run::Stepping { .. } | Run::SteppingLine)
    }

    /// Where the scripts are paused, if they are.
    pub fn in_script(&self) -> Option<&LinePause> {
        self.in_script.as_ref()
    }

    /// How the script paused at a line goes on, once a command said so.
    pub fn take_resume(&mut self) -> Option<Resume> {
        self.resume.take()
    }

    /// The enabled line breakpoints (script, line), for the Lua state.
    pub fn line_breaks(&self) -> Vec<(String, u32)> {
        self.breakpoints
            .iter()
            .filter(|b| b.breakpoint.enabled)
            .filter_map(|b| match &b.breakpoint.kind {
                BreakpointKind::Line { script, line } => Some((script.clone(), *line)),
                _ => None,
            })
            .collect()
    }

    /// The scripts paused at a line (a breakpoint, or the end of a step
    /// inside them): the robot is paused, mid-cycle.
    pub fn paused_in_script(&mut self, pause: LinePause, cycle: u64) {
        let breakpoint = if pause.at_breakpoint {
            self.breakpoints.iter().position(|b| {
                b.breakpoint.enabled
                    && matches!(&b.breakpoint.kind,
                        BreakpointKind::Line { script, line } if *script == pause.script && *line == pause.line)
            })
        } else {
            None
        };
        if let Some(i) = breakpoint {
            let b = &mut self.breakpoints[i];
            b.hits += 1;
            if b.breakpoint.once {
                b.breakpoint.enabled = false;
            }
        }
        let at = format!(
            "{}.lua:{} (inside cycle {cycle}; the snapshot is cycle {}'s)",
            pause.script,
            pause.line,
            cycle.saturating_sub(1)
        );
        self.run = Run::Paused(match breakpoint {
            Some(i) => PauseReason {
                kind: "line".into(),
                breakpoint: Some(i),
                detail: format!("line breakpoint at {at}"),
            },
            None => PauseReason {
                kind: "step_line".into(),
                breakpoint: None,
                detail: format!("stepped to {at}"),
            },
        });
        self.resume = None;
        self.in_script = Some(pause);
    }

    /// A command that lets the paused script go on.
    fn let_go(&mut self, how: Resume) {
        if self.in_script.take().is_some() {
            self.resume = Some(how);
        }
    }

    /// Carry out a command; whether to answer it now or after the step.
    pub fn command(&mut self, command: DebugCommand) -> Result<Answer, String> {
        match command {
            DebugCommand::SetBreakpoints { breakpoints } => {
                if breakpoints.len() > MAX_BREAKPOINTS {
                    return Err(format!(
                        "{} breakpoints: a robot keeps at most {MAX_BREAKPOINTS}",
                        breakpoints.len()
                    ));
                }
                for (i, b) in breakpoints.iter().enumerate() {
                    b.check()
                        .and_then(|()| match &b.kind {
                            BreakpointKind::Line { script, .. } => {
                                crate::lua::scripts::check_name(script).map_err(|e| e.message)
                            }
                            BreakpointKind::When { expr, .. } => crate::lua::eval::check(expr),
                            _ => Ok(()),
                        })
                        .map_err(|e| format!("breakpoint {}: {e}", i + 1))?;
                }
                self.breakpoints = breakpoints
                    .into_iter()
                    .map(|breakpoint| BreakpointStatus {
                        breakpoint,
                        hits: 0,
                    })
                    .collect();
                Ok(Answer::Now)
            }
            DebugCommand::Pause => {
                if !self.is_paused() {
                    self.run = Run::Paused(PauseReason {
                        kind: "pause".into(),
                        breakpoint: None,
                        detail: "paused by the studio".into(),
                    });
                }
                Ok(Answer::Now)
            }
            DebugCommand::Step { cycles } => {
                if cycles == 0 || cycles > MAX_STEP {
                    return Err(format!("step {cycles} cycles: give 1 to {MAX_STEP}"));
                }
                self.let_go(Resume::Continue);
                self.run = Run::Stepping { left: cycles };
                Ok(Answer::AfterStep)
            }
            DebugCommand::StepLine { step } => {
                if self.in_script.is_none() {
                    return Err(
                        "not paused inside a script: set a line breakpoint, or step whole cycles"
                            .into(),
                    );
                }
                self.let_go(Resume::Step(step));
                self.run = Run::SteppingLine;
                Ok(Answer::AfterStep)
            }
            DebugCommand::Continue => {
                self.let_go(Resume::Continue);
                self.run = Run::Running;
                Ok(Answer::Now)
            }
            DebugCommand::Watch { expressions } => {
                if expressions.len() > MAX_WATCH {
                    return Err(format!(
                        "{} watch expressions: a robot keeps at most {MAX_WATCH}",
                        expressions.len()
                    ));
                }
                for e in &expressions {
                    crate::lua::eval::check(e).map_err(|why| format!("watch {e}: {why}"))?;
                }
                self.watch = expressions;
                self.watch_values.clear();
                Ok(Answer::Now)
            }
            // Carried out by the robot, which has the Lua state.
            DebugCommand::Eval { .. } | DebugCommand::Status => Ok(Answer::Now),
        }
    }

    /// The read-only expressions the robot evaluates after each cycle:
    /// the watches, then the conditions of the conditional breakpoints, in
    /// order (the cycle record's `values` follow it).
    pub fn expressions(&self) -> Vec<String> {
        self.watch
            .iter()
            .cloned()
            .chain(
                self.breakpoints
                    .iter()
                    .filter_map(|b| match &b.breakpoint.kind {
                        BreakpointKind::When { expr, .. } => Some(expr.clone()),
                        _ => None,
                    }),
            )
            .collect()
    }

    /// After a cycle: count a step down, check the breakpoints; true when
    /// the robot pauses now.
    pub fn after_cycle(&mut self, record: &CycleRecord) -> bool {
        let path = record.hfsm_path.as_deref();
        let entered = path.filter(|p| self.previous_path.as_deref() != Some(*p));
        if !self.watch.is_empty() {
            self.watch_values = (0..self.watch.len())
                .map(|i| match record.values.get(i) {
                    Some(Ok(v)) => v.clone(),
                    Some(Err(e)) => serde_json::json!({ "error": e }),
                    None => {
                        serde_json::json!({ "error": "not evaluated (the scripts did not run)" })
                    }
                })
                .collect();
        }
        let hit = if self.breakpoints.is_empty() {
            None
        } else {
            let hit = self.check(record, entered);
            self.drop_spent_conditions(record);
            hit
        };
        if self.previous_path.as_deref() != path {
            self.previous_path = path.map(str::to_owned);
        }
        if let Some(reason) = hit {
            self.run = Run::Paused(reason);
            return true;
        }
        if self.run == Run::SteppingLine {
            self.run = Run::Paused(PauseReason {
                kind: "step".into(),
                breakpoint: None,
                detail: format!(
                    "the scripts of cycle {} ended while stepping in them",
                    record.cycle
                ),
            });
            return true;
        }
        if let Run::Stepping { left } = &mut self.run {
            *left -= 1;
            if *left == 0 {
                self.run = Run::Paused(PauseReason {
                    kind: "step".into(),
                    breakpoint: None,
                    detail: format!("stepped to cycle {}", record.cycle),
                });
                return true;
            }
        }
        false
    }

    /// What the debugger did on its own since the last call, for the
    /// studios.
    pub fn take_notices(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notices)
    }

    /// Conditions that ran out of their budget this cycle are removed (a
    /// condition costly enough to hit its limit every cycle would cost
    /// every cycle, and never be true), with a notice.
    fn drop_spent_conditions(&mut self, record: &CycleRecord) {
        let mut condition = self.watch.len();
        let mut spent = Vec::new();
        for (i, b) in self.breakpoints.iter().enumerate() {
            let BreakpointKind::When { expr, .. } = &b.breakpoint.kind else {
                continue;
            };
            condition += 1;
            if let Some(Err(e)) = record.values.get(condition - 1)
                && e.starts_with(crate::lua::eval::OUT_OF_BUDGET)
            {
                spent.push((i, format!("breakpoint when {expr} removed: {e}")));
            }
        }
        for (i, notice) in spent.into_iter().rev() {
            self.breakpoints.remove(i);
            self.notices.push(notice);
        }
    }

    /// The first enabled breakpoint this cycle hits, counted.
    fn check(&mut self, record: &CycleRecord, entered: Option<&str>) -> Option<PauseReason> {
        // The conditions' values follow the watches' in the record.
        let mut condition = self.watch.len();
        for (i, b) in self.breakpoints.iter_mut().enumerate() {
            let value = if matches!(b.breakpoint.kind, BreakpointKind::When { .. }) {
                condition += 1;
                record.values.get(condition - 1)
            } else {
                None
            };
            if !b.breakpoint.enabled {
                continue;
            }
            let (kind, detail) = match &b.breakpoint.kind {
                BreakpointKind::State { path } => match entered {
                    Some(p) if path_under(p, path) => ("state", format!("entered {p}")),
                    _ => continue,
                },
                BreakpointKind::Transition { transition, when } => {
                    let Some(t) = record.hfsm_transitions.iter().find(|t| {
                        transition
                            .split_once('/')
                            .is_some_and(|(m, n)| t.machine == m && t.name == n)
                    }) else {
                        continue;
                    };
                    let stops = match when {
                        TransitionWhen::Fired | TransitionWhen::True => t.result,
                        TransitionWhen::Tested => true,
                        TransitionWhen::False => !t.result,
                    };
                    if !stops {
                        continue;
                    }
                    let what = if t.result { "fired" } else { "tested false" };
                    (
                        "transition",
                        format!("{transition} {what} ({} → {})", t.from, t.to),
                    )
                }
                // Checked inside the scripts, by their hook.
                BreakpointKind::Line { .. } => continue,
                BreakpointKind::Error => match record.errors.first() {
                    Some(e) => ("error", format!("script error: {e}")),
                    None => continue,
                },
                BreakpointKind::When { expr, state } => {
                    let holds = matches!(value, Some(Ok(Json::Bool(true))));
                    let within = state.as_deref().is_none_or(|s| {
                        record
                            .hfsm_path
                            .as_deref()
                            .is_some_and(|p| path_under(p, s))
                    });
                    if !(holds && within) {
                        continue;
                    }
                    ("when", format!("{expr} is true"))
                }
            };
            b.hits += 1;
            if b.breakpoint.once {
                b.breakpoint.enabled = false;
            }
            return Some(PauseReason {
                kind: kind.into(),
                breakpoint: Some(i),
                detail,
            });
        }
        None
    }

    /// The state to answer with, from the robot's last telemetry frame.
    pub fn state(&self, last: Option<&TelemetryFrame>) -> DebugState {
        // The frame's named view: its wire arrays are read in one place.
        let f = TelemetryView::from(&last.cloned().unwrap_or_default());
        let lps = f
            .lps
            .iter()
            .map(|o| {
                (
                    o.object.clone(),
                    LpoSnapshot {
                        rho: o.rho,
                        theta: o.theta,
                        anchoring: o.anchoring,
                    },
                )
            })
            .collect();
        let snapshot = |v: &SetPointsView, kick: Option<String>| SetpointSnapshot {
            vlin: v.vlin,
            vlat: v.vlat,
            vrot: v.vrot,
            kick,
        };
        let setpoints = snapshot(&f.setpoints, f.kick.clone());
        let commanded = if self.is_paused() {
            snapshot(
                &SetPointsView {
                    vlin: 0.0,
                    vlat: 0.0,
                    vrot: 0.0,
                },
                None,
            )
        } else {
            snapshot(&f.applied, f.kick.clone())
        };
        DebugState {
            paused: self.is_paused(),
            reason: match &self.run {
                Run::Paused(r) => Some(r.clone()),
                _ => None,
            },
            cycle: f.cycle,
            t_ms: f.t_ms,
            hfsm_path: f.hfsm_path,
            behavior: f.behavior,
            lps,
            gs: GsSnapshot {
                x: f.pose.x,
                y: f.pose.y,
                theta: f.pose.theta,
                quality: f.pose.quality,
                ball_x: f.global_ball[0],
                ball_y: f.global_ball[1],
                ball_quality: f.global_ball_quality,
            },
            setpoints,
            commanded,
            breakpoints: self.breakpoints.clone(),
            watch: self.watch_values().into_iter().collect(),
            eval: None,
            stack: self
                .in_script
                .as_ref()
                .map(|p| p.stack.clone())
                .unwrap_or_default(),
        }
    }

    /// The watch expressions with their values after the last cycle.
    pub fn watch_values(&self) -> Vec<(String, Json)> {
        self.watch
            .iter()
            .cloned()
            .zip(self.watch_values.iter().cloned())
            .collect()
    }

    /// The breakpoints, with their hit counts.
    pub fn breakpoints(&self) -> &[BreakpointStatus] {
        &self.breakpoints
    }
}

/// A breakpoint on entering `path`, for tests and callers.
pub fn state_breakpoint(path: &str) -> Breakpoint {
    Breakpoint::new(BreakpointKind::State { path: path.into() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hfsm::explain::TransitionTest;

    fn record(cycle: u64, path: &str) -> CycleRecord {
        let mut r = crate::cycle::tests_support::empty_record();
        r.cycle = cycle;
        r.hfsm_path = Some(path.into());
        r
    }

    #[test]
    fn a_state_breakpoint_stops_on_entering_by_whole_segments() {
        let mut d = Debugger::default();
        d.command(DebugCommand::SetBreakpoints {
            breakpoints: vec![state_breakpoint("Attacker/Score")],
        })
        .unwrap();
        assert!(!d.after_cycle(&record(1, "Attacker/Scored")));
        assert!(d.after_cycle(&record(2, "Attacker/Score/Align")));
        assert_eq!(
            d.state(None).reason.unwrap().detail,
            "entered Attacker/Score/Align"
        );
        d.command(DebugCommand::Continue).unwrap();
        // Staying in the state is not entering it again; moving within is.
        assert!(!d.after_cycle(&record(3, "Attacker/Score/Align")));
        assert!(d.after_cycle(&record(4, "Attacker/Score/DoKick")));
        assert_eq!(d.breakpoints()[0].hits, 2);
    }

    #[test]
    fn a_step_pauses_after_exactly_its_cycles() {
        let mut d = Debugger::default();
        assert_eq!(
            d.command(DebugCommand::Step { cycles: 3 }),
            Ok(Answer::AfterStep)
        );
        assert!(!d.after_cycle(&record(10, "A")));
        assert!(!d.after_cycle(&record(11, "A")));
        assert!(d.after_cycle(&record(12, "A")));
        assert!(d.is_paused());
        assert!(d.command(DebugCommand::Step { cycles: 0 }).is_err());
        assert!(
            d.command(DebugCommand::Step {
                cycles: MAX_STEP + 1
            })
            .is_err()
        );
    }

    #[test]
    fn transition_breakpoints_follow_their_when_and_once() {
        let mut d = Debugger::default();
        let mut b = Breakpoint::new(BreakpointKind::Transition {
            transition: "Attacker/BallAhead".into(),
            when: TransitionWhen::False,
        });
        b.once = true;
        d.command(DebugCommand::SetBreakpoints {
            breakpoints: vec![b],
        })
        .unwrap();
        let mut r = record(1, "Attacker/FaceBall");
        r.hfsm_transitions.push(TransitionTest {
            level: 1,
            machine: "Attacker".into(),
            name: "BallAhead".into(),
            from: "FaceBall".into(),
            to: "GoToBall".into(),
            result: true,
        });
        assert!(!d.after_cycle(&r), "it fired: not false");
        r.hfsm_transitions[0].result = false;
        r.cycle = 2;
        assert!(d.after_cycle(&r));
        d.command(DebugCommand::Continue).unwrap();
        r.cycle = 3;
        assert!(!d.after_cycle(&r), "once: disabled after its stop");
        assert!(!d.breakpoints()[0].breakpoint.enabled);
    }

    #[test]
    fn bad_breakpoint_lists_are_refused_whole() {
        let mut d = Debugger::default();
        let e = d
            .command(DebugCommand::SetBreakpoints {
                breakpoints: vec![
                    state_breakpoint("A"),
                    Breakpoint::new(BreakpointKind::Transition {
                        transition: "NoMachine".into(),
                        when: TransitionWhen::Fired,
                    }),
                ],
            })
            .unwrap_err();
        assert!(e.starts_with("breakpoint 2:"), "{e}");
        assert!(d.breakpoints().is_empty());
        let many = vec![state_breakpoint("A"); MAX_BREAKPOINTS + 1];
        assert!(
            d.command(DebugCommand::SetBreakpoints { breakpoints: many })
                .is_err()
        );
    }

    /// A condition that runs out of its budget is dropped with a notice
    /// (it would cost every cycle and never hold); one that merely failed
    /// (an error in it) stays.
    #[test]
    fn a_condition_out_of_its_budget_is_removed_and_says_so() {
        let mut d = Debugger::default();
        let when = |expr: &str| {
            Breakpoint::new(BreakpointKind::When {
                expr: expr.into(),
                state: None,
            })
        };
        d.command(DebugCommand::SetBreakpoints {
            breakpoints: vec![when("costly()"), when("broken()")],
        })
        .unwrap();
        let mut r = record(1, "A");
        r.values = vec![
            Err(format!(
                "{} of 100000 instructions",
                crate::lua::eval::OUT_OF_BUDGET
            )),
            Err("attempt to call a nil value".into()),
        ];
        assert!(!d.after_cycle(&r));
        assert_eq!(d.breakpoints().len(), 1);
        assert_eq!(d.expressions(), ["broken()"]);
        let notices = d.take_notices();
        assert_eq!(notices.len(), 1);
        assert!(
            notices[0].starts_with("breakpoint when costly() removed: the expression ran out"),
            "{notices:?}"
        );
        assert!(d.take_notices().is_empty());
    }
}
