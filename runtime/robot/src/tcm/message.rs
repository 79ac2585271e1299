//! The team message: what one robot tells its teammates, in a fixed
//! 38-byte little-endian layout (the SPL limit is 128 bytes).

use crate::role::Role;

pub const HEADER: &[u8; 2] = b"TC";
pub const VERSION: u8 = 2;
pub const SIZE: usize = 38;
/// The SPL's limit for one team message.
pub const MAX_SIZE: usize = 128;
/// `ball_age_ms` of a ball never seen.
pub const BALL_UNKNOWN: u16 = u16::MAX;

/// This robot's part in the ball booking (traces name it in lower case).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BookingState {
    #[default]
    Idle = 0,
    /// Asked for the ball at `booking_stamp`.
    Requesting = 1,
    /// Holds the ball (asked at `booking_stamp`).
    Holding = 2,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TeamMessage {
    pub team: u8,
    pub player: u8,
    pub penalized: bool,
    pub seq: u16,
    /// Sender's robot time, ms.
    pub t_ms: u32,
    /// Pose: mm, mm, degrees; quality in [0, 1].
    pub x: i16,
    pub y: i16,
    pub theta: f32,
    pub pose_quality: f32,
    pub role: Option<Role>,
    /// Global ball, mm; age since seen (ms, [`BALL_UNKNOWN`] if never).
    pub ball_x: i16,
    pub ball_y: i16,
    pub ball_age_ms: u16,
    pub ball_quality: f32,
    /// The ball's velocity over ground as the sender saw it, mm/s.
    pub ball_vx: i16,
    pub ball_vy: i16,
    /// Distance from the sender to the ball, mm (role allocation).
    pub ball_distance: u16,
    pub booking: BookingState,
    /// When the sender asked for the ball (its robot time, ms).
    pub booking_stamp: u32,
}

fn unit(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn role_byte(r: Option<Role>) -> u8 {
    r.map_or(0, |r| r.lua_value() as u8)
}

fn role_of(b: u8) -> Option<Role> {
    Role::ALL
        .into_iter()
        .find(|r| r.lua_value() == i64::from(b))
}

impl TeamMessage {
    pub fn encode(&self) -> [u8; SIZE] {
        let mut b = [0u8; SIZE];
        b[0..2].copy_from_slice(HEADER);
        b[2] = VERSION;
        b[3] = self.team;
        b[4] = self.player;
        b[5] = u8::from(self.penalized);
        b[6..8].copy_from_slice(&self.seq.to_le_bytes());
        b[8..12].copy_from_slice(&self.t_ms.to_le_bytes());
        b[12..14].copy_from_slice(&self.x.to_le_bytes());
        b[14..16].copy_from_slice(&self.y.to_le_bytes());
        let theta = (self.theta * 100.0).round().clamp(-18000.0, 18000.0) as i16;
        b[16..18].copy_from_slice(&theta.to_le_bytes());
        b[18] = unit(self.pose_quality);
        b[19] = role_byte(self.role);
        b[20..22].copy_from_slice(&self.ball_x.to_le_bytes());
        b[22..24].copy_from_slice(&self.ball_y.to_le_bytes());
        b[24..26].copy_from_slice(&self.ball_age_ms.to_le_bytes());
        b[26] = unit(self.ball_quality);
        b[27] = self.booking as u8;
        b[28..32].copy_from_slice(&self.booking_stamp.to_le_bytes());
        b[32..34].copy_from_slice(&self.ball_distance.to_le_bytes());
        b[34..36].copy_from_slice(&self.ball_vx.to_le_bytes());
        b[36..38].copy_from_slice(&self.ball_vy.to_le_bytes());
        b
    }

    /// A message of our format, or None (wrong size, header, version,
    /// booking or role byte).
    pub fn decode(b: &[u8]) -> Option<TeamMessage> {
        if b.len() != SIZE || &b[0..2] != HEADER || b[2] != VERSION || b[5] > 1 {
            return None;
        }
        let u16_at = |i: usize| u16::from_le_bytes([b[i], b[i + 1]]);
        let i16_at = |i: usize| i16::from_le_bytes([b[i], b[i + 1]]);
        let booking = match b[27] {
            0 => BookingState::Idle,
            1 => BookingState::Requesting,
            2 => BookingState::Holding,
            _ => return None,
        };
        if b[19] != 0 && role_of(b[19]).is_none() {
            return None;
        }
        Some(TeamMessage {
            team: b[3],
            player: b[4],
            penalized: b[5] == 1,
            seq: u16_at(6),
            t_ms: u32::from_le_bytes([b[8], b[9], b[10], b[11]]),
            x: i16_at(12),
            y: i16_at(14),
            theta: f32::from(i16_at(16)) / 100.0,
            pose_quality: f32::from(b[18]) / 255.0,
            role: role_of(b[19]),
            ball_x: i16_at(20),
            ball_y: i16_at(22),
            ball_age_ms: u16_at(24),
            ball_quality: f32::from(b[26]) / 255.0,
            booking,
            booking_stamp: u32::from_le_bytes([b[28], b[29], b[30], b[31]]),
            ball_distance: u16_at(32),
            ball_vx: i16_at(34),
            ball_vy: i16_at(36),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> TeamMessage {
        TeamMessage {
            team: 21,
            player: 3,
            penalized: false,
            seq: 65_000,
            t_ms: 123_456,
            x: -2700,
            y: 1799,
            theta: -179.5,
            pose_quality: 0.8,
            role: Some(Role::Supporter),
            ball_x: 150,
            ball_y: -40,
            ball_age_ms: 350,
            ball_quality: 0.6,
            ball_vx: -1200,
            ball_vy: 35,
            ball_distance: 2900,
            booking: BookingState::Requesting,
            booking_stamp: 120_000,
        }
    }

    #[test]
    fn a_message_fits_the_spl_limit_and_reads_back() {
        let m = sample();
        let b = m.encode();
        assert!(b.len() <= MAX_SIZE);
        let back = TeamMessage::decode(&b).unwrap();
        assert_eq!(back.theta, -179.5);
        assert!((back.pose_quality - 0.8).abs() < 0.003);
        assert!((back.ball_quality - 0.6).abs() < 0.003);
        assert_eq!(
            TeamMessage {
                pose_quality: 0.8,
                ball_quality: 0.6,
                ..back
            },
            m
        );
        // Field layout: the player at byte 4, the booking at 27.
        assert_eq!((b[3], b[4], b[27]), (21, 3, 1));
        assert_eq!(&b[34..38], &[0x50, 0xfb, 35, 0], "velocity at 34..38");
    }

    #[test]
    fn foreign_or_damaged_datagrams_are_refused() {
        let b = sample().encode();
        assert!(TeamMessage::decode(&b[..SIZE - 1]).is_none());
        let mut long = b.to_vec();
        long.push(0);
        assert!(TeamMessage::decode(&long).is_none());
        for (at, v) in [(0, b'X'), (2, 1), (5, 7), (19, 9), (27, 3)] {
            let mut bad = b;
            bad[at] = v;
            assert!(TeamMessage::decode(&bad).is_none(), "byte {at} = {v}");
        }
        // A GameController packet is not a team message.
        assert!(TeamMessage::decode(b"RGme").is_none());
    }
}
