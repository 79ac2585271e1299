//! `chaos` — the `ThinkingCap` library described in behaviors/README.md, with the paper's names,
//! fields, constants and units. Every function is also a global of the
//! same name and every constant a global too, so behaviors written as the
//! paper writes them (with or without the `chaos.` prefix) run unchanged.
//!
//! The library reads and writes a [`ChaosState`] kept in the Lua state's
//! app data: the controller fills the inputs before a cycle's scripts run
//! and takes the outputs afterwards.

use mlua::{Lua, Table, Value, Variadic};

use crate::body::Kick;
use crate::game::{GameState, PENALIZED_LUA};
use crate::gm::GsView;
use crate::hfsm::explain::TransitionTest;
use crate::lua::globals::{GlobalType, GlobalValue, SharedGlobals};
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

/// The line of the Lua code calling the current library function.
// The closure is needed: the method path is not general over the lifetime.
#[allow(clippy::redundant_closure_for_method_calls)]
pub(crate) fn caller_line(lua: &Lua) -> Option<u32> {
    lua.inspect_stack(1, |d| d.current_line())
        .flatten()
        .and_then(|l| u32::try_from(l).ok())
}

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

fn lpo_table(lua: &Lua, v: &LpoView) -> mlua::Result<Table> {
    let t = lua.create_table_with_capacity(0, 7)?;
    t.set("rho", v.rho)?;
    t.set("theta", v.theta)?;
    t.set("anchoring", v.anchoring)?;
    t.set("seen", v.seen)?;
    t.set("age", v.age)?;
    t.set("x", v.x)?;
    t.set("y", v.y)?;
    Ok(t)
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

/// Every `chaos` function with a call to insert and a one-line doc (the
/// editor's side list; a test keeps it equal to what `install` defines).
pub const DOCS: &[(&str, &str, &str)] = &[
    (
        "lps_getLpo",
        "chaos.lps_getLpo(BALL)",
        "LPS object: {rho, theta, anchoring, seen, age, x, y} (mm, degrees)",
    ),
    (
        "gsGetMyPos",
        "chaos.gsGetMyPos()",
        "global pose: {x, y, theta, quality, sx, sy, stheta}",
    ),
    (
        "getGlobalBall",
        "chaos.getGlobalBall()",
        "ball on the field: {x, y, quality, source}",
    ),
    (
        "getBallVel",
        "chaos.getBallVel()",
        "ball velocity in the field frame: {vx, vy} mm/s",
    ),
    (
        "getMates",
        "chaos.getMates()",
        "teammates: array of {id, x, y, theta, role, ballX, ballY, age}",
    ),
    (
        "setVlin",
        "chaos.setVlin(0)",
        "forward speed set-point, mm/s",
    ),
    (
        "setVlat",
        "chaos.setVlat(0)",
        "sideways speed set-point, mm/s (left positive)",
    ),
    (
        "setVrot",
        "chaos.setVrot(0)",
        "turn rate set-point, degrees/s (left positive)",
    ),
    (
        "setKick",
        "chaos.setKick(KICK_FORWARD)",
        "kick this cycle: KICK_FORWARD, KICK_HEAD, KICK_ARMS, KICK_LEFT, KICK_RIGHT",
    ),
    (
        "setNeeded",
        "chaos.setNeeded(BALL, 1.0)",
        "how much an object is needed, 0..1 (drives the camera)",
    ),
    (
        "trackLandMarks",
        "chaos.trackLandMarks()",
        "need the landmarks most useful for localisation",
    ),
    (
        "setBehavior",
        "chaos.setBehavior(\"lookball\")",
        "select the low-level behavior for this cycle",
    ),
    (
        "getRole",
        "chaos.getRole()",
        "this robot's role: {role, name, since}",
    ),
    (
        "bookBall",
        "chaos.bookBall()",
        "ask the team for the ball (distributed mutual exclusion)",
    ),
    (
        "releaseBookedBall",
        "chaos.releaseBookedBall()",
        "give the ball booking back",
    ),
    (
        "haveBookedBall",
        "chaos.haveBookedBall()",
        "booking state: {booked, owner}",
    ),
    (
        "getBehaviorInfo",
        "chaos.getBehaviorInfo()",
        "{timer, isNew}: ms since activation, 1 on the first run",
    ),
    (
        "setGlobal",
        "chaos.setGlobal(\"KEY\", INTEGER, 1)",
        "store a value that survives reloads (STRING, INTEGER, FLOAT)",
    ),
    (
        "getGlobal",
        "chaos.getGlobal(\"KEY\")",
        "a stored value, or nil",
    ),
    (
        "getCurrentState",
        "chaos.getCurrentState()",
        "game state: INITIAL, READY, SET, PLAYING, FINISHED, STANDBY or PENALIZED",
    ),
    (
        "setHfsmState",
        "chaos.setHfsmState(\"Machine/State\")",
        "report the active HFSM path (generated code calls it)",
    ),
    (
        "setHfsmTransitions",
        "chaos.setHfsmTransitions({})",
        "report the transitions tested this step (generated code calls it)",
    ),
    (
        "log",
        "chaos.log(\"text\")",
        "a line in the robot's log (same as print)",
    ),
];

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
    data_access(lua, &mut functions)?;
    control_actions(lua, &mut functions)?;
    coordination(lua, &mut functions)?;
    persistence(lua, &mut functions)?;
    beyond_the_paper(lua, &mut functions)?;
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

/// Data access.
fn data_access(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.push((
        "lps_getLpo",
        lua.create_function(|lua, index: Value| {
            let object = object_arg(lua, "lps_getLpo", &index)?;
            let view = with_state(lua, |s| s.inputs.lps[object.index()])?;
            lpo_table(lua, &view)
        })?,
    ));
    functions.push((
        "gsGetMyPos",
        lua.create_function(|lua, ()| {
            let g = with_state(lua, |s| s.inputs.gs)?;
            let t = lua.create_table_with_capacity(0, 7)?;
            t.set("x", g.x)?;
            t.set("y", g.y)?;
            t.set("theta", g.theta)?;
            t.set("quality", g.quality)?;
            t.set("sx", g.sx)?;
            t.set("sy", g.sy)?;
            t.set("stheta", g.stheta)?;
            Ok(t)
        })?,
    ));
    functions.push((
        "getGlobalBall",
        lua.create_function(|lua, ()| {
            let b = with_state(lua, |s| s.inputs.ball)?;
            let t = lua.create_table_with_capacity(0, 4)?;
            t.set("x", b.x)?;
            t.set("y", b.y)?;
            t.set("quality", b.quality)?;
            t.set("source", b.source)?;
            Ok(t)
        })?,
    ));
    functions.push((
        "getBallVel",
        lua.create_function(|lua, ()| {
            let (vx, vy) = with_state(lua, |s| s.inputs.ball_vel)?;
            let t = lua.create_table_with_capacity(0, 2)?;
            t.set("vx", vx)?;
            t.set("vy", vy)?;
            Ok(t)
        })?,
    ));
    functions.push((
        "getMates",
        lua.create_function(|lua, ()| {
            let mates = with_state(lua, |s| s.inputs.mates.clone())?;
            let arr = lua.create_table_with_capacity(mates.len(), 0)?;
            for (i, m) in mates.iter().enumerate() {
                let t = lua.create_table_with_capacity(0, 8)?;
                t.set("id", m.id)?;
                t.set("x", m.x)?;
                t.set("y", m.y)?;
                t.set("theta", m.theta)?;
                t.set("role", m.role)?;
                t.set("ballX", m.ball_x)?;
                t.set("ballY", m.ball_y)?;
                t.set("age", m.age)?;
                arr.set(i + 1, t)?;
            }
            Ok(arr)
        })?,
    ));
    Ok(())
}

/// Control actions.
fn control_actions(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    for (name, pick) in [("setVlin", 0_usize), ("setVlat", 1), ("setVrot", 2)] {
        functions.push((
            name,
            lua.create_function(move |lua, v: Value| {
                let v = number_arg(lua, name, &v)?;
                with_state(lua, |s| s.frame.direct[pick] = Some(v))
            })?,
        ));
    }
    functions.push((
        "setKick",
        lua.create_function(|lua, id: Value| {
            let kick = match as_integer(&id) {
                Some(0) => None,
                Some(k) => Some(Kick::from_lua(k).ok_or_else(|| {
                    api_error(lua, format!("setKick: unknown kick {k} (use KICK_FORWARD, KICK_HEAD, KICK_ARMS, KICK_LEFT, KICK_RIGHT or KICK_NONE)"))
                })?),
                None => return Err(api_error(lua, format!("setKick: expected a kick constant, got {}", id.type_name()))),
            };
            with_state(lua, |s| {
                if let Some(k) = kick {
                    s.kick(k, 1.0);
                }
            })
        })?,
    ));
    functions.push((
        "setNeeded",
        lua.create_function(|lua, (index, value): (Value, Value)| {
            let object = object_arg(lua, "setNeeded", &index)?;
            let v = number_arg(lua, "setNeeded", &value)?;
            with_state(lua, |s| s.need(object, v, false))
        })?,
    ));
    functions.push((
        "trackLandMarks",
        lua.create_function(|lua, ()| with_state(lua, track_landmarks))?,
    ));
    functions.push((
        "setBehavior",
        lua.create_function(|lua, name: Value| {
            let Value::String(name) = name else {
                return Err(api_error(
                    lua,
                    format!(
                        "setBehavior: expected a behavior name, got {}",
                        name.type_name()
                    ),
                ));
            };
            // A name is at most 64 characters (anything longer fails to run).
            let bytes = name.as_bytes();
            let name =
                String::from_utf8_lossy(&bytes[..bytes.len().min(NAME_BYTES + 1)]).into_owned();
            with_state(lua, |s| s.outputs.behavior = Some(name))
        })?,
    ));
    Ok(())
}

/// Coordination.
fn coordination(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.push((
        "getRole",
        lua.create_function(|lua, ()| {
            let (role, since, now) = with_state(lua, |s| {
                (s.inputs.role, s.inputs.role_since_ms, s.inputs.now_ms)
            })?;
            let t = lua.create_table_with_capacity(0, 3)?;
            t.set("role", role.map_or(0, Role::lua_value))?;
            t.set("name", role.map_or("none", Role::name))?;
            t.set("since", now.saturating_sub(since))?;
            Ok(t)
        })?,
    ));
    functions.push((
        "bookBall",
        // True when this robot holds the ball (with teammates, once the
        // team has agreed; until then the request stands).
        lua.create_function(|lua, ()| {
            with_state(lua, |s| {
                s.outputs.booking = Some(true);
                if s.inputs.team_booking {
                    s.inputs.ball_holder.is_some_and(|(_, mine)| mine)
                } else {
                    s.ball_booked = true;
                    true
                }
            })
        })?,
    ));
    functions.push((
        "releaseBookedBall",
        lua.create_function(|lua, ()| {
            with_state(lua, |s| {
                s.outputs.booking = Some(false);
                s.ball_booked = false;
            })
        })?,
    ));
    functions.push((
        "haveBookedBall",
        lua.create_function(|lua, ()| {
            let holder = with_state(lua, |s| {
                if s.inputs.team_booking {
                    s.inputs.ball_holder.map(|(p, _)| p)
                } else {
                    s.ball_booked.then_some(s.inputs.my_id)
                }
            })?;
            let t = lua.create_table_with_capacity(0, 2)?;
            t.set("booked", holder.is_some())?;
            if let Some(owner) = holder {
                t.set("owner", owner)?;
            }
            Ok(t)
        })?,
    ));
    Ok(())
}

/// Persistence.
fn persistence(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.push((
        "getBehaviorInfo",
        lua.create_function(|lua, ()| {
            let info = with_state(lua, |s| s.behavior_info)?;
            let t = lua.create_table_with_capacity(0, 2)?;
            t.set("timer", info.timer_ms)?;
            t.set("isNew", i64::from(info.is_new))?;
            Ok(t)
        })?,
    ));
    functions.push((
        "setGlobal",
        lua.create_function(|lua, (key, ty, value): (Value, Value, Value)| {
            let Value::String(key) = key else {
                return Err(api_error(lua, format!("setGlobal: the key must be a string, got {}", key.type_name())));
            };
            let bound = with_state(lua, |s| s.limits.globals_bytes)?;
            let value_len = match &value {
                Value::String(v) => v.as_bytes().len(),
                _ => 0,
            };
            if key.as_bytes().len() + value_len > bound {
                return Err(api_error(lua, format!("setGlobal: {} bytes is more than the {bound} the globals may take", key.as_bytes().len() + value_len)));
            }
            let key = key.to_string_lossy();
            let ty = as_integer(&ty).and_then(GlobalType::from_lua).ok_or_else(|| {
                api_error(lua, format!("setGlobal(\"{key}\"): unknown type {ty:?} (use STRING, INTEGER or FLOAT)"))
            })?;
            let globals = with_state(lua, |s| std::sync::Arc::clone(&s.globals))?;
            let result = match globals.lock() {
                Ok(mut g) => g.set(&key, ty, &value),
                Err(_) => Err("setGlobal: the globals are unavailable".to_owned()),
            };
            result.map_err(|msg| api_error(lua, msg))
        })?,
    ));
    functions.push((
        "getGlobal",
        lua.create_function(|lua, key: mlua::LuaString| {
            let key = key.to_string_lossy();
            let globals = with_state(lua, |s| std::sync::Arc::clone(&s.globals))?;
            let v = globals.lock().ok().and_then(|g| g.get(&key).cloned());
            Ok(match v {
                None => Value::Nil,
                Some(GlobalValue::Integer(i)) => Value::Integer(i),
                Some(GlobalValue::Float(f)) => Value::Number(f),
                Some(GlobalValue::String(s)) => Value::String(lua.create_string(&s)?),
            })
        })?,
    ));
    functions.push((
        "getCurrentState",
        lua.create_function(|lua, ()| with_state(lua, |s| s.inputs.game_state))?,
    ));
    Ok(())
}

/// Beyond the paper.
fn beyond_the_paper(lua: &Lua, functions: &mut Registry) -> mlua::Result<()> {
    functions.push((
        "setHfsmState",
        lua.create_function(|lua, (path, entered): (mlua::LuaString, Option<bool>)| {
            let max = with_state(lua, |s| s.limits.hfsm_path_bytes)?;
            let bytes = path.as_bytes();
            let path = truncate(
                &String::from_utf8_lossy(&bytes[..bytes.len().min(max + 4)]),
                max,
            );
            with_state(lua, |s| {
                s.outputs.hfsm_path = Some(path);
                if entered == Some(true) {
                    // Entering a state restarts getBehaviorInfo().
                    s.outputs.hfsm_entered = true;
                    s.hfsm_state_since = Some(s.inputs.now_ms);
                    s.behavior_info = BehaviorInfo {
                        timer_ms: 0,
                        is_new: true,
                    };
                }
            })
        })?,
    ));
    functions.push((
        "setHfsmTransitions",
        lua.create_function(|lua, list: Table| {
            let mut tests = Vec::new();
            let text = |t: &Table, k: &str| -> mlua::Result<String> {
                Ok(match t.get::<Value>(k)? {
                    Value::String(s) => {
                        let b = s.as_bytes();
                        truncate(
                            &String::from_utf8_lossy(&b[..b.len().min(NAME_BYTES + 4)]),
                            NAME_BYTES,
                        )
                    }
                    _ => String::new(),
                })
            };
            for t in list.sequence_values::<Table>().take(TRANSITIONS_PER_STEP) {
                let t = t?;
                tests.push(TransitionTest {
                    level: t.get::<Option<u32>>("level")?.unwrap_or(0),
                    machine: text(&t, "machine")?,
                    name: text(&t, "name")?,
                    from: text(&t, "from")?,
                    to: text(&t, "to")?,
                    result: t.get::<Option<bool>>("result")?.unwrap_or(false),
                });
            }
            with_state(lua, |s| s.outputs.hfsm_transitions = tests)
        })?,
    ));
    let log = lua.create_function(|lua, args: Variadic<Value>| {
        let (room, max) = with_state(lua, |s| (s.log_room(), s.limits.log_line_bytes))?;
        if !room {
            return with_state(lua, |s| s.log(String::new()));
        }
        // Only what fits in a line is copied; the rest is counted.
        let mut line: Vec<u8> = Vec::new();
        let mut total = 0usize;
        for (i, a) in args.iter().enumerate() {
            // Numbers as Lua's tostring writes them ("0.0" for a float zero).
            let text = match a {
                Value::Integer(_) | Value::Number(_) | Value::String(_) => {
                    lua.coerce_string(a.clone())?.map(|s| s.as_bytes().to_vec())
                }
                _ => None,
            };
            let text = match text {
                Some(t) => t,
                None => a.to_string()?.into_bytes(),
            };
            if i > 0 {
                total += 1;
                if line.len() < max + 4 {
                    line.push(b'\t');
                }
            }
            total += text.len();
            let keep = (max + 4).saturating_sub(line.len()).min(text.len());
            line.extend_from_slice(&text[..keep]);
        }
        let text = String::from_utf8_lossy(&line);
        let text = if total > max {
            let mut end = max.saturating_sub(24).min(text.len());
            while !text.is_char_boundary(end) {
                end -= 1;
            }
            format!("{}… [{} bytes cut]", &text[..end], total - end)
        } else {
            text.into_owned()
        };
        crate::lua::limits::charge_bytes(lua, total as u64, 1)?;
        with_state(lua, |s| s.log(text))
    })?;
    functions.push(("log", log.clone()));
    Ok(())
}

/// `trackLandMarks()`: needs for the two landmarks most useful for
/// localisation — the least recently seen among those the head can reach
/// (or whose position is unknown, which makes the camera scan) — growing
/// with the time since they were seen, up to 0.9.
fn track_landmarks(s: &mut ChaosState) {
    let reach = s.inputs.head_reach_deg;
    let mut candidates: Vec<(ObjectId, u64)> = ObjectId::LANDMARKS
        .iter()
        .filter_map(|&o| {
            let v = &s.inputs.lps[o.index()];
            let usable = !s.inputs.expected[o.index()] || v.theta.abs() <= reach;
            usable.then_some((o, v.age))
        })
        .collect();
    candidates.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    for &(o, age) in candidates.iter().take(2) {
        let need = 0.9 * (age as f64 / 4000.0).min(1.0);
        s.need(o, need, false);
    }
}
