//! The robot's end of the studio link (its wire format is the `protocol` crate's): a tokio UDP endpoint on
//! its own thread. The control loop never waits on it: commands come in
//! and telemetry, logs and replies go out through bounded channels, and
//! when the link cannot keep up, telemetry frames are dropped (and
//! counted), never queued without bound.

mod endpoint;
pub mod frame;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use protocol::TeamKey;
use protocol::robot_to_studio::{LogLine, Rejection};
use protocol::studio_to_robot::ScriptKind;
use protocol::telemetry::TelemetryFrame;
use tokio::sync::mpsc;

/// How the endpoint is set up.
#[derive(Debug, Clone)]
pub struct LinkConfig {
    pub listen: SocketAddr,
    /// With a key, every datagram must carry a valid tag; without one only
    /// loopback peers are accepted.
    pub key: Option<TeamKey>,
    pub robot_id: u32,
    pub team: String,
    pub player: u8,
    pub script_cache: String,
    pub behaviors_dir: PathBuf,
}

/// A command the control loop carries out at a cycle boundary.
#[derive(Debug, Clone, PartialEq)]
pub enum CommandKind {
    Push {
        kind: ScriptKind,
        name: String,
        /// The Lua to run (for a project, generated on the link's thread).
        source: String,
        /// The project file's content and its source map, for a pushed
        /// project.
        project: Option<crate::lua::scripts::PushedProject>,
    },
    RunBehavior(String),
    RunHfsm(String),
    Stop,
    Debug(protocol::debug::DebugCommand),
}

/// What a command is answered with.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplyBody {
    /// An acknowledgement in words.
    Text(String),
    /// A push in place.
    Pushed(protocol::robot_to_studio::Pushed),
    /// The debugger's state.
    Debug(Box<protocol::debug::DebugState>),
}

/// Who to answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Ticket {
    peer: SocketAddr,
    sender: u64,
    request: u64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    pub ticket: Ticket,
    pub kind: CommandKind,
}

/// Counters of the endpoint (shared with the control loop for telemetry).
#[derive(Debug, Default)]
pub struct LinkStats {
    pub datagrams: AtomicU64,
    pub malformed: AtomicU64,
    pub unauthenticated: AtomicU64,
    pub replayed: AtomicU64,
    pub not_allowed: AtomicU64,
    pub telemetry_sent: AtomicU64,
    pub telemetry_dropped: AtomicU64,
    pub commands: AtomicU64,
    /// Messages to studios that could not be encoded (not sent).
    pub unencodable: AtomicU64,
    /// Datagrams the socket would not send (a studio's network gone).
    pub send_failed: AtomicU64,
    /// Studios subscribed to the cycles' tapes now (the robot tapes its
    /// cycles while there is one).
    pub tape_subscribers: AtomicU64,
    pub tapes_sent: AtomicU64,
}

impl LinkStats {
    /// Everything dropped: bad datagrams and unsent telemetry.
    pub fn drops(&self) -> u64 {
        self.malformed.load(Ordering::Relaxed)
            + self.unauthenticated.load(Ordering::Relaxed)
            + self.replayed.load(Ordering::Relaxed)
            + self.not_allowed.load(Ordering::Relaxed)
            + self.telemetry_dropped.load(Ordering::Relaxed)
            + self.unencodable.load(Ordering::Relaxed)
            + self.send_failed.load(Ordering::Relaxed)
    }
}

/// What the link knows of the robot besides the frames.
#[derive(Debug, Clone, Default)]
pub(crate) struct Shared {
    pub robot_ms: u64,
    pub hfsm: Option<String>,
}

pub(crate) enum Outbound {
    Reply(Ticket, Result<ReplyBody, Rejection>),
    Telemetry(Box<TelemetryFrame>),
    Tape(Box<protocol::tape::CycleTape>),
    Log(Vec<LogLine>),
}

/// The control loop's handle on the endpoint.
pub struct RobotLink {
    commands: mpsc::Receiver<Command>,
    outbound: mpsc::Sender<Outbound>,
    stats: Arc<LinkStats>,
    shared: Arc<Mutex<Shared>>,
    local_addr: SocketAddr,
    shutdown: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl RobotLink {
    /// Bind and start the endpoint thread.
    pub fn start(config: LinkConfig) -> std::io::Result<RobotLink> {
        let socket = std::net::UdpSocket::bind(config.listen)?;
        socket.set_nonblocking(true)?;
        let local_addr = socket.local_addr()?;
        if config.key.is_none() {
            eprintln!(
                "robot link on {local_addr}: no team key configured: accepting studios on loopback only"
            );
        } else {
            eprintln!(
                "robot link on {local_addr}: team key configured: every datagram must be authenticated"
            );
        }
        let (cmd_tx, commands) = mpsc::channel(32);
        let (outbound, out_rx) = mpsc::channel(16);
        let stats = Arc::new(LinkStats::default());
        let shared = Arc::new(Mutex::new(Shared::default()));
        let (shutdown, shutdown_rx) = tokio::sync::oneshot::channel();
        let ep_stats = Arc::clone(&stats);
        let ep_shared = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("robot-link".into())
            .spawn(move || {
                let rt = tokio::runtime::Builder::new_current_thread()
                    .enable_all()
                    .build();
                match rt {
                    Ok(rt) => rt.block_on(endpoint::run(
                        socket,
                        config,
                        cmd_tx,
                        out_rx,
                        ep_stats,
                        ep_shared,
                        shutdown_rx,
                    )),
                    Err(e) => eprintln!("robot link: cannot start its runtime: {e}"),
                }
            })?;
        Ok(RobotLink {
            commands,
            outbound,
            stats,
            shared,
            local_addr,
            shutdown: Some(shutdown),
            thread: Some(thread),
        })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.local_addr
    }

    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// The next command, if one is waiting (never blocks).
    pub fn try_command(&mut self) -> Option<Command> {
        self.commands.try_recv().ok()
    }

    /// Answer a command.
    pub fn reply(&self, ticket: Ticket, result: Result<String, Rejection>) {
        self.answer(ticket, result.map(ReplyBody::Text));
    }

    /// Answer a push with its outcome.
    pub fn reply_pushed(
        &self,
        ticket: Ticket,
        result: Result<protocol::robot_to_studio::Pushed, Rejection>,
    ) {
        self.answer(ticket, result.map(ReplyBody::Pushed));
    }

    /// Answer a debug command with the debugger's state.
    pub fn reply_debug(
        &self,
        ticket: Ticket,
        result: Result<protocol::debug::DebugState, Rejection>,
    ) {
        self.answer(ticket, result.map(|s| ReplyBody::Debug(Box::new(s))));
    }

    fn answer(&self, ticket: Ticket, result: Result<ReplyBody, Rejection>) {
        // A reply must not be lost to a full queue: it is small and rare, so
        // it may wait for room (the endpoint drains the queue continuously);
        // an error here means the endpoint is gone, and the studio with it.
        if let Err(mpsc::error::TrySendError::Full(o)) =
            self.outbound.try_send(Outbound::Reply(ticket, result))
        {
            let _ = self.outbound.blocking_send(o);
        }
    }

    /// Offer a telemetry frame; dropped (and counted) when the link is busy.
    pub fn publish(&self, mut frame: TelemetryFrame) {
        frame.drops = self.stats.drops();
        if self
            .outbound
            .try_send(Outbound::Telemetry(Box::new(frame)))
            .is_err()
        {
            self.stats.telemetry_dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Whether a studio wants the cycles' tapes.
    pub fn wants_tape(&self) -> bool {
        self.stats.tape_subscribers.load(Ordering::Relaxed) > 0
    }

    /// Offer a cycle's tape to the studios that subscribed to tapes;
    /// dropped (and counted) when the link is busy.
    pub fn publish_tape(&self, tape: Box<protocol::tape::CycleTape>) {
        if self.outbound.try_send(Outbound::Tape(tape)).is_err() {
            self.stats.telemetry_dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Offer log lines; dropped when the link is busy.
    pub fn log(&self, lines: Vec<LogLine>) {
        if !lines.is_empty() && self.outbound.try_send(Outbound::Log(lines)).is_err() {
            self.stats.telemetry_dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Tell the link the robot's time and the HFSM it runs (for hello/pong).
    pub fn set_state(&self, robot_ms: u64, hfsm: Option<String>) {
        if let Ok(mut s) = self.shared.lock() {
            s.robot_ms = robot_ms;
            s.hfsm = hfsm;
        }
    }
}

impl Drop for RobotLink {
    fn drop(&mut self) {
        if let Some(s) = self.shutdown.take() {
            let _ = s.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
