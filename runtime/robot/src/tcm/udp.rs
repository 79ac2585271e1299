//! The team messages' transport: one UDP socket per robot, unicast to each
//! teammate's address (or one broadcast address). Non-blocking: a cycle
//! never waits for the network.

use std::net::{SocketAddr, UdpSocket};

use super::message::{MAX_SIZE, TeamMessage};

pub struct TeamSocket {
    socket: UdpSocket,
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
        let socket = UdpSocket::bind(listen)?;
        socket.set_nonblocking(true)?;
        socket.set_broadcast(true)?;
        Ok(TeamSocket {
            socket,
            peers,
            malformed: 0,
            sent: 0,
            buf: [0; MAX_SIZE * 4],
        })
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
            .filter(|p| self.socket.send_to(&bytes, p).is_ok())
            .count();
        self.sent += n as u64;
        n
    }
}
