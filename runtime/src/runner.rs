//! Running one controlled robot in the simulated world: headless as fast as
//! the CPU allows, or in real time; writing the trace; the run's summary.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::cycle::{Controller, ControllerConfig, CycleRecord};
use crate::geometry::{Field, Point, Pose, to_degrees_normalized};
use crate::link::{CommandKind, LinkConfig, RobotLink};
use crate::lua::{HostError, LoadStrategy, ScriptStore};
use crate::sim::{SimConfig, World, WorldEvent};
use protocol::robot_to_studio::Rejection;

/// Cycle times kept for the summary (one hour at 10 Hz).
const MAX_CYCLE_TIMES: usize = 36_000;

#[derive(Debug, Clone, PartialEq)]
pub struct SimRunConfig {
    pub seconds: f64,
    pub seed: u64,
    pub realtime: bool,
    pub behaviors_dir: PathBuf,
    pub strategy: LoadStrategy,
    /// Watch the behaviors directory for changes.
    pub watch: bool,
    pub controller: ControllerConfig,
    pub sim: SimConfig,
    pub robot_start: Pose,
    pub ball_start: Point<Field>,
    /// Echo Lua `print`s and script errors to stderr.
    pub echo_log: bool,
    /// An HFSM (project JSON or generated Lua) run as the high-level step.
    pub hfsm: Option<PathBuf>,
    /// Serve studios on this address.
    pub listen: Option<std::net::SocketAddr>,
    /// Listen to the `GameController` (its referee overrides the
    /// simulator's own while packets arrive).
    pub gamecontroller: Option<crate::gamecontroller::GcConfig>,
    pub key: Option<protocol::TeamKey>,
}

impl Default for SimRunConfig {
    fn default() -> Self {
        Self {
            seconds: 30.0,
            seed: 1,
            realtime: false,
            behaviors_dir: PathBuf::from("behaviors"),
            strategy: LoadStrategy::Bytecode,
            watch: true,
            controller: ControllerConfig::default(),
            sim: SimConfig::default(),
            robot_start: Pose::new(-1500.0, -600.0, 0.0),
            ball_start: Point::new(0.0, 0.0),
            echo_log: false,
            hfsm: None,
            listen: None,
            gamecontroller: None,
            key: None,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Host(#[from] HostError),
    #[error("cannot watch the behaviors directory {dir}: {source}")]
    Watch { dir: String, source: notify::Error },
    #[error("behaviors directory {0} does not exist (pass --behaviors DIR)")]
    NoBehaviors(String),
    #[error("cannot listen on {addr}: {source}")]
    Listen {
        addr: String,
        source: std::io::Error,
    },
    #[error("HFSM file {0} does not exist")]
    NoHfsm(String),
    #[error("cannot start a thread: {0}")]
    Thread(std::io::Error),
    #[error("cannot write the trace {path}: {source}")]
    Trace {
        path: String,
        source: std::io::Error,
    },
}

pub use crate::lua::scripts::hfsm_script_name;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseOut {
    pub x: f64,
    pub y: f64,
    /// Degrees.
    pub theta: f64,
}

impl From<Pose> for PoseOut {
    fn from(p: Pose) -> Self {
        Self {
            x: p.x,
            y: p.y,
            theta: to_degrees_normalized(p.theta),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct XY {
    pub x: f64,
    pub y: f64,
}

/// Ground truth of the simulator, added to trace lines.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    pub robot: PoseOut,
    pub ball: XY,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Goals {
    pub home: u32,
    pub away: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Final {
    pub robot: PoseOut,
    pub ball: XY,
    pub estimate: PoseOut,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CycleTimes {
    pub median: u64,
    pub max: u64,
}

/// The one JSON line `robot sim` prints at the end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub behavior: String,
    pub seed: u64,
    pub script_cache: LoadStrategy,
    pub cycles: u64,
    pub sim_seconds: f64,
    pub wall_seconds: f64,
    pub script_errors: u64,
    pub ball_seen_cycles: u64,
    pub goals: Goals,
    pub kicks: u64,
    pub kicks_hit: u64,
    /// The active HFSM path at the end (with `--hfsm`).
    pub hfsm_path: Option<String>,
    #[serde(rename = "final")]
    pub final_state: Final,
    pub cycle_us: CycleTimes,
    /// Team communication, when the robot talks to teammates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub team: Option<TeamSummary>,
}

/// The robot's team at the end of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeamSummary {
    pub sent: u64,
    pub received: u64,
    /// Teammates heard recently (player numbers).
    pub mates: Vec<u8>,
    pub role: String,
    pub role_switches: u64,
    pub booking: String,
}

#[derive(Serialize)]
struct TraceLine<'a> {
    #[serde(flatten)]
    record: &'a CycleRecord,
    truth: Truth,
}

pub struct SimRunner {
    pub config: SimRunConfig,
    world: World,
    controller: Controller,
    robot: usize,
    trace: Option<(String, BufWriter<File>)>,
    cycle_us: Vec<u64>,
    kicks: u64,
    kicks_hit: u64,
    started: Instant,
    last_echoed_error: Option<String>,
    last_hfsm_path: Option<String>,
    /// More robots in the world, each with its own controller.
    others: Vec<(usize, Controller)>,
    link: Option<RobotLink>,
    last_logged_error: Option<(String, u64)>,
    gc: Option<crate::gamecontroller::GcReceiver>,
    /// Team sockets: of the main robot, and of others by world index.
    team_sockets: Vec<(Option<usize>, crate::tcm::udp::TeamSocket)>,
}

impl SimRunner {
    pub fn new(mut config: SimRunConfig) -> Result<Self, RunError> {
        if !config.behaviors_dir.is_dir() {
            return Err(RunError::NoBehaviors(
                config.behaviors_dir.display().to_string(),
            ));
        }
        let mut world = World::new(config.sim.clone(), config.seed);
        config.controller.seed = config.seed;
        config.controller.field = config.sim.field.clone();
        config.controller.half_fov_deg = config.sim.camera.fov_deg / 2.0;
        config.controller.camera.pan_limit_deg = config.sim.camera.pan_limit_deg;
        let robot = world.add_robot(
            config.controller.team,
            config.controller.player,
            config.robot_start,
        );
        world.place_ball(config.ball_start);
        let mut store = ScriptStore::new(&config.behaviors_dir, config.strategy);
        if let Some(path) = &config.hfsm {
            if !path.is_file() {
                return Err(RunError::NoHfsm(path.display().to_string()));
            }
            let name = hfsm_script_name(path);
            store.register_external(&name, path.clone());
            config.controller.high_level = Some(name);
        }
        if config.watch {
            store.watch().map_err(|source| RunError::Watch {
                dir: config.behaviors_dir.display().to_string(),
                source,
            })?;
        }
        let controller = Controller::new(config.controller.clone(), store)?;
        let link = match config.listen {
            Some(listen) => Some(
                RobotLink::start(LinkConfig {
                    listen,
                    key: config.key.clone(),
                    robot_id: config.controller.id,
                    team: match config.controller.team {
                        crate::game::Team::Home => "home".into(),
                        crate::game::Team::Away => "away".into(),
                    },
                    player: config.controller.player,
                    script_cache: config.strategy.name().into(),
                    behaviors_dir: config.behaviors_dir.clone(),
                })
                .map_err(|source| RunError::Listen {
                    addr: listen.to_string(),
                    source,
                })?,
            ),
            None => None,
        };
        // A robot does not die because the port is taken: it says so and
        // plays on with the simulator's referee.
        let gc = config.gamecontroller.and_then(|c| {
            crate::gamecontroller::GcReceiver::bind(c)
                .map_err(|e| {
                    eprintln!(
                        "GameController: cannot listen on UDP {}: {e}; playing without it (choose another with --gamecontroller-port)",
                        c.port
                    );
                })
                .ok()
        });
        Ok(Self {
            config,
            world,
            controller,
            robot,
            trace: None,
            cycle_us: Vec::new(),
            kicks: 0,
            kicks_hit: 0,
            started: Instant::now(),
            last_echoed_error: None,
            last_hfsm_path: None,
            others: Vec::new(),
            link,
            last_logged_error: None,
            gc,
            team_sockets: Vec::new(),
        })
    }

    /// Team communication for the main robot (`None`) or another robot
    /// (its world index, from [`SimRunner::add_robot`]).
    pub fn enable_team(
        &mut self,
        robot: Option<usize>,
        config: crate::tcm::TcmConfig,
        socket: crate::tcm::udp::TeamSocket,
    ) {
        if let Some(c) = self.controller_of(robot) {
            c.enable_team(config);
            self.team_sockets.push((robot, socket));
        }
    }

    fn controller_of(&mut self, robot: Option<usize>) -> Option<&mut Controller> {
        match robot {
            None => Some(&mut self.controller),
            Some(i) => self
                .others
                .iter_mut()
                .find(|(index, _)| *index == i)
                .map(|(_, c)| c),
        }
    }

    /// Team messages in, before the cycles; the budget from the
    /// `GameController` when it speaks.
    fn team_receive(&mut self) {
        let budget = self.gc.as_ref().and_then(|gc| gc.budget(Instant::now()));
        let mut sockets = std::mem::take(&mut self.team_sockets);
        for (robot, socket) in &mut sockets {
            let msgs = socket.receive();
            if let Some(c) = self.controller_of(*robot) {
                let now = c.now_ms();
                for m in msgs {
                    c.team_receive(m, now);
                }
                if let (Some((left, secs)), Some(t)) = (budget, c.team_mut()) {
                    t.set_budget(left, secs);
                }
            }
        }
        self.team_sockets = sockets;
    }

    /// Team messages out, after the cycles.
    fn team_send(&mut self) {
        let mut sockets = std::mem::take(&mut self.team_sockets);
        for (robot, socket) in &mut sockets {
            if let Some(c) = self.controller_of(*robot) {
                let now = c.now_ms();
                if let Some(m) = c.team_outgoing(now) {
                    socket.send(&m);
                }
            }
        }
        self.team_sockets = sockets;
    }

    /// The `GameController` receiver, if one listens.
    pub fn gamecontroller(&self) -> Option<&crate::gamecontroller::GcReceiver> {
        self.gc.as_ref()
    }

    /// Take the `GameController`'s newest packet before a cycle.
    fn poll_gamecontroller(&mut self) {
        if let Some(gc) = &mut self.gc {
            let now = Instant::now();
            gc.poll(now);
            self.controller
                .set_referee_override(gc.referee(now, self.controller.config.team));
        }
    }

    /// The robot's `RGrt` status after a cycle (sent once a second).
    fn report_to_gamecontroller(&mut self, record: &CycleRecord) {
        let Some(gc) = &mut self.gc else { return };
        let ball = record
            .lps
            .iter()
            .find(|e| e.object == crate::objects::ObjectId::Ball);
        let (ball_age, ball_xy) = match ball {
            Some(b) if b.view.anchoring > 0.0 => (
                b.view.age as f32 / 1000.0,
                [b.view.x as f32, b.view.y as f32],
            ),
            _ => (-1.0, [0.0, 0.0]),
        };
        let status = crate::gamecontroller::ReturnData {
            player_num: self.controller.config.player,
            team_num: gc.config().team,
            fallen: 0,
            pose: [
                record.gs.x as f32,
                record.gs.y as f32,
                record.gs.theta.to_radians() as f32,
            ],
            ball_age,
            ball: ball_xy,
        };
        gc.send_status(Instant::now(), &status);
    }

    /// Add another robot (world pose) running `config.behavior` (and
    /// `hfsm`, if given) with behaviors from the same directory.
    pub fn add_robot(
        &mut self,
        mut config: ControllerConfig,
        pose: Pose,
        hfsm: Option<PathBuf>,
    ) -> Result<usize, RunError> {
        let index = self.world.add_robot(config.team, config.player, pose);
        config.id = index as u32;
        config.seed = self.config.seed.wrapping_add(1000 * index as u64);
        config.field = self.config.sim.field.clone();
        config.half_fov_deg = self.config.sim.camera.fov_deg / 2.0;
        config.camera.pan_limit_deg = self.config.sim.camera.pan_limit_deg;
        let mut store = ScriptStore::new(&self.config.behaviors_dir, self.config.strategy);
        if let Some(path) = hfsm {
            let name = hfsm_script_name(&path);
            store.register_external(&name, path);
            config.high_level = Some(name);
        }
        let controller = Controller::new(config, store)?;
        self.others.push((index, controller));
        Ok(index)
    }

    /// The controller of another robot added with [`SimRunner::add_robot`].
    pub fn other(&self, index: usize) -> Option<&Controller> {
        self.others
            .iter()
            .find(|(i, _)| *i == index)
            .map(|(_, c)| c)
    }

    /// Write one JSON line per cycle to `path`.
    pub fn trace_to(&mut self, path: &std::path::Path) -> Result<(), RunError> {
        let label = path.display().to_string();
        let f = File::create(path).map_err(|source| RunError::Trace {
            path: label.clone(),
            source,
        })?;
        self.trace = Some((label, BufWriter::new(f)));
        Ok(())
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    pub fn truth(&self) -> Truth {
        let r = &self.world.robots[self.robot];
        Truth {
            robot: r.pose.into(),
            ball: XY {
                x: self.world.ball.position.x,
                y: self.world.ball.position.y,
            },
        }
    }

    /// The studio endpoint's address, when listening.
    pub fn link_addr(&self) -> Option<std::net::SocketAddr> {
        self.link.as_ref().map(RobotLink::local_addr)
    }

    pub fn link(&self) -> Option<&RobotLink> {
        self.link.as_ref()
    }

    /// Between cycles in real time: wait for the next cycle, carrying out
    /// studio commands as they arrive (still between two cycles).
    pub fn idle_until(&mut self, deadline: Instant) {
        loop {
            self.serve_commands();
            let Some(left) = deadline.checked_duration_since(Instant::now()) else {
                return;
            };
            let nap = if self.link.is_some() {
                left.min(Duration::from_millis(2))
            } else {
                left
            };
            std::thread::sleep(nap);
        }
    }

    /// Carry out the studios' commands (at a cycle boundary).
    fn serve_commands(&mut self) {
        let Some(mut link) = self.link.take() else {
            return;
        };
        while let Some(cmd) = link.try_command() {
            let result = self.apply(cmd.kind);
            link.reply(cmd.ticket, result);
        }
        self.link = Some(link);
    }

    fn apply(&mut self, cmd: CommandKind) -> Result<String, Rejection> {
        apply_command(&mut self.controller, cmd)
    }

    /// Telemetry and log lines of a cycle to the studios.
    fn publish(&mut self, record: &CycleRecord, truth: &Truth) {
        let Some(link) = &self.link else { return };
        let errors = self.controller.script_errors();
        link.set_state(record.t_ms, self.controller.config.high_level.clone());
        let mut frame = crate::link::frame::frame(
            record,
            self.controller.config.id,
            errors,
            self.controller.stopped(),
        );
        frame.truth = Some([
            protocol::telemetry::round1(truth.robot.x),
            protocol::telemetry::round1(truth.robot.y),
            protocol::telemetry::round1(truth.robot.theta),
            protocol::telemetry::round1(truth.ball.x),
            protocol::telemetry::round1(truth.ball.y),
        ]);
        link.publish(frame);
        let mut lines = crate::link::frame::log_lines(record);
        // The same error every cycle is sent once a second.
        lines.retain(|l| {
            if l.level != protocol::robot_to_studio::LogLevel::Error {
                return true;
            }
            let fresh = match &self.last_logged_error {
                Some((text, at)) => *text != l.text || record.t_ms >= at + 1000,
                None => true,
            };
            if fresh {
                self.last_logged_error = Some((l.text.clone(), record.t_ms));
            }
            fresh
        });
        if let Some(link) = &self.link {
            link.log(lines);
        }
    }

    /// One control cycle, then physics for one period. Returns the cycle's
    /// record and the ground truth at the time the cycle sensed.
    pub fn step(&mut self) -> Result<(CycleRecord, Truth), RunError> {
        self.serve_commands();
        self.poll_gamecontroller();
        self.team_receive();
        let truth = self.truth();
        let record = {
            let mut body = self.world.body(self.robot);
            self.controller.cycle(&mut body)
        };
        self.report_to_gamecontroller(&record);
        for (index, controller) in &mut self.others {
            let mut body = self.world.body(*index);
            controller.cycle(&mut body);
        }
        self.team_send();
        self.publish(&record, &truth);
        // Bounded for endless runs (the embedded robot): the summary's
        // figures are over the last hour of cycles at most.
        if self.cycle_us.len() >= MAX_CYCLE_TIMES {
            self.cycle_us.drain(..MAX_CYCLE_TIMES / 2);
        }
        self.cycle_us.push(record.cycle_us);
        if record.hfsm_path.is_some() {
            self.last_hfsm_path.clone_from(&record.hfsm_path);
        }
        if self.config.echo_log {
            self.echo(&record);
        }
        if let Some((label, w)) = &mut self.trace {
            let line = TraceLine {
                record: &record,
                truth,
            };
            let res = serde_json::to_writer(&mut *w, &line)
                .map_err(std::io::Error::other)
                .and_then(|()| w.write_all(b"\n"));
            if let Err(source) = res {
                return Err(RunError::Trace {
                    path: label.clone(),
                    source,
                });
            }
        }
        self.world
            .advance(self.config.controller.period_ms as f64 / 1000.0);
        for e in self.world.take_events() {
            if let WorldEvent::Kick { hit, .. } = e {
                self.kicks += 1;
                self.kicks_hit += u64::from(hit);
            }
        }
        Ok((record, truth))
    }

    fn echo(&mut self, record: &CycleRecord) {
        let t = record.t_ms as f64 / 1000.0;
        for line in &record.log {
            eprintln!("[{t:8.1}s {}] {line}", record.behavior);
        }
        for ev in &record.script_events {
            match ev {
                crate::lua::ScriptEvent::Replaced { name, version } => {
                    eprintln!("[{t:8.1}s] {name} v{version} in place");
                }
                crate::lua::ScriptEvent::Rejected { error } => {
                    eprintln!("[{t:8.1}s] rejected new version: {error}");
                }
                crate::lua::ScriptEvent::Removed { name } => {
                    eprintln!("[{t:8.1}s] {name}.lua removed; the loaded version keeps running");
                }
            }
        }
        for e in &record.errors {
            let text = e.to_string();
            if self.last_echoed_error.as_deref() != Some(&text) {
                eprintln!("[{t:8.1}s {}] script error: {text}", record.behavior);
                self.last_echoed_error = Some(text);
            }
        }
    }

    /// Run for the configured time, calling `observe` after every cycle
    /// with its record and the ground truth when it sensed.
    pub fn run(
        &mut self,
        mut observe: impl FnMut(&CycleRecord, &Truth),
    ) -> Result<Summary, RunError> {
        self.started = Instant::now();
        let period = Duration::from_millis(self.config.controller.period_ms);
        let cycles =
            (self.config.seconds * 1000.0 / self.config.controller.period_ms as f64).round() as u64;
        for k in 0..cycles {
            if crate::interrupt::requested() {
                break;
            }
            let (record, truth) = self.step()?;
            observe(&record, &truth);
            if self.config.realtime {
                let due = self.started + period * (k as u32 + 1);
                self.idle_until(due);
            }
        }
        if let Some((label, w)) = &mut self.trace {
            w.flush().map_err(|source| RunError::Trace {
                path: label.clone(),
                source,
            })?;
        }
        Ok(self.summary())
    }

    pub fn summary(&self) -> Summary {
        let mut times = self.cycle_us.clone();
        times.sort_unstable();
        let median = times.get(times.len() / 2).copied().unwrap_or(0);
        let max = times.last().copied().unwrap_or(0);
        let gs = self.controller.gm().state();
        let truth = self.truth();
        Summary {
            behavior: self.config.controller.behavior.clone(),
            seed: self.config.seed,
            script_cache: self.config.strategy,
            cycles: self.controller.cycles(),
            sim_seconds: self.world.time_s(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            script_errors: self.controller.script_errors(),
            ball_seen_cycles: self.controller.ball_seen_cycles(),
            goals: Goals {
                home: self.world.referee.home_score,
                away: self.world.referee.away_score,
            },
            kicks: self.kicks,
            kicks_hit: self.kicks_hit,
            hfsm_path: self.last_hfsm_path.clone(),
            final_state: Final {
                robot: truth.robot,
                ball: truth.ball,
                estimate: gs.pose.pose.into(),
            },
            cycle_us: CycleTimes { median, max },
            team: self.controller.team().map(|t| {
                let now = self.controller.now_ms();
                TeamSummary {
                    sent: t.stats.sent,
                    received: t.stats.received,
                    mates: t.mates(now).map(|m| m.msg.player).collect(),
                    role: t.role().name().to_owned(),
                    role_switches: t.stats.role_switches,
                    booking: format!("{:?}", t.booking()).to_lowercase(),
                }
            }),
        }
    }
}

/// Carry out a studio's command on a robot's controller (at a cycle
/// boundary): push, run alone, run an HFSM, stop.
pub fn apply_command(controller: &mut Controller, cmd: CommandKind) -> Result<String, Rejection> {
    let refuse = |message: String| Rejection {
        file: None,
        line: None,
        column: None,
        message,
    };
    let exists = |c: &Controller, name: &str| c.watchdog().path_of(name).is_file();
    match cmd {
        CommandKind::Push {
            name,
            source,
            project: Some(project),
            ..
        } => match controller.replace_project(&name, &source, &project) {
            Ok((version, path)) => Ok(format!(
                "{name} v{version} in place (project validated and generated, saved as {path})"
            )),
            Err(e) => Err(Rejection {
                file: Some(format!("{name}.hfsm.json")),
                line: e.line,
                column: e.column,
                message: e.message,
            }),
        },
        CommandKind::Push { name, source, .. } => match controller.replace_script(&name, &source) {
            Ok(version) => Ok(format!(
                "{name} v{version} in place (compiled, saved as {name}.lua)"
            )),
            Err(e) => {
                let column = if e.kind == crate::lua::ScriptErrorKind::Syntax {
                    crate::lua::syntax::check_source(&source)
                        .err()
                        .map(|s| s.column)
                } else {
                    None
                };
                Err(Rejection {
                    file: Some(format!("{name}.lua")),
                    line: e.line,
                    column,
                    message: e.message,
                })
            }
        },
        CommandKind::RunBehavior(name) => {
            if !exists(controller, &name) {
                return Err(refuse(format!("this robot has no behavior {name}")));
            }
            controller.set_high_level(None);
            controller.set_behavior(&name);
            controller.set_stopped(false);
            Ok(format!("running {name} alone"))
        }
        CommandKind::RunHfsm(name) => {
            if !exists(controller, &name) {
                return Err(refuse(format!(
                    "this robot has no HFSM {name} (push it first)"
                )));
            }
            controller.set_high_level(Some(name.clone()));
            controller.set_behavior("");
            controller.set_stopped(false);
            Ok(format!("running the HFSM {name}"))
        }
        CommandKind::Stop => {
            controller.set_stopped(true);
            Ok("stopped: set-points zero until a run command".into())
        }
    }
}
