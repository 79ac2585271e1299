//! Game state as the referee (the simulator's own, or the `GameController`) sees it.

use serde::{Deserialize, Serialize};

/// The `RoboCup` game states; the discriminants are the `GameController`'s state
/// byte and the Lua constants (`INITIAL` = 0 … `STANDBY` = 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum GameState {
    #[default]
    Initial = 0,
    Ready = 1,
    Set = 2,
    Playing = 3,
    Finished = 4,
    Standby = 5,
}

/// The Lua constant `PENALIZED`, returned by `chaos.getCurrentState()` while
/// this robot is penalised.
pub const PENALIZED_LUA: i64 = 6;

impl GameState {
    pub const ALL: [GameState; 6] = [
        GameState::Initial,
        GameState::Ready,
        GameState::Set,
        GameState::Playing,
        GameState::Finished,
        GameState::Standby,
    ];

    pub const fn name(self) -> &'static str {
        match self {
            GameState::Initial => "INITIAL",
            GameState::Ready => "READY",
            GameState::Set => "SET",
            GameState::Playing => "PLAYING",
            GameState::Finished => "FINISHED",
            GameState::Standby => "STANDBY",
        }
    }

    pub const fn lua_value(self) -> i64 {
        self as i64
    }
}

/// The game state as one robot lives it: the referee's state, or
/// `PENALIZED` while this robot is penalised (traces and telemetry carry
/// the upper-case name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum RobotState {
    #[default]
    Initial,
    Ready,
    Set,
    Playing,
    Finished,
    Standby,
    Penalized,
}

impl RobotState {
    pub const fn name(self) -> &'static str {
        match self {
            RobotState::Initial => "INITIAL",
            RobotState::Ready => "READY",
            RobotState::Set => "SET",
            RobotState::Playing => "PLAYING",
            RobotState::Finished => "FINISHED",
            RobotState::Standby => "STANDBY",
            RobotState::Penalized => "PENALIZED",
        }
    }
}

impl std::fmt::Display for RobotState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which side a robot plays for. `Home` attacks NET1 (+x).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Team {
    Home,
    Away,
}

impl Team {
    /// The side's name on every wire and in every file: `home`, `away`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Team::Home => "home",
            Team::Away => "away",
        }
    }

    /// Where this team's field frame sits in the simulator's world.
    pub fn frame(self) -> crate::geometry::TeamFrame {
        match self {
            Team::Home => crate::geometry::TeamFrame::HOME,
            Team::Away => crate::geometry::TeamFrame::AWAY,
        }
    }

    pub fn other(self) -> Team {
        match self {
            Team::Home => Team::Away,
            Team::Away => Team::Home,
        }
    }
}

/// What the referee says this cycle, from this robot's point of view.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct RefereeInfo {
    pub state: GameState,
    pub penalized: bool,
    pub home_score: u32,
    pub away_score: u32,
    /// Seconds left in the half.
    pub secs_remaining: i32,
}

impl RefereeInfo {
    /// The value `chaos.getCurrentState()` returns.
    pub fn lua_state(&self) -> i64 {
        if self.penalized {
            PENALIZED_LUA
        } else {
            self.state.lua_value()
        }
    }

    /// The state this robot is in: `PENALIZED` overrides the game state.
    pub fn robot_state(&self) -> RobotState {
        if self.penalized {
            return RobotState::Penalized;
        }
        match self.state {
            GameState::Initial => RobotState::Initial,
            GameState::Ready => RobotState::Ready,
            GameState::Set => RobotState::Set,
            GameState::Playing => RobotState::Playing,
            GameState::Finished => RobotState::Finished,
            GameState::Standby => RobotState::Standby,
        }
    }

    /// The state name shown in traces: `PENALIZED` overrides the game state.
    pub fn state_name(&self) -> &'static str {
        self.robot_state().name()
    }

    /// May the robot walk? Not in INITIAL, SET, FINISHED, STANDBY or penalised.
    pub fn may_walk(&self) -> bool {
        !self.penalized && matches!(self.state, GameState::Ready | GameState::Playing)
    }
}
