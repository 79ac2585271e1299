//! A lossy UDP proxy between a studio and a robot, for tests: it drops,
//! duplicates, reorders and truncates datagrams in both directions, with
//! seeded randomness, and keeps what the studio sent (as an eavesdropper
//! would, to replay it).

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use runtime::rng::Rng;

#[derive(Debug, Clone, Copy)]
pub struct Faults {
    pub drop: f64,
    pub duplicate: f64,
    /// Hold a datagram back and send it after the next one.
    pub reorder: f64,
    pub truncate: f64,
    pub seed: u64,
}

impl Faults {
    pub fn bad_wifi(seed: u64) -> Self {
        Self {
            drop: 0.20,
            duplicate: 0.05,
            reorder: 0.10,
            truncate: 0.02,
            seed,
        }
    }

    pub fn none() -> Self {
        Self {
            drop: 0.0,
            duplicate: 0.0,
            reorder: 0.0,
            truncate: 0.0,
            seed: 0,
        }
    }
}

#[derive(Debug, Default)]
pub struct ProxyStats {
    pub forwarded: AtomicU64,
    pub dropped: AtomicU64,
}

pub struct Proxy {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
    pub stats: Arc<ProxyStats>,
    /// Every datagram the studio side sent, as received.
    pub captured: Arc<Mutex<Vec<Vec<u8>>>>,
}

impl Proxy {
    /// Listen on loopback; forward to `robot`.
    pub fn start(robot: SocketAddr, faults: Faults) -> std::io::Result<Proxy> {
        let socket = UdpSocket::bind("127.0.0.1:0")?;
        socket.set_read_timeout(Some(Duration::from_millis(20)))?;
        let addr = socket.local_addr()?;
        let stop = Arc::new(AtomicBool::new(false));
        let stats = Arc::new(ProxyStats::default());
        let captured = Arc::new(Mutex::new(Vec::new()));
        let (s, st, cap) = (Arc::clone(&stop), Arc::clone(&stats), Arc::clone(&captured));
        let thread = std::thread::spawn(move || {
            let mut rng = Rng::new(faults.seed);
            let mut client: Option<SocketAddr> = None;
            let mut held: Option<(Vec<u8>, SocketAddr)> = None;
            let mut buf = vec![0u8; 4096];
            while !s.load(Ordering::Relaxed) {
                let Ok((n, from)) = socket.recv_from(&mut buf) else {
                    continue;
                };
                let to = if from == robot {
                    match client {
                        Some(c) => c,
                        None => continue,
                    }
                } else {
                    client = Some(from);
                    if let Ok(mut c) = cap.lock() {
                        c.push(buf[..n].to_vec());
                    }
                    robot
                };
                let mut d = buf[..n].to_vec();
                if rng.chance(faults.drop) {
                    st.dropped.fetch_add(1, Ordering::Relaxed);
                    continue;
                }
                if rng.chance(faults.truncate) && d.len() > 10 {
                    let keep = rng.index(d.len() - 1) + 1;
                    d.truncate(keep);
                }
                let copies = if rng.chance(faults.duplicate) { 2 } else { 1 };
                if held.is_none() && rng.chance(faults.reorder) {
                    held = Some((d, to));
                    continue;
                }
                for _ in 0..copies {
                    let _ = socket.send_to(&d, to);
                    st.forwarded.fetch_add(1, Ordering::Relaxed);
                }
                if let Some((h, hto)) = held.take() {
                    let _ = socket.send_to(&h, hto);
                }
            }
        });
        Ok(Proxy {
            addr,
            stop,
            thread: Some(thread),
            stats,
            captured,
        })
    }

    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// What the studio side sent so far.
    pub fn captured(&self) -> Vec<Vec<u8>> {
        self.captured.lock().map(|c| c.clone()).unwrap_or_default()
    }
}

impl Drop for Proxy {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
