//! Where a robot's datagrams go — team messages, `GameController`
//! packets: a UDP socket (a robot on a network, a run a studio or another
//! process talks to), or a port on a [`LocalNet`], a network inside this
//! process that delivers a datagram the moment it is sent.
//!
//! A simulated match nobody attaches to uses a [`LocalNet`]. The bytes are
//! the same (the same encoders and decoders run), but whether a datagram
//! sent this cycle has arrived when the receiver reads no longer depends
//! on the kernel: over loopback UDP the delivery is done by the network
//! stack's deferred work, which a loaded machine may run late, and the
//! same seed could then play another match.

use std::collections::{BTreeMap, VecDeque};
use std::io;
use std::net::{SocketAddr, UdpSocket};
use std::sync::{Arc, Mutex, PoisonError};

/// Datagrams waiting at one port (more are dropped, as a full socket
/// buffer would).
const QUEUE: usize = 256;
/// The largest datagram a local port takes (UDP's own bound).
const MAX_DATAGRAM: usize = 65_507;

type Queue = VecDeque<(Vec<u8>, SocketAddr)>;

/// A network inside this process: ports that hand datagrams over
/// through memory, in the order they are sent.
#[derive(Debug, Clone, Default)]
pub struct LocalNet {
    ports: Arc<Mutex<LocalPorts>>,
}

#[derive(Debug, Default)]
struct LocalPorts {
    next: u16,
    queues: BTreeMap<SocketAddr, Queue>,
}

impl LocalNet {
    pub fn new() -> LocalNet {
        LocalNet::default()
    }

    /// A new port on this network, with an address of its own (a
    /// loopback address that is not a socket of the machine).
    pub fn bind(&self) -> Port {
        let mut ports = self.lock();
        ports.next = ports.next.wrapping_add(1).max(1);
        let addr = SocketAddr::from(([127, 0, 0, 1], ports.next));
        ports.queues.insert(addr, VecDeque::new());
        Port::Local {
            net: self.clone(),
            addr,
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, LocalPorts> {
        // A panic while holding the lock leaves consistent queues.
        self.ports.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// One end for datagrams.
#[derive(Debug)]
pub enum Port {
    /// A non-blocking UDP socket.
    Udp(UdpSocket),
    /// A port on a [`LocalNet`].
    Local { net: LocalNet, addr: SocketAddr },
}

impl Port {
    /// A non-blocking UDP socket bound to `addr`, broadcasts allowed.
    pub fn udp(addr: SocketAddr) -> io::Result<Port> {
        let socket = UdpSocket::bind(addr)?;
        socket.set_nonblocking(true)?;
        socket.set_broadcast(true)?;
        Ok(Port::Udp(socket))
    }

    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        match self {
            Port::Udp(s) => s.local_addr(),
            Port::Local { addr, .. } => Ok(*addr),
        }
    }

    /// The next waiting datagram into `buf`; `WouldBlock` when none is
    /// there. A datagram longer than `buf` is cut, as UDP's is.
    pub fn recv_from(&self, buf: &mut [u8]) -> io::Result<(usize, SocketAddr)> {
        match self {
            Port::Udp(s) => s.recv_from(buf),
            Port::Local { net, addr } => {
                let next = net
                    .lock()
                    .queues
                    .get_mut(addr)
                    .and_then(VecDeque::pop_front);
                match next {
                    Some((bytes, from)) => {
                        let n = bytes.len().min(buf.len());
                        buf[..n].copy_from_slice(&bytes[..n]);
                        Ok((n, from))
                    }
                    None => Err(io::ErrorKind::WouldBlock.into()),
                }
            }
        }
    }

    /// Send `bytes` to `to`. On a local network a datagram to an address
    /// nobody holds is lost, as UDP's would be.
    pub fn send_to(&self, bytes: &[u8], to: SocketAddr) -> io::Result<usize> {
        match self {
            Port::Udp(s) => s.send_to(bytes, to),
            Port::Local { net, addr } => {
                if bytes.len() > MAX_DATAGRAM {
                    return Err(io::ErrorKind::InvalidInput.into());
                }
                if let Some(q) = net.lock().queues.get_mut(&to)
                    && q.len() < QUEUE
                {
                    q.push_back((bytes.to_vec(), *addr));
                }
                Ok(bytes.len())
            }
        }
    }
}

impl Drop for Port {
    fn drop(&mut self) {
        if let Port::Local { net, addr } = self {
            net.lock().queues.remove(addr);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_local_datagram_is_there_as_soon_as_it_is_sent_in_order() {
        let net = LocalNet::new();
        let a = net.bind();
        let b = net.bind();
        let to = b.local_addr().unwrap();
        assert_ne!(a.local_addr().unwrap(), to);
        a.send_to(b"one", to).unwrap();
        a.send_to(b"two", to).unwrap();
        let mut buf = [0u8; 8];
        let (n, from) = b.recv_from(&mut buf).unwrap();
        assert_eq!((&buf[..n], from), (&b"one"[..], a.local_addr().unwrap()));
        let (n, _) = b.recv_from(&mut buf).unwrap();
        assert_eq!(&buf[..n], b"two");
        assert_eq!(
            b.recv_from(&mut buf).unwrap_err().kind(),
            io::ErrorKind::WouldBlock
        );
    }

    #[test]
    fn a_datagram_to_nobody_or_to_a_full_port_is_lost_and_a_long_one_is_cut() {
        let net = LocalNet::new();
        let a = net.bind();
        let gone = {
            let b = net.bind();
            b.local_addr().unwrap()
        };
        assert_eq!(a.send_to(b"x", gone).unwrap(), 1);
        let b = net.bind();
        let to = b.local_addr().unwrap();
        for _ in 0..QUEUE + 10 {
            a.send_to(b"abcdef", to).unwrap();
        }
        let mut buf = [0u8; 3];
        let mut got = 0;
        while let Ok((n, _)) = b.recv_from(&mut buf) {
            assert_eq!(&buf[..n], b"abc");
            got += 1;
        }
        assert_eq!(got, QUEUE);
    }
}
