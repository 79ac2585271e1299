//! The team messages' transport: one UDP socket per robot, unicast to each
//! teammate's address (or one broadcast address), or a port on a network
//! inside the process ([`tc_base::datagram::LocalNet`], a simulated match's).
//! Non-blocking: a cycle never waits for the network.

use std::net::SocketAddr;

use tc_base::datagram::Port;

use super::message::{MAX_SIZE, TeamMessage};

pub struct TeamSocket {
    socket: Port,
    peers: Vec<SocketAddr>,
    /// Datagrams that were not team messages.
    pub malformed: u64,
    pub sent: u64,
    buf: [u8; MAX_SIZE * 4],
}

impl TeamSocket {
    /// Listen on `listen` (SPL: port 10000 + team number) and send to
    /// `peers` (set later with [`TeamSocket::set_peers`] when their ports
    /// are not known yet).
    pub fn bind(listen: SocketAddr, peers: Vec<SocketAddr>) -> std::io::Result<TeamSocket> {
        Ok(TeamSocket::on(Port::udp(listen)?, peers))
    }

    /// Team messages through `port` (a UDP socket or a local one).
    pub fn on(port: Port, peers: Vec<SocketAddr>) -> TeamSocket {
        TeamSocket {
            socket: port,
            peers,
            malformed: 0,
            sent: 0,
            buf: [0; MAX_SIZE * 4],
        }
    }

    /// Whether the messages cross a real network (not a network inside
    /// this process).
    pub fn is_udp(&self) -> bool {
        matches!(self.socket, Port::Udp(_))
    }

    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    pub fn set_peers(&mut self, peers: Vec<SocketAddr>) {
        self.peers = peers;
    }

    /// Every message waiting.
    pub fn receive(&mut self) -> Vec<TeamMessage> {
        let mut out = Vec::new();
        loop {
            match self.socket.recv_from(&mut self.buf) {
                Ok((n, _)) => match TeamMessage::decode(&self.buf[..n]) {
                    Some(m) => out.push(m),
                    None => self.malformed += 1,
                },
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => return out,
                Err(_) => self.malformed += 1,
            }
        }
    }

    /// Send to every peer; how many datagrams went out.
    pub fn send(&mut self, m: &TeamMessage) -> usize {
        let bytes = m.encode();
        let n = self
            .peers
            .iter()
            .filter(|p| self.socket.send_to(&bytes, **p).is_ok())
            .count();
        self.sent += n as u64;
        n
    }
}
