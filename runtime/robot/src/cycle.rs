//! The control cycle of one robot (see the control cycle in ARCHITECTURE.md): sense → PAM → GM → high-level
//! step → HBM step → camera control → CM → (TCM, telemetry with later
//! issues). One [`Controller::cycle`] per period; it never blocks on disk
//! or network, and a script error is data, never a panic.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::body::{Body, WalkLimits};
use crate::cm::{Applied, Commander, SetPoints};
use crate::field::FieldConfig;
use crate::game::{RefereeInfo, RobotState, Team};
use crate::geometry::to_degrees_normalized;
use crate::gm::{BallSource, GlobalMap, GmConfig, GsView};
use crate::hbm::{HbmConfig, HbmNode};
use crate::hfsm::explain::TransitionTest;
use crate::lua::chaos::{BallView, ChaosInputs, MateView};
use crate::lua::limits::Pacing;
use crate::lua::line_debug::{LinePause, Resume};
use crate::lua::{HostError, LuaHost, LuaLimits, ScriptError, ScriptEvent, ScriptStore};
use crate::objects::ObjectId;
use crate::pam::lps::CameraView;
use crate::pam::{
    CameraControl, CameraControlConfig, HeadDecision, LpoSource, LpoView, Lps, LpsConfig,
};
use crate::role::Role;
use crate::tcm::{BookingState, OwnState, TcmConfig, TeamMessage, TeamState};
use crate::think::ThinkJob;
use crate::watchdog::{ThinkOn, Thinking, Watchdog};

/// The control cycle's period, ms (the paper's 100 ms): a controller's
/// default, and the step of a world that waits for its robots.
pub const CYCLE_PERIOD_MS: u64 = 100;

/// Everything that configures one robot's control software.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ControllerConfig {
    /// Control period, ms.
    pub period_ms: u64,
    /// The low-level behavior run when no high-level script selects one.
    pub behavior: String,
    /// A high-level script run first each cycle; it selects the low-level
    /// behavior with `chaos.setBehavior(name)`.
    pub high_level: Option<String>,
    pub id: u32,
    pub team: Team,
    /// SPL player number (1 = goalkeeper).
    pub player: u8,
    /// Seed of the robot's own randomness (the localisation filter).
    pub seed: u64,
    pub field: FieldConfig,
    pub lps: LpsConfig,
    pub gm: GmConfig,
    pub camera: CameraControlConfig,
    /// Half the camera's field of view, degrees (for `trackLandMarks`).
    pub half_fov_deg: f64,
    pub walk: WalkLimits,
    pub lua: LuaLimits,
    pub hbm: HbmConfig,
    /// The behavior that stands in for a disabled script (none: stand
    /// still).
    pub fallback: Option<String>,
    /// Where the scripts run: their own thread (a robot), or the thread
    /// that runs the cycle (a harness whose world waits for it).
    pub think_on: ThinkOn,
    /// Real time (a robot, the studio's robots, `--realtime`) or
    /// simulated time (a run that is not paced: the deterministic budgets
    /// alone decide what a script may do in a cycle).
    pub pacing: Pacing,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            period_ms: CYCLE_PERIOD_MS,
            behavior: "lookball".into(),
            high_level: None,
            id: 0,
            team: Team::Home,
            player: 2,
            seed: 1,
            field: FieldConfig::default(),
            lps: LpsConfig::default(),
            gm: GmConfig::default(),
            camera: CameraControlConfig::default(),
            half_fov_deg: 28.5,
            walk: WalkLimits::default(),
            lua: LuaLimits::default(),
            hbm: HbmConfig::default(),
            fallback: Some("stand".into()),
            think_on: ThinkOn::ScriptThread,
            pacing: Pacing::RealTime,
        }
    }
}

/// One LPO as the trace and telemetry carry it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LpsEntry {
    pub object: ObjectId,
    #[serde(flatten)]
    pub view: LpoView,
    pub need: f64,
    pub source: LpoSource,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BallEntry {
    pub x: f64,
    pub y: f64,
    pub quality: f64,
    pub source: BallSource,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallVelEntry {
    pub vx: f64,
    pub vy: f64,
}

/// Everything about one cycle: the content of a `--trace` line and, later,
/// of a telemetry frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleRecord {
    pub cycle: u64,
    pub t_ms: u64,
    pub behavior: String,
    pub hfsm_path: Option<String>,
    /// The transitions the HFSM step tested, in checking order.
    pub hfsm_transitions: Vec<TransitionTest>,
    pub game_state: RobotState,
    pub role: Role,
    pub lps: Vec<LpsEntry>,
    pub fixation: Option<ObjectId>,
    pub scanning: bool,
    /// Head pan, degrees.
    pub head_pan: f64,
    pub gs: GsView,
    pub ball: BallEntry,
    pub ball_vel: BallVelEntry,
    /// What the behaviors asked for.
    pub setpoints: SetPoints,
    /// What the commander applied.
    pub applied: Applied,
    pub errors: Vec<ScriptError>,
    pub script_events: Vec<ScriptEvent>,
    pub log: Vec<String>,
    /// The HBM activation tree with every rule's truth.
    pub hbm: Option<HbmNode>,
    pub lua_instructions: u64,
    /// The values of the debugger's expressions (see
    /// [`Controller::set_expressions`]), in their order.
    #[serde(skip)]
    pub values: Vec<Result<serde_json::Value, String>>,
    pub cycle_us: u64,
    /// The team view, when team communication runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub team: Option<TeamEntry>,
    /// The body's condition, when it reports one (a real robot's inputs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<crate::body::BodyStatus>,
    /// The cycle's tape, while the controller tapes
    /// ([`Controller::set_taping`]).
    #[serde(skip)]
    pub tape: Option<Box<protocol::tape::CycleTape>>,
}

/// The team as this robot sees it at the end of a cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeamEntry {
    /// Who holds the ball (player number).
    pub ball_holder: Option<u32>,
    /// This robot's booking: idle, requesting, holding.
    pub booking: BookingState,
    /// Teammates heard recently: player, x, y, theta, role.
    pub mates: Vec<[f64; 5]>,
}

pub struct Controller {
    pub config: ControllerConfig,
    lps: Lps,
    gm: GlobalMap,
    camera: CameraControl,
    cm: Commander,
    /// The Lua state, behind the watchdog on its script thread.
    lua: Watchdog,
    referee: RefereeInfo,
    /// The `GameController`'s view, which overrides the body's referee.
    referee_override: Option<RefereeInfo>,
    role: Role,
    role_since_ms: u64,
    /// TCM: this robot's view of its team, when team communication runs.
    team: Option<TeamState>,
    /// What the last cycle knew of this robot, for its team message.
    own: OwnState,
    last_now_ms: u64,
    cycles: u64,
    script_errors: u64,
    ball_seen_cycles: u64,
    stopped: bool,
    /// Read-only expressions evaluated after every cycle's scripts.
    exprs: std::sync::Arc<[String]>,
    /// A cycle whose scripts are paused at a line (the debugger's): it
    /// ends once they are let go.
    suspended: Option<Suspended>,
    /// Tape every cycle (someone records them).
    taping: bool,
}

/// What a cycle paused in its scripts still needs once they are done.
#[derive(Debug, Clone)]
struct Suspended {
    started: Instant,
    now: u64,
    head_pan: f64,
    kicking: bool,
    /// The body's condition when it sensed.
    body: Option<crate::body::BodyStatus>,
    /// The job and inputs, for the tape.
    tape: Option<Box<(protocol::tape::TapeJob, protocol::tape::TapeInputs)>>,
}

impl Controller {
    pub fn new(config: ControllerConfig, mut store: ScriptStore) -> Result<Self, HostError> {
        store.set_max_bytes(config.lua.script_bytes);
        let mut lua = Watchdog::new(store, config.lua, config.id)?;
        lua.set_think_on(config.think_on);
        lua.set_pacing(config.pacing);
        Ok(Self {
            lps: Lps::new(config.lps),
            gm: GlobalMap::new(config.gm, config.field.clone(), config.seed),
            camera: CameraControl::new(config.camera),
            cm: Commander::new(config.walk),
            lua,
            referee: RefereeInfo::default(),
            referee_override: None,
            role: Role::for_player(config.player),
            role_since_ms: 0,
            team: None,
            own: OwnState::default(),
            last_now_ms: 0,
            cycles: 0,
            script_errors: 0,
            ball_seen_cycles: 0,
            stopped: false,
            exprs: std::sync::Arc::from(Vec::new()),
            suspended: None,
            taping: false,
            config,
        })
    }

    pub fn lps(&self) -> &Lps {
        &self.lps
    }

    pub fn gm(&self) -> &GlobalMap {
        &self.gm
    }

    /// The Lua state, when it is home between cycles (not out on a late
    /// cycle, not being rebuilt).
    pub fn host(&self) -> Option<&LuaHost> {
        self.lua.host()
    }

    pub fn host_mut(&mut self) -> Option<&mut LuaHost> {
        self.lua.host_mut()
    }

    /// The Lua state for a change of `name`: refused while the state is out
    /// on a late cycle or being rebuilt.
    fn home_host(&mut self, name: &str) -> Result<&mut LuaHost, ScriptError> {
        if let Some(p) = self.lua.line_pause() {
            return Err(ScriptError::new(
                crate::lua::ScriptErrorKind::Runtime,
                name,
                None,
                format!(
                    "the scripts are paused at {}.lua:{} by the debugger; continue (or step out of the cycle) and push again",
                    p.script, p.line
                ),
            ));
        }
        self.lua.host_mut().ok_or_else(|| {
            ScriptError::new(
                crate::lua::ScriptErrorKind::Overrun,
                name,
                None,
                "the robot's Lua state is being replaced after a script hung; push again in a second",
            )
        })
    }

    /// Replace a script (compiled first, written to disk when accepted);
    /// a disabled script runs again from its new version.
    pub fn replace_script(&mut self, name: &str, source: &str) -> Result<u32, ScriptError> {
        let host = self.home_host(name)?;
        let version = host.replace(name, source)?;
        self.lua.lift(name);
        Ok(version)
    }

    /// Replace the HFSM project `name`: `source` is the Lua generated from
    /// `project` (off the control loop). The project file is written when
    /// the Lua compiles; the version and the file are returned.
    pub fn replace_project(
        &mut self,
        name: &str,
        source: &str,
        project: &crate::lua::scripts::PushedProject,
    ) -> Result<(u32, String), ScriptError> {
        let host = self.home_host(name)?;
        let (version, path) = host.replace_project(name, source, project)?;
        self.lua.register_external(name, path.clone());
        self.lua.lift(name);
        Ok((version, path.display().to_string()))
    }

    /// Put a studio's push in place with the next cycle's scripts (on
    /// their thread, never this one); its outcome comes back through
    /// [`Controller::take_pushed`].
    pub fn queue_push(&mut self, push: crate::think::Push) {
        self.lua.queue_push(push);
    }

    /// What became of queued pushes since the last call.
    pub fn take_pushed(&mut self) -> Vec<crate::think::PushOutcome> {
        self.lua.take_pushed()
    }

    /// Put the queued pushes in place without a cycle (a robot the
    /// debugger holds), and collect what the script thread sent back.
    pub fn apply_pushes_now(&mut self) {
        self.lua.poll(self.last_now_ms);
        self.lua.apply_pushes(self.last_now_ms);
    }

    /// Pushes queued and not answered yet.
    pub fn pushes_pending(&self) -> bool {
        self.lua.pushes_pending()
    }

    /// The watchdog over the scripts.
    pub fn watchdog(&self) -> &Watchdog {
        &self.lua
    }

    pub fn watchdog_mut(&mut self) -> &mut Watchdog {
        &mut self.lua
    }

    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// Play in a team: roles and ball booking come from team messages.
    pub fn enable_team(&mut self, config: TcmConfig) {
        let team = TeamState::new(config);
        // The scripts see the team's starting role from the first cycle.
        self.role = team.role();
        self.team = Some(team);
    }

    pub fn team(&self) -> Option<&TeamState> {
        self.team.as_ref()
    }

    pub fn team_mut(&mut self) -> Option<&mut TeamState> {
        self.team.as_mut()
    }

    /// A teammate's message (robot time `now_ms`).
    pub fn team_receive(&mut self, msg: TeamMessage, now_ms: u64) {
        if let Some(t) = &mut self.team {
            t.receive(msg, now_ms);
        }
    }

    /// This robot's team message, if one is due (after a cycle).
    /// Nothing is sent in INITIAL, SET or FINISHED (robots stand; the
    /// budget is kept for play), except by a penalised robot.
    pub fn team_outgoing(&mut self, now_ms: u64) -> Option<TeamMessage> {
        use crate::game::GameState;
        let standing = matches!(
            self.referee.state,
            GameState::Initial | GameState::Set | GameState::Finished
        );
        if standing && !self.referee.penalized {
            return None;
        }
        let own = self.own;
        self.team.as_mut()?.outgoing(now_ms, &own)
    }

    /// Robot time of the last cycle, ms.
    pub fn now_ms(&self) -> u64 {
        self.last_now_ms
    }

    /// The `GameController`'s referee (None: the body's own, if any).
    pub fn set_referee_override(&mut self, referee: Option<RefereeInfo>) {
        self.referee_override = referee;
    }

    pub fn referee(&self) -> &RefereeInfo {
        &self.referee
    }

    pub fn script_errors(&self) -> u64 {
        self.script_errors
    }

    pub fn ball_seen_cycles(&self) -> u64 {
        self.ball_seen_cycles
    }

    /// Run `name` as the low-level behavior from the next cycle on.
    pub fn set_behavior(&mut self, name: &str) {
        name.clone_into(&mut self.config.behavior);
    }

    /// Run `name` as the high-level (HFSM) step from the next cycle on, or
    /// none.
    pub fn set_high_level(&mut self, name: Option<String>) {
        self.config.high_level = name;
    }

    /// The read-only expressions to evaluate after every cycle's scripts
    /// (the record's `values` follow their order).
    pub fn set_expressions(&mut self, exprs: Vec<String>) {
        if *self.exprs != *exprs {
            self.exprs = std::sync::Arc::from(exprs);
        }
    }

    /// Evaluate read-only expressions once, now, against the last cycle's
    /// inputs (on the script thread, behind the watchdog like a cycle's
    /// scripts; no script runs). Empty when Lua is not available.
    pub fn eval(&mut self, exprs: Vec<String>) -> Vec<Result<serde_json::Value, String>> {
        let job = ThinkJob {
            inputs: crate::lua::chaos::ChaosInputs::default(),
            behavior: String::new(),
            high_level: None,
            hbm: self.config.hbm,
            fallback: None,
            deadline: None,
            exprs: std::sync::Arc::from(exprs),
            eval_only: true,
            tape: false,
            pushes: Vec::new(),
        };
        let n = job.exprs.len();
        let thought = self.lua.think(job, self.last_now_ms);
        if thought.values.len() == n {
            return thought.values;
        }
        // Lua could not run them (paused at a line, being rebuilt): say why.
        let why = thought.pass.errors.first().map_or_else(
            || "Lua is not available on the robot right now".to_owned(),
            |e| e.message.clone(),
        );
        vec![Err(why); n]
    }

    /// Go on from a recorded moment (a fork or a scenario): the pose
    /// estimate, the role and the scripts' state of `point`. The LPS
    /// starts empty: the robot sees again what is in view.
    pub fn resume_from(&mut self, point: &protocol::tape::ResumePoint) -> Result<(), String> {
        let [x, y, theta, _, sx, sy, stheta] = point.estimate;
        self.gm.seed_pose(
            crate::geometry::Pose::new(x, y, theta.to_radians()),
            sx,
            sy,
            stheta.to_radians(),
        );
        if let Some(role) = point
            .role
            .and_then(|v| Role::ALL.into_iter().find(|r| r.lua_value() == v))
        {
            self.role = role;
            self.role_since_ms = point.role_since_ms;
        }
        let host = self
            .lua
            .host_mut()
            .ok_or("the robot's Lua state is not available")?;
        host.apply_seed(&point.seed, point.seed.globals.as_deref())
    }

    /// Tape every cycle from now on (the record's `tape`), or stop.
    pub fn set_taping(&mut self, on: bool) {
        self.taping = on;
    }

    pub fn taping(&self) -> bool {
        self.taping
    }

    /// Stopped: the cycle runs, but set-points are zero and no kick starts.
    pub fn set_stopped(&mut self, stopped: bool) {
        self.stopped = stopped;
    }

    pub fn stopped(&self) -> bool {
        self.stopped
    }

    /// What the team is told about this robot.
    fn own_state(&self, now_ms: u64) -> OwnState {
        let gs = self.gm.state();
        let pose = gs.pose_view();
        let ball = self.lps.get(ObjectId::Ball);
        let view = ball.view(now_ms, self.lps.started_ms());
        let known = gs.ball_quality > 0.0;
        // The team hears what this robot saw itself, never the team ball
        // (that would echo a teammate's report back as a new sighting).
        let own = gs.own_ball;
        OwnState {
            x: pose.x,
            y: pose.y,
            theta: pose.theta,
            pose_quality: pose.quality,
            ball: own.map(|o| (o.position.x, o.position.y, view.age, o.quality)),
            ball_velocity: own.map_or((0.0, 0.0), |o| (o.velocity.x, o.velocity.y)),
            ball_distance: if view.anchoring > 0.0 {
                Some(view.rho)
            } else if known {
                Some((gs.ball.x - pose.x).hypot(gs.ball.y - pose.y))
            } else {
                None
            },
            penalized: self.referee.penalized,
            stopped: matches!(
                self.referee.state,
                crate::game::GameState::Ready | crate::game::GameState::Set
            ),
        }
    }

    fn chaos_inputs(&self, now_ms: u64) -> ChaosInputs {
        let started = self.lps.started_ms();
        let lost = self.camera.config.lost_below;
        let gs = self.gm.state();
        ChaosInputs {
            now_ms,
            lps: ObjectId::ALL.map(|o| self.lps.get(o).view(now_ms, started)),
            expected: ObjectId::ALL.map(|o| self.lps.get(o).is_expected(lost)),
            gs: gs.pose_view(),
            ball: BallView {
                x: gs.ball.x,
                y: gs.ball.y,
                quality: gs.ball_quality,
                source: gs.ball_source.name(),
            },
            ball_vel: (gs.ball_velocity.x, gs.ball_velocity.y),
            mates: self
                .team
                .as_ref()
                .map(|t| {
                    t.mates(now_ms)
                        .map(|m| MateView {
                            id: u32::from(m.msg.player),
                            x: f64::from(m.msg.x),
                            y: f64::from(m.msg.y),
                            theta: f64::from(m.msg.theta),
                            role: m.msg.role.map_or(0, Role::lua_value),
                            ball_x: f64::from(m.msg.ball_x),
                            ball_y: f64::from(m.msg.ball_y),
                            age: now_ms.saturating_sub(m.heard_ms),
                        })
                        .collect()
                })
                .unwrap_or_default(),
            team_booking: self.team.is_some(),
            ball_holder: self.team.as_ref().and_then(|t| {
                t.holder(now_ms)
                    .map(|p| (u32::from(p), p == self.config.player))
            }),
            game_state: self.referee.lua_state(),
            role: Some(self.role),
            role_since_ms: self.role_since_ms,
            my_id: self.config.id,
            head_reach_deg: self.camera.config.pan_limit_deg + self.config.half_fov_deg,
        }
    }

    /// One control cycle against `body` (a pause of the scripts at a line
    /// is let go at once: only a [`crate::robot::Robot`] holds one).
    pub fn cycle(&mut self, body: &mut dyn Body) -> CycleRecord {
        let mut record = self.cycle_or_pause(body);
        loop {
            match record {
                Some(r) => return r,
                None => record = self.resume_cycle(body, Resume::Continue),
            }
        }
    }

    /// Whether a cycle is paused in its scripts.
    pub fn is_suspended(&self) -> bool {
        self.suspended.is_some()
    }

    /// Where the scripts of the suspended cycle are paused.
    pub fn line_pause(&self) -> Option<LinePause> {
        self.lua.line_pause()
    }

    /// Pause the scripts at these lines (script name, line).
    pub fn set_line_breakpoints(&mut self, lines: Vec<(String, u32)>) {
        self.lua.set_line_breakpoints(lines);
    }

    /// Go on with the cycle paused in its scripts: its record once it
    /// ends, None when the scripts pause again. Without a suspended
    /// cycle, a new one runs.
    pub fn resume_cycle(&mut self, body: &mut dyn Body, how: Resume) -> Option<CycleRecord> {
        let Some(suspended) = self.suspended.take() else {
            return self.cycle_or_pause(body);
        };
        match self.lua.resume(how, suspended.now) {
            Thinking::Done(thought) => Some(self.finish(body, suspended, thought)),
            Thinking::Paused => {
                self.suspended = Some(suspended);
                None
            }
        }
    }

    /// One control cycle against `body`; None when its scripts paused at
    /// a line breakpoint ([`Controller::resume_cycle`] goes on with it).
    pub fn cycle_or_pause(&mut self, body: &mut dyn Body) -> Option<CycleRecord> {
        let started = Instant::now();
        self.lua.prepare();
        // 1. Sense.
        let sense = body.sense();
        let now = sense.time_ms;
        if let Some(r) = self.referee_override.or(sense.referee) {
            if self.referee.penalized && !r.penalized {
                // Back from a penalty: the referee placed it by hand.
                self.gm.reenter();
            }
            self.referee = r;
        }
        // 2. PAM.
        let view = CameraView {
            pan: sense.head_pan,
            half_fov: self.config.half_fov_deg.to_radians(),
        };
        self.lps
            .update(now, sense.odometry, &sense.detections, Some(view));
        // 3. GM, then GM predictions for what the LPS does not know.
        let mates_balls = self
            .team
            .as_ref()
            .map(|t| t.ball_reports(now))
            .unwrap_or_default();
        self.gm.update(
            now,
            sense.odometry,
            &sense.detections,
            &self.lps,
            &mates_balls,
        );
        let gm = &self.gm;
        self.lps.fill_predictions(|o| gm.predict(o));
        if self.lps.get(ObjectId::Ball).seen {
            self.ball_seen_cycles += 1;
        }
        // 4.–5. High-level step, then the selected low-level behavior, on
        // the script thread; the loop waits at most Lua's share of the
        // cycle for them.
        let job = ThinkJob {
            inputs: self.chaos_inputs(now),
            behavior: self.config.behavior.clone(),
            high_level: self.config.high_level.clone(),
            hbm: self.config.hbm,
            fallback: self.config.fallback.clone(),
            deadline: None,
            exprs: std::sync::Arc::clone(&self.exprs),
            eval_only: false,
            tape: self.taping,
            pushes: Vec::new(),
        };
        let suspended = Suspended {
            started,
            now,
            head_pan: sense.head_pan,
            kicking: sense.kicking.is_some(),
            body: sense.status.clone(),
            tape: self.taping.then(|| {
                let mut taped = crate::tape::job_to_tape(&job);
                taped.side = self.config.team.as_str().into();
                taped.player = self.config.player;
                Box::new((taped, crate::tape::inputs_to_tape(&job.inputs)))
            }),
        };
        match self.lua.think_or_pause(job, now) {
            Thinking::Done(thought) => Some(self.finish(body, suspended, thought)),
            Thinking::Paused => {
                self.suspended = Some(suspended);
                None
            }
        }
    }

    /// Steps 6–8 of a cycle, once its scripts are done.
    fn finish(
        &mut self,
        body: &mut dyn Body,
        suspended: Suspended,
        thought: crate::think::Thought,
    ) -> CycleRecord {
        let Suspended {
            started,
            now,
            head_pan,
            kicking,
            body: body_status,
            tape,
        } = suspended;
        let pass = &thought.pass;
        let rejections = thought
            .events
            .iter()
            .filter(|e| matches!(e, ScriptEvent::Rejected { .. }))
            .count();
        self.script_errors += (pass.errors.len() + rejections) as u64;
        // 6. TCM: the team's view takes this cycle's booking calls, then
        // decides the booking and the roles (messages go out after the
        // cycle, by the transport).
        self.last_now_ms = now;
        self.own = self.own_state(now);
        if let Some(team) = &mut self.team {
            match pass.booking {
                Some(true) => team.book(now),
                Some(false) => team.release(),
                None => {}
            }
            team.update(now, &self.own);
            if team.role() != self.role {
                self.role = team.role();
                self.role_since_ms = now;
            }
        }
        // 7. Camera control.
        let head = self.camera.decide(&pass.needs, &self.lps, head_pan);
        // 8. CM: a failed cycle stops the robot walking for that cycle, and
        // so does a body whose inputs cannot be trusted.
        let period_s = self.config.period_ms as f64 / 1000.0;
        let halted = body_status.as_ref().is_some_and(|b| b.halted.is_some());
        let actuation = if pass.ok && !self.stopped && !halted {
            self.cm.command(
                &pass.setpoints,
                &self.referee,
                kicking,
                period_s,
                head.pan_target,
            )
        } else {
            self.cm.halt(head.pan_target)
        };
        body.actuate(&actuation);
        self.cycles += 1;
        let tape = tape.map(|t| {
            let (job, inputs) = *t;
            Box::new(protocol::tape::CycleTape {
                cycle: self.cycles,
                t_ms: now,
                robot: self.config.id,
                job,
                inputs,
                seed: thought.seed.clone().unwrap_or_default(),
                out: crate::tape::decision(&thought.pass, &thought.events),
            })
        });
        let mut record = self.record(now, head_pan, head, thought, started);
        record.tape = tape;
        record.body = body_status;
        record
    }

    fn record(
        &self,
        now: u64,
        head_pan: f64,
        head: HeadDecision,
        thought: crate::think::Thought,
        started: Instant,
    ) -> CycleRecord {
        let crate::think::Thought {
            pass,
            events,
            instructions: lua_instructions,
            values,
            ..
        } = thought;
        let gs = self.gm.state();
        let started_ms = self.lps.started_ms();
        CycleRecord {
            cycle: self.cycles,
            t_ms: now,
            behavior: pass.behavior,
            hfsm_path: pass.hfsm_path,
            hfsm_transitions: pass.hfsm_transitions,
            game_state: self.referee.robot_state(),
            role: self.role,
            lps: ObjectId::ALL
                .iter()
                .map(|&o| {
                    let lpo = self.lps.get(o);
                    LpsEntry {
                        object: o,
                        view: lpo.view(now, started_ms),
                        need: pass.needs.get(o),
                        source: lpo.source,
                    }
                })
                .collect(),
            fixation: head.fixation,
            scanning: head.scanning,
            head_pan: to_degrees_normalized(head_pan),
            gs: gs.pose_view(),
            ball: BallEntry {
                x: gs.ball.x,
                y: gs.ball.y,
                quality: gs.ball_quality,
                source: gs.ball_source,
            },
            ball_vel: BallVelEntry {
                vx: gs.ball_velocity.x,
                vy: gs.ball_velocity.y,
            },
            setpoints: pass.setpoints,
            applied: self.cm.last(),
            errors: pass.errors,
            script_events: events,
            log: pass.log,
            hbm: pass.hbm,
            lua_instructions,
            values,
            cycle_us: started.elapsed().as_micros() as u64,
            team: self.team.as_ref().map(|t| TeamEntry {
                ball_holder: t.holder(now).map(u32::from),
                booking: t.booking(),
                mates: t
                    .mates(now)
                    .map(|m| {
                        [
                            f64::from(m.msg.player),
                            f64::from(m.msg.x),
                            f64::from(m.msg.y),
                            f64::from(m.msg.theta),
                            m.msg.role.map_or(0.0, |r| r.lua_value() as f64),
                        ]
                    })
                    .collect(),
            }),
            body: None,
            tape: None,
        }
    }
}

/// A record of nothing, for tests of what reads records.
#[cfg(test)]
pub(crate) mod tests_support {
    use super::{BallEntry, BallVelEntry, CycleRecord};

    pub fn empty_record() -> CycleRecord {
        CycleRecord {
            cycle: 0,
            t_ms: 0,
            behavior: String::new(),
            hfsm_path: None,
            hfsm_transitions: Vec::new(),
            game_state: crate::game::RobotState::default(),
            role: crate::role::Role::Attacker,
            lps: Vec::new(),
            fixation: None,
            scanning: false,
            head_pan: 0.0,
            gs: crate::gm::GsView::default(),
            ball: BallEntry {
                x: 0.0,
                y: 0.0,
                quality: 0.0,
                source: crate::gm::BallSource::None,
            },
            ball_vel: BallVelEntry { vx: 0.0, vy: 0.0 },
            setpoints: crate::cm::SetPoints::default(),
            applied: crate::cm::Applied::default(),
            errors: Vec::new(),
            script_events: Vec::new(),
            log: Vec::new(),
            hbm: None,
            lua_instructions: 0,
            values: Vec::new(),
            cycle_us: 0,
            team: None,
            body: None,
            tape: None,
        }
    }
}
