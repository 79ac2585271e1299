//! Team roles (`chaos.getRole()`); the goalkeeper is fixed, the others are
//! allocated dynamically once team communication exists.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    Goalkeeper = 1,
    Attacker = 2,
    Defender = 3,
    Supporter = 4,
}

impl Role {
    pub const ALL: [Role; 4] = [
        Role::Goalkeeper,
        Role::Attacker,
        Role::Defender,
        Role::Supporter,
    ];

    pub const fn lua_value(self) -> i64 {
        self as i64
    }

    /// The Lua constant's name.
    pub const fn constant(self) -> &'static str {
        match self {
            Role::Goalkeeper => "ROLE_GOALKEEPER",
            Role::Attacker => "ROLE_ATTACKER",
            Role::Defender => "ROLE_DEFENDER",
            Role::Supporter => "ROLE_SUPPORTER",
        }
    }

    pub const fn name(self) -> &'static str {
        match self {
            Role::Goalkeeper => "goalkeeper",
            Role::Attacker => "attacker",
            Role::Defender => "defender",
            Role::Supporter => "supporter",
        }
    }

    /// The role a lone robot plays: player 1 keeps goal, anyone else attacks.
    pub fn for_player(player: u8) -> Role {
        if player == 1 {
            Role::Goalkeeper
        } else {
            Role::Attacker
        }
    }
}
