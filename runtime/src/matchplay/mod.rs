//! Simulated matches: two teams of robot runtimes — each its own
//! controller and Lua state, its own team socket, `GameController`
//! receiver and (with a listen base) studio link — in one simulated
//! world, refereed by the built-in referee through real `GameController`
//! packets.
//!
//! A match that is not paced in real time is a function of its inputs —
//! the teams' scripts, the seed and the options —, whatever the machine
//! is doing: the scripts run in simulated time (the deterministic budgets
//! alone bound them), team messages and `GameController` packets cross a
//! network inside the process that delivers them as they are sent, and
//! each team thinks on one thread in a fixed order. What could still make
//! it otherwise (the stuck guard stopping a script, a studio's command, a
//! time limit) is in its summary: `reproducible` and `not_reproducible`.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use crate::body::{Actuation, Body, Sensation};
use crate::cycle::{Controller, ControllerConfig};
use crate::game::{GameState, Team};
use crate::gamecontroller::{GcConfig, GcReceiver};
use crate::geometry::{Pose, WorldFrame};
use crate::link::{LinkConfig, RobotLink};
use crate::lua::limits::ScriptProgress;
use crate::lua::{LoadStrategy, ScriptStore};
use crate::robot::{GroundTruth, Robot};
use crate::role::Role;
use crate::runner::{RunError, hfsm_script_name};
use crate::sim::gc_sender::{GcSender, SPL_MESSAGE_BUDGET, Sides};
use crate::sim::referee::RefereeConfig;
use crate::sim::world::{SimConfig, World, WorldEvent};
use crate::tcm::udp::TeamSocket;
use crate::tcm::{BookingState, TcmConfig};
use crate::watchdog::{self, ThinkOn};
use tc_base::datagram::LocalNet;
use tc_base::thread_cpu::ThreadCpu;

#[derive(Debug, Clone, PartialEq)]
pub struct MatchConfig {
    /// Each side's scripts: behaviors, field players' and goalkeeper's HFSM.
    pub home: TeamScripts,
    pub away: TeamScripts,
    /// Robots per team, the goalkeeper included.
    pub players: u8,
    pub minutes: f64,
    pub seed: u64,
    pub realtime: bool,
    /// Threads that think (`None`: one per core; at least one, at most
    /// one per team): the robots' cycles run on them, a team on each,
    /// while the match's own thread senses and acts. A tournament running
    /// matches side by side gives each match one.
    pub thinkers: Option<usize>,
    /// Studio links on `127.0.0.1:<base + k>` for robot k (0-based); a
    /// base of 0 gives every robot a free port (see `Match::link_addrs`).
    pub listen_base: Option<u16>,
    /// SPL team numbers.
    pub home_team: u8,
    pub away_team: u8,
    /// Share of team messages lost on the way (each message, each
    /// receiver; seeded), to test the team logic on a bad network.
    pub loss: f64,
    /// The built-in referee calls penalties (illegal defender, leaving
    /// the field; see [`penalties`]).
    pub penalties: bool,
    /// Stop the match as void once it has taken this long (wall clock):
    /// a team whose scripts make the simulation crawl costs its own match,
    /// not the machine's day.
    pub time_limit: Option<Duration>,
}

impl MatchConfig {
    /// Both sides from one behaviors folder and one goalkeeper, each with
    /// its field players' HFSM.
    pub fn new(home: PathBuf, away: PathBuf, goalie: PathBuf, behaviors_dir: PathBuf) -> Self {
        let home = TeamScripts {
            behaviors: behaviors_dir.clone(),
            field_player: home,
            goalie: goalie.clone(),
        };
        let away = TeamScripts {
            behaviors: behaviors_dir,
            field_player: away,
            goalie,
        };
        Self::of_teams(home, away)
    }

    /// Two teams, each with its own scripts (see [`TeamScripts::folder`]).
    pub fn of_teams(home: TeamScripts, away: TeamScripts) -> Self {
        Self {
            home,
            away,
            players: 4,
            minutes: 10.0,
            seed: 1,
            realtime: false,
            thinkers: None,
            listen_base: None,
            home_team: 1,
            away_team: 2,
            loss: 0.0,
            penalties: false,
            time_limit: None,
        }
    }

    /// The scripts of `team`.
    pub fn team(&self, team: Team) -> &TeamScripts {
        match team {
            Team::Home => &self.home,
            Team::Away => &self.away,
        }
    }

    pub fn team_mut(&mut self, team: Team) -> &mut TeamScripts {
        match team {
            Team::Home => &mut self.home,
            Team::Away => &mut self.away,
        }
    }

    /// The HFSM project player `number` of `team` runs.
    pub fn project_of(&self, team: Team, number: u8) -> &PathBuf {
        let t = self.team(team);
        if number == 1 {
            &t.goalie
        } else {
            &t.field_player
        }
    }
}

/// One robot of the match, and what the match measures of it.
struct Player {
    world_index: usize,
    team: Team,
    robot: Robot,
    cycle_us: Vec<u64>,
    /// Playing cycles: distance from the GM pose to the truth, mm; the
    /// pose quality; the global ball's distance to the truth when known.
    pose_error_mm: Vec<f32>,
    pose_quality: Vec<f32>,
    ball_error_mm: Vec<f32>,
    /// Playing cycles whose global ball came from teammates only.
    team_ball_cycles: u64,
    /// The last cycle's record, kept while the match records.
    last: Option<crate::cycle::CycleRecord>,
    /// Lua instructions its scripts used over the match.
    lua_instructions: u64,
}

/// A body that is a cycle's sensation in and its actuation out: robots
/// think in parallel while the world waits.
struct BufferedBody {
    sense: Option<Sensation>,
    actuation: Actuation,
}

impl Body for BufferedBody {
    fn sense(&mut self) -> Sensation {
        self.sense.take().unwrap_or_default()
    }

    fn actuate(&mut self, actuation: &Actuation) {
        self.actuation = *actuation;
    }
}

impl Player {
    /// One tick of the robot on `sense`; returns what the body should do.
    fn think(&mut self, sense: Sensation, truth: GroundTruth) -> Actuation {
        let mut body = BufferedBody {
            sense: Some(sense),
            actuation: Actuation::default(),
        };
        if let Some(record) = self.robot.tick(&mut body, Some(truth)) {
            self.cycle_us.push(record.cycle_us);
            self.lua_instructions += record.lua_instructions;
            if record.tape.is_some() {
                self.last = Some(record);
            }
        }
        body.actuation
    }

    fn controller(&self) -> &Controller {
        self.robot.controller()
    }
}

pub mod penalties;
mod summary;
pub mod team;

use summary::{Conflicts, median};
pub use summary::{MatchSummary, PerTeam, RobotSummary, RunWith, binary as summary_binary};
pub use team::{TeamError, TeamScripts};

/// Where the robots start, in the world: the goalkeeper in its goal, the
/// others spread over their own half.
fn start_pose(team: Team, player: u8) -> Pose<WorldFrame> {
    let (x, y) = match player {
        1 => (-2600.0, 0.0),
        2 => (-1200.0, 0.0),
        3 => (-1800.0, 900.0),
        4 => (-1800.0, -900.0),
        p => (-900.0, if p % 2 == 0 { 600.0 } else { -600.0 }),
    };
    // The same place in each team's own field frame.
    team.frame().pose_to_world(Pose::new(x, y, 0.0))
}

/// One robot runtime of the match: its controller running `hfsm`, its
/// team socket, `GameController` receiver and studio link.
fn start_player(
    config: &MatchConfig,
    world: &mut World,
    sim: &SimConfig,
    net: Option<&LocalNet>,
    team: Team,
    number: u8,
    k: u16,
) -> Result<Player, RunError> {
    let pose = start_pose(team, number);
    let world_index = world.add_robot(team, number, pose);
    let hfsm = config.project_of(team, number);
    let behaviors = &config.team(team).behaviors;
    let mut store = ScriptStore::new(behaviors, LoadStrategy::Bytecode);
    let name = hfsm_script_name(hfsm);
    store.register_external(&name, hfsm.clone());
    let mut controller_config = ControllerConfig {
        behavior: String::new(),
        high_level: Some(name),
        id: world_index as u32,
        team,
        player: number,
        seed: config.seed.wrapping_add(1000 * world_index as u64),
        // The world waits for the robots: without studio links (and
        // so without the debugger) the scripts run on the thinking
        // thread itself, sparing two thread crossings a cycle.
        think_on: if config.listen_base.is_none() {
            ThinkOn::CallingThread
        } else {
            ThinkOn::ScriptThread
        },
        pacing: crate::runner::pacing(config.realtime),
        ..ControllerConfig::default()
    };
    crate::runner::fit_to_world(&mut controller_config, sim);
    let controller = Controller::new(controller_config, store)?;
    let spl_team = match team {
        Team::Home => config.home_team,
        Team::Away => config.away_team,
    };
    let gc_config = GcConfig {
        port: 0,
        half_secs: (config.minutes * 30.0).round() as u32,
        ..GcConfig::new(spl_team, number)
    };
    let (tcm, gc) = player_ports(net, gc_config)?;
    let link = match config.listen_base {
        Some(base) => {
            let port = if base == 0 { 0 } else { base + k };
            let listen = SocketAddr::from(([127, 0, 0, 1], port));
            Some(
                RobotLink::start(LinkConfig {
                    listen,
                    key: None,
                    robot_id: world_index as u32,
                    team: team.as_str().into(),
                    player: number,
                    script_cache: LoadStrategy::Bytecode.name().into(),
                    behaviors_dir: behaviors.clone(),
                })
                .map_err(|source| RunError::Listen {
                    addr: listen.to_string(),
                    source,
                })?,
            )
        }
        None => None,
    };
    let mut robot = Robot::new(controller);
    // The match serves the studios' commands between its steps (`step`),
    // never from inside a robot's tick on a thinking thread.
    robot.set_commands_in_tick(false);
    robot.set_team(
        TcmConfig {
            players: config.players,
            ..TcmConfig::new(spl_team, number)
        },
        tcm,
    );
    robot.set_team_loss(
        config.loss,
        crate::rng::Rng::fork(config.seed, &format!("tcm-loss-{world_index}")),
    );
    robot.set_gamecontroller(gc);
    if let Some(link) = link {
        robot.set_link(link);
    }
    Ok(Player {
        world_index,
        team,
        robot,
        cycle_us: Vec::new(),
        pose_error_mm: Vec::new(),
        pose_quality: Vec::new(),
        ball_error_mm: Vec::new(),
        team_ball_cycles: 0,
        last: None,
        lua_instructions: 0,
    })
}

/// A robot's team socket and `GameController` receiver: on the match's
/// network inside the process, or on loopback UDP.
fn player_ports(
    net: Option<&LocalNet>,
    gc_config: GcConfig,
) -> Result<(TeamSocket, GcReceiver), RunError> {
    if let Some(net) = net {
        return Ok((
            TeamSocket::on(net.bind(), Vec::new()),
            GcReceiver::on(net.bind(), gc_config),
        ));
    }
    let loopback = SocketAddr::from(([127, 0, 0, 1], 0));
    let tcm = TeamSocket::bind(loopback, Vec::new()).map_err(|source| RunError::Listen {
        addr: "127.0.0.1:0 (team socket)".into(),
        source,
    })?;
    let gc = GcReceiver::bind(gc_config).map_err(|source| RunError::Listen {
        addr: "0.0.0.0:0 (GameController)".into(),
        source,
    })?;
    Ok((tcm, gc))
}

/// A cycle's work for one thread: robots with their sensation and truth.
type Job = Vec<(Player, Sensation, GroundTruth)>;

/// A thread that thinks for a share of the robots, kept for the whole
/// match (a thread spawned every cycle cost as much as a robot's cycle).
/// Its stack is a script thread's: the robots' scripts may run on it.
struct Thinker {
    jobs: mpsc::Sender<Job>,
    done: mpsc::Receiver<Vec<(Player, Actuation)>>,
    /// The thread's CPU clock (for the stuck guard).
    cpu: ThreadCpu,
}

impl Thinker {
    fn start(k: usize) -> std::io::Result<Thinker> {
        let (jobs, job_rx) = mpsc::channel::<Job>();
        let (done_tx, done) = mpsc::channel();
        let (cpu_tx, cpu_rx) = mpsc::channel();
        std::thread::Builder::new()
            .name(format!("match-thinker-{k}"))
            .stack_size(watchdog::STACK_BYTES)
            .spawn(move || {
                let _ = cpu_tx.send(ThreadCpu::current());
                // Ends when the match (the sender) is dropped.
                while let Ok(job) = job_rx.recv() {
                    let out: Vec<(Player, Actuation)> = job
                        .into_iter()
                        .map(|(mut p, s, tr)| {
                            let a = p.think(s, tr);
                            (p, a)
                        })
                        .collect();
                    if done_tx.send(out).is_err() {
                        break;
                    }
                }
            })?;
        let cpu = cpu_rx.recv().unwrap_or_else(|_| ThreadCpu::none());
        Ok(Thinker { jobs, done, cpu })
    }
}

pub struct Match {
    pub config: MatchConfig,
    pub world: World,
    players: Vec<Player>,
    thinkers: Vec<Thinker>,
    /// The robots' actions of a step in which one robot paused inside its
    /// scripts (in `players` order): they wait for its cycle to end.
    held: Option<Vec<Actuation>>,
    gc: GcSender,
    cycles: u64,
    playing_cycles: u64,
    possession: PerTeam<u64>,
    shots: PerTeam<u64>,
    on_target: PerTeam<u64>,
    /// Zero or two attackers; two holders of the ball.
    attackers: PerTeam<Conflicts>,
    holders: PerTeam<Conflicts>,
    booked: PerTeam<u64>,
    kick_offs: u64,
    ball_outs: u64,
    placements: u64,
    /// The built-in referee's penalty calls and the robots serving them.
    penalties: penalties::Penalties,
    started: Instant,
    /// `--record`: every robot's cycles and the world, to MCAP; the first
    /// write error ends it.
    recorder: Option<crate::recording::harness::HarnessRecorder>,
    record_error: Option<crate::recording::harness::HarnessRecordError>,
    /// Each robot's TCM role in the last cycle, and every change seen.
    roles: Vec<Option<Role>>,
    role_changes: Vec<RoleChange>,
    /// Why the match ended before its time, if it did (a time limit, a
    /// thinking thread that did not come back): it counts for nothing.
    void: Option<String>,
    /// The network inside the process the robots talk over (a match not
    /// paced in real time); kept for the match's life.
    _net: Option<LocalNet>,
}

/// One robot's change of role, as the match saw it at the end of a
/// cycle: when, who, from what to what, and where the ball was.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoleChange {
    /// Match time (simulated), ms from the start.
    pub time_ms: u64,
    pub team: Team,
    pub player: u8,
    pub from: Role,
    pub to: Role,
    /// The game state then (`PLAYING`, `READY` …), and whether the robot
    /// was out serving a penalty.
    pub state: &'static str,
    pub penalized: bool,
    /// The ball on the field (mm, the home team attacks +x) and its
    /// speed (mm/s).
    pub ball_x: f64,
    pub ball_y: f64,
    pub ball_speed: f64,
    /// The whole team then (the robot itself included): what each thought
    /// its role was and where it truly stood.
    pub team_now: Vec<TeammateNow>,
}

/// One robot of the team at a role change.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TeammateNow {
    pub player: u8,
    pub role: Option<Role>,
    /// True pose on the field (mm).
    pub x: f64,
    pub y: f64,
    pub penalized: bool,
}

/// Wait for a thinking thread's robots: as long as it works on them,
/// until it has used `limit` of CPU time in this step (a loaded machine or
/// a stopped process does not count); then its running robot's scripts
/// are asked to stop, and a thread that still does not come back within
/// as long again is given up on (the match is void).
fn wait_for(
    t: &Thinker,
    robots: &[Arc<ScriptProgress>],
    limit: Duration,
) -> Result<Vec<(Player, Actuation)>, String> {
    const LOOK_EVERY: Duration = Duration::from_millis(25);
    let start = Instant::now();
    let from = t.cpu.used();
    let mut asked: Option<Instant> = None;
    loop {
        match t.done.recv_timeout(LOOK_EVERY) {
            Ok(done) => return Ok(done),
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err("a thinking thread of the match died".into());
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        let spent = match (from, t.cpu.used()) {
            (Some(a), Some(b)) => b.saturating_sub(a),
            _ => start.elapsed(),
        };
        match asked {
            None if spent >= limit => {
                for r in robots {
                    if r.job.load(std::sync::atomic::Ordering::Acquire) != 0 {
                        r.request_abort();
                    }
                }
                asked = Some(Instant::now());
            }
            Some(at) if at.elapsed() >= limit => {
                return Err(format!(
                    "a thinking thread was stuck for over {} ms of CPU in one cycle and did not stop when asked",
                    limit.as_millis()
                ));
            }
            _ => {}
        }
    }
}

/// Role changes kept a match (a bound for a team that changes roles every
/// cycle: eight robots for an hour at 10 Hz would be 288 000).
pub const MAX_ROLE_CHANGES: usize = 100_000;

/// The world's step: the robots' control cycle.
const PERIOD_MS: u64 = crate::cycle::CYCLE_PERIOD_MS;
/// The `GameController` sends twice a second.
const GC_EVERY: u64 = 5;

/// Every robot sends its team messages to its teammates' sockets.
fn connect_teammates(players: &mut [Player]) {
    // Every robot sends to its teammates' sockets.
    let addrs: Vec<(Team, SocketAddr)> = players
        .iter()
        .map(|p| {
            (
                p.team,
                p.robot
                    .team_socket()
                    .and_then(|s| s.local_addr().ok())
                    .unwrap_or(SocketAddr::from(([127, 0, 0, 1], 0))),
            )
        })
        .collect();
    for (i, p) in players.iter_mut().enumerate() {
        let peers = addrs
            .iter()
            .enumerate()
            .filter(|(j, (t, _))| *j != i && *t == p.team)
            .map(|(_, (_, a))| *a)
            .collect();
        if let Some(s) = p.robot.team_socket_mut() {
            s.set_peers(peers);
        }
    }
}

impl Match {
    pub fn new(config: MatchConfig) -> Result<Match, RunError> {
        for t in [&config.home, &config.away] {
            if !t.behaviors.is_dir() {
                return Err(RunError::NoBehaviors(t.behaviors.display().to_string()));
            }
            for p in [&t.field_player, &t.goalie] {
                if !p.is_file() {
                    return Err(RunError::NoHfsm(p.display().to_string()));
                }
            }
        }
        // Two halves of `minutes / 2` of playing time, each opened by a
        // kick-off (READY, then SET with everybody placed).
        let sim = SimConfig {
            referee: RefereeConfig {
                start_state: GameState::Ready,
                half_secs: config.minutes * 60.0 / 2.0,
                halves: 2,
                ..RefereeConfig::default()
            },
            ..SimConfig::default()
        };
        let mut world = World::new(sim.clone(), config.seed);
        world.place_ball(crate::geometry::Point::new(0.0, 0.0));
        // Not paced: the robots talk over a network inside the process.
        let net = (!config.realtime).then(LocalNet::new);
        let mut players = Vec::new();
        let mut k = 0u16;
        for team in [Team::Home, Team::Away] {
            for number in 1..=config.players {
                players.push(start_player(
                    &config,
                    &mut world,
                    &sim,
                    net.as_ref(),
                    team,
                    number,
                    k,
                )?);
                k += 1;
            }
        }
        connect_teammates(&mut players);
        let targets = players
            .iter()
            .filter_map(|p| p.robot.gamecontroller())
            .filter_map(|gc| {
                let a = gc.local_addr().ok()?;
                // A UDP receiver listens on every interface: reach it on
                // loopback.
                Some(SocketAddr::from(([127, 0, 0, 1], a.port())))
            })
            .collect();
        let sides = Sides {
            home_team: config.home_team,
            away_team: config.away_team,
            players_per_team: config.players,
        };
        let gc = match &net {
            Some(net) => GcSender::on(net.bind(), targets, sides),
            None => GcSender::new(targets, sides).map_err(|source| RunError::Listen {
                addr: "0.0.0.0:0 (built-in GameController)".into(),
                source,
            })?,
        };
        // One thinking thread per core, at most one per team.
        let count = config
            .thinkers
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
            .clamp(1, 2);
        let thinkers = (0..count)
            .map(Thinker::start)
            .collect::<std::io::Result<Vec<_>>>()
            .map_err(RunError::Thread)?;
        let players_count = players.len();
        // The roles the robots start with: a change in the first cycle is
        // a change too.
        let roles = players
            .iter()
            .map(|p| p.controller().team().map(crate::tcm::TeamState::role))
            .collect();
        Ok(Match {
            config,
            world,
            players,
            thinkers,
            held: None,
            gc,
            cycles: 0,
            playing_cycles: 0,
            possession: PerTeam::default(),
            shots: PerTeam::default(),
            on_target: PerTeam::default(),
            attackers: PerTeam::default(),
            holders: PerTeam::default(),
            booked: PerTeam::default(),
            kick_offs: 0,
            ball_outs: 0,
            placements: 0,
            penalties: penalties::Penalties::new(players_count),
            started: Instant::now(),
            recorder: None,
            record_error: None,
            roles,
            role_changes: Vec::new(),
            void: None,
            _net: net,
        })
    }

    /// Every robot's change of role so far, in time order (at most
    /// [`MAX_ROLE_CHANGES`]).
    pub fn role_changes(&self) -> &[RoleChange] {
        &self.role_changes
    }

    /// Note the robots whose TCM role changed this cycle.
    fn note_role_changes(&mut self) {
        let time_ms = self.cycles * PERIOD_MS;
        let ball = self.world.ball;
        let state = self.world.referee.state.name();
        let mut changes = Vec::new();
        for (k, p) in self.players.iter().enumerate() {
            let now = p.controller().team().map(crate::tcm::TeamState::role);
            let Some(slot) = self.roles.get_mut(k) else {
                continue;
            };
            let before = std::mem::replace(slot, now);
            if let (Some(from), Some(to)) = (before, now)
                && from != to
                && self.role_changes.len() + changes.len() < MAX_ROLE_CHANGES
            {
                changes.push(RoleChange {
                    time_ms,
                    team: p.team,
                    player: p.controller().config.player,
                    from,
                    to,
                    state,
                    penalized: self.penalties.is_out(k),
                    ball_x: ball.position.x,
                    ball_y: ball.position.y,
                    ball_speed: ball.velocity.x.hypot(ball.velocity.y),
                    team_now: Vec::new(),
                });
            }
        }
        for mut change in changes {
            change.team_now = self
                .players
                .iter()
                .enumerate()
                .filter(|(_, q)| q.team == change.team)
                .map(|(k, q)| {
                    let pose = self.world.robots[q.world_index].pose;
                    TeammateNow {
                        player: q.controller().config.player,
                        role: self.roles.get(k).copied().flatten(),
                        x: pose.x,
                        y: pose.y,
                        penalized: self.penalties.is_out(k),
                    }
                })
                .collect();
            self.role_changes.push(change);
        }
    }

    /// Record every robot's cycles (telemetry, tapes, log lines) and the
    /// world's true state to `path` (MCAP), with the behaviors and the
    /// projects attached.
    pub fn record_to(&mut self, path: &std::path::Path) -> Result<(), RunError> {
        let mut rec = crate::recording::harness::HarnessRecorder::create(
            path,
            &self.world,
            &self.config.home.behaviors,
        )?;
        for p in &mut self.players {
            p.robot.set_recording(true);
            let project = self.config.project_of(p.team, p.controller().config.player);
            rec.robot(&p.robot, Some(project))?;
        }
        self.recorder = Some(rec);
        Ok(())
    }

    /// End the recording, if one runs (the file gets its summary); the
    /// write error that ended it early, if one did.
    pub fn finish_recording(&mut self) -> Result<(), RunError> {
        if let Some(e) = self.record_error.take() {
            self.recorder = None;
            return Err(e.into());
        }
        if let Some(rec) = self.recorder.take() {
            rec.finish()?;
        }
        Ok(())
    }

    /// This cycle's records and the world, while recording.
    fn record_cycle(&mut self) {
        let Some(rec) = &mut self.recorder else {
            return;
        };
        let mut result = Ok(());
        for p in &mut self.players {
            if let Some(r) = p.last.take() {
                result = result.and_then(|()| rec.cycle(&p.robot, &r));
            }
        }
        let result = result.and_then(|()| rec.world(&self.world));
        if let Err(e) = result {
            self.record_error = Some(e);
            self.recorder = None;
        }
    }

    /// Studio link addresses, robot by robot.
    pub fn link_addrs(&self) -> Vec<SocketAddr> {
        self.players
            .iter()
            .filter_map(|p| p.robot.link().map(RobotLink::local_addr))
            .collect()
    }

    /// One control cycle of every robot, then physics for one period —
    /// unless the debugger holds a robot: then the whole match (every
    /// robot, the ball, the referee and its clock) waits, and only the
    /// studios' commands are carried out. False when it waited.
    pub fn step(&mut self) -> bool {
        for p in &mut self.players {
            p.robot.serve_commands();
        }
        if self.players.iter().any(|p| p.robot.is_paused()) {
            for p in &mut self.players {
                let mut body = self.world.body(p.world_index);
                p.robot.hold(&mut body);
            }
            return false;
        }
        if let Some(held) = self.held.take() {
            return self.finish_held(held);
        }
        if self.cycles.is_multiple_of(GC_EVERY) {
            // The GameController counts the team messages it hears.
            let sent = |team: Team| -> u64 {
                self.players
                    .iter()
                    .filter(|p| p.team == team)
                    .filter_map(|p| p.controller().team().map(|t| t.stats.sent))
                    .sum()
            };
            let left = |team| {
                u16::try_from(u64::from(SPL_MESSAGE_BUDGET).saturating_sub(sent(team))).unwrap_or(0)
            };
            self.gc.budgets = [left(Team::Home), left(Team::Away)];
            self.send_gamecontroller();
        }
        // Sense in a fixed order (the world's randomness stays
        // reproducible), think in parallel (every robot has its own
        // controller and Lua state), act in the same order.
        let sensed: Vec<Sensation> = self
            .players
            .iter()
            .map(|p| self.world.body(p.world_index).sense())
            .collect();
        let truth: Vec<[f64; 5]> = self
            .players
            .iter()
            .map(|p| {
                // The truth in the robot's own team frame, as its GS is.
                let pose = self.world.pose_in_team_frame(p.world_index);
                let ball = self.ball_in_team_frame(p.team);
                [pose.x, pose.y, pose.theta.to_degrees(), ball.x, ball.y]
            })
            .collect();
        let actions = self.think_all(sensed, truth);
        self.act(actions)
    }

    /// The robots paused inside their scripts finish their cycle (the
    /// others' actions wait in `held`, the world with them).
    fn finish_held(&mut self, mut held: Vec<Actuation>) -> bool {
        for (k, p) in self.players.iter_mut().enumerate() {
            if p.controller().is_suspended() {
                // The world has not moved: the truth is the one it sensed.
                let pose = self.world.pose_in_team_frame(p.world_index);
                let ball = self.world.ball_in_team_frame(p.team);
                let truth = [pose.x, pose.y, pose.theta.to_degrees(), ball.x, ball.y];
                held[k] = p.think(Sensation::default(), truth);
            }
        }
        self.act(held)
    }

    /// Act on every robot's cycle and run the world one period — unless a
    /// robot's cycle paused inside its scripts: then every robot's action
    /// waits with the world until it ends, so stepping stays exact.
    fn act(&mut self, actions: Vec<Actuation>) -> bool {
        if self.players.iter().any(|p| p.controller().is_suspended()) {
            self.held = Some(actions);
            return false;
        }
        for (p, a) in self.players.iter().zip(&actions) {
            self.world.body(p.world_index).actuate(a);
        }
        self.record_cycle();
        self.account();
        self.world.advance(PERIOD_MS as f64 / 1000.0);
        for e in self.world.take_events() {
            match e {
                WorldEvent::Kick {
                    robot, hit: true, ..
                } => {
                    if let Some(w) = self.world.robots.get(robot as usize) {
                        let team = w.team;
                        *self.shots.get_mut(team) += 1;
                        if self.heads_for_goal(team) {
                            *self.on_target.get_mut(team) += 1;
                        }
                    }
                }
                WorldEvent::KickOff { kicking, .. } => self.place_for_kick_off(kicking),
                WorldEvent::BallOut { .. } => self.ball_outs += 1,
                _ => {}
            }
        }
        if self.config.penalties && self.world.referee.state == GameState::Playing {
            self.call_penalties();
        }
        self.cycles += 1;
        true
    }

    /// The robots as the referee sees them (true poses, own team frames).
    fn seen(&self) -> Vec<penalties::Seen> {
        self.players
            .iter()
            .map(|p| penalties::Seen {
                team: p.team,
                player: p.controller().config.player,
                pose: self.world.pose_in_team_frame(p.world_index),
            })
            .collect()
    }

    /// The referee's state and the penalties being served, to every robot.
    fn send_gamecontroller(&mut self) {
        let penalties = self.penalties.for_gamecontroller(&self.seen());
        self.gc.send(&self.world.referee, &penalties);
    }

    /// One period of play judged: robots called go out, robots that
    /// served their time come back (and the robots hear it at once).
    fn call_penalties(&mut self) {
        let seen = self.seen();
        let field = self.world.config.field.clone();
        let changes = self
            .penalties
            .step(PERIOD_MS as f64 / 1000.0, &field, &seen);
        for change in &changes {
            match *change {
                penalties::Change::Called(k, _) => {
                    let p = &self.players[k];
                    let spot = penalties::waiting_spot(&field, seen[k].player);
                    self.world
                        .take_out(p.world_index, p.team.frame().pose_to_world(spot));
                }
                penalties::Change::Ended(k) => {
                    let p = &self.players[k];
                    let ball = self.world.ball_in_team_frame(p.team);
                    let spot = penalties::return_spot(&field, ball);
                    self.world
                        .put_back(p.world_index, p.team.frame().pose_to_world(spot));
                }
            }
        }
        if !changes.is_empty() {
            self.send_gamecontroller();
        }
    }

    /// Whether the ball, as it leaves a kick of `team`, rolls into the
    /// opponent's goal mouth if nothing stops it: heading between the
    /// posts, fast enough to reach the line.
    fn heads_for_goal(&self, team: Team) -> bool {
        let at = self.world.ball_in_team_frame(team);
        let v = team.frame().vector(self.world.ball.velocity);
        let f = &self.world.config.field;
        let to_line = f.half_length() - at.x;
        if v.x <= 0.0 || to_line < 0.0 {
            return false;
        }
        let y = at.y + v.y * to_line / v.x;
        let path = to_line.hypot(y - at.y);
        y.abs() < f.goal_width / 2.0 && self.world.config.ball.rolling_distance(v.norm()) >= path
    }

    fn ball_in_team_frame(&self, team: Team) -> crate::geometry::Point<crate::geometry::Field> {
        self.world.ball_in_team_frame(team)
    }

    /// Localisation and the global ball against the truth, robot by robot.
    fn account_gm(&mut self) {
        for i in 0..self.players.len() {
            if self.penalties.is_out(i) {
                continue; // waiting off the field
            }
            let team = self.players[i].team;
            let truth = self.world.pose_in_team_frame(self.players[i].world_index);
            let ball = self.ball_in_team_frame(team);
            let p = &mut self.players[i];
            let gs = p.robot.controller().gm().state();
            let err = gs.pose.pose.position().distance(truth.position());
            p.pose_error_mm.push(err as f32);
            p.pose_quality.push(gs.pose.quality as f32);
            if gs.ball_quality > 0.0 {
                p.ball_error_mm.push(gs.ball.distance(ball) as f32);
            }
            if gs.ball_source == crate::gm::BallSource::Team {
                p.team_ball_cycles += 1;
            }
        }
    }

    /// Every robot's cycle, a team on each thinking thread (robots come
    /// back in their order). A team's robots think one after the other, in
    /// their order, on one thread: a teammate's message of this cycle is
    /// then heard, or not yet, the same way in every run. Split across
    /// threads, that would be a race, and the same seed could play a
    /// different match.
    fn think_all(&mut self, sensed: Vec<Sensation>, truth: Vec<[f64; 5]>) -> Vec<Actuation> {
        let n = self.players.len();
        let threads = self.thinkers.len();
        let mut jobs: Vec<Job> = (0..threads).map(|_| Vec::new()).collect();
        let mut order: Vec<Vec<usize>> = vec![Vec::new(); threads];
        let inputs = sensed.into_iter().zip(truth);
        for (k, (p, (s, tr))) in std::mem::take(&mut self.players)
            .into_iter()
            .zip(inputs)
            .enumerate()
        {
            let t = match p.team {
                Team::Home => 0,
                Team::Away => 1,
            } % threads;
            jobs[t].push((p, s, tr));
            order[t].push(k);
        }
        let mut busy = Vec::new();
        let mut back: Vec<Option<(Player, Actuation)>> = (0..n).map(|_| None).collect();
        for ((t, job), order) in self.thinkers.iter().zip(jobs).zip(order) {
            if !job.is_empty() {
                let robots: Vec<Arc<ScriptProgress>> = job
                    .iter()
                    .map(|(p, _, _)| p.controller().watchdog().progress())
                    .collect();
                let limit = job
                    .iter()
                    .map(|(p, _, _)| p.controller().config.lua.stuck_after_ms)
                    .max()
                    .unwrap_or(0);
                if let Err(mpsc::SendError(job)) = t.jobs.send(job) {
                    // The thread is gone: its robots stand, and the match
                    // is void (reported as such, the others go on).
                    self.void = Some("a thinking thread of the match died".into());
                    for (k, (p, _, _)) in order.into_iter().zip(job) {
                        back[k] = Some((p, Actuation::default()));
                    }
                    continue;
                }
                busy.push((t, order, robots, Duration::from_millis(limit)));
            }
        }
        for (t, order, robots, limit) in busy {
            match wait_for(t, &robots, limit) {
                Ok(done) => {
                    for (k, pa) in order.into_iter().zip(done) {
                        back[k] = Some(pa);
                    }
                }
                Err(why) => self.void = Some(why),
            }
        }
        let mut actions = Vec::with_capacity(n);
        for (p, a) in back.into_iter().flatten() {
            self.players.push(p);
            actions.push(a);
        }
        actions
    }

    /// Whether the match was stopped before its end and counts for
    /// nothing, and why.
    pub fn void(&self) -> Option<&str> {
        self.void.as_deref()
    }

    /// The over-limit message: when, and which team's scripts did the
    /// most work (Lua instructions, robot by robot).
    fn over_time_limit(&self, limit: Duration) -> String {
        use std::fmt::Write as _;
        let mut most: Option<(&Player, u64)> = None;
        let mut per_team = PerTeam::<u64>::default();
        for p in &self.players {
            *per_team.get_mut(p.team) += p.lua_instructions;
            if most.is_none_or(|(_, n)| p.lua_instructions > n) {
                most = Some((p, p.lua_instructions));
            }
        }
        let played = self.playing_cycles as f64 * PERIOD_MS as f64 / 60_000.0;
        let mut why = format!(
            "the match went over its time limit of {} s with {played:.1} of {} minutes played; Lua instructions: home {}, away {}",
            limit.as_secs(),
            self.config.minutes,
            per_team.home,
            per_team.away
        );
        if let Some((p, n)) = most {
            let side = p.team.as_str();
            let _ = write!(
                why,
                "; the most: {side} player {} ({n}, running {})",
                p.controller().config.player,
                self.config.team(p.team).describe()
            );
        }
        why
    }

    /// At SET the referee places the robots that are not in a legal
    /// kick-off position (as SPL referees do by hand): in the opponent
    /// half, off the field, or — for the side not kicking off — inside the
    /// centre circle. They go to their manual-placement spot (the match's
    /// start poses), which their localisation must notice; robots that
    /// walked to their spot in READY keep it.
    fn place_for_kick_off(&mut self, kicking: Team) {
        let f = &self.world.config.field;
        let circle = f.center_circle_radius + self.world.config.robot_radius;
        let (hx, hy) = (f.half_length(), f.half_width());
        for (k, p) in self.players.iter().enumerate() {
            if self.penalties.is_out(k) {
                continue;
            }
            let at = self.world.pose_in_team_frame(p.world_index);
            let illegal = at.x > 0.0
                || at.x.abs() > hx
                || at.y.abs() > hy
                || (p.team != kicking && at.position().norm() < circle);
            if !illegal {
                continue;
            }
            let number = p.controller().config.player;
            self.world.robots[p.world_index].pose = start_pose(p.team, number);
            self.placements += 1;
        }
        self.kick_offs += 1;
    }

    /// Possession, attackers and booking holders of this cycle.
    fn account(&mut self) {
        self.note_role_changes();
        let ball = self.world.ball.position;
        let nearest = self
            .world
            .robots
            .iter()
            .filter(|w| !w.out_of_play)
            .min_by(|a, b| {
                let da = (a.pose.x - ball.x).hypot(a.pose.y - ball.y);
                let db = (b.pose.x - ball.x).hypot(b.pose.y - ball.y);
                da.total_cmp(&db)
            })
            .map(|w| w.team);
        if let Some(t) = nearest {
            *self.possession.get_mut(t) += 1;
        }
        if self.world.referee.state != GameState::Playing {
            for team in [Team::Home, Team::Away] {
                self.attackers.get_mut(team).pause();
                self.holders.get_mut(team).pause();
            }
            return;
        }
        self.playing_cycles += 1;
        self.account_gm();
        for team in [Team::Home, Team::Away] {
            // A robot out serving a penalty plays no role.
            let count = |pred: &dyn Fn(&crate::tcm::TeamState) -> bool| {
                self.players
                    .iter()
                    .enumerate()
                    .filter(|(k, p)| {
                        p.team == team
                            && !self.penalties.is_out(*k)
                            && p.controller().team().is_some_and(pred)
                    })
                    .count()
            };
            let attackers = count(&|t| t.role() == Role::Attacker);
            let holders = count(&|t| t.booking() == BookingState::Holding);
            self.attackers.get_mut(team).cycle(attackers != 1);
            self.holders.get_mut(team).cycle(holders > 1);
            if holders > 0 {
                *self.booked.get_mut(team) += 1;
            }
        }
    }

    /// Play the whole match, both halves and the breaks (real time with
    /// `realtime`).
    pub fn run(&mut self) -> MatchSummary {
        let period = Duration::from_millis(PERIOD_MS);
        // Playing time plus kick-offs, the break and a goal every 20 s at
        // most: a bound, in case a referee never ends the game.
        let cap = ((self.config.minutes * 60.0 * 3.0 + 120.0) * 1000.0 / PERIOD_MS as f64) as u64;
        let mut next = Instant::now();
        let mut k = 0u64;
        while !self.world.referee.over && k < cap && !crate::interrupt::requested() {
            if self.void.is_some() {
                break;
            }
            if let Some(limit) = self.config.time_limit
                && self.started.elapsed() > limit
            {
                self.void = Some(self.over_time_limit(limit));
                break;
            }
            if !self.step() {
                // Held by the debugger: time runs, the match does not.
                std::thread::sleep(Duration::from_millis(2));
                next = Instant::now();
                continue;
            }
            k += 1;
            if self.config.realtime {
                next += period;
                if let Some(wait) = next.checked_duration_since(Instant::now()) {
                    std::thread::sleep(wait);
                }
            }
        }
        self.summary()
    }

    pub fn summary(&self) -> MatchSummary {
        let not_reproducible = self.not_reproducible();
        let total = self.cycles.max(1) as f64;
        let playing = self.playing_cycles.max(1) as f64;
        let mut messages = PerTeam::default();
        let mut script_errors = PerTeam::default();
        let mut role_switches = PerTeam::default();
        let mut back_line_switches = PerTeam::default();
        let mut calls = PerTeam::default();
        let mut by_rule = [PerTeam::default(); 2];
        for &(k, call) in &self.penalties.calls {
            let team = self.players[k].team;
            *calls.get_mut(team) += 1;
            let rule = usize::from(call == penalties::Call::LeavingTheField);
            *by_rule[rule].get_mut(team) += 1;
        }
        let robots = self
            .players
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let stats = p.controller().team().map(|t| t.stats).unwrap_or_default();
                *messages.get_mut(p.team) += stats.sent;
                *script_errors.get_mut(p.team) += p.controller().script_errors();
                *role_switches.get_mut(p.team) += stats.role_switches;
                *back_line_switches.get_mut(p.team) += stats.defender_supporter_switches;
                self.robot_summary(k, p, playing)
            })
            .collect();
        let budget = |m: u64| m as f64 / f64::from(SPL_MESSAGE_BUDGET);
        let all_pose: Vec<f32> = self
            .players
            .iter()
            .flat_map(|p| p.pose_error_mm.iter().copied())
            .collect();
        let all_ball: Vec<f32> = self
            .players
            .iter()
            .flat_map(|p| p.ball_error_mm.iter().copied())
            .collect();
        MatchSummary {
            seed: self.config.seed,
            teams: PerTeam {
                home: self.config.home.describe(),
                away: self.config.away.describe(),
            },
            minutes: self.config.minutes,
            players: self.config.players,
            referee_penalties: self.config.penalties,
            sim_seconds: self.world.time_s(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            score: PerTeam {
                home: self.world.referee.home_score,
                away: self.world.referee.away_score,
            },
            possession: self.possession.map(|&c| c as f64 / total),
            shots: self.shots,
            on_target: self.on_target,
            role_switches,
            defender_supporter_switches: back_line_switches,
            attacker_conflicts: self.attackers.map(|c| c.cycles as f64 / playing),
            booking_conflicts: self.holders.map(|c| c.cycles),
            attacker_conflict_max_ms: self.attackers.map(|c| c.longest * PERIOD_MS),
            booking_overlap_max_ms: self.holders.map(|c| c.longest * PERIOD_MS),
            booked_cycles: self.booked,
            budget_used: messages.map(|&m| budget(m)),
            messages,
            script_errors,
            gamecontroller_packets: self.gc.sent,
            kick_offs: self.kick_offs,
            placements: self.placements,
            penalties: calls,
            illegal_defender: by_rule[0],
            leaving_the_field: by_rule[1],
            ball_outs: self.ball_outs,
            playing_seconds: self.playing_cycles as f64 * PERIOD_MS as f64 / 1000.0,
            pose_error_mm_median: median(&all_pose).round(),
            lost_share: all_pose.iter().filter(|&&e| e > 500.0).count() as f64
                / all_pose.len().max(1) as f64,
            ball_error_mm_median: median(&all_ball).round(),
            robots,
            reproducible: not_reproducible.is_empty() && self.void.is_none(),
            not_reproducible,
            void: self.void.clone(),
            run_with: self.run_with(),
        }
    }

    /// What the match is played with, besides its seed and options.
    pub fn run_with(&self) -> RunWith {
        RunWith {
            binary: summary::binary(),
            team_hashes: PerTeam {
                home: self.config.home.content_hash(),
                away: self.config.away.content_hash(),
            },
            loss: self.config.loss,
            time_limit_s: self.config.time_limit.map(|d| d.as_secs()),
        }
    }

    /// Robot `k`'s line of the summary (`playing`: the playing cycles).
    fn robot_summary(&self, k: usize, p: &Player, playing: f64) -> RobotSummary {
        let stats = p.controller().team().map(|t| t.stats).unwrap_or_default();
        let mut c = p.cycle_us.clone();
        c.sort_unstable();
        RobotSummary {
            team: p.team.as_str(),
            player: p.controller().config.player,
            cycle_us_median: c.get(c.len() / 2).copied().unwrap_or(0),
            cycle_us_max: c.last().copied().unwrap_or(0),
            role_switches: stats.role_switches,
            messages_sent: stats.sent,
            script_errors: p.controller().script_errors(),
            penalties: self.penalties.of_robot(k),
            pose_error_mm_median: median(&p.pose_error_mm).round(),
            pose_quality_median: (median(&p.pose_quality) * 100.0).round() / 100.0,
            ball_error_mm_median: median(&p.ball_error_mm).round(),
            team_ball_share: p.team_ball_cycles as f64 / playing,
        }
    }

    /// Why the match is not a function of its inputs alone, robot by
    /// robot (empty: it is).
    pub fn not_reproducible(&self) -> Vec<String> {
        let mut why = Vec::new();
        for p in &self.players {
            let side = p.team.as_str();
            let who = format!("{side} player {}", p.controller().config.player);
            why.extend(
                p.robot
                    .unreproducible()
                    .into_iter()
                    .map(|w| format!("{who}: {w}")),
            );
        }
        if let Some(v) = &self.void {
            why.push(format!("void: {v}"));
        }
        why
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // a failure is the test failing
    use super::*;

    fn root() -> PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    /// Timings out of a summary, recursively.
    fn without_timings(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| !k.contains("wall") && !k.contains("cycle_us"));
                m.values_mut().for_each(without_timings);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(without_timings),
            _ => {}
        }
    }

    /// One seed's match, its summary without timings and its role changes,
    /// on `thinkers` threads, with studio links (the scripts on their own
    /// threads) or without (on the thinking threads).
    fn played(thinkers: usize, links: bool) -> (serde_json::Value, Vec<RoleChange>) {
        let home = TeamScripts::folder(&root());
        let away = TeamScripts::folder(&root().join("teams/baseline"));
        let mut config = MatchConfig::of_teams(home, away);
        config.minutes = 1.0;
        config.seed = 5;
        config.thinkers = Some(thinkers);
        if links {
            config.listen_base = Some(0);
        }
        let mut m = Match::new(config).unwrap();
        let summary = m.run();
        for p in &m.players {
            let stats = p.controller().watchdog().stats;
            assert_eq!(stats.calling_thread_cycles > 0, !links, "{stats:?}");
        }
        let mut v = serde_json::to_value(&summary).unwrap();
        without_timings(&mut v);
        (v, m.role_changes().to_vec())
    }

    #[test]
    fn the_same_seed_plays_the_same_match_on_one_thread_on_two_and_on_the_script_threads() {
        let one = played(1, false);
        assert_eq!(
            one.0["robots"].as_array().map(Vec::len),
            Some(8),
            "{}",
            one.0
        );
        assert!(!one.1.is_empty(), "roles changed in a minute");
        assert_eq!(played(2, false), one, "a team on each of two threads");
        assert_eq!(played(2, true), one, "the scripts on their own threads");
    }

    #[test]
    fn a_shot_on_target_heads_between_the_posts_fast_enough_to_reach_the_line() {
        let team = TeamScripts::folder(&root());
        let mut config = MatchConfig::of_teams(team.clone(), team);
        config.players = 1;
        config.thinkers = Some(1);
        let mut m = Match::new(config).unwrap();
        let mut shot = |team: Team, x: f64, y: f64, vx: f64, vy: f64| {
            // Given in the kicking team's frame.
            let frame = team.frame();
            m.world.ball.position = frame.point_to_world(crate::geometry::Point::new(x, y));
            m.world.ball.velocity = frame.vector_to_world(crate::geometry::Vector::new(vx, vy));
            m.heads_for_goal(team)
        };
        // 1.5 m out, straight at the centre, firm: on target, for either side.
        assert!(shot(Team::Home, 1200.0, 0.0, 2500.0, 0.0));
        assert!(shot(Team::Away, 1200.0, 0.0, 2500.0, 0.0));
        // Towards the post side, inside it; and just wide of it.
        assert!(shot(
            Team::Home,
            1200.0,
            0.0,
            2500.0,
            2500.0 * 350.0 / 1500.0
        ));
        assert!(!shot(
            Team::Home,
            1200.0,
            0.0,
            2500.0,
            2500.0 * 420.0 / 1500.0
        ));
        // Too slow to get there (it stops about 0.67 m on), or going back.
        assert!(!shot(Team::Home, 1200.0, 0.0, 800.0, 0.0));
        assert!(!shot(Team::Home, 1200.0, 0.0, -2500.0, 0.0));
        // Towards the own net is not a shot on target.
        assert!(!shot(Team::Away, -1200.0, 0.0, -2500.0, 0.0));
    }

    #[test]
    fn a_field_player_held_in_its_own_goal_area_is_out_for_thirty_seconds_then_back() {
        let team = TeamScripts::folder(&root());
        let mut config = MatchConfig::of_teams(team.clone(), team);
        config.players = 2;
        config.minutes = 4.0;
        config.thinkers = Some(1);
        config.penalties = true;
        let mut m = Match::new(config).unwrap();
        while m.world.referee.state != GameState::Playing {
            assert!(m.step());
        }
        let k = 1; // home player 2
        assert_eq!(m.players[k].controller().config.player, 2);
        let index = m.players[k].world_index;
        let in_area = Team::Home
            .frame()
            .pose_to_world(Pose::new(-2500.0, 100.0, 0.0));
        // Held in its goal area: called after a second.
        let mut cycles = 0;
        while !m.world.robots[index].out_of_play {
            m.world.robots[index].pose = in_area;
            assert!(m.step());
            cycles += 1;
            assert!(cycles <= 11, "not called after {cycles} cycles");
        }
        assert_eq!(m.penalties.calls, [(k, penalties::Call::IllegalDefender)]);
        // The GameController tells the robot: it is PENALIZED and stands.
        for _ in 0..5 {
            m.step();
        }
        assert!(m.players[k].controller().referee().penalized);
        let waiting = m.world.robots[index].pose;
        let field = m.world.config.field.clone();
        assert!(waiting.y.abs() > field.half_width() + field.border_y);
        // 30 s of play later it is back on the half-way line.
        let mut played = 0;
        while m.world.robots[index].out_of_play {
            let before = m.world.referee.played;
            assert!(m.step());
            if m.world.referee.played > before {
                played += 1;
            }
            assert!(played <= 300, "still out after {played} cycles of play");
        }
        assert!(played >= 290, "back after {played} cycles of play");
        let back = m.world.pose_in_team_frame(index);
        assert!(back.x.abs() < 300.0, "{back:?}");
        assert!(
            (back.y.abs() - (field.half_width() - 50.0)).abs() < 100.0,
            "{back:?}"
        );
        let mut told = 0;
        while m.players[k].controller().referee().penalized {
            m.step();
            told += 1;
            assert!(
                told <= 10,
                "still PENALIZED {told} cycles after coming back"
            );
        }
        // Its GM starts again from the two spots on the half-way line (it
        // was put there by hand): right from the start it knows where it is.
        for cycle in 0..20 {
            m.step();
            let truth = m.world.pose_in_team_frame(index);
            let gm = m.players[k].controller().gm().state().pose.pose;
            let err = gm.position().distance(truth.position());
            assert!(
                err < 120.0,
                "GM pose {err:.0} mm off {cycle} cycles after coming back"
            );
        }
        let s = m.summary();
        assert_eq!(s.penalties.home, 1);
        assert_eq!(s.illegal_defender.home, 1);
        assert_eq!(s.robots[k].penalties, 1);
    }
}
