//! A recorded moment: everything the simulator needs to start again
//! there — the world (the simulator's truth when the recording came from
//! it, else the robots' own estimates), the game state, and every robot
//! with its side, number, scripts, pose estimate, role and script state.
//! `robot fork` runs two arms from one; `studio scenario-from` writes one
//! into a scenario file that `robot scenario` runs.

use std::net::SocketAddr;
use std::path::{Path, PathBuf};

use protocol::tape::{CycleTape, ResumePoint, TapeGlobal};
use serde::{Deserialize, Serialize};

use crate::cycle::ControllerConfig;
use crate::game::{GameState, Team};
use crate::recording::read::TapeFile;
use crate::runner::{RunError, SimRunConfig, SimRunner};
use crate::sim::SimConfig;
use crate::sim::snapshot::{RefereeSnapshot, RobotSnapshot, WorldSnapshot};
use crate::tcm::TcmConfig;
use crate::tcm::udp::TeamSocket;

/// One robot at the moment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MomentRobot {
    /// Its name in the recording.
    pub name: String,
    pub side: Team,
    pub player: u8,
    /// The HFSM project it ran, by file name (`attacker.hfsm.json`);
    /// none: it ran `behavior` alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub project: Option<String>,
    /// The low-level behavior (run when no HFSM selects one).
    #[serde(default)]
    pub behavior: String,
    /// Where its control software goes on from.
    pub resume: ResumePoint,
}

/// A moment of a recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Moment {
    /// The recording it came from and when in it (s from its start).
    pub recording: String,
    pub at_s: f64,
    /// The world then (home frame, mm, rad).
    pub world: WorldSnapshot,
    /// The world is the simulator's truth (else the robots' estimates).
    pub truth: bool,
    pub robots: Vec<MomentRobot>,
    /// The robot the moment is about.
    pub subject: String,
}

/// Why a moment cannot be taken or started.
#[derive(Debug, thiserror::Error)]
pub enum MomentError {
    #[error("{0}")]
    Recording(String),
    #[error("{} ends at {end:.1} s: no moment at {at:.1} s", path.display())]
    After { path: PathBuf, at: f64, end: f64 },
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("{0}")]
    Start(String),
}

fn team(side: &str) -> Team {
    if side == "away" {
        Team::Away
    } else {
        Team::Home
    }
}

/// The game state of a `getCurrentState()` value (a penalised robot
/// plays on in the moment).
fn game_state(lua: i64) -> GameState {
    GameState::ALL
        .into_iter()
        .find(|s| s.lua_value() == lua)
        .unwrap_or(GameState::Playing)
}

/// The globals known at `upto` (inclusive) of a robot's tapes.
fn globals_at(tapes: &[(u64, CycleTape)], upto: usize) -> Vec<(String, TapeGlobal)> {
    tapes[..=upto]
        .iter()
        .rev()
        .find_map(|(_, t)| t.seed.globals.clone())
        .unwrap_or_default()
}

fn resume_point(tapes: &[(u64, CycleTape)], k: usize) -> ResumePoint {
    let tape = &tapes[k].1;
    let mut seed = tape.seed.clone();
    seed.globals = Some(globals_at(tapes, k));
    ResumePoint {
        estimate: tape.inputs.gs,
        role: tape.inputs.role,
        role_since_ms: tape.inputs.role_since_ms,
        seed,
    }
}

/// The moment `at_s` seconds into `file`, about robot `subject` (None:
/// the first).
pub fn moment_at(file: &TapeFile, at_s: f64, subject: Option<&str>) -> Result<Moment, MomentError> {
    let at_ms = file.start_ms + (at_s.max(0.0) * 1000.0).round() as u64;
    if at_ms > file.end_ms {
        return Err(MomentError::After {
            path: file.path.clone(),
            at: at_s,
            end: file.end_ms.saturating_sub(file.start_ms) as f64 / 1000.0,
        });
    }
    let subject = file.robot(subject).map_err(MomentError::Recording)?;
    let k = subject.tapes.partition_point(|(t, _)| *t < at_ms);
    let Some((log_ms, tape)) = subject.tapes.get(k) else {
        let end = subject.tapes.last().map_or(0.0, |(t, _)| {
            t.saturating_sub(file.start_ms) as f64 / 1000.0
        });
        return Err(MomentError::After {
            path: file.path.clone(),
            at: at_s,
            end,
        });
    };
    let mut robots = Vec::new();
    for r in file.robots.values() {
        // Each robot's cycle at the subject's (the same log time when the
        // simulator recorded; the nearest before it on a live link).
        let i = r.tapes.partition_point(|(t, _)| *t <= *log_ms);
        let Some(i) = i.checked_sub(1) else { continue };
        let t = &r.tapes[i].1;
        let info = file.info(&r.name);
        robots.push(MomentRobot {
            name: r.name.clone(),
            side: team(&t.job.side),
            player: t.job.player,
            project: info
                .and_then(|i| i.project.clone())
                .or_else(|| t.job.high_level.as_ref().map(|h| format!("{h}.hfsm.json"))),
            behavior: t.job.behavior.clone(),
            resume: resume_point(&r.tapes, i),
        });
    }
    let (world, truth) = match file.world_at(*log_ms) {
        Some(w) => (w.clone(), true),
        None => (estimated_world(tape, &robots), false),
    };
    Ok(Moment {
        recording: file.path.display().to_string(),
        at_s: log_ms.saturating_sub(file.start_ms) as f64 / 1000.0,
        world,
        truth,
        robots,
        subject: subject.name.clone(),
    })
}

/// A world from what the robots believed (no simulator truth): their
/// pose estimates, the subject's ball.
fn estimated_world(subject: &CycleTape, robots: &[MomentRobot]) -> WorldSnapshot {
    let flip = |side: Team, x: f64, y: f64| match side {
        Team::Home => (x, y),
        Team::Away => (-x, -y),
    };
    let side = team(&subject.job.side);
    let (bx, by) = flip(side, subject.inputs.ball[0], subject.inputs.ball[1]);
    let (vx, vy) = flip(side, subject.inputs.ball_vel[0], subject.inputs.ball_vel[1]);
    WorldSnapshot {
        t_ms: subject.t_ms,
        ball: [bx, by, vx, vy],
        robots: robots
            .iter()
            .map(|r| {
                let e = r.resume.estimate;
                let (x, y) = flip(r.side, e[0], e[1]);
                let theta = match r.side {
                    Team::Home => e[2].to_radians(),
                    Team::Away => e[2].to_radians() + std::f64::consts::PI,
                };
                RobotSnapshot {
                    id: 0,
                    team: r.side,
                    player: r.player,
                    pose: [x, y, theta],
                    velocity: [0.0; 3],
                    head_pan: 0.0,
                }
            })
            .collect(),
        referee: RefereeSnapshot {
            state: game_state(subject.inputs.game_state),
            in_state: 0.0,
            played: 0.0,
            home_score: 0,
            away_score: 0,
            kicking: Team::Home,
            first_half: true,
            over: false,
        },
    }
}

/// Where each robot's scripts come from.
#[derive(Debug, Clone, PartialEq)]
pub struct Scripts {
    pub behaviors: PathBuf,
    /// Where project files named in the moment are found.
    pub projects: PathBuf,
    /// The subject's project instead of the one named in the moment.
    pub project: Option<PathBuf>,
}

impl Scripts {
    /// The project `robot` runs: the one given for the subject, else the
    /// file the moment names, in `projects` — a file name only: a moment
    /// comes from a recording or a scenario file, and what it names must
    /// not reach outside the projects folder.
    fn project_of(
        &self,
        robot: &MomentRobot,
        subject: bool,
    ) -> Result<Option<PathBuf>, MomentError> {
        if subject && let Some(p) = &self.project {
            return Ok(Some(p.clone()));
        }
        let Some(name) = &robot.project else {
            return Ok(None);
        };
        let mut parts = Path::new(name).components();
        match (parts.next(), parts.next()) {
            (Some(std::path::Component::Normal(_)), None) => Ok(Some(self.projects.join(name))),
            _ => Err(MomentError::Start(format!(
                "robot {} runs the project {name:?}: a project is named by its file name alone, found in {} (no folders, no '..')",
                robot.name,
                self.projects.display()
            ))),
        }
    }
}

/// The simulator started at `moment`: the subject is the runner's robot,
/// the others are added; `subject_scripts` run the subject, `scripts`
/// everyone else. Every robot goes on from its resume point.
pub fn start(
    moment: &Moment,
    seed: u64,
    seconds: f64,
    subject_scripts: &Scripts,
    scripts: &Scripts,
) -> Result<(SimRunner, Vec<usize>), MomentError> {
    let subject = moment
        .robots
        .iter()
        .find(|r| r.name == moment.subject)
        .ok_or_else(|| MomentError::Start(format!("the moment has no robot {}", moment.subject)))?;
    let hfsm = subject_scripts.project_of(subject, true)?;
    let sim = SimConfig {
        referee: crate::sim::referee::RefereeConfig {
            start_state: moment.world.referee.state,
            ..crate::sim::referee::RefereeConfig::default()
        },
        ..SimConfig::default()
    };
    let mut runner = SimRunner::new(SimRunConfig {
        seconds,
        seed,
        behaviors_dir: subject_scripts.behaviors.clone(),
        watch: false,
        sim,
        controller: ControllerConfig {
            behavior: subject.behavior.clone(),
            team: subject.side,
            player: subject.player,
            ..ControllerConfig::default()
        },
        hfsm,
        ..SimRunConfig::default()
    })?;
    let mut indices = vec![0];
    for r in moment.robots.iter().filter(|r| r.name != moment.subject) {
        let pose = moment
            .world
            .robots
            .iter()
            .find(|w| w.team == r.side && w.player == r.player)
            .map_or(crate::geometry::Pose::in_world(0.0, 0.0, 0.0), |w| {
                crate::geometry::Pose::in_world(w.pose[0], w.pose[1], w.pose[2])
            });
        let index = runner.add_robot_from(
            ControllerConfig {
                behavior: r.behavior.clone(),
                team: r.side,
                player: r.player,
                ..ControllerConfig::default()
            },
            pose,
            scripts.project_of(r, false)?,
            &scripts.behaviors,
        )?;
        indices.push(index);
    }
    runner
        .world_mut()
        .restore(&moment.world)
        .map_err(|e| MomentError::Start(e.to_string()))?;
    connect_teams(&mut runner)?;
    let mut others = moment.robots.iter().filter(|r| r.name != moment.subject);
    runner
        .controller_mut()
        .resume_from(&subject.resume)
        .map_err(MomentError::Start)?;
    for &index in &indices[1..] {
        if let Some(r) = others.next() {
            runner
                .other_mut(index)
                .ok_or_else(|| MomentError::Start(format!("robot {index} went missing")))?
                .resume_from(&r.resume)
                .map_err(MomentError::Start)?;
        }
    }
    Ok((runner, indices))
}

/// Team communication over loopback among the robots of each side that
/// has more than one (as in a match).
fn connect_teams(runner: &mut SimRunner) -> Result<(), MomentError> {
    let loopback = SocketAddr::from(([127, 0, 0, 1], 0));
    for side in [Team::Home, Team::Away] {
        let members: Vec<(Option<usize>, u8)> = runner
            .robots()
            .into_iter()
            .filter(|(_, team, _)| *team == side)
            .map(|(index, _, player)| (index, player))
            .collect();
        if members.len() < 2 {
            continue;
        }
        let mut sockets = Vec::new();
        for _ in &members {
            let port = runner
                .team_port()
                .map_err(|e| MomentError::Start(format!("cannot open a team socket: {e}")))?;
            sockets.push(TeamSocket::on(port, Vec::new()));
        }
        let addrs: Vec<SocketAddr> = sockets
            .iter()
            .map(|s| s.local_addr().unwrap_or(loopback))
            .collect();
        let team_number = match side {
            Team::Home => 1,
            Team::Away => 2,
        };
        for (k, ((index, player), mut socket)) in members.into_iter().zip(sockets).enumerate() {
            let peers = addrs
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(_, a)| *a)
                .collect();
            socket.set_peers(peers);
            runner.enable_team(index, TcmConfig::new(team_number, player), socket);
        }
    }
    Ok(())
}

/// Read a recording for moments (every robot, the world, the scripts).
pub fn open(path: &Path) -> Result<TapeFile, MomentError> {
    TapeFile::open(path, |_| true).map_err(|e| MomentError::Recording(e.to_string()))
}

/// Read what a moment `at_s` seconds into a recording needs: the few
/// seconds before it (the persistent globals come with a tape at least
/// every 5 s) and a second after, with the metadata and the scripts.
pub fn open_at(path: &Path, at_s: f64) -> Result<TapeFile, MomentError> {
    TapeFile::open_window(path, at_s - 6.0, at_s + 1.0)
        .map_err(|e| MomentError::Recording(e.to_string()))
}

#[cfg(test)]
mod confinement_tests {
    use super::*;

    fn robot(project: &str) -> MomentRobot {
        MomentRobot {
            name: "home 2".into(),
            side: Team::Home,
            player: 2,
            project: Some(project.into()),
            behavior: String::new(),
            resume: ResumePoint {
                estimate: [0.0; 7],
                role: None,
                role_since_ms: 0,
                seed: protocol::tape::TapeSeed::default(),
            },
        }
    }

    #[test]
    fn a_moment_names_a_project_by_file_name_inside_the_projects_folder() {
        let scripts = Scripts {
            behaviors: "/b".into(),
            projects: "/team/projects".into(),
            project: None,
        };
        assert_eq!(
            scripts
                .project_of(&robot("attacker.hfsm.json"), false)
                .unwrap(),
            Some(PathBuf::from("/team/projects/attacker.hfsm.json"))
        );
        for outside in [
            "../../etc/passwd",
            "/etc/passwd",
            "sub/x.hfsm.json",
            "..",
            "",
        ] {
            let e = scripts.project_of(&robot(outside), false).unwrap_err();
            assert!(
                e.to_string().contains("by its file name alone"),
                "{outside}: {e}"
            );
        }
    }
}
