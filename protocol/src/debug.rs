//! The debugger's messages: breakpoints, pause / step / continue at cycle
//! granularity, and the snapshot of a paused robot.
//!
//! A studio sends a [`DebugCommand`] in `studio_to_robot::Message::Debug`;
//! the robot carries it out at a cycle boundary and answers with
//! `robot_to_studio::Message::DebugState` (its [`DebugState`]) or a
//! rejection. A step is answered once its cycles have run, so the answer
//! is the snapshot after them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The most breakpoints a robot keeps (the list travels in one message).
pub const MAX_BREAKPOINTS: usize = 64;
/// The most cycles one step command runs.
pub const MAX_STEP: u32 = 10_000;
/// The longest state path or transition name in a breakpoint, bytes.
pub const MAX_BREAKPOINT_TEXT: usize = 256;
/// The most watch expressions a robot keeps.
pub const MAX_WATCH: usize = 16;
/// The longest expression, bytes.
pub const MAX_EXPR: usize = 1024;

/// When a transition breakpoint stops the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TransitionWhen {
    /// The transition fired (its guard returned `true` and it was taken).
    #[default]
    Fired,
    /// The guard was tested, whatever it gave.
    Tested,
    /// The guard was tested and gave `true`.
    True,
    /// The guard was tested and gave anything but `true`.
    False,
}

/// What stops the robot.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BreakpointKind {
    /// The HFSM enters a state whose path starts with `path` (whole
    /// segments: `Attacker/Score` matches `Attacker/Score/Align`, not
    /// `Attacker/Scored`).
    State { path: String },
    /// A transition, named `MACHINE/NAME`.
    Transition {
        transition: String,
        #[serde(default)]
        when: TransitionWhen,
    },
    /// A script error in any behavior or the HFSM.
    Error,
    /// A read-only Lua expression, evaluated after each cycle, is `true`
    /// (e.g. `chaos.lps_getLpo(BALL).rho < 300`) — while the HFSM is at or
    /// below `state`, when one is given.
    When {
        expr: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        state: Option<String>,
    },
    /// Pause inside the scripts when `line` of `script` is about to run.
    /// `script` names a behavior or a generated HFSM file by its script
    /// name (`go2ball`, also given as `go2ball.lua` or a path to it).
    Line { script: String, line: u32 },
}

/// How to step inside a script paused at a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LineStep {
    /// To the next line of this function (calls run through), or of its
    /// caller once it returns.
    Over,
    /// To the next line that runs, inside a called function too.
    Into,
    /// To the next line of the caller, once this function returns.
    Out,
}

/// The script name a line breakpoint's file means: `behaviors/go2ball.lua`
/// and `go2ball.lua` are the script `go2ball`.
pub fn script_name(file: &str) -> &str {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    base.strip_suffix(".lua").unwrap_or(base)
}

/// A breakpoint as a studio sets it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Breakpoint {
    #[serde(flatten)]
    pub kind: BreakpointKind,
    /// Off breakpoints stay in the list but never stop the robot.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Disable itself after the first stop.
    #[serde(default)]
    pub once: bool,
}

fn yes() -> bool {
    true
}

impl Breakpoint {
    pub fn new(kind: BreakpointKind) -> Self {
        Breakpoint {
            kind,
            enabled: true,
            once: false,
        }
    }

    /// Why this breakpoint cannot be set, if it cannot.
    pub fn check(&self) -> Result<(), String> {
        let text = match &self.kind {
            BreakpointKind::State { path } => path,
            BreakpointKind::Transition { transition, .. } => transition,
            BreakpointKind::Error => return Ok(()),
            BreakpointKind::Line { script, line } => {
                if *line == 0 {
                    return Err(format!("line breakpoint in {script}: lines count from 1"));
                }
                if script_name(script) != script {
                    return Err(format!(
                        "line breakpoint in '{script}': name the script ({})",
                        script_name(script)
                    ));
                }
                script
            }
            BreakpointKind::When { expr, state } => {
                if expr.len() > MAX_EXPR {
                    return Err(format!(
                        "an expression of {} bytes (at most {MAX_EXPR})",
                        expr.len()
                    ));
                }
                match state {
                    Some(s) => s,
                    None => return Ok(()),
                }
            }
        };
        if text.trim().is_empty() {
            return Err("an empty state path or transition name".into());
        }
        if text.len() > MAX_BREAKPOINT_TEXT {
            return Err(format!(
                "a state path or transition name of {} bytes (at most {MAX_BREAKPOINT_TEXT})",
                text.len()
            ));
        }
        if let BreakpointKind::Transition { transition, .. } = &self.kind
            && !transition.contains('/')
        {
            return Err(format!(
                "transition breakpoint '{transition}': name it MACHINE/NAME"
            ));
        }
        Ok(())
    }

    /// How a person would write it (`state Attacker/Score`, …).
    pub fn describe(&self) -> String {
        match &self.kind {
            BreakpointKind::State { path } => format!("state {path}"),
            BreakpointKind::Transition { transition, when } => {
                let when = match when {
                    TransitionWhen::Fired => "fired",
                    TransitionWhen::Tested => "tested",
                    TransitionWhen::True => "true",
                    TransitionWhen::False => "false",
                };
                format!("transition {transition} ({when})")
            }
            BreakpointKind::Error => "script error".into(),
            BreakpointKind::Line { script, line } => format!("line {script}.lua:{line}"),
            BreakpointKind::When { expr, state: None } => format!("when {expr}"),
            BreakpointKind::When {
                expr,
                state: Some(s),
            } => format!("when {expr} in {s}"),
        }
    }
}

/// What a studio asks of the robot's debugger.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "do", rename_all = "snake_case")]
pub enum DebugCommand {
    /// Replace the breakpoints.
    SetBreakpoints { breakpoints: Vec<Breakpoint> },
    /// Stop at the next cycle boundary.
    Pause,
    /// Run exactly `cycles` cycles, then stop (answered after them).
    Step { cycles: u32 },
    /// Step inside the script the robot is paused in (at a line);
    /// answered at the next pause, or when the cycle's scripts end.
    StepLine { step: LineStep },
    /// Run until a breakpoint.
    Continue,
    /// Replace the watch expressions (read-only Lua, evaluated after each
    /// cycle; their values come with the state).
    Watch { expressions: Vec<String> },
    /// Evaluate a read-only Lua expression once, now (against the last
    /// cycle's inputs); its value comes back as the state's `eval`.
    Eval { expr: String },
    /// Only the state.
    Status,
}

/// Why a robot stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PauseReason {
    /// `pause`, `step`, `state`, `transition`, `error`.
    pub kind: String,
    /// The breakpoint that stopped it (index into the list), if one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub breakpoint: Option<usize>,
    /// In words, e.g. `entered Attacker/Score/Align`.
    pub detail: String,
}

/// An object of the LPS as the snapshot shows it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LpoSnapshot {
    /// mm.
    pub rho: f64,
    /// Degrees.
    pub theta: f64,
    pub anchoring: f64,
}

/// The global state as the snapshot shows it (field frame, mm, degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GsSnapshot {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub quality: f64,
    pub ball_x: f64,
    pub ball_y: f64,
    pub ball_quality: f64,
}

/// The set-points of the last cycle (mm/s, degrees/s, the kick's name).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetpointSnapshot {
    pub vlin: f64,
    pub vlat: f64,
    pub vrot: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kick: Option<String>,
}

/// A breakpoint with how often it stopped the robot.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct BreakpointStatus {
    #[serde(flatten)]
    pub breakpoint: Breakpoint,
    pub hits: u32,
}

/// The robot's debugger state and the last cycle, as answered to every
/// debug command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DebugState {
    pub paused: bool,
    /// Why it is paused (none while running).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<PauseReason>,
    /// The last cycle run.
    pub cycle: u64,
    pub t_ms: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hfsm_path: Option<String>,
    pub behavior: String,
    /// Object name → where the LPS has it.
    pub lps: BTreeMap<String, LpoSnapshot>,
    pub gs: GsSnapshot,
    pub setpoints: SetpointSnapshot,
    /// What the robot actually commands now (zero while paused).
    pub commanded: SetpointSnapshot,
    pub breakpoints: Vec<BreakpointStatus>,
    /// Watch expression → its value after the last cycle (`{"error": …}`
    /// when it failed).
    #[serde(default)]
    pub watch: BTreeMap<String, serde_json::Value>,
    /// The value of an `eval` command (only in its answer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eval: Option<serde_json::Value>,
    /// Paused inside a script: the call stack, innermost first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stack: Vec<StackFrame>,
}

/// One frame of a paused script's call stack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StackFrame {
    /// The function's name as its caller knows it (`?` when unknown,
    /// `main chunk` for a file's body).
    pub function: String,
    /// The script (`go2ball.lua`), or `[C]` for a library function.
    pub source: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<u32>,
    /// The locals visible at this point (an inner one hides an outer one
    /// of the same name), values as JSON, tables to a bounded depth.
    #[serde(default)]
    pub locals: BTreeMap<String, serde_json::Value>,
    #[serde(default)]
    pub upvalues: BTreeMap<String, serde_json::Value>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn breakpoints_read_as_their_json_says() {
        let b: Breakpoint =
            serde_json::from_str(r#"{"kind":"state","path":"Attacker/Score"}"#).unwrap();
        assert_eq!(
            b,
            Breakpoint::new(BreakpointKind::State {
                path: "Attacker/Score".into()
            })
        );
        let t: Breakpoint = serde_json::from_str(
            r#"{"kind":"transition","transition":"Score/Kickable","when":"true","once":true}"#,
        )
        .unwrap();
        assert!(t.once && t.enabled);
        assert_eq!(t.describe(), "transition Score/Kickable (true)");
        let c: DebugCommand = serde_json::from_str(r#"{"do":"step","cycles":3}"#).unwrap();
        assert_eq!(c, DebugCommand::Step { cycles: 3 });
    }

    #[test]
    fn a_breakpoint_that_names_nothing_is_refused() {
        let empty = Breakpoint::new(BreakpointKind::State { path: " ".into() });
        assert!(empty.check().is_err());
        let unqualified = Breakpoint::new(BreakpointKind::Transition {
            transition: "Kickable".into(),
            when: TransitionWhen::Fired,
        });
        assert!(unqualified.check().unwrap_err().contains("MACHINE/NAME"));
        let long = Breakpoint::new(BreakpointKind::State {
            path: "x".repeat(MAX_BREAKPOINT_TEXT + 1),
        });
        assert!(long.check().is_err());
        assert!(Breakpoint::new(BreakpointKind::Error).check().is_ok());
    }
}
