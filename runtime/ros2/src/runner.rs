//! `robot ros2`: one robot on a ROS 2 body, paced in real time by its
//! cycle, with the studio link, the `GameController`, team communication
//! and hot reload as `robot sim --realtime --listen` has them. The same
//! [`Robot::tick`] as every other harness; after each cycle the state
//! goes out to ROS's viewers.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};
use tc_robot::cycle::{Controller, ControllerConfig, CycleRecord};
use tc_robot::echo::Echo;
use tc_robot::gamecontroller::{GcConfig, GcReceiver};
use tc_robot::link::{LinkConfig, RobotLink};
use tc_robot::lua::scripts::hfsm_script_name;
use tc_robot::lua::{HostError, LoadStrategy, ScriptStore};
use tc_robot::robot::Robot;
use tc_robot::tcm::TcmConfig;
use tc_robot::tcm::udp::TeamSocket;

use crate::body::{Ros2Body, Ros2Error};
use crate::config::Ros2Config;

/// Cycle times kept for the summary (one hour at 10 Hz).
const MAX_CYCLE_TIMES: usize = 36_000;

#[derive(Debug, Clone)]
pub struct Ros2RunConfig {
    pub ros2: Ros2Config,
    pub behaviors_dir: PathBuf,
    pub strategy: LoadStrategy,
    pub controller: ControllerConfig,
    /// An HFSM (project JSON or generated Lua) run as the high-level step.
    pub hfsm: Option<PathBuf>,
    /// Serve studios on this address.
    pub listen: Option<std::net::SocketAddr>,
    pub key: Option<protocol::TeamKey>,
    pub gamecontroller: Option<GcConfig>,
    /// Stand in INITIAL until a `GameController` packet comes (else play).
    pub wait_for_gamecontroller: bool,
    /// Echo Lua prints, script errors and the body's condition to stderr.
    pub echo_log: bool,
    /// Seconds to run (infinite: until stopped).
    pub seconds: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum Ros2RunError {
    #[error(transparent)]
    Ros2(#[from] Ros2Error),
    #[error(transparent)]
    Host(#[from] HostError),
    #[error("behaviors directory {0} does not exist (pass --behaviors DIR)")]
    NoBehaviors(String),
    #[error("HFSM file {0} does not exist")]
    NoHfsm(String),
    #[error("cannot watch the behaviors directory {dir}: {source}")]
    Watch { dir: String, source: notify::Error },
    #[error("cannot listen for studios on {addr}: {source}")]
    Listen {
        addr: String,
        source: std::io::Error,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CycleTimes {
    pub median: u64,
    pub p99: u64,
    pub max: u64,
}

/// The JSON line `robot ros2` prints when it ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ros2Summary {
    pub node: String,
    pub behavior: String,
    pub hfsm_path: Option<String>,
    pub cycles: u64,
    pub wall_seconds: f64,
    pub script_errors: u64,
    /// Cycles in which the body stood on stale inputs.
    pub halted_cycles: u64,
    /// Input messages dropped (NaN, frame, class, order, undecodable).
    pub dropped: u64,
    pub last_dropped: Option<String>,
    /// Messages DDS would not publish.
    pub publish_errors: u64,
    /// A cycle's own time (sense to actuate), µs.
    pub cycle_us: CycleTimes,
}

pub struct Ros2Runner {
    config: Ros2RunConfig,
    robot: Robot,
    body: Ros2Body,
    echo: Echo,
    cycle_us: Vec<u64>,
    halted_cycles: u64,
    last_hfsm_path: Option<String>,
    started: Instant,
}

impl Ros2Runner {
    pub fn new(mut config: Ros2RunConfig) -> Result<Self, Ros2RunError> {
        if !config.behaviors_dir.is_dir() {
            return Err(Ros2RunError::NoBehaviors(
                config.behaviors_dir.display().to_string(),
            ));
        }
        let mut store = ScriptStore::new(&config.behaviors_dir, config.strategy);
        if let Some(path) = &config.hfsm {
            if !path.is_file() {
                return Err(Ros2RunError::NoHfsm(path.display().to_string()));
            }
            let name = hfsm_script_name(path);
            store.register_external(&name, path.clone());
            config.controller.high_level = Some(name);
        }
        store.watch().map_err(|source| Ros2RunError::Watch {
            dir: config.behaviors_dir.display().to_string(),
            source,
        })?;
        // A real robot lives in real time.
        config.controller.pacing = tc_robot::lua::limits::Pacing::RealTime;
        let mut robot = Robot::new(Controller::new(config.controller.clone(), store)?);
        if let Some(c) = config.gamecontroller {
            match GcReceiver::bind(c) {
                Ok(gc) => robot.set_gamecontroller(gc),
                Err(e) => eprintln!(
                    "GameController: cannot listen on UDP {}: {e}; playing without it (choose another with --gamecontroller-port)",
                    c.port
                ),
            }
        }
        if let Some(listen) = config.listen {
            let c = &robot.controller().config;
            let link = RobotLink::start(LinkConfig {
                listen,
                key: config.key.clone(),
                robot_id: c.id,
                team: c.team.as_str().into(),
                player: c.player,
                script_cache: config.strategy.name().into(),
                behaviors_dir: config.behaviors_dir.clone(),
            })
            .map_err(|source| Ros2RunError::Listen {
                addr: listen.to_string(),
                source,
            })?;
            robot.set_link(link);
        }
        let body = Ros2Body::start(config.ros2.clone(), config.wait_for_gamecontroller)?;
        Ok(Self {
            config,
            robot,
            body,
            echo: Echo::default(),
            cycle_us: Vec::new(),
            halted_cycles: 0,
            last_hfsm_path: None,
            started: Instant::now(),
        })
    }

    /// Talk to teammates over `socket`.
    pub fn set_team(&mut self, config: TcmConfig, socket: TeamSocket) {
        self.robot.set_team(config, socket);
    }

    /// The studio endpoint's address, when listening.
    pub fn link_addr(&self) -> Option<std::net::SocketAddr> {
        self.robot.link().map(RobotLink::local_addr)
    }

    pub fn body(&self) -> &Ros2Body {
        &self.body
    }

    /// One tick; the record when a cycle ran (none while the debugger
    /// holds the robot: the body then commands zero walk).
    pub fn tick(&mut self) -> Option<CycleRecord> {
        let record = self.robot.tick(&mut self.body, None)?;
        self.after_cycle(&record);
        Some(record)
    }

    fn after_cycle(&mut self, record: &CycleRecord) {
        let config = self.body.config().clone();
        let pubs = self.body.state_publishers();
        let mut errors = 0;
        errors += u64::from(
            pubs.pose
                .publish(crate::state::pose(record, &config))
                .is_err(),
        );
        errors += u64::from(
            pubs.markers
                .publish(crate::state::markers(record, &config))
                .is_err(),
        );
        let (path, behavior) = crate::state::path_and_behavior(record);
        errors += u64::from(pubs.hfsm_path.publish(path).is_err());
        errors += u64::from(pubs.behavior.publish(behavior).is_err());
        self.body.publish_errors += errors;
        if self.cycle_us.len() >= MAX_CYCLE_TIMES {
            self.cycle_us.drain(..MAX_CYCLE_TIMES / 2);
        }
        self.cycle_us.push(record.cycle_us);
        if record.body.as_ref().is_some_and(|b| b.halted.is_some()) {
            self.halted_cycles += 1;
        }
        if record.hfsm_path.is_some() {
            self.last_hfsm_path.clone_from(&record.hfsm_path);
        }
        if self.config.echo_log {
            self.echo.record(record);
        }
    }

    /// Run until `stop` says so or the configured time is up, one cycle
    /// per period; the body stands at the end.
    pub fn run(&mut self, stop: impl Fn() -> bool) -> Ros2Summary {
        self.started = Instant::now();
        let period = Duration::from_millis(self.config.controller.period_ms);
        let end = (self.config.seconds.is_finite())
            .then(|| self.started + Duration::from_secs_f64(self.config.seconds.max(0.0)));
        let mut due = Instant::now();
        while !stop() && end.is_none_or(|e| Instant::now() < e) {
            self.tick();
            due += period;
            // A cycle that overran (or a pause) does not make the next
            // ones come in a burst.
            let now = Instant::now();
            if due < now {
                due = now;
            }
            self.robot.idle_until(due);
        }
        self.body.stand();
        self.summary()
    }

    pub fn summary(&self) -> Ros2Summary {
        let mut times = self.cycle_us.clone();
        times.sort_unstable();
        let at = |q: f64| {
            times
                .get(((times.len() as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(0)
        };
        let c = self.robot.controller();
        let status = self.body.status();
        Ros2Summary {
            node: self.body.node_name(),
            behavior: self.config.controller.behavior.clone(),
            hfsm_path: self.last_hfsm_path.clone(),
            cycles: c.cycles(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            script_errors: c.script_errors(),
            halted_cycles: self.halted_cycles,
            dropped: status.dropped,
            last_dropped: status.last_dropped.clone(),
            publish_errors: self.body.publish_errors,
            cycle_us: CycleTimes {
                median: at(0.5),
                p99: at(0.99),
                max: times.last().copied().unwrap_or(0),
            },
        }
    }
}
