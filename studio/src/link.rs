//! The studio's link layer: a blocking client for one robot, usable
//! without the GUI. Requests are retransmitted with back-off until the
//! robot answers; large messages go as chunks and only the chunks the robot
//! reports missing are sent again. Telemetry and log lines that arrive
//! meanwhile are kept for [`Client::next_event`].
//!
//! The client draws a session nonce of its own and learns the robot's
//! session number from the hello (see `protocol::session`); it admits only
//! datagrams sealed with its nonce, and when the robot says it does not
//! know the session (it restarted) the client says hello again by itself.

use std::collections::{BTreeSet, VecDeque};
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use std::time::{Duration, Instant};

use protocol::chunk::{MAX_MESSAGE, Reassembler, ReassemblyLimits, split};
use protocol::envelope::{Kind, MAX_PAYLOAD, Opened, Opener, ProtocolError, Sealer};
use protocol::robot_to_studio::{self as r2s, LogLine, Rejection, ScriptInfo};
use protocol::session::nonce;
use protocol::studio_to_robot::{self as s2r, Include, ScriptKind};
use protocol::telemetry::TelemetryFrame;
use protocol::transfer::{Inbox, Received};
use protocol::{ReplayGuard, TeamKey, VERSION};

/// What went wrong talking to a robot.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error(
        "no answer from the robot at {robot} to {what} after {attempts} attempts in {seconds:.1} s (is it running and listening, and is the team key the same?)"
    )]
    Timeout {
        robot: SocketAddr,
        what: &'static str,
        attempts: u32,
        seconds: f64,
    },
    #[error("the robot refused: {0}")]
    Refused(String),
    #[error("rejected by the robot: {}", render_rejection(.0))]
    Rejected(Rejection),
    #[error("{0}")]
    Protocol(#[from] ProtocolError),
    #[error("unexpected answer: {0}")]
    Unexpected(String),
}

/// A robot address the user typed that is not one.
#[derive(Debug, thiserror::Error)]
pub enum AddressError {
    #[error("{text}: expected HOST:PORT ({source})")]
    Invalid {
        text: String,
        source: std::io::Error,
    },
    #[error("{0}: no address")]
    Unresolved(String),
}

/// `HOST:PORT` to an address.
pub fn resolve(text: &str) -> Result<SocketAddr, AddressError> {
    text.to_socket_addrs()
        .map_err(|source| AddressError::Invalid {
            text: text.to_owned(),
            source,
        })?
        .next()
        .ok_or_else(|| AddressError::Unresolved(text.to_owned()))
}

/// `file:line:col: message`, as far as known.
pub fn render_rejection(r: &Rejection) -> String {
    match (&r.file, r.line, r.column) {
        (Some(f), Some(l), Some(c)) => format!("{f}:{l}:{c}: {}", r.message),
        (Some(f), Some(l), None) => format!("{f}:{l}: {}", r.message),
        (Some(f), None, _) => format!("{f}: {}", r.message),
        _ => r.message.clone(),
    }
}

/// What a robot says about itself.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotHello {
    pub robot_id: u32,
    pub team: String,
    pub player: u8,
    pub script_cache: String,
    pub scripts: Vec<ScriptInfo>,
    pub hfsm: Option<String>,
}

/// Something the robot sent unasked.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A telemetry frame and when it arrived (ms since the Unix epoch).
    Telemetry {
        frame: Box<TelemetryFrame>,
        received_ms: u64,
    },
    Log(Vec<LogLine>),
    /// A cycle's tape (subscribed with `Include::tape`) and when it
    /// arrived.
    Tape {
        tape: Box<protocol::tape::CycleTape>,
        received_ms: u64,
    },
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClientStats {
    pub datagrams: u64,
    pub dropped: u64,
    pub retransmissions: u64,
}

pub fn now_ms() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64)
}

pub struct Client {
    socket: UdpSocket,
    robot: SocketAddr,
    sealer: Sealer,
    inbox: Inbox,
    guard: ReplayGuard,
    /// This client's session nonce: what the robot's datagrams carry.
    nonce: u64,
    /// The robot's number for the session, once the hello is answered.
    session: Option<u64>,
    next_request: u64,
    next_msg_id: u64,
    events: VecDeque<Event>,
    pub stats: ClientStats,
    buf: Vec<u8>,
}

/// Kept unasked events, at most.
const MAX_EVENTS: usize = 512;

/// How long a renewal waits for a new hello after the robot restarted.
const REHELLO: Duration = Duration::from_millis(300);

/// Admission of a robot's datagram: sealed with this client's nonce and
/// fresh, or a bare message outside any session (only an "unknown
/// session" notice is taken from those).
fn admit(guard: &mut ReplayGuard, nonce: u64, o: &Opened) -> Result<(), ProtocolError> {
    if o.session == 0 && o.kind != Kind::Message {
        return Err(ProtocolError::SessionRequired);
    }
    if o.session != 0 && o.session != nonce {
        return Err(ProtocolError::UnknownSession);
    }
    if !guard.admit(o.sender, o.counter) {
        return Err(ProtocolError::Replayed(o.counter));
    }
    Ok(())
}

impl Client {
    /// A client for the robot at `robot` (nothing is sent yet).
    pub fn new(robot: SocketAddr, key: Option<TeamKey>) -> std::io::Result<Client> {
        let bind: SocketAddr = if robot.ip().is_loopback() {
            if robot.is_ipv4() {
                "127.0.0.1:0"
            } else {
                "[::1]:0"
            }
        } else if robot.is_ipv4() {
            "0.0.0.0:0"
        } else {
            "[::]:0"
        }
        .parse()
        .map_err(|e| std::io::Error::other(format!("{e}")))?;
        let socket = UdpSocket::bind(bind)?;
        socket.connect(robot)?;
        Ok(Client {
            socket,
            robot,
            sealer: Sealer::new(key.clone()),
            inbox: Inbox::new(
                Opener::new(key),
                Reassembler::new(ReassemblyLimits::default()),
            ),
            guard: ReplayGuard::default(),
            nonce: nonce(),
            session: None,
            next_request: 1,
            next_msg_id: 1,
            events: VecDeque::new(),
            stats: ClientStats::default(),
            buf: vec![0; 2048],
        })
    }

    pub fn robot(&self) -> SocketAddr {
        self.robot
    }

    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    fn send_raw(&mut self, d: &[u8]) {
        // A send error on UDP (e.g. the robot's port not open yet) is like a loss.
        let _ = self.socket.send(d);
    }

    /// Receive one message until `until`; unasked events are queued.
    /// Read datagrams until `until`; a reply is returned, unasked events
    /// are queued (and end the wait when `for_event`).
    fn recv_until(
        &mut self,
        until: Instant,
        for_event: bool,
    ) -> Result<Option<r2s::Message>, LinkError> {
        loop {
            let now = Instant::now();
            if now >= until {
                return Ok(None);
            }
            self.socket
                .set_read_timeout(Some((until - now).max(Duration::from_millis(1))))?;
            let n = match self.socket.recv(&mut self.buf) {
                Ok(n) => n,
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) =>
                {
                    return Ok(None);
                }
                // A refused port (robot not up yet) or a signal (Ctrl+C,
                // handled by whoever installed the handler): wait on.
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::ConnectionRefused | std::io::ErrorKind::Interrupted
                    ) =>
                {
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            self.stats.datagrams += 1;
            let datagram = self.buf[..n].to_vec();
            let (guard, mine) = (&mut self.guard, self.nonce);
            let admit = |o: &Opened| admit(guard, mine, o);
            match self.inbox.receive(&datagram, Instant::now(), admit) {
                Ok(Received::Message {
                    bytes, session: 0, ..
                }) => match r2s::decode(&bytes) {
                    // All a robot says outside a session: it lost ours.
                    Ok(r2s::Message::UnknownSession) => {
                        self.session = None;
                        return Ok(Some(r2s::Message::UnknownSession));
                    }
                    _ => self.stats.dropped += 1,
                },
                Ok(Received::Message { bytes, .. }) => match r2s::decode(&bytes) {
                    Ok(r2s::Message::Telemetry(frame)) => {
                        self.queue(Event::Telemetry {
                            frame,
                            received_ms: now_ms(),
                        });
                        if for_event {
                            return Ok(None);
                        }
                    }
                    Ok(r2s::Message::Log { lines }) => {
                        self.queue(Event::Log(lines));
                        if for_event {
                            return Ok(None);
                        }
                    }
                    Ok(r2s::Message::Tape(tape)) => {
                        self.queue(Event::Tape {
                            tape,
                            received_ms: now_ms(),
                        });
                        if for_event {
                            return Ok(None);
                        }
                    }
                    Ok(m) => return Ok(Some(m)),
                    Err(_) => self.stats.dropped += 1,
                },
                Ok(Received::Partial { .. }) => {}
                Err(_) => self.stats.dropped += 1,
            }
        }
    }

    fn queue(&mut self, e: Event) {
        if self.events.len() >= MAX_EVENTS {
            self.events.pop_front();
        }
        self.events.push_back(e);
    }

    /// Send a request built with its id and wait for the answer to it.
    pub fn request(
        &mut self,
        what: &'static str,
        make: impl FnOnce(u64) -> s2r::Message,
        timeout: Duration,
    ) -> Result<r2s::Message, LinkError> {
        let request = self.next_request;
        self.next_request += 1;
        let bytes = s2r::encode(&make(request))?;
        if bytes.len() > MAX_MESSAGE {
            return Err(ProtocolError::TooLarge {
                bytes: bytes.len() as u64,
                limit: MAX_MESSAGE as u64,
            }
            .into());
        }
        let msg_id = self.next_msg_id;
        self.next_msg_id += 1;
        let chunks = if bytes.len() > MAX_PAYLOAD {
            Some(split(msg_id, &bytes)?)
        } else {
            None
        };
        let mut missing: BTreeSet<u16> = chunks
            .as_ref()
            .map(|c| (0..c.len() as u16).collect())
            .unwrap_or_default();
        let start = Instant::now();
        let deadline = start + timeout;
        let mut wait = Duration::from_millis(30);
        let mut attempts = 0;
        loop {
            let session = self.session_or_hello(deadline)?;
            match &chunks {
                None => {
                    let d = self.sealer.seal(Kind::Message, session, &bytes)?;
                    self.send_raw(&d);
                }
                Some(cs) => {
                    for &i in &missing {
                        let d =
                            self.sealer
                                .seal(Kind::Chunk, session, &cs[usize::from(i)].encode())?;
                        self.send_raw(&d);
                    }
                }
            }
            if attempts > 0 {
                self.stats.retransmissions += 1;
            }
            attempts += 1;
            let round_end = (Instant::now() + wait).min(deadline);
            let mut progress = false;
            while let Some(m) = self.recv_until(round_end, false)? {
                match m {
                    r2s::Message::ChunkStatus {
                        msg_id: id,
                        missing: m,
                        ..
                    } if id == msg_id => {
                        let fewer = m.len() < missing.len();
                        missing = m.into_iter().collect();
                        progress |= fewer;
                    }
                    r2s::Message::Refused { reason } => return Err(LinkError::Refused(reason)),
                    r2s::Message::ChunkRefused { msg_id: id, reason } if id == msg_id => {
                        return Err(LinkError::Refused(reason));
                    }
                    // The robot restarted: the next round says hello again
                    // and sends everything (the robot lost the chunks too).
                    r2s::Message::UnknownSession => {
                        missing = chunks
                            .as_ref()
                            .map(|c| (0..c.len() as u16).collect())
                            .unwrap_or_default();
                        progress = true;
                        break;
                    }
                    r2s::Message::Reject {
                        request: r,
                        rejection,
                    } if r == request => {
                        return Err(LinkError::Rejected(rejection));
                    }
                    m if m.answers() == Some(request) => return Ok(m),
                    _ => {}
                }
            }
            if Instant::now() >= deadline {
                return Err(LinkError::Timeout {
                    robot: self.robot,
                    what,
                    attempts,
                    seconds: start.elapsed().as_secs_f64(),
                });
            }
            wait = if progress {
                Duration::from_millis(30)
            } else {
                (wait * 2).min(Duration::from_millis(500))
            };
        }
    }

    /// The session number, saying hello first when there is none.
    fn session_or_hello(&mut self, deadline: Instant) -> Result<u64, LinkError> {
        if let Some(s) = self.session {
            return Ok(s);
        }
        let left = deadline.saturating_duration_since(Instant::now());
        self.hello(left.max(Duration::from_millis(50)))?;
        self.session
            .ok_or_else(|| LinkError::Unexpected("no session after hello".into()))
    }

    /// The handshake: opens (or renews) this client's session.
    pub fn hello(&mut self, timeout: Duration) -> Result<RobotHello, LinkError> {
        let hello = s2r::encode(&s2r::Message::Hello {
            version: VERSION,
            client: "studio".into(),
            nonce: self.nonce,
        })?;
        let start = Instant::now();
        let deadline = start + timeout;
        let mut wait = Duration::from_millis(50);
        let mut attempts = 0;
        while Instant::now() < deadline {
            let d = self.sealer.seal(Kind::Message, 0, &hello)?;
            self.send_raw(&d);
            attempts += 1;
            let round_end = (Instant::now() + wait).min(deadline);
            while let Some(m) = self.recv_until(round_end, false)? {
                match m {
                    r2s::Message::Hello {
                        robot_id,
                        team,
                        player,
                        script_cache,
                        scripts,
                        hfsm,
                        session,
                        ..
                    } => {
                        self.session = Some(session);
                        return Ok(RobotHello {
                            robot_id,
                            team,
                            player,
                            script_cache,
                            scripts,
                            hfsm,
                        });
                    }
                    r2s::Message::Refused { reason } => return Err(LinkError::Refused(reason)),
                    _ => {}
                }
            }
            wait = (wait * 2).min(Duration::from_millis(500));
        }
        Err(LinkError::Timeout {
            robot: self.robot,
            what: "hello",
            attempts,
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    fn ack(m: r2s::Message) -> Result<String, LinkError> {
        match m {
            r2s::Message::Ack { message, .. } => Ok(message),
            other => Err(LinkError::Unexpected(format!("{other:?}"))),
        }
    }

    /// Push a script; the robot compiles it before it replaces the old
    /// one. The acknowledgement in words (see [`Client::push_outcome`]).
    pub fn push(
        &mut self,
        kind: ScriptKind,
        name: &str,
        source: &str,
        timeout: Duration,
    ) -> Result<String, LinkError> {
        self.push_outcome(kind, name, source, timeout)
            .map(|p| p.message())
    }

    /// Push a script: the version now in place and the file it is kept
    /// in, as fields.
    pub fn push_outcome(
        &mut self,
        kind: ScriptKind,
        name: &str,
        source: &str,
        timeout: Duration,
    ) -> Result<r2s::Pushed, LinkError> {
        let m = self.request(
            "push",
            |request| s2r::Message::PushScript {
                request,
                kind,
                name: name.to_owned(),
                source: source.to_owned(),
            },
            timeout,
        )?;
        match m {
            r2s::Message::Ack {
                pushed: Some(p), ..
            } => Ok(p),
            other => Err(LinkError::Unexpected(format!(
                "a push answered without its outcome: {other:?}"
            ))),
        }
    }

    pub fn pull(&mut self, name: &str, timeout: Duration) -> Result<String, LinkError> {
        match self.request(
            "pull",
            |request| s2r::Message::PullScript {
                request,
                name: name.to_owned(),
            },
            timeout,
        )? {
            r2s::Message::Script { source, .. } => Ok(source),
            other => Err(LinkError::Unexpected(format!("{other:?}"))),
        }
    }

    pub fn list(&mut self, timeout: Duration) -> Result<Vec<ScriptInfo>, LinkError> {
        match self.request(
            "list",
            |request| s2r::Message::ListScripts { request },
            timeout,
        )? {
            r2s::Message::Scripts { scripts, .. } => Ok(scripts),
            other => Err(LinkError::Unexpected(format!("{other:?}"))),
        }
    }

    pub fn run_behavior(&mut self, name: &str, timeout: Duration) -> Result<String, LinkError> {
        let m = self.request(
            "run",
            |request| s2r::Message::RunBehavior {
                request,
                name: name.to_owned(),
            },
            timeout,
        )?;
        Self::ack(m)
    }

    pub fn run_hfsm(&mut self, name: &str, timeout: Duration) -> Result<String, LinkError> {
        let m = self.request(
            "run the HFSM",
            |request| s2r::Message::RunHfsm {
                request,
                name: name.to_owned(),
            },
            timeout,
        )?;
        Self::ack(m)
    }

    pub fn stop(&mut self, timeout: Duration) -> Result<String, LinkError> {
        let m = self.request("stop", |request| s2r::Message::Stop { request }, timeout)?;
        Self::ack(m)
    }

    /// A debugger command; the robot's debugger state after it (a step
    /// is answered once its cycles have run: give `timeout` room for them).
    pub fn debug(
        &mut self,
        command: protocol::debug::DebugCommand,
        timeout: Duration,
    ) -> Result<protocol::debug::DebugState, LinkError> {
        match self.request(
            "debug",
            |request| s2r::Message::Debug { request, command },
            timeout,
        )? {
            r2s::Message::DebugState { state, .. } => Ok(*state),
            other => Err(LinkError::Unexpected(format!("{other:?}"))),
        }
    }

    /// Round-trip time of a ping.
    pub fn ping(&mut self, timeout: Duration) -> Result<Duration, LinkError> {
        let start = Instant::now();
        self.request(
            "ping",
            |request| s2r::Message::Ping {
                request,
                sent_ms: now_ms(),
            },
            timeout,
        )?;
        Ok(start.elapsed())
    }

    /// Ask for telemetry (fire and forget; renew every few seconds). After
    /// the robot restarted this says hello again first; a robot that does
    /// not answer yet is retried at the next renewal.
    pub fn subscribe(&mut self, rate_hz: f64, include: Include) -> Result<(), LinkError> {
        let session = match self.session_or_hello(Instant::now() + REHELLO) {
            Ok(s) => s,
            Err(LinkError::Timeout { .. }) => return Ok(()),
            Err(e) => return Err(e),
        };
        let d = self.sealer.seal(
            Kind::Message,
            session,
            &s2r::encode(&s2r::Message::Subscribe { rate_hz, include })?,
        )?;
        self.send_raw(&d);
        Ok(())
    }

    pub fn unsubscribe(&mut self) -> Result<(), LinkError> {
        let Some(session) = self.session else {
            return Ok(());
        };
        let d = self.sealer.seal(
            Kind::Message,
            session,
            &s2r::encode(&s2r::Message::Unsubscribe)?,
        )?;
        self.send_raw(&d);
        Ok(())
    }

    /// The next unasked event, waiting at most `timeout`.
    pub fn next_event(&mut self, timeout: Duration) -> Result<Option<Event>, LinkError> {
        if let Some(e) = self.events.pop_front() {
            return Ok(Some(e));
        }
        let until = Instant::now() + timeout;
        while Instant::now() < until {
            let _ = self.recv_until(until, true)?;
            if let Some(e) = self.events.pop_front() {
                return Ok(Some(e));
            }
        }
        Ok(None)
    }
}
