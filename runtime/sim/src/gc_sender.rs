//! The built-in referee's `GameController`: it turns the simulator's
//! referee into real `RGme` v18 packets sent over UDP (or, in a match
//! nobody attaches to, a network inside the process), so simulated
//! matches take the same code path as a real game (the `RoboCup` SPL
//! `GameController` protocol).

use std::net::SocketAddr;

use crate::referee::Referee;
use tc_base::datagram::Port;
use tc_base::game::Team;
use tc_base::gamecontroller::{GameControlData, MAX_PLAYERS, RobotInfo, TeamInfo};

/// The SPL identity of the two sides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sides {
    pub home_team: u8,
    pub away_team: u8,
    pub players_per_team: u8,
}

/// A penalised player: side, player number (1-based), seconds left and
/// the SPL penalty code.
pub type Penalty = (Team, u8, u8, u8);

/// Team messages per team and game in the SPL.
pub const SPL_MESSAGE_BUDGET: u16 = 1200;

/// SPL `PENALTY_SPL_ILLEGAL_POSITION` (`RoboCupGameControlData.h` v18;
/// it took over the older `ILLEGAL_DEFENDER`): a field player in its own
/// goal area.
pub const PENALTY_ILLEGAL_POSITION: u8 = 5;
/// SPL `PENALTY_SPL_LEAVING_THE_FIELD`.
pub const PENALTY_LEAVING_THE_FIELD: u8 = 6;

pub struct GcSender {
    socket: Port,
    targets: Vec<SocketAddr>,
    sides: Sides,
    packet_number: u8,
    pub sent: u64,
    /// Team messages each side may still send (home, away).
    pub budgets: [u16; 2],
}

impl GcSender {
    /// Send to every address in `targets` (the robots' `GameController`
    /// ports; a broadcast address works too).
    pub fn new(targets: Vec<SocketAddr>, sides: Sides) -> std::io::Result<GcSender> {
        let socket = Port::udp(SocketAddr::from(([0, 0, 0, 0], 0)))?;
        Ok(GcSender::on(socket, targets, sides))
    }

    /// Send through `port` (a UDP socket, or a port on a network inside
    /// the process).
    pub fn on(port: Port, targets: Vec<SocketAddr>, sides: Sides) -> GcSender {
        GcSender {
            socket: port,
            targets,
            sides,
            packet_number: 0,
            sent: 0,
            budgets: [SPL_MESSAGE_BUDGET; 2],
        }
    }

    /// The packet for the referee's state now. Team 0 is home.
    pub fn packet(&self, referee: &Referee, penalties: &[Penalty]) -> GameControlData {
        let kicking = referee.kicking;
        let team = |side: Team| {
            let (number, score) = match side {
                Team::Home => (self.sides.home_team, referee.home_score),
                Team::Away => (self.sides.away_team, referee.away_score),
            };
            let mut players = [RobotInfo::default(); MAX_PLAYERS];
            for &(s, player, secs, code) in penalties {
                if let Some(p) = usize::from(player)
                    .checked_sub(1)
                    .and_then(|i| players.get_mut(i))
                    .filter(|_| s == side)
                {
                    *p = RobotInfo {
                        penalty: code,
                        secs_till_unpenalised: secs,
                    };
                }
            }
            TeamInfo {
                team_number: number,
                // SPL colours: blue and red for the field players, yellow
                // and black for the goalkeepers.
                field_player_colour: u8::from(side != Team::Home),
                goalkeeper_colour: 2 + u8::from(side != Team::Home),
                goalkeeper: 1,
                score: u8::try_from(score).unwrap_or(u8::MAX),
                message_budget: match side {
                    Team::Home => self.budgets[0],
                    Team::Away => self.budgets[1],
                },
                players,
                ..TeamInfo::default()
            }
        };
        let info = referee.info();
        GameControlData {
            packet_number: self.packet_number,
            players_per_team: self.sides.players_per_team,
            state: info.state,
            first_half: u8::from(referee.first_half),
            kicking_team: match kicking {
                Team::Home => self.sides.home_team,
                Team::Away => self.sides.away_team,
            },
            secs_remaining: i16::try_from(info.secs_remaining).unwrap_or(i16::MAX),
            teams: [team(Team::Home), team(Team::Away)],
            ..GameControlData::default()
        }
    }

    /// Send the referee's state to every target; how many went out.
    pub fn send(&mut self, referee: &Referee, penalties: &[Penalty]) -> usize {
        let bytes = self.packet(referee, penalties).encode();
        self.packet_number = self.packet_number.wrapping_add(1);
        let n = self
            .targets
            .iter()
            .filter(|t| self.socket.send_to(&bytes, **t).is_ok())
            .count();
        self.sent += n as u64;
        n
    }
}
