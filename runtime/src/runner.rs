//! Running one controlled robot in the simulated world: headless as fast as
//! the CPU allows, or in real time; writing the trace; the run's summary.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::cycle::{Controller, ControllerConfig, CycleRecord};
use crate::geometry::{Field, Point, Pose, WorldFrame, to_degrees_normalized};
use crate::link::{LinkConfig, RobotLink};
use crate::lua::{HostError, LoadStrategy, ScriptStore};
use crate::robot::Robot;
use crate::sim::{SimConfig, World, WorldEvent};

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
    /// Where the robot and the ball start, in the robot's team's field
    /// frame (converted to the world at the door).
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
    #[error(transparent)]
    Record(#[from] crate::recording::harness::HarnessRecordError),
}

pub use crate::lua::scripts::hfsm_script_name;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseOut {
    pub x: f64,
    pub y: f64,
    /// Degrees.
    pub theta: f64,
}

impl Truth {
    /// As the link carries it: robot x, y, θ (degrees), ball x, y.
    pub fn frame(&self) -> crate::robot::GroundTruth {
        [
            self.robot.x,
            self.robot.y,
            self.robot.theta,
            self.ball.x,
            self.ball.y,
        ]
    }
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

/// Ground truth of the simulator in the robot's own team's field frame
/// (what its GM estimates), added to trace lines.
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
    /// Whether the run was a function of its inputs alone (the same
    /// options, scripts and seed give the same summary, wall-clock
    /// fields aside); if not, why not, robot by robot.
    #[serde(default)]
    pub reproducible: bool,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub not_reproducible: Vec<String>,
    /// The binary that ran: its version and the commit it was built from.
    #[serde(default)]
    pub binary: String,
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
    pub booking: crate::tcm::BookingState,
}

#[derive(Serialize)]
struct TraceLine<'a> {
    #[serde(flatten)]
    record: &'a CycleRecord,
    truth: Truth,
}

/// A step whose robots have not all finished their cycle yet.
struct InStep {
    truth: Truth,
    main: Option<CycleRecord>,
    /// Per robot of `others`: its record once its cycle is done.
    others_done: Vec<Option<CycleRecord>>,
}

pub struct SimRunner {
    pub config: SimRunConfig,
    world: World,
    /// The network inside this process for the robots' team messages in
    /// a run that is not paced ([`SimRunner::team_port`]).
    net: tc_base::datagram::LocalNet,
    /// The robot this run is about (its trace, summary and studio link).
    robot: Robot,
    robot_index: usize,
    trace: Option<(String, BufWriter<File>)>,
    cycle_us: Vec<u64>,
    kicks: u64,
    kicks_hit: u64,
    started: Instant,
    echo: tc_robot::echo::Echo,
    last_hfsm_path: Option<String>,
    /// More robots in the world (a scenario's opponent, a test's
    /// teammate), each a robot of its own, ticked the same way.
    others: Vec<(usize, Robot)>,
    /// A step under way: a robot's cycle paused inside its scripts.
    in_step: Option<InStep>,
    /// `--record`: every robot's cycles and the world, to MCAP.
    recorder: Option<crate::recording::harness::HarnessRecorder>,
    /// The world's events of the last step.
    step_events: Vec<WorldEvent>,
    /// The records of the other robots in the last step.
    others_last: Vec<CycleRecord>,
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
        // Not paced: the deterministic budgets alone bound the scripts.
        config.controller.pacing = pacing(config.realtime);
        fit_to_world(&mut config.controller, &config.sim);
        let frame = config.controller.team.frame();
        let robot_index = world.add_robot(
            config.controller.team,
            config.controller.player,
            frame.pose_to_world(config.robot_start),
        );
        world.place_ball(frame.point_to_world(config.ball_start));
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
        let robot = Robot::new(Controller::new(config.controller.clone(), store)?);
        let mut robot = robot;
        // A robot does not die because the port is taken: it says so and
        // plays on with the simulator's referee.
        if let Some(c) = config.gamecontroller {
            match crate::gamecontroller::GcReceiver::bind(c) {
                Ok(gc) => robot.set_gamecontroller(gc),
                Err(e) => eprintln!(
                    "GameController: cannot listen on UDP {}: {e}; playing without it (choose another with --gamecontroller-port)",
                    c.port
                ),
            }
        }
        let listen = config.listen;
        let key = config.key.clone();
        let mut runner = Self {
            config,
            world,
            net: tc_base::datagram::LocalNet::new(),
            robot,
            robot_index,
            trace: None,
            cycle_us: Vec::new(),
            kicks: 0,
            kicks_hit: 0,
            started: Instant::now(),
            echo: tc_robot::echo::Echo::default(),
            last_hfsm_path: None,
            others: Vec::new(),
            in_step: None,
            recorder: None,
            step_events: Vec::new(),
            others_last: Vec::new(),
        };
        if let Some(listen) = listen {
            runner.serve(listen, key)?;
        }
        Ok(runner)
    }

    /// Serve studios on `listen` (with `key`, else loopback only); the
    /// address it listens on.
    pub fn serve(
        &mut self,
        listen: std::net::SocketAddr,
        key: Option<protocol::TeamKey>,
    ) -> Result<std::net::SocketAddr, RunError> {
        let c = &self.robot.controller().config;
        let link = RobotLink::start(LinkConfig {
            listen,
            key,
            robot_id: c.id,
            team: c.team.as_str().into(),
            player: c.player,
            script_cache: self.config.strategy.name().into(),
            behaviors_dir: self.config.behaviors_dir.clone(),
        })
        .map_err(|source| RunError::Listen {
            addr: listen.to_string(),
            source,
        })?;
        let addr = link.local_addr();
        self.robot.set_link(link);
        Ok(addr)
    }

    /// Record every robot's cycles (telemetry, tapes, log lines) and the
    /// world's true state to `path` (MCAP), from the next step on; the
    /// behaviors and the HFSM are attached. Robots added later are
    /// recorded too.
    pub fn record_to(&mut self, path: &std::path::Path) -> Result<(), RunError> {
        let mut rec = crate::recording::harness::HarnessRecorder::create(
            path,
            &self.world,
            &self.config.behaviors_dir,
        )?;
        self.robot.set_recording(true);
        rec.robot(&self.robot, self.config.hfsm.as_deref())?;
        for (_, r) in &mut self.others {
            r.set_recording(true);
            rec.robot(r, None)?;
        }
        self.recorder = Some(rec);
        Ok(())
    }

    /// End the recording, if one runs (the file gets its summary).
    pub fn finish_recording(&mut self) -> Result<(), RunError> {
        if let Some(rec) = self.recorder.take() {
            rec.finish()?;
        }
        Ok(())
    }

    /// Team communication for the main robot (`None`) or another robot
    /// (its world index, from [`SimRunner::add_robot`]).
    pub fn enable_team(
        &mut self,
        robot: Option<usize>,
        config: crate::tcm::TcmConfig,
        socket: crate::tcm::udp::TeamSocket,
    ) {
        let robot = match robot {
            None => Some(&mut self.robot),
            Some(i) => self
                .others
                .iter_mut()
                .find(|(index, _)| *index == i)
                .map(|(_, r)| r),
        };
        if let Some(r) = robot {
            r.set_team(config, socket);
        }
    }

    /// A port for a robot's team messages: on the network inside this
    /// run when it is not paced (what is sent in a cycle is there when a
    /// teammate reads, whatever the machine does), on loopback UDP in real
    /// time.
    pub fn team_port(&self) -> std::io::Result<tc_base::datagram::Port> {
        if self.config.realtime {
            tc_base::datagram::Port::udp(std::net::SocketAddr::from(([127, 0, 0, 1], 0)))
        } else {
            Ok(self.net.bind())
        }
    }

    /// Why this run's summary is not a function of its inputs alone
    /// (robot by robot), if it is not.
    pub fn not_reproducible(&self) -> Vec<String> {
        let label = |r: &Robot| {
            let c = &r.controller().config;
            let side = c.team.as_str();
            format!("{side} player {}", c.player)
        };
        std::iter::once(&self.robot)
            .chain(self.others.iter().map(|(_, r)| r))
            .flat_map(|r| {
                let who = label(r);
                r.unreproducible()
                    .into_iter()
                    .map(move |why| format!("{who}: {why}"))
            })
            .collect()
    }

    /// The `GameController` receiver, if one listens.
    pub fn gamecontroller(&self) -> Option<&crate::gamecontroller::GcReceiver> {
        self.robot.gamecontroller()
    }

    /// Add another robot (at a world pose) running `config.behavior` (and
    /// `hfsm`, if given) with behaviors from the same directory.
    pub fn add_robot(
        &mut self,
        config: ControllerConfig,
        pose: Pose<WorldFrame>,
        hfsm: Option<PathBuf>,
    ) -> Result<usize, RunError> {
        let dir = self.config.behaviors_dir.clone();
        self.add_robot_from(config, pose, hfsm, &dir)
    }

    /// Add another robot whose behaviors come from `behaviors_dir`.
    pub fn add_robot_from(
        &mut self,
        mut config: ControllerConfig,
        pose: Pose<WorldFrame>,
        hfsm: Option<PathBuf>,
        behaviors_dir: &std::path::Path,
    ) -> Result<usize, RunError> {
        if !behaviors_dir.is_dir() {
            return Err(RunError::NoBehaviors(behaviors_dir.display().to_string()));
        }
        let index = self.world.add_robot(config.team, config.player, pose);
        config.id = index as u32;
        config.pacing = pacing(self.config.realtime);
        config.seed = self.config.seed.wrapping_add(1000 * index as u64);
        fit_to_world(&mut config, &self.config.sim);
        let mut store = ScriptStore::new(behaviors_dir, self.config.strategy);
        if let Some(path) = hfsm {
            if !path.is_file() {
                return Err(RunError::NoHfsm(path.display().to_string()));
            }
            let name = hfsm_script_name(&path);
            store.register_external(&name, path);
            config.high_level = Some(name);
        }
        let mut robot = Robot::new(Controller::new(config, store)?);
        if let Some(rec) = &mut self.recorder {
            robot.set_recording(true);
            rec.robot(&robot, None)?;
        }
        self.others.push((index, robot));
        Ok(index)
    }

    /// The controller of another robot added with [`SimRunner::add_robot`].
    pub fn other(&self, index: usize) -> Option<&Controller> {
        self.others
            .iter()
            .find(|(i, _)| *i == index)
            .map(|(_, r)| r.controller())
    }

    pub fn other_mut(&mut self, index: usize) -> Option<&mut Controller> {
        self.others
            .iter_mut()
            .find(|(i, _)| *i == index)
            .map(|(_, r)| r.controller_mut())
    }

    /// Every robot: (None for the run's own robot, else its world index),
    /// its side and player number.
    pub fn robots(&self) -> Vec<(Option<usize>, crate::game::Team, u8)> {
        let c = &self.robot.controller().config;
        std::iter::once((None, c.team, c.player))
            .chain(self.others.iter().map(|(i, r)| {
                let c = &r.controller().config;
                (Some(*i), c.team, c.player)
            }))
            .collect()
    }

    /// The world's events of the last step (kicks, goals, …).
    pub fn step_events(&self) -> &[WorldEvent] {
        &self.step_events
    }

    /// The other robots' records of the last step, in the order they were
    /// added.
    pub fn others_records(&self) -> &[CycleRecord] {
        &self.others_last
    }

    /// The world index of the run's own robot.
    pub fn robot_index(&self) -> usize {
        self.robot_index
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

    /// The ball, in the robot's team's field frame.
    pub fn ball(&self) -> Point<Field> {
        self.world
            .ball_in_team_frame(self.world.robots[self.robot_index].team)
    }

    /// Put the ball, still, at `at` of the robot's team's field frame.
    pub fn place_ball(&mut self, at: Point<Field>) {
        let frame = self.world.robots[self.robot_index].team.frame();
        self.world.place_ball(frame.point_to_world(at));
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    pub fn controller(&self) -> &Controller {
        self.robot.controller()
    }

    pub fn controller_mut(&mut self) -> &mut Controller {
        self.robot.controller_mut()
    }

    /// The run's own robot (its controller and links).
    pub fn robot_mut(&mut self) -> &mut Robot {
        &mut self.robot
    }

    pub fn truth(&self) -> Truth {
        self.truth_of(self.robot_index)
    }

    /// The ground truth of robot `index` of the world.
    fn truth_of(&self, index: usize) -> Truth {
        let team = self.world.robots[index].team;
        let ball = self.world.ball_in_team_frame(team);
        Truth {
            robot: self.world.pose_in_team_frame(index).into(),
            ball: XY {
                x: ball.x,
                y: ball.y,
            },
        }
    }

    /// The studio endpoint's address, when listening.
    pub fn link_addr(&self) -> Option<std::net::SocketAddr> {
        self.robot.link().map(RobotLink::local_addr)
    }

    pub fn link(&self) -> Option<&RobotLink> {
        self.robot.link()
    }

    /// Between cycles in real time: wait for the next cycle, carrying out
    /// studio commands as they arrive (still between two cycles).
    pub fn idle_until(&mut self, deadline: Instant) {
        self.robot.idle_until(deadline);
    }

    /// One control cycle, then physics for one period. Returns the cycle's
    /// record and the ground truth at the time the cycle sensed. While the
    /// debugger holds the robot, this waits (the world with it), carrying
    /// out studio commands; loops that must stay responsive to a stop use
    /// [`SimRunner::try_step`].
    pub fn step(&mut self) -> Result<(CycleRecord, Truth), RunError> {
        let period = Duration::from_millis(self.config.controller.period_ms);
        loop {
            if let Some(done) = self.try_step()? {
                return Ok(done);
            }
            self.idle_until(Instant::now() + period);
        }
    }

    /// One control cycle and physics for one period, or None when the
    /// debugger holds a robot: then no robot cycles and the world stands
    /// still, so stepping is exact.
    pub fn try_step(&mut self) -> Result<Option<(CycleRecord, Truth)>, RunError> {
        self.robot.serve_commands();
        for (_, robot) in &mut self.others {
            robot.serve_commands();
        }
        if self.robot.is_paused() || self.others.iter().any(|(_, r)| r.is_paused()) {
            let mut body = self.world.body(self.robot_index);
            self.robot.hold(&mut body);
            for (index, robot) in &mut self.others {
                let mut body = self.world.body(*index);
                robot.hold(&mut body);
            }
            return Ok(None);
        }
        // A step may take several calls when a robot's cycle pauses inside
        // its scripts: the robots that finished wait, the world with them.
        let mut step = self.in_step.take().unwrap_or_else(|| InStep {
            truth: self.truth(),
            main: None,
            others_done: vec![None; self.others.len()],
        });
        if step.main.is_none() {
            let mut body = self.world.body(self.robot_index);
            step.main = self.robot.tick(&mut body, Some(step.truth.frame()));
        }
        if step.main.is_some() {
            for k in 0..self.others.len() {
                if step.others_done[k].is_none() {
                    let index = self.others[k].0;
                    let truth = self.truth_of(index).frame();
                    let mut body = self.world.body(index);
                    step.others_done[k] = self.others[k].1.tick(&mut body, Some(truth));
                }
            }
        }
        if step.main.is_none() || step.others_done.iter().any(Option::is_none) {
            self.in_step = Some(step);
            return Ok(None);
        }
        let truth = step.truth;
        let Some(record) = step.main else {
            return Ok(None);
        };
        if let Some(rec) = &mut self.recorder {
            rec.cycle(&self.robot, &record)?;
            for ((_, robot), done) in self.others.iter().zip(&step.others_done) {
                if let Some(r) = done {
                    rec.cycle(robot, r)?;
                }
            }
            rec.world(&self.world)?;
        }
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
            self.echo.record(&record);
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
        self.step_events = self.world.take_events();
        for e in &self.step_events {
            if let WorldEvent::Kick { hit, .. } = e {
                self.kicks += 1;
                self.kicks_hit += u64::from(*hit);
            }
        }
        self.others_last = step.others_done.into_iter().flatten().collect();
        Ok(Some((record, truth)))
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
        let mut done = 0;
        let mut due = self.started;
        while done < cycles {
            if crate::interrupt::requested() {
                break;
            }
            let Some((record, truth)) = self.try_step()? else {
                // Held by the debugger: time runs, the world does not.
                due = Instant::now() + period;
                self.idle_until(due);
                continue;
            };
            done += 1;
            observe(&record, &truth);
            if self.config.realtime {
                due += period;
                self.idle_until(due);
            }
        }
        if let Some((label, w)) = &mut self.trace {
            w.flush().map_err(|source| RunError::Trace {
                path: label.clone(),
                source,
            })?;
        }
        self.finish_recording()?;
        Ok(self.summary())
    }

    pub fn summary(&self) -> Summary {
        let mut times = self.cycle_us.clone();
        times.sort_unstable();
        let median = times.get(times.len() / 2).copied().unwrap_or(0);
        let max = times.last().copied().unwrap_or(0);
        let controller = self.robot.controller();
        let gs = controller.gm().state();
        let truth = self.truth();
        let not_reproducible = self.not_reproducible();
        Summary {
            behavior: self.config.controller.behavior.clone(),
            seed: self.config.seed,
            script_cache: self.config.strategy,
            cycles: controller.cycles(),
            sim_seconds: self.world.time_s(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            script_errors: controller.script_errors(),
            ball_seen_cycles: controller.ball_seen_cycles(),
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
            team: controller.team().map(|t| {
                let now = controller.now_ms();
                TeamSummary {
                    sent: t.stats.sent,
                    received: t.stats.received,
                    mates: t.mates(now).map(|m| m.msg.player).collect(),
                    role: t.role().name().to_owned(),
                    role_switches: t.stats.role_switches,
                    booking: t.booking(),
                }
            }),
            reproducible: not_reproducible.is_empty(),
            not_reproducible,
            binary: crate::matchplay::summary_binary(),
        }
    }
}

/// A robot in a simulated world knows that world's field and its camera:
/// the field's lines and landmarks, the field of view, how far the head
/// turns. Every harness that puts a robot in a world does this.
pub fn fit_to_world(config: &mut ControllerConfig, sim: &SimConfig) {
    config.field = sim.field.clone();
    config.half_fov_deg = sim.camera.fov_deg / 2.0;
    config.camera.pan_limit_deg = sim.camera.pan_limit_deg;
}

/// The pacing of a run's robots: real time, or simulated time.
pub fn pacing(realtime: bool) -> crate::lua::limits::Pacing {
    if realtime {
        crate::lua::limits::Pacing::RealTime
    } else {
        crate::lua::limits::Pacing::Simulated
    }
}

pub use crate::robot::apply_command;
