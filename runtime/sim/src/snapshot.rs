//! The world's state at one moment, for recordings and for forking a
//! simulation from a recorded moment ([`World::snapshot`],
//! [`World::restore`]). Positions in the world frame (the home team's),
//! mm, rad; velocities mm/s and rad/s.

use serde::{Deserialize, Serialize};
use tc_base::game::{GameState, Team};
use tc_base::geometry::{Point, Pose, Vector};

use crate::world::World;

/// The schema name of world snapshots in recordings.
pub const WORLD_SCHEMA_NAME: &str = "thinkingcap.WorldSnapshot";
/// The topic of world snapshots in recordings made by the simulator.
pub const WORLD_TOPIC: &str = "/sim/world";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotSnapshot {
    /// The world's index of the robot (its id in the simulator).
    pub id: u32,
    pub team: Team,
    pub player: u8,
    /// x, y (mm), theta (rad).
    pub pose: [f64; 3],
    /// vx, vy (mm/s, robot frame), omega (rad/s).
    pub velocity: [f64; 3],
    pub head_pan: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefereeSnapshot {
    pub state: GameState,
    pub in_state: f64,
    pub played: f64,
    pub home_score: u32,
    pub away_score: u32,
    pub kicking: Team,
    pub first_half: bool,
    pub over: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldSnapshot {
    /// Simulated time, ms.
    pub t_ms: u64,
    /// x, y (mm), vx, vy (mm/s).
    pub ball: [f64; 4],
    pub robots: Vec<RobotSnapshot>,
    pub referee: RefereeSnapshot,
}

/// Why a snapshot does not fit a world.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("world snapshot: {0}")]
pub struct SnapshotError(pub String);

impl World {
    /// The state now.
    pub fn snapshot(&self) -> WorldSnapshot {
        let r = &self.referee;
        WorldSnapshot {
            t_ms: self.time_ms(),
            ball: [
                self.ball.position.x,
                self.ball.position.y,
                self.ball.velocity.x,
                self.ball.velocity.y,
            ],
            robots: self
                .robots
                .iter()
                .map(|w| RobotSnapshot {
                    id: w.id,
                    team: w.team,
                    player: w.player,
                    pose: [w.pose.x, w.pose.y, w.pose.theta],
                    velocity: [w.vx, w.vy, w.omega],
                    head_pan: w.head.pan,
                })
                .collect(),
            referee: RefereeSnapshot {
                state: r.state,
                in_state: r.in_state,
                played: r.played,
                home_score: r.home_score,
                away_score: r.away_score,
                kicking: r.kicking,
                first_half: r.first_half,
                over: r.over,
            },
        }
    }

    /// Put the world in `snapshot`'s state: the clock, the ball, the
    /// referee, and each robot the snapshot names (by team and player;
    /// the world must hold them already, [`World::add_robot`]). Kicks in
    /// progress are not in a snapshot: every robot starts standing.
    pub fn restore(&mut self, snapshot: &WorldSnapshot) -> Result<(), SnapshotError> {
        for s in &snapshot.robots {
            let w = self
                .robots
                .iter_mut()
                .find(|w| w.team == s.team && w.player == s.player)
                .ok_or_else(|| {
                    SnapshotError(format!(
                        "the world has no {:?} player {} to put where the snapshot has it",
                        s.team, s.player
                    ))
                })?;
            if !s.pose.iter().chain(&s.velocity).all(|v| v.is_finite()) {
                return Err(SnapshotError(format!(
                    "{:?} player {}: a pose or velocity that is not a number",
                    s.team, s.player
                )));
            }
            w.pose = Pose::in_world(s.pose[0], s.pose[1], s.pose[2]);
            w.vx = s.velocity[0];
            w.vy = s.velocity[1];
            w.omega = s.velocity[2];
            w.head.pan = s.head_pan;
            w.head.target = s.head_pan;
            w.kick = None;
        }
        if !snapshot.ball.iter().all(|v| v.is_finite()) {
            return Err(SnapshotError("the ball is not at a number".into()));
        }
        self.ball.position = Point::new(snapshot.ball[0], snapshot.ball[1]);
        self.ball.velocity = Vector::new(snapshot.ball[2], snapshot.ball[3]);
        let r = &snapshot.referee;
        self.referee.state = r.state;
        self.referee.in_state = r.in_state;
        self.referee.played = r.played;
        self.referee.home_score = r.home_score;
        self.referee.away_score = r.away_score;
        self.referee.kicking = r.kicking;
        self.referee.first_half = r.first_half;
        self.referee.over = r.over;
        self.set_time_ms(snapshot.t_ms);
        Ok(())
    }
}
