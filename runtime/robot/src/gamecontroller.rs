//! The SPL `GameController` link of one robot (the `RoboCup` SPL `GameController` protocol): `RGme` v18
//! packets received on UDP (port 3838 unless told otherwise) become the
//! referee the control cycle sees — game state, this robot's penalty,
//! scores, seconds remaining — and the robot answers with its `RGrt` v4
//! status once a second. Packets that are malformed, or that list neither
//! team as ours, are ignored and counted. The socket is non-blocking and
//! read between cycles: a cycle never waits on it.
//!
//! Time here is the robot's own (ms, as its cycles see it): a packet is
//! stale after five seconds of robot time, and the status goes back once
//! a second of it. In real time that is the wall clock; in a simulated
//! run it is simulated time, so that how fast the machine runs the
//! simulation cannot change what the robots make of the referee.

pub use tc_base::gamecontroller as packet;

use std::net::SocketAddr;

use tc_base::datagram::Port;

use crate::game::{RefereeInfo, Team};
pub use packet::{
    GAMECONTROLLER_PORT, GameControlData, GcError, PENALTY_NONE, RETURN_PORT, ReturnData,
};

/// A packet older than this (robot time, ms) no longer counts (the
/// simulator's own referee, if any, takes over again).
pub const STALE_AFTER_MS: u64 = 5000;
/// How often the status goes back to the `GameController` (robot time,
/// ms).
pub const STATUS_EVERY_MS: u64 = 1000;

/// Who this robot is for the `GameController`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GcConfig {
    /// UDP port to listen on (0: any free port, for tests).
    pub port: u16,
    /// SPL team number.
    pub team: u8,
    /// SPL player number (1-based).
    pub player: u8,
    /// Where the status goes: the sender's address at this port.
    pub return_port: u16,
    /// Length of a half, seconds (SPL: 600). The message budget is for the
    /// whole game, so in the first half a half's time is still to come
    /// after the seconds the packet says remain.
    pub half_secs: u32,
}

impl GcConfig {
    pub fn new(team: u8, player: u8) -> Self {
        Self {
            port: GAMECONTROLLER_PORT,
            team,
            player,
            return_port: RETURN_PORT,
            half_secs: 600,
        }
    }
}

/// What the receiver has seen since start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GcStats {
    pub received: u64,
    /// Wrong size, header, version or state.
    pub malformed: u64,
    /// Well-formed, but neither team is ours.
    pub other_teams: u64,
    pub status_sent: u64,
}

pub struct GcReceiver {
    socket: Port,
    config: GcConfig,
    /// The newest packet for our team, with the robot time it came at.
    latest: Option<(u64, GameControlData, SocketAddr)>,
    last_status: Option<u64>,
    pub stats: GcStats,
    buf: Vec<u8>,
}

impl GcReceiver {
    /// Listen on `0.0.0.0:port` (broadcasts included).
    pub fn bind(config: GcConfig) -> std::io::Result<GcReceiver> {
        let socket = Port::udp(SocketAddr::from(([0, 0, 0, 0], config.port)))?;
        Ok(GcReceiver::on(socket, config))
    }

    /// Listen on `port` (a UDP socket, or a port of a network inside the
    /// process; `config.port` is then not used).
    pub fn on(port: Port, config: GcConfig) -> GcReceiver {
        GcReceiver {
            socket: port,
            config,
            latest: None,
            last_status: None,
            stats: GcStats::default(),
            buf: vec![0; 2048],
        }
    }

    pub fn local_port(&self) -> u16 {
        self.socket.local_addr().map_or(0, |a| a.port())
    }

    /// Where packets are to be sent to reach this receiver.
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// Whether packets come over a real network (not a network inside
    /// this process).
    pub fn is_udp(&self) -> bool {
        matches!(self.socket, Port::Udp(_))
    }

    pub fn config(&self) -> GcConfig {
        self.config
    }

    /// Read every waiting datagram (robot time `now`, ms); keep the newest
    /// packet for our team.
    pub fn poll(&mut self, now: u64) {
        loop {
            let (n, from) = match self.socket.recv_from(&mut self.buf) {
                Ok(x) => x,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => return,
                // A datagram too long for the buffer, or an ICMP error:
                // nothing to take, keep reading.
                Err(_) => {
                    self.stats.malformed += 1;
                    continue;
                }
            };
            match GameControlData::decode(&self.buf[..n]) {
                Ok(d) if d.teams_for(self.config.team).is_some() => {
                    self.stats.received += 1;
                    self.latest = Some((now, d, from));
                }
                Ok(_) => self.stats.other_teams += 1,
                Err(_) => self.stats.malformed += 1,
            }
        }
    }

    /// The newest packet for our team, unless it is stale.
    pub fn current(&self, now: u64) -> Option<&GameControlData> {
        self.latest
            .as_ref()
            .filter(|(at, _, _)| now.saturating_sub(*at) < STALE_AFTER_MS)
            .map(|(_, d, _)| d)
    }

    /// Our team's message budget and the seconds of the game left (this
    /// half's, plus a whole half in the first), from the newest packet:
    /// what the team schedule spreads.
    pub fn budget(&self, now: u64) -> Option<(u32, u32)> {
        let d = self.current(now)?;
        let (ours, _) = d.teams_for(self.config.team)?;
        let half = u32::try_from(d.secs_remaining.max(0)).unwrap_or(0);
        let later = if d.first_half != 0 {
            self.config.half_secs
        } else {
            0
        };
        Some((u32::from(ours.message_budget), half + later))
    }

    /// The referee as the control cycle sees it, from the newest packet.
    pub fn referee(&self, now: u64, side: Team) -> Option<RefereeInfo> {
        let d = self.current(now)?;
        let (ours, theirs) = d.teams_for(self.config.team)?;
        let penalized = ours
            .player(self.config.player)
            .is_some_and(|p| p.penalty != PENALTY_NONE);
        let (home, away) = match side {
            Team::Home => (ours.score, theirs.score),
            Team::Away => (theirs.score, ours.score),
        };
        Some(RefereeInfo {
            state: d.state,
            penalized,
            home_score: u32::from(home),
            away_score: u32::from(away),
            secs_remaining: i32::from(d.secs_remaining),
        })
    }

    /// Send the status to the `GameController` we hear, once a second.
    pub fn send_status(&mut self, now: u64, status: &ReturnData) {
        let Some((_, _, from)) = self.latest else {
            return;
        };
        if self
            .last_status
            .is_some_and(|t| now.saturating_sub(t) < STATUS_EVERY_MS)
        {
            return;
        }
        self.last_status = Some(now);
        let to = SocketAddr::new(from.ip(), self.config.return_port);
        if self.socket.send_to(&status.encode(), to).is_ok() {
            self.stats.status_sent += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::GameState;
    use std::net::UdpSocket;
    use std::time::Duration;

    fn packet(state: GameState, team: u8, penalised_player: Option<u8>) -> GameControlData {
        let mut d = GameControlData {
            state,
            secs_remaining: 321,
            ..GameControlData::default()
        };
        d.teams[0].team_number = team;
        d.teams[0].score = 2;
        d.teams[1].team_number = 40;
        d.teams[1].score = 1;
        if let Some(p) = penalised_player {
            d.teams[0].players[usize::from(p) - 1].penalty = 5;
        }
        d
    }

    fn receiver(team: u8, player: u8) -> (GcReceiver, UdpSocket, UdpSocket) {
        let status = UdpSocket::bind("127.0.0.1:0").unwrap();
        let r = GcReceiver::bind(GcConfig {
            port: 0,
            team,
            player,
            return_port: status.local_addr().unwrap().port(),
            half_secs: 600,
        })
        .unwrap();
        let gc = UdpSocket::bind("127.0.0.1:0").unwrap();
        gc.connect(("127.0.0.1", r.local_port())).unwrap();
        (r, gc, status)
    }

    fn settle(r: &mut GcReceiver, now: u64) {
        // However long a busy machine takes to deliver it.
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        while std::time::Instant::now() < deadline {
            r.poll(now);
            std::thread::sleep(Duration::from_millis(2));
            if r.stats.received + r.stats.malformed + r.stats.other_teams > 0 {
                r.poll(now);
                return;
            }
        }
    }

    #[test]
    fn the_budget_is_spread_over_the_whole_game() {
        let (mut r, gc, _status) = receiver(12, 3);
        let now = 1000;
        let mut d = packet(GameState::Playing, 12, None);
        d.teams[0].message_budget = 777;
        d.first_half = 1;
        gc.send(&d.encode()).unwrap();
        settle(&mut r, now);
        assert_eq!(
            r.budget(now),
            Some((777, 321 + 600)),
            "a half still to come"
        );
        d.first_half = 0;
        let before = r.stats.received;
        gc.send(&d.encode()).unwrap();
        // However long a busy machine takes to deliver it.
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        while std::time::Instant::now() < deadline {
            r.poll(now);
            if r.stats.received > before {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        assert_eq!(r.budget(now), Some((777, 321)), "the last half");
    }

    #[test]
    fn our_packets_become_the_referee_and_others_are_counted() {
        let (mut r, gc, status) = receiver(12, 3);
        let now = 1000;
        assert_eq!(r.referee(now, Team::Home), None);
        gc.send(&packet(GameState::Playing, 12, None).encode())
            .unwrap();
        settle(&mut r, now);
        let info = r.referee(now, Team::Home).unwrap();
        assert_eq!(info.state, GameState::Playing);
        assert!(!info.penalized);
        assert_eq!(
            (info.home_score, info.away_score, info.secs_remaining),
            (2, 1, 321)
        );
        assert_eq!(r.referee(now, Team::Away).unwrap().home_score, 1);
        // Our player penalised.
        gc.send(&packet(GameState::Playing, 12, Some(3)).encode())
            .unwrap();
        let before = r.stats.received;
        // However long a busy machine takes to deliver it.
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        while std::time::Instant::now() < deadline {
            r.poll(now);
            if r.stats.received > before {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        assert!(r.referee(now, Team::Home).unwrap().penalized);
        assert_eq!(
            r.referee(now, Team::Home).unwrap().lua_state(),
            crate::game::PENALIZED_LUA
        );
        // Another match's packet, and junk, change nothing.
        gc.send(&packet(GameState::Finished, 99, None).encode())
            .unwrap();
        gc.send(b"RGme").unwrap();
        let mut wrong_version = packet(GameState::Finished, 12, None).encode();
        wrong_version[4] = 17;
        gc.send(&wrong_version).unwrap();
        // However long a busy machine takes to deliver it.
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        while std::time::Instant::now() < deadline {
            r.poll(now);
            if r.stats.other_teams + r.stats.malformed >= 3 {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        assert_eq!((r.stats.other_teams, r.stats.malformed), (1, 2));
        assert_eq!(
            r.referee(now, Team::Home).unwrap().state,
            GameState::Playing
        );
        // Stale after 5 s.
        assert_eq!(r.referee(now + STALE_AFTER_MS, Team::Home), None);
        // The status goes back to the sender, at most once a second.
        let s = ReturnData {
            player_num: 3,
            team_num: 12,
            ..ReturnData::default()
        };
        r.send_status(now, &s);
        r.send_status(now + 300, &s);
        assert_eq!(r.stats.status_sent, 1);
        status
            .set_read_timeout(Some(Duration::from_secs(2)))
            .unwrap();
        let mut buf = [0u8; 64];
        let n = status.recv(&mut buf).unwrap();
        assert_eq!(ReturnData::decode(&buf[..n]), Some(s));
    }
}
