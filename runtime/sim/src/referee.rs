//! The simulator's own referee: game state, goals, kick-offs, halves.
//!
//! A match (`halves: 2`) starts in READY, then SET with the robots placed
//! for the kick-off of the home side, then PLAYING. A goal leads through
//! READY and SET (robots and ball placed) to a kick-off by the side that
//! conceded. When the first half's time is up the game is FINISHED for
//! the half-time break, then the second half starts like the first with
//! the away side kicking off. Time runs only while PLAYING.

use serde::{Deserialize, Serialize};

use tc_base::game::{GameState, RefereeInfo, Team};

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
    /// A ball out of the field this long is put back, seconds.
    pub ball_out_secs: f64,
    /// Halves to play (1: FINISHED after the first; 2: a half-time break
    /// of `half_time_secs`, then the second half).
    pub halves: u8,
    pub half_time_secs: f64,
}

impl Default for RefereeConfig {
    fn default() -> Self {
        Self {
            start_state: GameState::Playing,
            ready_secs: 3.0,
            set_secs: 2.0,
            half_secs: 600.0,
            ball_out_secs: 1.0,
            halves: 1,
            half_time_secs: 5.0,
        }
    }
}

/// What the referee wants the world to do after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefereeAction {
    None,
    /// Kick-off: put the ball on the centre spot, at rest (and, in a
    /// match, the robots on their kick-off positions).
    KickOff,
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
    /// The side that kicks off next (or kicked off last).
    pub kicking: Team,
    pub first_half: bool,
    /// Whole game over (the last half's time ran out).
    pub over: bool,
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
            kicking: Team::Home,
            first_half: true,
            over: false,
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
        self.kicking = team.other();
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
                    self.over = !self.first_half || self.config.halves < 2;
                    self.enter(GameState::Finished);
                }
                RefereeAction::None
            }
            GameState::Finished if !self.over && self.in_state >= self.config.half_time_secs => {
                self.first_half = false;
                self.played = 0.0;
                self.kicking = Team::Away;
                self.enter(GameState::Ready);
                RefereeAction::None
            }
            GameState::Ready if self.in_state >= self.config.ready_secs => {
                self.enter(GameState::Set);
                RefereeAction::KickOff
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
            if r.step(0.01) == RefereeAction::KickOff {
                placed += 1;
            }
        }
        assert_eq!(placed, 1);
        assert_eq!(r.state, GameState::Playing);
        assert_eq!(r.kicking, Team::Away, "the side that conceded kicks off");
    }

    #[test]
    fn two_halves_with_a_break_and_the_kick_off_changing_sides() {
        let mut r = Referee::new(RefereeConfig {
            start_state: GameState::Ready,
            half_secs: 10.0,
            halves: 2,
            ..RefereeConfig::default()
        });
        let mut kick_offs = Vec::new();
        let mut states = vec![r.state];
        let mut t: f64 = 0.0;
        while !r.over && t < 100.0 {
            if r.step(0.01) == RefereeAction::KickOff {
                kick_offs.push(r.kicking);
            }
            if states.last() != Some(&r.state) {
                states.push(r.state);
            }
            t += 0.01;
        }
        let half = [
            GameState::Ready,
            GameState::Set,
            GameState::Playing,
            GameState::Finished,
        ];
        assert_eq!(states, [half, half].concat());
        assert_eq!(kick_offs, [Team::Home, Team::Away]);
        // 2 x (3 s READY + 2 s SET + 10 s playing) + 5 s break.
        // (each state may last one 10 ms step longer: float time.)
        assert!((t - 35.0).abs() < 0.1, "{t}");
        assert!(!r.first_half);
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
        assert!(r.over, "one half only");
    }
}
