//! The simulations the studio runs itself: embedded simulated robots (the
//! attacker started by default, more from the Simulation menu) and
//! two-team matches, each serving the studio link on loopback. This
//! module starts, pauses and restarts them; the fleet connects to them
//! like to any robot.

use std::fmt;
use std::net::SocketAddr;
use std::path::PathBuf;

use protocol::TeamKey;
use runtime::embedded::{EmbeddedConfig, EmbeddedError, EmbeddedMatch, EmbeddedRobot};
use runtime::matchplay::MatchConfig;

/// The label of the first simulated robot.
pub const EMBEDDED_LABEL: &str = "simulated robot";

/// The kinds of simulated robot the Simulation menu starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimKind {
    /// `projects/attacker.hfsm.json` against a ball (the default robot).
    Attacker,
    /// `projects/goalie.hfsm.json`.
    Goalkeeper,
}

impl SimKind {
    pub const ALL: [SimKind; 2] = [SimKind::Attacker, SimKind::Goalkeeper];

    pub fn project(self) -> &'static str {
        match self {
            SimKind::Attacker => "attacker.hfsm.json",
            SimKind::Goalkeeper => "goalie.hfsm.json",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            SimKind::Attacker => "attacker",
            SimKind::Goalkeeper => "goalkeeper",
        }
    }
}

/// An embedded simulated robot and what it takes to start it again.
pub struct Simulated {
    pub label: String,
    pub kind: SimKind,
    pub robot: EmbeddedRobot,
    config: EmbeddedConfig,
}

/// A simulated two-team match and the labels of its robots.
pub struct SimulatedMatch {
    /// 1, 2, … in the order started.
    pub number: usize,
    pub labels: Vec<String>,
    pub game: EmbeddedMatch,
    config: MatchConfig,
    tag: String,
}

impl SimulatedMatch {
    /// (label, address) of every robot of the match.
    pub fn robots(&self) -> impl Iterator<Item = (String, SocketAddr)> + '_ {
        self.labels
            .iter()
            .cloned()
            .zip(self.game.robots.iter().map(|(_, a)| *a))
    }
}

#[derive(Debug, thiserror::Error)]
#[error("the {what} did not start: {source}")]
pub struct SimulationError {
    pub what: String,
    pub source: EmbeddedError,
}

/// A robot to connect to, as a simulation started it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Endpoint {
    pub label: String,
    pub addr: SocketAddr,
    pub key: Option<TeamKey>,
}

/// A simulation started (or restarted), with the robots to connect to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Started {
    Robot {
        endpoint: Endpoint,
        project: &'static str,
    },
    Match {
        number: usize,
        robots: Vec<Endpoint>,
    },
}

impl Started {
    pub fn endpoints(&self) -> Vec<Endpoint> {
        match self {
            Started::Robot { endpoint, .. } => vec![endpoint.clone()],
            Started::Match { robots, .. } => robots.clone(),
        }
    }
}

impl fmt::Display for Started {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Started::Robot { endpoint, project } => write!(
                f,
                "{} running {project} on {}",
                endpoint.label, endpoint.addr
            ),
            Started::Match { number, robots } => write!(
                f,
                "match {number} running: {} robots ({})",
                robots.len(),
                robots
                    .iter()
                    .map(|r| r.label.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
}

/// The two arms of a fork, each a simulated robot with its world.
pub struct SimulatedFork {
    /// (label, robot): the recorded scripts first, the edits second.
    pub arms: Vec<(String, EmbeddedRobot)>,
}

/// The studio's simulations.
pub struct Simulations {
    pub robots: Vec<Simulated>,
    pub matches: Vec<SimulatedMatch>,
    pub forks: Vec<SimulatedFork>,
    workspace: PathBuf,
    next_id: u32,
}

impl Simulations {
    /// Simulations of the projects and behaviors in `workspace`.
    pub fn new(workspace: PathBuf) -> Self {
        Simulations {
            robots: Vec::new(),
            matches: Vec::new(),
            forks: Vec::new(),
            workspace,
            next_id: 1,
        }
    }

    /// Start a simulated robot on loopback with a generated team key.
    pub fn start_robot(&mut self, kind: SimKind) -> Result<Started, SimulationError> {
        let id = self.next_id;
        self.next_id += 1;
        let label = if id == 1 {
            EMBEDDED_LABEL.to_owned()
        } else {
            format!("simulated {} {id}", kind.name())
        };
        let config = EmbeddedConfig {
            key: Some(TeamKey::generate()),
            hfsm: Some(self.workspace.join("projects").join(kind.project())),
            id,
            seed: u64::from(id),
            ..EmbeddedConfig::loopback(
                &format!("studio-robot-{id}"),
                &self.workspace.join("behaviors"),
            )
        };
        self.launch(label, kind, config)
    }

    /// Start the embedded robot of `config` and keep it.
    fn launch(
        &mut self,
        label: String,
        kind: SimKind,
        config: EmbeddedConfig,
    ) -> Result<Started, SimulationError> {
        let robot = EmbeddedRobot::start(config.clone()).map_err(|source| SimulationError {
            what: label.clone(),
            source,
        })?;
        let started = Started::Robot {
            endpoint: Endpoint {
                label: label.clone(),
                addr: robot.addr,
                key: config.key.clone(),
            },
            project: kind.project(),
        };
        self.robots.push(Simulated {
            label,
            kind,
            robot,
            config,
        });
        Ok(started)
    }

    /// Start a simulated match of two teams of `players` (goalkeepers run
    /// `projects/goalie`, the others `projects/fieldplayer`).
    pub fn start_match(&mut self, players: u8) -> Result<Started, SimulationError> {
        let number = self.matches.len() + 1;
        let projects = self.workspace.join("projects");
        let field = projects.join("fieldplayer.hfsm.json");
        let mut config = MatchConfig::new(
            field.clone(),
            field,
            projects.join("goalie.hfsm.json"),
            self.workspace.join("behaviors"),
        );
        config.players = players;
        config.seed = number as u64;
        let tag = format!("studio-match-{number}");
        let game =
            EmbeddedMatch::start(config.clone(), &tag).map_err(|source| SimulationError {
                what: "match".into(),
                source,
            })?;
        Ok(self.add_match(number, game, config, tag))
    }

    fn add_match(
        &mut self,
        number: usize,
        game: EmbeddedMatch,
        config: MatchConfig,
        tag: String,
    ) -> Started {
        let m = SimulatedMatch {
            number,
            labels: game
                .robots
                .iter()
                .map(|(name, _)| format!("match {number} {name}"))
                .collect(),
            game,
            config,
            tag,
        };
        let robots = m
            .robots()
            .map(|(label, addr)| Endpoint {
                label,
                addr,
                key: None,
            })
            .collect();
        self.matches.push(m);
        Started::Match { number, robots }
    }

    /// Start the two arms of a fork as simulated robots on loopback:
    /// (base label, edits label) and their endpoints.
    pub fn start_fork(
        &mut self,
        arms: crate::whatif::ForkArms,
    ) -> Result<Started, SimulationError> {
        let number = self.forks.len() + 1;
        let crate::whatif::ForkArms {
            base,
            edits,
            base_dir,
            edits_dir,
            at_s,
            robot,
        } = arms;
        let mut started = Vec::new();
        for (what, mut runner, dir) in
            [("recorded", base, base_dir), ("my edits", edits, edits_dir)]
        {
            let label = format!("fork {number} {what} (robot {robot} at {at_s:.1} s)");
            let key = TeamKey::generate();
            let fail = |source| SimulationError {
                what: label.clone(),
                source,
            };
            runner
                .serve(SocketAddr::from(([127, 0, 0, 1], 0)), Some(key.clone()))
                .map_err(|e| fail(EmbeddedError::Failed(e.to_string())))?;
            let embedded = EmbeddedRobot::from_runner(*runner, dir).map_err(fail)?;
            started.push((
                Endpoint {
                    label: label.clone(),
                    addr: embedded.addr,
                    key: Some(key),
                },
                embedded,
            ));
        }
        let robots = started.iter().map(|(e, _)| e.clone()).collect();
        self.forks.push(SimulatedFork {
            arms: started.into_iter().map(|(e, r)| (e.label, r)).collect(),
        });
        Ok(Started::Match { number, robots })
    }

    /// Stop the simulated robot with this label; whether there was one.
    pub fn stop_robot(&mut self, label: &str) -> bool {
        let before = self.robots.len();
        self.robots.retain(|s| s.label != label);
        let arms_before: usize = self.forks.iter().map(|f| f.arms.len()).sum();
        for f in &mut self.forks {
            f.arms.retain(|(l, _)| l != label);
        }
        self.forks.retain(|f| !f.arms.is_empty());
        let arms_after: usize = self.forks.iter().map(|f| f.arms.len()).sum();
        self.robots.len() != before || arms_after != arms_before
    }

    /// Every label a simulation gave its robots.
    pub fn labels(&self) -> Vec<String> {
        self.robots
            .iter()
            .map(|s| s.label.clone())
            .chain(self.matches.iter().flat_map(|m| m.labels.iter().cloned()))
            .chain(
                self.forks
                    .iter()
                    .flat_map(|f| f.arms.iter().map(|(l, _)| l.clone())),
            )
            .collect()
    }

    /// Start every simulation again from its initial world (same labels,
    /// new ports): one outcome each.
    pub fn restart(&mut self) -> Vec<Result<Started, SimulationError>> {
        let mut out = Vec::new();
        // A fork starts at a recorded moment, not at an initial world: it
        // stops (fork again from the replay).
        self.forks.clear();
        for s in std::mem::take(&mut self.robots) {
            let Simulated {
                label,
                kind,
                robot,
                config,
            } = s;
            // The old robot stops (and frees its port) before the new one starts.
            drop(robot);
            out.push(self.launch(label, kind, config));
        }
        for m in std::mem::take(&mut self.matches) {
            let SimulatedMatch {
                number,
                game,
                config,
                tag,
                ..
            } = m;
            drop(game);
            match EmbeddedMatch::start(config.clone(), &tag) {
                Ok(game) => out.push(Ok(self.add_match(number, game, config, tag))),
                Err(source) => out.push(Err(SimulationError {
                    what: format!("match {number}"),
                    source,
                })),
            }
        }
        out
    }

    /// Pause or resume every simulated robot and match.
    pub fn pause(&self, paused: bool) {
        for s in &self.robots {
            s.robot.set_paused(paused);
        }
        for m in &self.matches {
            m.game.set_paused(paused);
        }
        for (_, r) in self.forks.iter().flat_map(|f| &f.arms) {
            r.set_paused(paused);
        }
    }

    pub fn paused(&self) -> bool {
        self.robots
            .first()
            .map(|s| s.robot.is_paused())
            .or_else(|| self.matches.first().map(|m| m.game.is_paused()))
            .unwrap_or(false)
    }

    /// Simulated robots, matches and forks running.
    pub fn count(&self) -> usize {
        self.robots.len() + self.matches.len() + self.forks.len()
    }
}
