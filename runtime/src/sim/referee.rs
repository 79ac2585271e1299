//! The simulator's own referee: game state, goals, kick-off after a goal.

use serde::{Deserialize, Serialize};

use crate::game::{GameState, RefereeInfo, Team};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RefereeConfig {
    /// State at the start of a run (`robot sim` starts in PLAYING).
    pub start_state: GameState,
    /// After a goal: seconds in READY, then in SET, then PLAYING again.
    pub ready_secs: f64,
    pub set_secs: f64,
    /// Length of a half, seconds; FINISHED when it runs out.
    pub half_secs: f64,
}

impl Default for RefereeConfig {
    fn default() -> Self {
        Self {
            start_state: GameState::Playing,
            ready_secs: 3.0,
            set_secs: 2.0,
            half_secs: 600.0,
        }
    }
}

/// What the referee wants the world to do after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefereeAction {
    None,
    /// Put the ball on the centre spot, at rest.
    PlaceBallForKickOff,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Referee {
    pub config: RefereeConfig,
    pub state: GameState,
    /// Seconds spent in the current state.
    pub in_state: f64,
    /// Seconds played in the half.
    pub played: f64,
    pub home_score: u32,
    pub away_score: u32,
}

impl Referee {
    pub fn new(config: RefereeConfig) -> Self {
        Self {
            config,
            state: config.start_state,
            in_state: 0.0,
            played: 0.0,
            home_score: 0,
            away_score: 0,
        }
    }

    pub fn info(&self) -> RefereeInfo {
        RefereeInfo {
            state: self.state,
            penalized: false,
            home_score: self.home_score,
            away_score: self.away_score,
            secs_remaining: (self.config.half_secs - self.played).ceil() as i32,
        }
    }

    /// Record a goal scored by `team` (only counts while PLAYING).
    pub fn goal(&mut self, team: Team) -> bool {
        if self.state != GameState::Playing {
            return false;
        }
        match team {
            Team::Home => self.home_score += 1,
            Team::Away => self.away_score += 1,
        }
        self.enter(GameState::Ready);
        true
    }

    fn enter(&mut self, state: GameState) {
        self.state = state;
        self.in_state = 0.0;
    }

    pub fn step(&mut self, dt: f64) -> RefereeAction {
        self.in_state += dt;
        match self.state {
            GameState::Playing => {
                self.played += dt;
                if self.played >= self.config.half_secs {
                    self.enter(GameState::Finished);
                }
                RefereeAction::None
            }
            GameState::Ready if self.in_state >= self.config.ready_secs => {
                self.enter(GameState::Set);
                RefereeAction::PlaceBallForKickOff
            }
            GameState::Set if self.in_state >= self.config.set_secs => {
                self.enter(GameState::Playing);
                RefereeAction::None
            }
            _ => RefereeAction::None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_leads_through_ready_and_set_back_to_playing() {
        let mut r = Referee::new(RefereeConfig::default());
        assert!(r.goal(Team::Home));
        assert_eq!((r.home_score, r.state), (1, GameState::Ready));
        assert!(!r.goal(Team::Away), "no goals outside PLAYING");
        let mut placed = 0;
        for _ in 0..600 {
            if r.step(0.01) == RefereeAction::PlaceBallForKickOff {
                placed += 1;
            }
        }
        assert_eq!(placed, 1);
        assert_eq!(r.state, GameState::Playing);
    }

    #[test]
    fn half_ends() {
        let mut r = Referee::new(RefereeConfig {
            half_secs: 1.0,
            ..RefereeConfig::default()
        });
        for _ in 0..101 {
            r.step(0.01);
        }
        assert_eq!(r.state, GameState::Finished);
    }
}
