//! `chaos` — the `ThinkingCap` library described in behaviors/README.md, with the paper's names,
//! fields, constants and units. Every function is also a global of the
//! same name and every constant a global too, so behaviors written as the
//! paper writes them (with or without the `chaos.` prefix) run unchanged.
//!
//! The library reads and writes a [`ChaosState`] kept in the Lua state's
//! app data: the controller fills the inputs before a cycle's scripts run
//! and takes the outputs afterwards.

use mlua::{Lua, Value};

use crate::body::Kick;
use crate::game::{GameState, PENALIZED_LUA};
use crate::gm::GsView;
use crate::hfsm::explain::TransitionTest;
use crate::lua::globals::{GlobalType, SharedGlobals};
use crate::lua::limits::LuaLimits;
use crate::objects::ObjectId;
use crate::pam::{LpoView, Needs};
use crate::role::Role;
use tc_fuzzy::terms::{ControlVar, TermSet};

/// The global ball in API units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallView {
    pub x: f64,
    pub y: f64,
    pub quality: f64,
    pub source: &'static str,
}

/// A teammate as `chaos.getMates()` reports it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MateView {
    pub id: u32,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub role: i64,
    pub ball_x: f64,
    pub ball_y: f64,
    pub age: u64,
}

/// What the scripts can read this cycle.
#[derive(Debug, Clone, Default)]
pub struct ChaosInputs {
    pub now_ms: u64,
    pub lps: [LpoView; ObjectId::COUNT],
    /// Whether each LPO has a usable position (perceived or predicted).
    pub expected: [bool; ObjectId::COUNT],
    pub gs: GsView,
    pub ball: BallView,
    /// Ball velocity, field frame, mm/s.
    pub ball_vel: (f64, f64),
    pub mates: Vec<MateView>,
    /// `getCurrentState()`'s value.
    pub game_state: i64,
    pub role: Option<Role>,
    /// Robot time when the role was assigned, ms.
    pub role_since_ms: u64,
    pub my_id: u32,
    /// Team communication runs: booking is the team's (else it always
    /// succeeds).
    pub team_booking: bool,
    /// Who holds the ball as the team view says: (player, is it me).
    pub ball_holder: Option<(u32, bool)>,
    /// Landmarks within this bearing (degrees) can be fixated by the head.
    pub head_reach_deg: f64,
}

/// What the scripts asked for this cycle, across all behaviors run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChaosOutputs {
    /// The last booking call this cycle: Some(true) book, Some(false) release.
    pub booking: Option<bool>,
    /// Perceptual needs, each scaled by the activation of the chain that
    /// asserted it, combined by max.
    pub needs: Needs,
    /// Kick applicabilities (index `Kick as usize - 1`), scaled and
    /// combined the same way.
    pub kicks: [f64; 5],
    pub behavior: Option<String>,
    pub hfsm_path: Option<String>,
    /// The HFSM entered a state this cycle.
    pub hfsm_entered: bool,
    /// The transitions the HFSM step tested, in checking order.
    pub hfsm_transitions: Vec<TransitionTest>,
    pub log: Vec<String>,
    /// Log lines dropped this cycle (over the per-cycle limit).
    pub log_dropped: u64,
}

impl ChaosOutputs {
    /// The most applicable kick above 0.5, if any.
    pub fn chosen_kick(&self) -> Option<Kick> {
        Kick::ALL
            .iter()
            .zip(self.kicks)
            .fold(
                (None, 0.5),
                |acc, (k, v)| if v > acc.1 { (Some(*k), v) } else { acc },
            )
            .0
    }
}

/// One `fuzzy.rule` call: "if truth then VAR is term".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RuleFire {
    pub var: ControlVar,
    pub term: usize,
    pub truth: f64,
}

/// One `fuzzy.use(truth, name)` call.
#[derive(Debug, Clone, PartialEq)]
pub struct UseCall {
    pub name: String,
    pub truth: f64,
    /// Line of the call in the using behavior.
    pub line: Option<u32>,
}

/// What one run of one behavior's chunk produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Activation along the chain of meta-rules that led here (1 at the top).
    pub chain: f64,
    /// Direct set-points (`chaos.setVlin` …), API units (mm, mm/s, deg/s); they fix the
    /// variable for this behavior.
    pub direct: [Option<f64>; 3],
    pub rules: Vec<RuleFire>,
    /// Meta-rules `fuzzy.use(truth, name)`, in call order.
    pub uses: Vec<UseCall>,
    /// Needs as asserted (before activation scaling); `true` marks a
    /// perceptual rule (`fuzzy.need`), `false` a direct `setNeeded` or
    /// `trackLandMarks` assertion.
    pub needs: Vec<(ObjectId, f64, bool)>,
    pub kicks: Vec<(Kick, f64)>,
}

impl Frame {
    pub fn new(chain: f64) -> Self {
        Self {
            chain,
            direct: [None; 3],
            rules: Vec::new(),
            uses: Vec::new(),
            needs: Vec::new(),
            kicks: Vec::new(),
        }
    }
}

impl Default for Frame {
    fn default() -> Self {
        Self::new(1.0)
    }
}

/// `getBehaviorInfo()`: ms since activation and whether this is the first run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BehaviorInfo {
    pub timer_ms: u64,
    pub is_new: bool,
}

/// Needs and kicks one run of a behavior records for the monitor (all of
/// them count for the outputs).
const MAX_TRACE: usize = 64;

/// Transitions `setHfsmTransitions` keeps per step, and the bytes of each
/// name in them.
pub const TRANSITIONS_PER_STEP: usize = 64;
const NAME_BYTES: usize = 64;

/// `text` cut to at most `max` bytes (at a character boundary), saying
/// how much was cut.
pub fn truncate(text: &str, max: usize) -> String {
    if text.len() <= max {
        return text.to_owned();
    }
    let mut end = max.saturating_sub(24);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… [{} bytes cut]", &text[..end], text.len() - end)
}

/// The state the library works on.
#[derive(Debug, Clone, Default)]
pub struct ChaosState {
    pub inputs: ChaosInputs,
    pub outputs: ChaosOutputs,
    pub behavior_info: BehaviorInfo,
    /// Typed globals; survive script reloads and a fresh Lua state.
    pub globals: SharedGlobals,
    /// Ball booking of a robot without teammates (always succeeds).
    pub ball_booked: bool,
    /// Log lines dropped since the start.
    pub log_dropped: u64,
    /// The limits on what scripts can fill.
    pub limits: LuaLimits,
    /// The behavior chunk running now.
    pub frame: Frame,
    /// The output terms of `GO`, `STRAFE`, `TURN`.
    pub terms: Option<TermSet>,
    /// Robot time when the HFSM last entered a state.
    pub hfsm_state_since: Option<u64>,
}

impl ChaosState {
    /// A need (`rule`: from `fuzzy.need`): recorded in the frame, scaled by
    /// the chain.
    pub fn need(&mut self, object: ObjectId, truth: f64, rule: bool) {
        let t = clamp_truth(truth);
        if self.frame.needs.len() < MAX_TRACE {
            self.frame.needs.push((object, t, rule));
        }
        self.outputs.needs.assert(object, t.min(self.frame.chain));
    }

    /// A kick's applicability: recorded in the frame, scaled by the chain.
    pub fn kick(&mut self, kick: Kick, truth: f64) {
        let t = clamp_truth(truth);
        if self.frame.kicks.len() < MAX_TRACE {
            self.frame.kicks.push((kick, t));
        }
        let slot = &mut self.outputs.kicks[kick.lua_value() as usize - 1];
        *slot = slot.max(t.min(self.frame.chain));
    }

    /// Room for another log line this cycle?
    fn log_room(&self) -> bool {
        self.outputs.log.len() < self.limits.log_lines_per_cycle
    }

    fn log(&mut self, line: String) {
        if self.log_room() {
            self.outputs.log.push(line);
        } else {
            self.log_dropped += 1;
            self.outputs.log_dropped += 1;
        }
    }
}

/// The library's functions, by name.
type Registry = Vec<(&'static str, mlua::Function)>;

/// An error raised by a library function, located at the calling line.
pub(crate) fn api_error(lua: &Lua, msg: impl Into<String>) -> mlua::Error {
    error_at(lua, 1, msg)
}

/// An error located at the Lua code `level` frames up.
pub(crate) fn error_at(lua: &Lua, level: usize, msg: impl Into<String>) -> mlua::Error {
    let msg = msg.into();
    let at = lua.inspect_stack(level, |d| {
        let src = d.source().short_src.map(std::borrow::Cow::into_owned);
        (src, d.current_line())
    });
    match at {
        Some((Some(src), Some(line))) => mlua::Error::runtime(format!("{src}:{line}: {msg}")),
        _ => mlua::Error::runtime(msg),
    }
}

/// A truth value in [0, 1]; NaN counts as 0.
pub fn clamp_truth(t: f64) -> f64 {
    if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) }
}

pub(crate) fn as_integer(v: &Value) -> Option<i64> {
    match v {
        Value::Integer(i) => Some(*i),
        Value::Number(n) if n.is_finite() && n.fract() == 0.0 => Some(*n as i64),
        _ => None,
    }
}

pub(crate) fn as_number(v: &Value) -> Option<f64> {
    match v {
        Value::Integer(i) => Some(*i as f64),
        Value::Number(n) => Some(*n),
        _ => None,
    }
}

pub(crate) fn object_arg(lua: &Lua, func: &str, v: &Value) -> mlua::Result<ObjectId> {
    as_integer(v)
        .and_then(ObjectId::from_lua_index)
        .ok_or_else(|| {
            api_error(
                lua,
                format!(
                    "{func}: unknown object {v:?} (use BALL, NET1, NET2, LM1, LM2, LM3 or LM4)"
                ),
            )
        })
}

pub(crate) fn number_arg(lua: &Lua, func: &str, v: &Value) -> mlua::Result<f64> {
    match as_number(v) {
        Some(n) if n.is_finite() => Ok(n),
        Some(n) => Err(api_error(
            lua,
            format!("{func}: expected a finite number, got {n}"),
        )),
        None => Err(api_error(
            lua,
            format!("{func}: expected a number, got {}", v.type_name()),
        )),
    }
}

pub(crate) fn with_state<R>(lua: &Lua, f: impl FnOnce(&mut ChaosState) -> R) -> mlua::Result<R> {
    let mut state = lua
        .app_data_mut::<ChaosState>()
        .ok_or_else(|| mlua::Error::runtime("chaos: library state missing"))?;
    Ok(f(&mut state))
}

/// The tables of the data access functions, made in Lua from the
/// values the Rust functions return (same fields, same values).
const TABLES_LUA: &str = r"
local raw_lpo, raw_pos, raw_ball, raw_vel = ...
local function lps_getLpo(i)
  local rho, theta, anchoring, seen, age, x, y = raw_lpo(i)
  return { rho = rho, theta = theta, anchoring = anchoring, seen = seen, age = age, x = x, y = y }
end
local function gsGetMyPos()
  local x, y, theta, quality, sx, sy, stheta = raw_pos()
  return { x = x, y = y, theta = theta, quality = quality, sx = sx, sy = sy, stheta = stheta }
end
local function getGlobalBall()
  local x, y, quality, source = raw_ball()
  return { x = x, y = y, quality = quality, source = source }
end
local function getBallVel()
  local vx, vy = raw_vel()
  return { vx = vx, vy = vy }
end
return lps_getLpo, gsGetMyPos, getGlobalBall, getBallVel
";

/// Put the Lua wrappers of [`TABLES_LUA`] in place of the raw functions.
fn wrap_tables(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    const NAMES: [&str; 4] = ["lps_getLpo", "gsGetMyPos", "getGlobalBall", "getBallVel"];
    let raw = NAMES.map(|n| {
        functions
            .iter()
            .find(|(name, _)| *name == n)
            .map(|(_, f)| f.clone())
    });
    let [Some(a), Some(b), Some(c), Some(d)] = raw else {
        return Err(mlua::Error::runtime(
            "chaos: a data access function is missing",
        ));
    };
    let wrapped: (
        mlua::Function,
        mlua::Function,
        mlua::Function,
        mlua::Function,
    ) = lua.load(TABLES_LUA).set_name("=chaos").call((a, b, c, d))?;
    let wrapped = [wrapped.0, wrapped.1, wrapped.2, wrapped.3];
    for (name, f) in NAMES.iter().zip(wrapped) {
        if let Some(slot) = functions.iter_mut().find(|(n, _)| n == name) {
            slot.1 = f;
        }
    }
    Ok(())
}

/// The constants, as (name, value).
pub fn constants() -> Vec<(&'static str, i64)> {
    let mut c: Vec<(&'static str, i64)> = ObjectId::ALL
        .iter()
        .map(|o| (o.name(), o.lua_index()))
        .collect();
    c.extend(Kick::ALL.iter().map(|k| (k.name(), k.lua_value())));
    c.push(("KICK_NONE", 0));
    c.extend(GlobalType::ALL.iter().map(|t| (t.name(), *t as i64)));
    c.extend(GameState::ALL.iter().map(|s| (s.name(), s.lua_value())));
    c.push(("PENALIZED", PENALIZED_LUA));
    c.extend(Role::ALL.iter().map(|r| (r.constant(), r.lua_value())));
    c
}

mod docs;
mod functions;

pub use docs::DOCS;

/// Install `chaos`, its global aliases, the constants and `print` into
/// `lua`, with the robot's persistent globals and limits.
pub fn install(lua: &Lua, globals: SharedGlobals, limits: LuaLimits) -> mlua::Result<()> {
    lua.set_app_data(ChaosState {
        globals,
        limits,
        ..ChaosState::default()
    });
    let chaos = lua.create_table()?;
    let globals = lua.globals();
    for (name, value) in constants() {
        chaos.set(name, value)?;
        globals.set(name, value)?;
    }

    let mut functions: Registry = Vec::new();
    functions::data_access(lua, &mut functions)?;
    wrap_tables(lua, &mut functions)?;
    functions::control_actions(lua, &mut functions)?;
    functions::coordination(lua, &mut functions)?;
    functions::persistence(lua, &mut functions)?;
    functions::beyond_the_paper(lua, &mut functions)?;
    let print = functions
        .iter()
        .find(|(n, _)| *n == "log")
        .map(|(_, f)| f.clone())
        .ok_or_else(|| mlua::Error::runtime("chaos: log missing"))?;
    globals.set("print", print)?;
    for (name, f) in functions {
        chaos.set(name, f.clone())?;
        globals.set(name, f)?;
    }
    globals.set("chaos", chaos)?;
    Ok(())
}
