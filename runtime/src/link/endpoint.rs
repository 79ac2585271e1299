//! The endpoint's event loop: datagrams in (checked, reassembled, decoded),
//! answers to what the link can answer itself (hello, ping, pull, list,
//! subscriptions), commands to the control loop, and telemetry, logs and
//! replies out. Replies are cached so a repeated request is answered again
//! without being applied twice.

use std::collections::{HashMap, HashSet, VecDeque};
use std::net::{IpAddr, SocketAddr};
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use protocol::chunk::{Reassembler, ReassemblyLimits};
use protocol::envelope::{MAX_PAYLOAD, Opener, ProtocolError, Sealer};
use protocol::robot_to_studio::{self as r2s, LogLine, Rejection, ScriptInfo};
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
const LOG_LINES_PER_MESSAGE: usize = 16;

struct Subscriber {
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
        Ok(lua) => Ok(CommandKind::Push {
            kind,
            name,
            source: lua,
            project: Some(source),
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
    async fn send(&mut self, to: SocketAddr, m: &r2s::Message) {
        let id = self.next_msg_id;
        self.next_msg_id += 1;
        self.send_as(to, m, id).await;
    }

    async fn send_as(&mut self, to: SocketAddr, m: &r2s::Message, id: u64) {
        let bytes = r2s::encode(m);
        if let Ok(ds) = datagrams(&mut self.sealer, &bytes, id) {
            for d in ds {
                let _ = self.socket.send_to(&d, to).await;
            }
        }
    }

    fn count(&self, e: &ProtocolError) {
        let c = match e {
            ProtocolError::Unauthenticated
            | ProtocolError::UnexpectedTag
            | ProtocolError::BadMac => &self.stats.unauthenticated,
            ProtocolError::Replayed(_) => &self.stats.replayed,
            _ => &self.stats.malformed,
        };
        c.fetch_add(1, Ordering::Relaxed);
    }

    async fn datagram(&mut self, d: &[u8], from: SocketAddr) {
        self.stats.datagrams.fetch_add(1, Ordering::Relaxed);
        if self.config.key.is_none() && !from.ip().is_loopback() {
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
        match self.inbox.receive(d, Instant::now()) {
            Err(e) => self.count(&e),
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
                match done.and_then(|r| self.cached(sender, r)) {
                    Some((id, reply)) => self.send_as(from, &reply, id).await,
                    None => {
                        self.send(
                            from,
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
                msg_id,
                bytes,
            }) => match s2r::decode(&bytes) {
                Err(e) => self.count(&e),
                Ok(m) => self.message(sender, msg_id, from, m).await,
            },
        }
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
        self.send_as(from, &m, id).await;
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
                self.send_as(from, &reply, id).await;
                return;
            }
            if self.pending.contains(&key) {
                return; // already with the control loop; its reply will come
            }
        }
        match m {
            s2r::Message::Hello { version, .. } => {
                let reply = self.hello_reply(version);
                self.send(from, &reply).await;
            }
            s2r::Message::Subscribe { rate_hz, include } => {
                if let Some(refusal) = self.subscribe(from, rate_hz, include) {
                    self.send(from, &refusal).await;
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
            _ => {
                self.stats.malformed.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    fn hello_reply(&self, version: u8) -> r2s::Message {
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
        }
    }

    /// Add or renew a subscription; a refusal when there are too many.
    fn subscribe(
        &mut self,
        from: SocketAddr,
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
                interval: Duration::from_secs_f64(1.0 / rate),
                include,
                last,
                until: Instant::now() + SUBSCRIPTION,
            },
        );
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
            self.send(from, &busy).await;
        }
    }

    async fn outbound(&mut self, out: Outbound) {
        match out {
            Outbound::Reply(ticket, result) => {
                let key = (ticket.sender, ticket.request);
                self.pending.remove(&key);
                let m = match result {
                    Ok(message) => r2s::Message::Ack {
                        request: ticket.request,
                        message,
                    },
                    Err(rejection) => r2s::Message::Reject {
                        request: ticket.request,
                        rejection,
                    },
                };
                self.answer(ticket.peer, key, m).await;
            }
            Outbound::Telemetry(frame) => self.telemetry(&frame),
            Outbound::Log(lines) => self.log(lines).await,
        }
    }

    fn telemetry(&mut self, frame: &protocol::telemetry::TelemetryFrame) {
        let now = Instant::now();
        let sent = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_millis() as u64);
        let due: Vec<(SocketAddr, Include)> = self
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
                (*a, s.include)
            })
            .collect();
        for (to, include) in due {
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
            let bytes = r2s::encode(&r2s::Message::Telemetry(Box::new(f)));
            match self.sealer.seal(protocol::Kind::Message, &bytes) {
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
        let to: Vec<SocketAddr> = self
            .subscribers
            .iter()
            .filter(|(_, s)| s.include.log)
            .map(|(a, _)| *a)
            .collect();
        for batch in lines.chunks(LOG_LINES_PER_MESSAGE) {
            let m = r2s::Message::Log {
                lines: batch.to_vec(),
            };
            for a in &to {
                self.send(*a, &m).await;
            }
        }
    }
}
