//! Telemetry: one frame per datagram. The wire form ([`TelemetryFrame`])
//! is compact — short keys, fixed-order arrays, one decimal — so that a
//! frame with the LPS, the global state, set-points and the HBM activation
//! tree fits in one datagram; [`TelemetryView`] is the same content with
//! names (what `studio watch --json` prints).

use serde::{Deserialize, Serialize};
use tc_base::objects::ObjectId;

/// The LPS objects' names in the order of [`TelemetryFrame::lps`]: the
/// robot's own order (`ObjectId::ALL`), taken from it when this compiles,
/// so the two cannot drift apart.
pub const OBJECTS: [&str; ObjectId::COUNT] = {
    let mut names = [""; ObjectId::COUNT];
    let mut i = 0;
    while i < ObjectId::COUNT {
        names[i] = ObjectId::ALL[i].name();
        i += 1;
    }
    names
};

/// A node of the HBM activation tree: behavior, activation, children.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TreeNode(pub String, pub f64, pub Vec<TreeNode>);

impl TreeNode {
    fn prune(&mut self, depth: usize) {
        if depth == 0 {
            self.2.clear();
        } else {
            for c in &mut self.2 {
                c.prune(depth - 1);
            }
        }
    }
}

/// One telemetry frame on the wire. Units: mm, degrees, mm/s, deg/s, ms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct TelemetryFrame {
    /// Sequence number per robot.
    pub seq: u64,
    /// Send time, ms since the Unix epoch (for latency).
    pub sent: u64,
    pub robot: u32,
    pub cycle: u64,
    /// Robot time, ms.
    pub t: u64,
    /// The active low-level behavior ("" when none).
    pub beh: String,
    /// The active HFSM path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Transitions tested this step, in order: (level, name, fired).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tested: Vec<(u32, String, bool)>,
    /// Game state name (`PLAYING`, `PENALIZED`, …).
    pub state: String,
    pub role: String,
    /// Ball booking: booked, owner.
    pub book: (bool, Option<u32>),
    /// LPS, in [`OBJECTS`] order: rho, theta, anchoring, seen (0/1), age, need.
    pub lps: Vec<[f64; 6]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fix: Option<String>,
    pub scan: bool,
    /// Head pan.
    pub pan: f64,
    /// Pose estimate: x, y, theta, quality, sx, sy, stheta.
    pub pose: [f64; 7],
    /// Global ball: x, y, quality; and its source.
    pub ball: [f64; 3],
    pub bsrc: String,
    /// Ball velocity: vx, vy.
    pub bvel: [f64; 2],
    /// Teammates: id, x, y, theta, role.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mates: Vec<[f64; 5]>,
    /// Set-points asked for and applied: vlin, vlat, vrot.
    pub sp: [f64; 3],
    pub app: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kick: Option<String>,
    /// HBM activation tree.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tree: Option<TreeNode>,
    /// The fuzzy rules of the behaviors that ran, in order: behavior,
    /// rule number (1-based, in the behavior's order), output variable,
    /// the term it fires, its truth.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rules: Vec<(String, u32, String, String, f64)>,
    /// The debugger's watch expressions and their values.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub watch: Vec<(String, serde_json::Value)>,
    /// Some of the persistent globals (`chaos.setGlobal`), name and value:
    /// a window that moves on every frame, so that all of them come by
    /// (`globals_n` says how many there are).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub globals: Vec<(String, serde_json::Value)>,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub globals_n: u32,
    /// The robot's team side (`home`, `away`) and player number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub who: Option<(String, u8)>,
    pub cyc_us: u64,
    /// Script errors since start.
    pub errs: u64,
    /// Lua instructions this cycle.
    pub lua: u64,
    /// Whether the robot is stopped by a `stop` command.
    pub stopped: bool,
    /// Why the debugger paused the robot, while it is paused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paused: Option<String>,
    /// Datagrams the robot's link dropped since start (malformed, bad tag,
    /// replayed, not allowed) and telemetry frames it could not send.
    pub drops: u64,
    /// Ground truth, simulator only: robot x, y, theta and ball x, y.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<[f64; 5]>,
    /// The condition of a real body's inputs (a ROS 2 robot's topics);
    /// a simulated body has none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<BodyReport>,
}

/// What a body reports of its inputs: whether it stands because they are
/// stale, and the input messages it dropped.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct BodyReport {
    /// Why the robot stands still (its inputs are stale), if it does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub halted: Option<String>,
    /// Input messages dropped since start.
    #[serde(default)]
    pub dropped: u64,
    /// Why the newest of them was dropped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_dropped: Option<String>,
}

#[allow(clippy::trivially_copy_pass_by_ref)] // serde's skip_serializing_if passes a reference
fn is_zero(n: &u32) -> bool {
    *n == 0
}

/// Round to one decimal (the wire's resolution).
pub fn round1(x: f64) -> f64 {
    if x.is_finite() {
        (x * 10.0).round() / 10.0
    } else {
        0.0
    }
}

/// Round to two decimals (truth values).
pub fn round2(x: f64) -> f64 {
    if x.is_finite() {
        (x * 100.0).round() / 100.0
    } else {
        0.0
    }
}

impl TelemetryFrame {
    pub fn encoded_len(&self) -> usize {
        serde_json::to_vec(self).map_or(usize::MAX, |v| v.len())
    }

    /// Drop detail until the JSON is at most `limit` bytes: the rules
    /// first (those of the deepest behaviors first), the globals (they
    /// come again with later frames), then the tree's deeper levels, the
    /// tested transitions, the tree, the teammates, the watches.
    pub fn fit(&mut self, limit: usize) -> bool {
        while self.encoded_len() > limit && !self.rules.is_empty() {
            let keep = self.rules.len() / 2;
            self.rules.truncate(keep);
        }
        while self.encoded_len() > limit && !self.globals.is_empty() {
            let keep = self.globals.len() / 2;
            self.globals.truncate(keep);
        }
        for depth in [3, 2, 1, 0] {
            if self.encoded_len() <= limit {
                return true;
            }
            if let Some(t) = &mut self.tree {
                t.prune(depth);
            }
        }
        if self.encoded_len() > limit {
            self.tested.clear();
        }
        if self.encoded_len() > limit {
            self.tree = None;
        }
        if self.encoded_len() > limit {
            self.mates.clear();
        }
        if self.encoded_len() > limit {
            self.watch.clear();
        }
        self.encoded_len() <= limit
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LpoView {
    pub object: String,
    pub rho: f64,
    pub theta: f64,
    pub anchoring: f64,
    pub seen: bool,
    pub age: u64,
    pub need: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseView {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub quality: f64,
    pub sx: f64,
    pub sy: f64,
    pub stheta: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetPointsView {
    pub vlin: f64,
    pub vlat: f64,
    pub vrot: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TreeView {
    pub behavior: String,
    pub activation: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub children: Vec<TreeView>,
}

/// One fuzzy rule of a behavior that ran: its number in the behavior,
/// the output variable and term it fires, and its truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleView {
    pub behavior: String,
    pub rule: u32,
    pub output: String,
    pub term: String,
    pub truth: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WatchView {
    pub expr: String,
    pub value: serde_json::Value,
}

impl From<&(String, u32, String, String, f64)> for RuleView {
    fn from((behavior, rule, output, term, truth): &(String, u32, String, String, f64)) -> Self {
        RuleView {
            behavior: behavior.clone(),
            rule: *rule,
            output: output.clone(),
            term: term.clone(),
            truth: *truth,
        }
    }
}

impl From<&(String, serde_json::Value)> for WatchView {
    fn from((expr, value): &(String, serde_json::Value)) -> Self {
        WatchView {
            expr: expr.clone(),
            value: value.clone(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TestedView {
    pub level: u32,
    pub transition: String,
    pub fired: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MateView {
    pub id: u32,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub role: u32,
}

/// A frame with names: what `studio watch --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TelemetryView {
    pub robot: u32,
    pub seq: u64,
    pub sent_ms: u64,
    pub cycle: u64,
    pub t_ms: u64,
    pub behavior: String,
    pub hfsm_path: Option<String>,
    pub hfsm_tested: Vec<TestedView>,
    pub game_state: String,
    pub role: String,
    pub ball_booked: bool,
    pub ball_owner: Option<u32>,
    pub lps: Vec<LpoView>,
    pub fixation: Option<String>,
    pub scanning: bool,
    pub head_pan: f64,
    pub pose: PoseView,
    pub global_ball: [f64; 2],
    pub global_ball_quality: f64,
    pub global_ball_source: String,
    pub ball_velocity: [f64; 2],
    pub mates: Vec<MateView>,
    pub setpoints: SetPointsView,
    pub applied: SetPointsView,
    pub kick: Option<String>,
    pub activation_tree: Option<TreeView>,
    /// The fuzzy rules of the behaviors that ran, with their truths.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rules: Vec<RuleView>,
    /// The debugger's watch expressions and their values.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub watch: Vec<WatchView>,
    /// Persistent globals this frame carries (a moving window of them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub globals: Vec<WatchView>,
    /// How many persistent globals the robot has.
    #[serde(default)]
    pub globals_count: u32,
    /// The robot's team side (`home`, `away`) and player number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub player: Option<u8>,
    pub cycle_us: u64,
    pub script_errors: u64,
    pub lua_instructions: u64,
    pub stopped: bool,
    /// Why the debugger paused the robot, while it is paused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paused: Option<String>,
    pub link_drops: u64,
    /// Ground truth (simulated robots only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<TruthView>,
    /// A real body's inputs: stale or not, messages dropped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<BodyReport>,
}

/// The simulator's ground truth when the cycle sensed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthView {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub ball_x: f64,
    pub ball_y: f64,
}

fn tree_view(t: &TreeNode) -> TreeView {
    TreeView {
        behavior: t.0.clone(),
        activation: t.1,
        children: t.2.iter().map(tree_view).collect(),
    }
}

impl TelemetryView {
    /// "home player 2": the team side and player number the frame gives
    /// (a match robot's id is not its player number).
    pub fn team_and_player(&self) -> Option<String> {
        match (&self.side, self.player) {
            (Some(side), Some(p)) => Some(format!("{side} player {p}")),
            _ => None,
        }
    }
}

impl From<&TelemetryFrame> for TelemetryView {
    fn from(f: &TelemetryFrame) -> Self {
        let sp = |v: [f64; 3]| SetPointsView {
            vlin: v[0],
            vlat: v[1],
            vrot: v[2],
        };
        TelemetryView {
            robot: f.robot,
            seq: f.seq,
            sent_ms: f.sent,
            cycle: f.cycle,
            t_ms: f.t,
            behavior: f.beh.clone(),
            hfsm_path: f.path.clone(),
            hfsm_tested: f
                .tested
                .iter()
                .map(|(level, transition, fired)| TestedView {
                    level: *level,
                    transition: transition.clone(),
                    fired: *fired,
                })
                .collect(),
            game_state: f.state.clone(),
            role: f.role.clone(),
            ball_booked: f.book.0,
            ball_owner: f.book.1,
            lps: f
                .lps
                .iter()
                .zip(OBJECTS)
                .map(|(l, o)| LpoView {
                    object: o.to_owned(),
                    rho: l[0],
                    theta: l[1],
                    anchoring: l[2],
                    seen: l[3] > 0.5,
                    age: l[4] as u64,
                    need: l[5],
                })
                .collect(),
            fixation: f.fix.clone(),
            scanning: f.scan,
            head_pan: f.pan,
            pose: PoseView {
                x: f.pose[0],
                y: f.pose[1],
                theta: f.pose[2],
                quality: f.pose[3],
                sx: f.pose[4],
                sy: f.pose[5],
                stheta: f.pose[6],
            },
            global_ball: [f.ball[0], f.ball[1]],
            global_ball_quality: f.ball[2],
            global_ball_source: f.bsrc.clone(),
            ball_velocity: f.bvel,
            mates: f
                .mates
                .iter()
                .map(|m| MateView {
                    id: m[0] as u32,
                    x: m[1],
                    y: m[2],
                    theta: m[3],
                    role: m[4] as u32,
                })
                .collect(),
            setpoints: sp(f.sp),
            applied: sp(f.app),
            kick: f.kick.clone(),
            activation_tree: f.tree.as_ref().map(tree_view),
            rules: f.rules.iter().map(RuleView::from).collect(),
            watch: f.watch.iter().map(WatchView::from).collect(),
            globals: f.globals.iter().map(WatchView::from).collect(),
            globals_count: f.globals_n,
            side: f.who.as_ref().map(|w| w.0.clone()),
            player: f.who.as_ref().map(|w| w.1),
            cycle_us: f.cyc_us,
            script_errors: f.errs,
            lua_instructions: f.lua,
            stopped: f.stopped,
            paused: f.paused.clone(),
            link_drops: f.drops,
            truth: f.truth.map(|t| TruthView {
                x: t[0],
                y: t[1],
                theta: t[2],
                ball_x: t[3],
                ball_y: t[4],
            }),
            body: f.body.clone(),
        }
    }
}
