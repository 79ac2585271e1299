//! A simulated robot listening on loopback, run in real time on a thread
//! (the studio's embedded robot, with a copy of the workspace's behaviors).

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use protocol::TeamKey;
use runtime::embedded::{EmbeddedConfig, EmbeddedRobot, EmbeddedStats};

/// The workspace's behaviors directory.
pub fn workspace_behaviors() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../behaviors")
}

pub struct RobotThread {
    pub addr: SocketAddr,
    pub dir: PathBuf,
    robot: EmbeddedRobot,
}

impl RobotThread {
    /// Start a robot running `behavior` in real time (100 ms cycles).
    pub fn start(tag: &str, behavior: &str, key: Option<TeamKey>) -> RobotThread {
        Self::start_at(tag, behavior, key, SocketAddr::from(([127, 0, 0, 1], 0)))
    }

    /// The same, listening at `listen` (to restart a robot where it was).
    pub fn start_at(
        tag: &str,
        behavior: &str,
        key: Option<TeamKey>,
        listen: SocketAddr,
    ) -> RobotThread {
        let robot = EmbeddedRobot::start(EmbeddedConfig {
            behavior: behavior.to_owned(),
            key,
            listen,
            ..EmbeddedConfig::loopback(&format!("e2e-{tag}"), &workspace_behaviors())
        })
        .expect("robot starts");
        RobotThread {
            addr: robot.addr,
            dir: robot.dir.clone(),
            robot,
        }
    }

    pub fn stats(&self) -> &Arc<EmbeddedStats> {
        &self.robot.stats
    }
}
