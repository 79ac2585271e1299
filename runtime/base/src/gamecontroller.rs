//! The SPL `GameController` wire formats (the `RoboCup` SPL `GameController` protocol), byte for byte:
//! `RoboCupGameControlData` version 18 (118 bytes, header `RGme`) from the
//! `GameController`, and `RoboCupGameControlReturnData` version 4 (32
//! bytes, header `RGrt`) from the robot. Little-endian throughout.

use crate::game::GameState;

pub const GAMECONTROLLER_PORT: u16 = 3838;
pub const RETURN_PORT: u16 = 3939;

pub const DATA_HEADER: &[u8; 4] = b"RGme";
pub const DATA_VERSION: u8 = 18;
pub const DATA_SIZE: usize = 118;
pub const RETURN_HEADER: &[u8; 4] = b"RGrt";
pub const RETURN_VERSION: u8 = 4;
pub const RETURN_SIZE: usize = 32;

pub const MAX_PLAYERS: usize = 20;
const TEAM_OFFSETS: [usize; 2] = [18, 68];
const TEAM_SIZE: usize = 50;

/// `penalty` of a robot that is not penalised.
pub const PENALTY_NONE: u8 = 0;

/// Why a datagram is not a packet we take (each is ignored and counted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum GcError {
    #[error("{0} bytes, not {DATA_SIZE}")]
    Size(usize),
    #[error("header is not RGme")]
    Header,
    #[error("version {0}, not {DATA_VERSION}")]
    Version(u8),
    #[error("unknown game state {0}")]
    State(u8),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RobotInfo {
    /// Penalty code, [`PENALTY_NONE`] when playing.
    pub penalty: u8,
    pub secs_till_unpenalised: u8,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TeamInfo {
    pub team_number: u8,
    pub field_player_colour: u8,
    pub goalkeeper_colour: u8,
    /// Player number of the goalkeeper (1-based).
    pub goalkeeper: u8,
    pub score: u8,
    pub penalty_shot: u8,
    /// Bits: which penalty shots scored.
    pub single_shots: u16,
    /// Team messages the team may still send.
    pub message_budget: u16,
    pub players: [RobotInfo; MAX_PLAYERS],
}

/// `RoboCupGameControlData`, version 18.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GameControlData {
    pub packet_number: u8,
    pub players_per_team: u8,
    pub competition_phase: u8,
    pub competition_type: u8,
    pub game_phase: u8,
    pub state: GameState,
    pub set_play: u8,
    pub first_half: u8,
    /// Team number of the team that kicks off (or has the set play).
    pub kicking_team: u8,
    pub secs_remaining: i16,
    pub secondary_time: i16,
    pub teams: [TeamInfo; 2],
}

impl Default for GameControlData {
    fn default() -> Self {
        Self {
            packet_number: 0,
            players_per_team: 5,
            competition_phase: 0,
            competition_type: 0,
            game_phase: 0,
            state: GameState::Initial,
            set_play: 0,
            first_half: 1,
            kicking_team: 0,
            secs_remaining: 600,
            secondary_time: 0,
            teams: [TeamInfo::default(); 2],
        }
    }
}

fn state_of(b: u8) -> Result<GameState, GcError> {
    GameState::ALL
        .into_iter()
        .find(|s| s.lua_value() == i64::from(b))
        .ok_or(GcError::State(b))
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}

fn i16_at(b: &[u8], at: usize) -> i16 {
    i16::from_le_bytes([b[at], b[at + 1]])
}

impl TeamInfo {
    fn decode(b: &[u8]) -> TeamInfo {
        let mut players = [RobotInfo::default(); MAX_PLAYERS];
        for (i, p) in players.iter_mut().enumerate() {
            *p = RobotInfo {
                penalty: b[10 + 2 * i],
                secs_till_unpenalised: b[11 + 2 * i],
            };
        }
        TeamInfo {
            team_number: b[0],
            field_player_colour: b[1],
            goalkeeper_colour: b[2],
            goalkeeper: b[3],
            score: b[4],
            penalty_shot: b[5],
            single_shots: u16_at(b, 6),
            message_budget: u16_at(b, 8),
            players,
        }
    }

    fn encode(&self, b: &mut [u8]) {
        b[0] = self.team_number;
        b[1] = self.field_player_colour;
        b[2] = self.goalkeeper_colour;
        b[3] = self.goalkeeper;
        b[4] = self.score;
        b[5] = self.penalty_shot;
        b[6..8].copy_from_slice(&self.single_shots.to_le_bytes());
        b[8..10].copy_from_slice(&self.message_budget.to_le_bytes());
        for (i, p) in self.players.iter().enumerate() {
            b[10 + 2 * i] = p.penalty;
            b[11 + 2 * i] = p.secs_till_unpenalised;
        }
    }

    /// A player by its 1-based number.
    pub fn player(&self, number: u8) -> Option<&RobotInfo> {
        usize::from(number)
            .checked_sub(1)
            .and_then(|i| self.players.get(i))
    }
}

impl GameControlData {
    /// Decode a datagram; anything but a 118-byte `RGme` v18 packet with a
    /// known state is an error.
    pub fn decode(b: &[u8]) -> Result<GameControlData, GcError> {
        if b.len() != DATA_SIZE {
            return Err(GcError::Size(b.len()));
        }
        if &b[0..4] != DATA_HEADER {
            return Err(GcError::Header);
        }
        if b[4] != DATA_VERSION {
            return Err(GcError::Version(b[4]));
        }
        let team = |i: usize| TeamInfo::decode(&b[TEAM_OFFSETS[i]..TEAM_OFFSETS[i] + TEAM_SIZE]);
        Ok(GameControlData {
            packet_number: b[5],
            players_per_team: b[6],
            competition_phase: b[7],
            competition_type: b[8],
            game_phase: b[9],
            state: state_of(b[10])?,
            set_play: b[11],
            first_half: b[12],
            kicking_team: b[13],
            secs_remaining: i16_at(b, 14),
            secondary_time: i16_at(b, 16),
            teams: [team(0), team(1)],
        })
    }

    pub fn encode(&self) -> [u8; DATA_SIZE] {
        let mut b = [0u8; DATA_SIZE];
        b[0..4].copy_from_slice(DATA_HEADER);
        b[4] = DATA_VERSION;
        b[5] = self.packet_number;
        b[6] = self.players_per_team;
        b[7] = self.competition_phase;
        b[8] = self.competition_type;
        b[9] = self.game_phase;
        b[10] = self.state.lua_value() as u8;
        b[11] = self.set_play;
        b[12] = self.first_half;
        b[13] = self.kicking_team;
        b[14..16].copy_from_slice(&self.secs_remaining.to_le_bytes());
        b[16..18].copy_from_slice(&self.secondary_time.to_le_bytes());
        for (i, t) in self.teams.iter().enumerate() {
            t.encode(&mut b[TEAM_OFFSETS[i]..TEAM_OFFSETS[i] + TEAM_SIZE]);
        }
        b
    }

    /// Our team's block and the other's, if the packet lists our team.
    pub fn teams_for(&self, team_number: u8) -> Option<(&TeamInfo, &TeamInfo)> {
        match self
            .teams
            .iter()
            .position(|t| t.team_number == team_number)?
        {
            0 => Some((&self.teams[0], &self.teams[1])),
            _ => Some((&self.teams[1], &self.teams[0])),
        }
    }
}

/// `RoboCupGameControlReturnData`, version 4: the robot's status.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReturnData {
    pub player_num: u8,
    pub team_num: u8,
    /// 1 when the robot has fallen.
    pub fallen: u8,
    /// x, y in mm, theta in radians (the field frame of the robot's team).
    pub pose: [f32; 3],
    /// Seconds since the ball was last seen (-1 when never).
    pub ball_age: f32,
    /// Ball relative to the robot, mm.
    pub ball: [f32; 2],
}

impl ReturnData {
    pub fn encode(&self) -> [u8; RETURN_SIZE] {
        let mut b = [0u8; RETURN_SIZE];
        b[0..4].copy_from_slice(RETURN_HEADER);
        b[4] = RETURN_VERSION;
        b[5] = self.player_num;
        b[6] = self.team_num;
        b[7] = self.fallen;
        let floats = [
            self.pose[0],
            self.pose[1],
            self.pose[2],
            self.ball_age,
            self.ball[0],
            self.ball[1],
        ];
        for (i, f) in floats.iter().enumerate() {
            b[8 + 4 * i..12 + 4 * i].copy_from_slice(&f.to_le_bytes());
        }
        b
    }

    /// Decode a status packet (the built-in referee reads them).
    pub fn decode(b: &[u8]) -> Option<ReturnData> {
        if b.len() != RETURN_SIZE || &b[0..4] != RETURN_HEADER || b[4] != RETURN_VERSION {
            return None;
        }
        let f = |i: usize| {
            f32::from_le_bytes([b[8 + 4 * i], b[9 + 4 * i], b[10 + 4 * i], b[11 + 4 * i]])
        };
        Some(ReturnData {
            player_num: b[5],
            team_num: b[6],
            fallen: b[7],
            pose: [f(0), f(1), f(2)],
            ball_age: f(3),
            ball: [f(4), f(5)],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A packet written byte by byte from the SPL `GameController` layout (and the
    /// `RoboCupGameControlData.h` struct order), independent of `encode`.
    fn hand_built() -> Vec<u8> {
        let mut b = Vec::new();
        b.extend_from_slice(b"RGme"); // 0..4 header
        b.push(18); // 4 version
        b.push(77); // 5 packetNumber
        b.push(5); // 6 playersPerTeam
        b.push(1); // 7 competitionPhase
        b.push(0); // 8 competitionType
        b.push(0); // 9 gamePhase
        b.push(3); // 10 state = PLAYING
        b.push(0); // 11 setPlay
        b.push(1); // 12 firstHalf
        b.push(12); // 13 kickingTeam
        b.extend_from_slice(&417i16.to_le_bytes()); // 14..16 secsRemaining
        b.extend_from_slice(&(-3i16).to_le_bytes()); // 16..18 secondaryTime
        for (number, score, budget, penalised) in [(12u8, 2u8, 1200u16, 3usize), (7, 1, 980, 99)] {
            assert_eq!(b.len() % 50, 18, "team block at 18 or 68");
            b.push(number); // teamNumber
            b.push(1); // fieldPlayerColour
            b.push(2); // goalkeeperColour
            b.push(1); // goalkeeper
            b.push(score); // score
            b.push(0); // penaltyShot
            b.extend_from_slice(&0b101u16.to_le_bytes()); // singleShots
            b.extend_from_slice(&budget.to_le_bytes()); // messageBudget
            for p in 1..=20usize {
                if p == penalised {
                    b.push(5); // penalty (5 = PENALTY_SPL_PLAYER_PUSHING)
                    b.push(28); // secsTillUnpenalised
                } else {
                    b.push(0);
                    b.push(0);
                }
            }
        }
        assert_eq!(b.len(), 118);
        b
    }

    #[test]
    fn a_hand_built_v18_packet_decodes_to_its_fields() {
        let d = GameControlData::decode(&hand_built()).unwrap();
        assert_eq!(d.packet_number, 77);
        assert_eq!(d.players_per_team, 5);
        assert_eq!(d.competition_phase, 1);
        assert_eq!(d.state, GameState::Playing);
        assert_eq!(d.first_half, 1);
        assert_eq!(d.kicking_team, 12);
        assert_eq!(d.secs_remaining, 417);
        assert_eq!(d.secondary_time, -3);
        let (ours, theirs) = d.teams_for(12).unwrap();
        assert_eq!(
            (ours.team_number, ours.score, ours.message_budget),
            (12, 2, 1200)
        );
        assert_eq!(
            (theirs.team_number, theirs.score, theirs.message_budget),
            (7, 1, 980)
        );
        assert_eq!(ours.single_shots, 0b101);
        assert_eq!(ours.player(3).unwrap().penalty, 5);
        assert_eq!(ours.player(3).unwrap().secs_till_unpenalised, 28);
        assert_eq!(ours.player(2).unwrap().penalty, PENALTY_NONE);
        assert_eq!(ours.player(0), None);
        assert!(d.teams_for(99).is_none());
        let (seven, _) = d.teams_for(7).unwrap();
        assert_eq!(seven.team_number, 7);
        // And encoding gives the same bytes back.
        assert_eq!(d.encode().to_vec(), hand_built());
    }

    #[test]
    fn wrong_size_header_version_or_state_are_refused() {
        let good = hand_built();
        assert_eq!(
            GameControlData::decode(&good[..117]),
            Err(GcError::Size(117))
        );
        let mut long = good.clone();
        long.push(0);
        assert_eq!(GameControlData::decode(&long), Err(GcError::Size(119)));
        assert_eq!(GameControlData::decode(&[]), Err(GcError::Size(0)));
        for i in 0..4 {
            let mut bad = good.clone();
            bad[i] ^= 0x20;
            assert_eq!(
                GameControlData::decode(&bad),
                Err(GcError::Header),
                "byte {i}"
            );
        }
        for v in [0u8, 15, 17, 19, 255] {
            let mut bad = good.clone();
            bad[4] = v;
            assert_eq!(GameControlData::decode(&bad), Err(GcError::Version(v)));
        }
        let mut bad = good.clone();
        bad[10] = 6;
        assert_eq!(GameControlData::decode(&bad), Err(GcError::State(6)));
        // A return packet is not a data packet.
        assert!(GameControlData::decode(&ReturnData::default().encode()).is_err());
    }

    #[test]
    fn every_state_byte_maps_to_its_state() {
        for (byte, state) in [
            (0u8, GameState::Initial),
            (1, GameState::Ready),
            (2, GameState::Set),
            (3, GameState::Playing),
            (4, GameState::Finished),
            (5, GameState::Standby),
        ] {
            let mut b = hand_built();
            b[10] = byte;
            assert_eq!(GameControlData::decode(&b).unwrap().state, state);
        }
    }

    #[test]
    fn the_return_packet_has_the_v4_layout() {
        let r = ReturnData {
            player_num: 3,
            team_num: 12,
            fallen: 1,
            pose: [-1500.0, 250.5, 1.5],
            ball_age: 0.25,
            ball: [800.0, -120.0],
        };
        let b = r.encode();
        assert_eq!(&b[0..4], b"RGrt");
        assert_eq!(b[4], 4);
        assert_eq!((b[5], b[6], b[7]), (3, 12, 1));
        let f = |at: usize| f32::from_le_bytes(b[at..at + 4].try_into().unwrap());
        assert_eq!(
            [f(8), f(12), f(16), f(20), f(24), f(28)],
            [-1500.0, 250.5, 1.5, 0.25, 800.0, -120.0]
        );
        assert_eq!(ReturnData::decode(&b), Some(r));
        assert_eq!(ReturnData::decode(&b[..31]), None);
        let mut v3 = b;
        v3[4] = 3;
        assert_eq!(ReturnData::decode(&v3), None);
    }
}
