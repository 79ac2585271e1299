//! The endpoint's event loop: datagrams in (checked, reassembled, decoded),
//! answers to what the link can answer itself (hello, ping, pull, list,
//! subscriptions), commands to the control loop, and telemetry, logs and
//! replies out. Replies are cached so a repeated request is answered again
//! without being applied twice.
//!
//! Every datagram is admitted by the session table first (see
//! `protocol::session`): a hello opens or renews a studio's session, any
//! other datagram must carry its sender's session number and a fresh
//! counter, and only admitted datagrams reach reassembly or decoding.

use std::collections::{HashMap, HashSet, VecDeque};
use std::net::{IpAddr, SocketAddr};
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use protocol::chunk::{Reassembler, ReassemblyLimits};
use protocol::envelope::{Kind, MAX_PAYLOAD, Opened, Opener, ProtocolError, Sealer};
use protocol::robot_to_studio::{self as r2s, LogLine, Rejection, ScriptInfo};
use protocol::session::Sessions;
use protocol::studio_to_robot::{self as s2r, Include};
use protocol::transfer::{Inbox, Received, datagrams};
use protocol::{MAX_DATAGRAM, VERSION};
use tokio::net::UdpSocket;
use tokio::sync::mpsc;

use crate::link::{Command, CommandKind, LinkConfig, LinkStats, Outbound, Shared, Ticket};
use crate::lua::scripts::{content_hash, valid_name};

const MAX_SUBSCRIBERS: usize = 8;
const SUBSCRIPTION: Duration = Duration::from_secs(10);
const CACHED_REPLIES: usize = 256;

struct Subscriber {
    /// The studio's session nonce, carried by what is sent to it.
    nonce: u64,
    interval: Duration,
    include: Include,
    last: Option<Instant>,
    until: Instant,
}

struct Endpoint {
    socket: UdpSocket,
    config: LinkConfig,
    sealer: Sealer,
    inbox: Inbox,
    sessions: Sessions,
    stats: Arc<LinkStats>,
    shared: Arc<Mutex<Shared>>,
    commands: mpsc::Sender<Command>,
    subscribers: HashMap<SocketAddr, Subscriber>,
    /// Replies by (sender, request), with the message id they go out under
    /// (the same on every resend, so the studio can reassemble across them).
    replies: VecDeque<((u64, u64), u64, r2s::Message)>,
    pending: HashSet<(u64, u64)>,
    /// Chunked messages already complete: (sender, msg id) → request.
    completed: VecDeque<((u64, u64), u64)>,
    warned: HashSet<IpAddr>,
    next_msg_id: u64,
    seq: u64,
}

pub(crate) async fn run(
    socket: std::net::UdpSocket,
    config: LinkConfig,
    commands: mpsc::Sender<Command>,
    mut outbound: mpsc::Receiver<Outbound>,
    stats: Arc<LinkStats>,
    shared: Arc<Mutex<Shared>>,
    mut shutdown: tokio::sync::oneshot::Receiver<()>,
) {
    let socket = match UdpSocket::from_std(socket) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("robot link: cannot use its socket: {e}");
            return;
        }
    };
    let key = config.key.clone();
    let mut ep = Endpoint {
        socket,
        sealer: Sealer::new(key.clone()),
        inbox: Inbox::new(
            Opener::new(key),
            Reassembler::new(ReassemblyLimits::default()),
        ),
        sessions: Sessions::default(),
        config,
        stats,
        shared,
        commands,
        subscribers: HashMap::new(),
        replies: VecDeque::new(),
        pending: HashSet::new(),
        completed: VecDeque::new(),
        warned: HashSet::new(),
        next_msg_id: 1,
        seq: 0,
    };
    let mut buf = vec![0u8; 2048];
    let mut tick = tokio::time::interval(Duration::from_secs(1));
    loop {
        tokio::select! {
            _ = &mut shutdown => return,
            r = ep.socket.recv_from(&mut buf) => {
                if let Ok((n, from)) = r {
                    let datagram = buf[..n].to_vec();
                    ep.datagram(&datagram, from).await;
                }
            }
            Some(out) = outbound.recv() => ep.outbound(out).await,
            _ = tick.tick() => {
                let now = Instant::now();
                ep.subscribers.retain(|_, s| s.until > now);
                ep.inbox.reassembler.expire(now);
            }
        }
    }
}

/// The command for a push. A project is validated and generated here, off
/// the control loop; a project that does not generate is rejected at once.
fn push_command(
    kind: s2r::ScriptKind,
    name: String,
    source: String,
) -> Result<CommandKind, Rejection> {
    if kind != s2r::ScriptKind::Project {
        return Ok(CommandKind::Push {
            kind,
            name,
            source,
            project: None,
        });
    }
    let label = format!("{name}.hfsm.json");
    match crate::lua::scripts::generate_project(&name, &label, &source) {
        Ok(script) => Ok(CommandKind::Push {
            kind,
            name,
            source: script.lua,
            project: script
                .map
                .map(|map| crate::lua::scripts::PushedProject { json: source, map }),
        }),
        Err(e) => Err(Rejection {
            file: Some(label),
            line: e.line,
            column: None,
            message: e.message,
        }),
    }
}

impl Endpoint {
    /// The session nonce of what goes to `sender` (0 when forgotten: the
    /// studio then drops it and says hello again).
    fn nonce_of(&self, sender: u64) -> u64 {
        self.sessions.studio_nonce(sender).unwrap_or(0)
    }

    async fn send(&mut self, to: SocketAddr, nonce: u64, m: &r2s::Message) {
        let id = self.next_msg_id;
        self.next_msg_id += 1;
        self.send_as(to, nonce, m, id).await;
    }

    async fn send_as(&mut self, to: SocketAddr, nonce: u64, m: &r2s::Message, id: u64) {
        let Some(bytes) = self.encoded(m) else { return };
        match datagrams(&mut self.sealer, nonce, &bytes, id) {
            Ok(ds) => {
                for d in ds {
                    self.transmit(&d, to).await;
                }
            }
            Err(_) => {
                self.stats.unencodable.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    /// Send one datagram; a failure is counted (UDP: like a loss).
    async fn transmit(&self, d: &[u8], to: SocketAddr) {
        if self.socket.send_to(d, to).await.is_err() {
            self.stats.send_failed.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// A message as JSON; one that cannot be encoded is counted and not
    /// sent.
    fn encoded(&self, m: &r2s::Message) -> Option<Vec<u8>> {
        match r2s::encode(m) {
            Ok(b) => Some(b),
            Err(_) => {
                self.stats.unencodable.fetch_add(1, Ordering::Relaxed);
                None
            }
        }
    }

    fn count(&self, e: &ProtocolError) {
        let c = match e {
            ProtocolError::Unauthenticated
            | ProtocolError::UnexpectedTag
            | ProtocolError::BadMac => &self.stats.unauthenticated,
            ProtocolError::Replayed(_) | ProtocolError::UnknownSession => &self.stats.replayed,
            _ => &self.stats.malformed,
        };
        c.fetch_add(1, Ordering::Relaxed);
    }

    async fn datagram(&mut self, d: &[u8], from: SocketAddr) {
        self.stats.datagrams.fetch_add(1, Ordering::Relaxed);
        // A dual-stack `[::]` socket sees IPv4 peers as `::ffff:a.b.c.d`.
        if self.config.key.is_none() && !from.ip().to_canonical().is_loopback() {
            self.stats.not_allowed.fetch_add(1, Ordering::Relaxed);
            if self.warned.len() < 64 && self.warned.insert(from.ip()) {
                eprintln!(
                    "robot link: refused {from}: no team key configured, only loopback peers are accepted (start with --key-file)"
                );
            }
            return;
        }
        if d.len() > MAX_DATAGRAM {
            self.stats.malformed.fetch_add(1, Ordering::Relaxed);
            return;
        }
        let sessions = &mut self.sessions;
        match self
            .inbox
            .receive(d, Instant::now(), |o| admit(sessions, o))
        {
            Err(e) => {
                self.count(&e);
                self.refusal(d, from, &e).await;
            }
            Ok(Received::Partial {
                sender,
                msg_id,
                count,
                missing,
            }) => {
                let done = self
                    .completed
                    .iter()
                    .find(|(k, _)| *k == (sender, msg_id))
                    .map(|(_, r)| *r);
                let nonce = self.nonce_of(sender);
                match done.and_then(|r| self.cached(sender, r)) {
                    Some((id, reply)) => self.send_as(from, nonce, &reply, id).await,
                    None => {
                        self.send(
                            from,
                            nonce,
                            &r2s::Message::ChunkStatus {
                                msg_id,
                                count,
                                missing,
                            },
                        )
                        .await;
                    }
                }
            }
            Ok(Received::Message {
                sender,
                session,
                counter,
                msg_id,
                bytes,
            }) => match (s2r::decode(&bytes), session) {
                (Err(e), _) => self.count(&e),
                (Ok(s2r::Message::Hello { version, nonce, .. }), 0) => {
                    self.hello(from, sender, counter, version, nonce).await;
                }
                (Ok(_), 0) => self.count(&ProtocolError::SessionRequired),
                (Ok(m), _) => self.message(sender, msg_id, from, m).await,
            },
        }
    }

    /// What an authenticated studio is told when its datagram is refused:
    /// to say hello again, or that its message is too large. Nothing is
    /// said to datagrams that failed the envelope checks.
    async fn refusal(&mut self, d: &[u8], from: SocketAddr, e: &ProtocolError) {
        match e {
            ProtocolError::UnknownSession => {
                let Some(m) = self.encoded(&r2s::Message::UnknownSession) else {
                    return;
                };
                match self.sealer.seal(Kind::Message, 0, &m) {
                    Ok(d) => self.transmit(&d, from).await,
                    Err(_) => {
                        self.stats.unencodable.fetch_add(1, Ordering::Relaxed);
                    }
                }
            }
            ProtocolError::TooLarge { .. } => {
                let Ok(p) = Opener::parse(d) else { return };
                let Ok(chunk) = protocol::chunk::Chunk::decode(p.payload) else {
                    return;
                };
                let m = r2s::Message::ChunkRefused {
                    msg_id: chunk.msg_id,
                    reason: e.to_string(),
                };
                let nonce = self.nonce_of(p.sender);
                self.send(from, nonce, &m).await;
            }
            _ => {}
        }
    }

    /// A hello: open or renew the sender's session and answer with its
    /// number, sealed with the studio's nonce.
    async fn hello(
        &mut self,
        from: SocketAddr,
        sender: u64,
        counter: u64,
        version: u8,
        nonce: u64,
    ) {
        let session = match self.sessions.hello(sender, counter, nonce) {
            Ok(session) => session,
            Err(e) => return self.count(&e),
        };
        let reply = self.hello_reply(version, session);
        self.send(from, nonce, &reply).await;
    }

    fn cached(&self, sender: u64, request: u64) -> Option<(u64, r2s::Message)> {
        self.replies
            .iter()
            .find(|(k, _, _)| *k == (sender, request))
            .map(|(_, id, m)| (*id, m.clone()))
    }

    async fn answer(&mut self, from: SocketAddr, key: (u64, u64), m: r2s::Message) {
        let id = self.next_msg_id;
        self.next_msg_id += 1;
        if self.replies.len() >= CACHED_REPLIES {
            self.replies.pop_front();
        }
        self.replies.push_back((key, id, m.clone()));
        let nonce = self.nonce_of(key.0);
        self.send_as(from, nonce, &m, id).await;
    }

    fn scripts(&self) -> Vec<ScriptInfo> {
        let store = crate::lua::ScriptStore::new(
            &self.config.behaviors_dir,
            crate::lua::LoadStrategy::Bytecode,
        );
        store
            .names_on_disk()
            .into_iter()
            .filter_map(|name| {
                let source = std::fs::read_to_string(store.path_of(&name)).ok()?;
                Some(ScriptInfo {
                    hash: format!("{:016x}", content_hash(&source)),
                    bytes: source.len(),
                    name,
                })
            })
            .collect()
    }

    async fn message(
        &mut self,
        sender: u64,
        msg_id: Option<u64>,
        from: SocketAddr,
        m: s2r::Message,
    ) {
        if let Some(request) = m.request() {
            let key = (sender, request);
            if let Some(id) = msg_id {
                if self.completed.len() >= CACHED_REPLIES {
                    self.completed.pop_front();
                }
                self.completed.push_back(((sender, id), request));
            }
            if let Some((id, reply)) = self.cached(sender, request) {
                let nonce = self.nonce_of(sender);
                self.send_as(from, nonce, &reply, id).await;
                return;
            }
            if self.pending.contains(&key) {
                return; // already with the control loop; its reply will come
            }
        }
        match m {
            s2r::Message::Hello { .. } => {
                // A hello inside a session: hellos come with session 0.
                self.count(&ProtocolError::SessionRequired);
            }
            s2r::Message::Subscribe { rate_hz, include } => {
                let nonce = self.nonce_of(sender);
                if let Some(refusal) = self.subscribe(from, nonce, rate_hz, include) {
                    self.send(from, nonce, &refusal).await;
                }
            }
            s2r::Message::Unsubscribe => {
                self.subscribers.remove(&from);
            }
            s2r::Message::Ping { request, sent_ms } => {
                let robot_ms = self.shared.lock().map_or(0, |s| s.robot_ms);
                self.answer(
                    from,
                    (sender, request),
                    r2s::Message::Pong {
                        request,
                        sent_ms,
                        robot_ms,
                    },
                )
                .await;
            }
            s2r::Message::ListScripts { request } => {
                let scripts = self.scripts();
                self.answer(
                    from,
                    (sender, request),
                    r2s::Message::Scripts { request, scripts },
                )
                .await;
            }
            s2r::Message::PullScript { request, name } => {
                let reply = self.pull_reply(request, name);
                self.answer(from, (sender, request), reply).await;
            }
            s2r::Message::PushScript {
                request,
                kind,
                name,
                source,
            } => {
                let push = push_command(kind, name, source);
                match push {
                    Ok(cmd) => self.command(from, sender, request, cmd).await,
                    Err(rejection) => {
                        let m = r2s::Message::Reject { request, rejection };
                        self.answer(from, (sender, request), m).await;
                    }
                }
            }
            s2r::Message::RunBehavior { request, name } => {
                self.command(from, sender, request, CommandKind::RunBehavior(name))
                    .await;
            }
            s2r::Message::RunHfsm { request, name } => {
                self.command(from, sender, request, CommandKind::RunHfsm(name))
                    .await;
            }
            s2r::Message::Stop { request } => {
                self.command(from, sender, request, CommandKind::Stop).await;
            }
            s2r::Message::Debug { request, command } => {
                self.command(from, sender, request, CommandKind::Debug(command))
                    .await;
            }
            _ => {
                self.stats.malformed.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    fn hello_reply(&self, version: u8, session: u64) -> r2s::Message {
        if version != VERSION {
            return r2s::Message::Refused {
                reason: format!(
                    "the studio speaks protocol version {version}, this robot version {VERSION}; update one of them"
                ),
            };
        }
        let hfsm = self.shared.lock().ok().and_then(|s| s.hfsm.clone());
        r2s::Message::Hello {
            version: VERSION,
            robot_id: self.config.robot_id,
            team: self.config.team.clone(),
            player: self.config.player,
            script_cache: self.config.script_cache.clone(),
            scripts: self.scripts(),
            hfsm,
            session,
        }
    }

    /// Add or renew a subscription; a refusal when there are too many.
    fn subscribe(
        &mut self,
        from: SocketAddr,
        nonce: u64,
        rate_hz: f64,
        include: Include,
    ) -> Option<r2s::Message> {
        if !self.subscribers.contains_key(&from) && self.subscribers.len() >= MAX_SUBSCRIBERS {
            return Some(r2s::Message::Refused {
                reason: format!("already {MAX_SUBSCRIBERS} studios watch this robot"),
            });
        }
        let rate = if rate_hz.is_finite() {
            rate_hz.clamp(0.1, 100.0)
        } else {
            10.0
        };
        let last = self.subscribers.get(&from).and_then(|s| s.last);
        self.subscribers.insert(
            from,
            Subscriber {
                nonce,
                interval: Duration::from_secs_f64(1.0 / rate),
                include,
                last,
                until: Instant::now() + SUBSCRIPTION,
            },
        );
        let tapes = self.subscribers.values().filter(|s| s.include.tape).count();
        self.stats
            .tape_subscribers
            .store(tapes as u64, Ordering::Relaxed);
        None
    }

    fn pull_reply(&self, request: u64, name: String) -> r2s::Message {
        let store = crate::lua::ScriptStore::new(
            &self.config.behaviors_dir,
            crate::lua::LoadStrategy::Bytecode,
        );
        match (
            valid_name(&name),
            std::fs::read_to_string(store.path_of(&name)),
        ) {
            (true, Ok(source)) => r2s::Message::Script {
                request,
                name,
                source,
            },
            _ => r2s::Message::Reject {
                request,
                rejection: Rejection {
                    file: None,
                    line: None,
                    column: None,
                    message: format!("this robot has no script {name}"),
                },
            },
        }
    }

    async fn command(&mut self, from: SocketAddr, sender: u64, request: u64, kind: CommandKind) {
        let ticket = Ticket {
            peer: from,
            sender,
            request,
        };
        self.stats.commands.fetch_add(1, Ordering::Relaxed);
        if self.commands.try_send(Command { ticket, kind }).is_ok() {
            self.pending.insert((sender, request));
        } else {
            // Not cached: the studio's retry may find room.
            let busy = r2s::Message::Reject {
                request,
                rejection: Rejection {
                    file: None,
                    line: None,
                    column: None,
                    message: "the robot is busy; try again".into(),
                },
            };
            let nonce = self.nonce_of(sender);
            self.send(from, nonce, &busy).await;
        }
    }

    async fn outbound(&mut self, out: Outbound) {
        match out {
            Outbound::Reply(ticket, result) => {
                let key = (ticket.sender, ticket.request);
                self.pending.remove(&key);
                let m = match result {
                    Ok(super::ReplyBody::Text(message)) => r2s::Message::Ack {
                        request: ticket.request,
                        message,
                        pushed: None,
                    },
                    Ok(super::ReplyBody::Pushed(pushed)) => r2s::Message::Ack {
                        request: ticket.request,
                        message: pushed.message(),
                        pushed: Some(pushed),
                    },
                    Ok(super::ReplyBody::Debug(state)) => r2s::Message::DebugState {
                        request: ticket.request,
                        state,
                    },
                    Err(rejection) => r2s::Message::Reject {
                        request: ticket.request,
                        rejection,
                    },
                };
                self.answer(ticket.peer, key, m).await;
            }
            Outbound::Telemetry(frame) => self.telemetry(&frame),
            Outbound::Tape(tape) => self.tape(tape).await,
            Outbound::Log(lines) => self.log(lines).await,
        }
    }

    /// A cycle's tape to every studio subscribed to tapes (chunked: a
    /// tape is larger than a datagram; a lost chunk loses that tape).
    async fn tape(&mut self, tape: Box<protocol::tape::CycleTape>) {
        let now = Instant::now();
        let to: Vec<(SocketAddr, u64)> = self
            .subscribers
            .iter()
            .filter(|(_, s)| s.until > now && s.include.tape)
            .map(|(a, s)| (*a, s.nonce))
            .collect();
        self.stats
            .tape_subscribers
            .store(to.len() as u64, Ordering::Relaxed);
        let m = r2s::Message::Tape(tape);
        for (addr, nonce) in to {
            self.send(addr, nonce, &m).await;
            self.stats.tapes_sent.fetch_add(1, Ordering::Relaxed);
        }
    }

    fn telemetry(&mut self, frame: &protocol::telemetry::TelemetryFrame) {
        let now = Instant::now();
        let tapes = self
            .subscribers
            .values()
            .filter(|s| s.until > now && s.include.tape)
            .count();
        self.stats
            .tape_subscribers
            .store(tapes as u64, Ordering::Relaxed);
        let sent = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_millis() as u64);
        let due: Vec<(SocketAddr, u64, Include)> = self
            .subscribers
            .iter_mut()
            .filter(|(_, s)| {
                s.until > now
                    && s.last.is_none_or(|l| {
                        now.duration_since(l) + Duration::from_millis(5) >= s.interval
                    })
            })
            .map(|(a, s)| {
                s.last = Some(now);
                (*a, s.nonce, s.include)
            })
            .collect();
        for (to, nonce, include) in due {
            let mut f = frame.clone();
            self.seq += 1;
            f.seq = self.seq;
            f.sent = sent;
            if !include.tree {
                f.tree = None;
            }
            if !include.transitions {
                f.tested.clear();
            }
            // The message wraps the frame with {"type":"telemetry", ...}.
            if !f.fit(MAX_PAYLOAD - 20) {
                self.stats.telemetry_dropped.fetch_add(1, Ordering::Relaxed);
                continue;
            }
            let Some(bytes) = self.encoded(&r2s::Message::Telemetry(Box::new(f))) else {
                self.stats.telemetry_dropped.fetch_add(1, Ordering::Relaxed);
                continue;
            };
            match self.sealer.seal(Kind::Message, nonce, &bytes) {
                Ok(d) => {
                    if self.socket.try_send_to(&d, to).is_ok() {
                        self.stats.telemetry_sent.fetch_add(1, Ordering::Relaxed);
                    } else {
                        self.stats.telemetry_dropped.fetch_add(1, Ordering::Relaxed);
                    }
                }
                Err(_) => {
                    self.stats.telemetry_dropped.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
    }

    async fn log(&mut self, lines: Vec<LogLine>) {
        let to: Vec<(SocketAddr, u64)> = self
            .subscribers
            .iter()
            .filter(|(_, s)| s.include.log)
            .map(|(a, s)| (*a, s.nonce))
            .collect();
        if to.is_empty() {
            return;
        }
        for m in log_messages(lines) {
            let Some(bytes) = self.encoded(&m) else {
                continue;
            };
            for &(a, nonce) in &to {
                match self.sealer.seal(Kind::Message, nonce, &bytes) {
                    Ok(d) => self.transmit(&d, a).await,
                    Err(_) => {
                        self.stats.unencodable.fetch_add(1, Ordering::Relaxed);
                    }
                }
            }
        }
    }
}

/// Admission of an opened datagram: a hello (session 0, one datagram) is
/// judged when decoded; anything else needs its sender's session.
fn admit(sessions: &mut Sessions, o: &Opened) -> Result<(), ProtocolError> {
    match (o.session, o.kind) {
        (0, Kind::Message) => Ok(()),
        (0, Kind::Chunk) => Err(ProtocolError::SessionRequired),
        (session, _) => sessions.admit(o.sender, session, o.counter),
    }
}

/// Log lines as messages that each fit one datagram, so a lost datagram
/// loses only its own lines and an error line never waits behind a big
/// print. A line too long for a datagram alone is cut, saying how much.
pub(crate) fn log_messages(lines: Vec<LogLine>) -> Vec<r2s::Message> {
    // The message wraps its lines in {"type":"log","lines":[...]}.
    const ROOM: usize = MAX_PAYLOAD - 32;
    let size = |l: &LogLine| serde_json::to_vec(l).map_or(usize::MAX, |v| v.len()) + 1;
    let mut out = Vec::new();
    let mut batch: Vec<LogLine> = Vec::new();
    let mut used = 0;
    for mut line in lines {
        let mut n = size(&line);
        if n > ROOM {
            cut_to_fit(&mut line, ROOM, size);
            n = size(&line);
        }
        if used + n > ROOM && !batch.is_empty() {
            out.push(r2s::Message::Log {
                lines: std::mem::take(&mut batch),
            });
            used = 0;
        }
        used += n;
        batch.push(line);
    }
    if !batch.is_empty() {
        out.push(r2s::Message::Log { lines: batch });
    }
    out
}

/// Shorten a line's text (on a character boundary) until it fits `room`.
fn cut_to_fit(line: &mut LogLine, room: usize, size: impl Fn(&LogLine) -> usize) {
    let original = line.text.len();
    let mut keep = original.min(room);
    loop {
        while !line.text.is_char_boundary(keep) {
            keep -= 1;
        }
        let candidate = LogLine {
            text: format!("{}… [{} bytes cut]", &line.text[..keep], original - keep),
            ..line.clone()
        };
        if size(&candidate) <= room || keep == 0 {
            *line = candidate;
            return;
        }
        // JSON escapes can take up to six bytes per byte of text.
        let over = size(&candidate) - room;
        keep = keep.saturating_sub(over.max(keep / 8).max(1));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use protocol::robot_to_studio::LogLevel;

    fn line(level: LogLevel, text: String) -> LogLine {
        LogLine {
            t_ms: 1,
            level,
            behavior: Some("flood".into()),
            text,
        }
    }

    #[test]
    fn log_batches_fit_one_datagram_and_the_error_after_big_prints_arrives() {
        let mut lines: Vec<LogLine> = (0..40)
            .map(|i| line(LogLevel::Print, format!("{i}:{}", "\u{1b}\"x".repeat(400))))
            .collect();
        lines.push(line(LogLevel::Error, "flood.lua:3: boom".into()));
        let messages = log_messages(lines);
        let mut seen = Vec::new();
        for m in &messages {
            let bytes = r2s::encode(m).unwrap();
            assert!(bytes.len() <= MAX_PAYLOAD, "{} bytes", bytes.len());
            let r2s::Message::Log { lines } = m else {
                panic!("{m:?}")
            };
            seen.extend(lines.iter().cloned());
        }
        assert_eq!(seen.len(), 41, "no line lost");
        assert!(seen[0].text.ends_with("bytes cut]"), "{}", seen[0].text);
        assert_eq!(seen[40].text, "flood.lua:3: boom");
        assert_eq!(seen[40].level, LogLevel::Error);
        // Small lines share a datagram.
        let small = log_messages(
            (0..10)
                .map(|i| line(LogLevel::Print, i.to_string()))
                .collect(),
        );
        assert_eq!(small.len(), 1);
    }
}
