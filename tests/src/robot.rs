//! A simulated robot listening on loopback, run in real time on a thread.

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use protocol::TeamKey;
use runtime::cycle::ControllerConfig;
use runtime::lua::LoadStrategy;
use runtime::runner::{SimRunConfig, SimRunner};

/// A copy of the workspace's behaviors in a fresh directory (so pushes do
/// not touch the repository).
pub fn behaviors_copy(tag: &str) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../behaviors");
    let dst = std::env::temp_dir().join(format!("e2e-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dst);
    std::fs::create_dir_all(&dst).expect("temp dir");
    for e in std::fs::read_dir(&src).expect("behaviors").flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "lua") {
            std::fs::copy(&p, dst.join(e.file_name())).expect("copy");
        }
    }
    dst
}

pub struct RobotThread {
    pub addr: SocketAddr,
    pub dir: PathBuf,
    stop: Arc<AtomicBool>,
    /// Cycles run so far, and the longest gap between two cycle starts (µs).
    pub cycles: Arc<AtomicU64>,
    pub worst_gap_us: Arc<AtomicU64>,
    pub drops: Arc<AtomicU64>,
    thread: Option<JoinHandle<()>>,
}

impl RobotThread {
    /// Start a robot running `behavior` in real time (100 ms cycles).
    pub fn start(tag: &str, behavior: &str, key: Option<TeamKey>) -> RobotThread {
        let dir = behaviors_copy(tag);
        let (tx, rx) = std::sync::mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let cycles = Arc::new(AtomicU64::new(0));
        let worst = Arc::new(AtomicU64::new(0));
        let drops = Arc::new(AtomicU64::new(0));
        let (s, c, w, d) = (
            Arc::clone(&stop),
            Arc::clone(&cycles),
            Arc::clone(&worst),
            Arc::clone(&drops),
        );
        let behaviors_dir = dir.clone();
        let behavior = behavior.to_owned();
        let thread = std::thread::spawn(move || {
            let mut runner = SimRunner::new(SimRunConfig {
                seconds: f64::INFINITY,
                behaviors_dir,
                strategy: LoadStrategy::Bytecode,
                watch: true,
                controller: ControllerConfig {
                    behavior,
                    ..ControllerConfig::default()
                },
                listen: Some("127.0.0.1:0".parse().expect("addr")),
                key,
                ..SimRunConfig::default()
            })
            .expect("robot starts");
            let _ = tx.send(runner.link_addr().expect("listening"));
            let period = Duration::from_millis(100);
            let start = Instant::now();
            let mut last: Option<Instant> = None;
            let mut k = 0u32;
            while !s.load(Ordering::Relaxed) {
                let now = Instant::now();
                if let Some(l) = last {
                    w.fetch_max(now.duration_since(l).as_micros() as u64, Ordering::Relaxed);
                }
                last = Some(now);
                runner.step().expect("cycle");
                c.fetch_add(1, Ordering::Relaxed);
                if let Some(link) = runner.link() {
                    d.store(link.stats().drops(), Ordering::Relaxed);
                }
                k += 1;
                runner.idle_until(start + period * k);
            }
        });
        let addr = rx
            .recv_timeout(Duration::from_secs(10))
            .expect("robot listening");
        RobotThread {
            addr,
            dir,
            stop,
            cycles,
            worst_gap_us: worst,
            drops,
            thread: Some(thread),
        }
    }
}

impl Drop for RobotThread {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
