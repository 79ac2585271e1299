//! The objects a robot perceives and anchors: the ball, two nets, four beacons.

use serde::{Deserialize, Serialize};

/// One perceivable object. Its Lua index (`BALL` = 1 … `LM4` = 7) is
/// [`ObjectId::lua_index`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum ObjectId {
    Ball,
    /// The opponent net, at +x.
    Net1,
    /// The own net, at −x.
    Net2,
    /// Beacon at (+x, +y).
    Lm1,
    /// Beacon at (+x, −y).
    Lm2,
    /// Beacon at (−x, +y).
    Lm3,
    /// Beacon at (−x, −y).
    Lm4,
}

/// How an object behaves for anchoring and localisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectClass {
    Ball,
    Net,
    Beacon,
}

impl ObjectId {
    pub const ALL: [ObjectId; 7] = [
        ObjectId::Ball,
        ObjectId::Net1,
        ObjectId::Net2,
        ObjectId::Lm1,
        ObjectId::Lm2,
        ObjectId::Lm3,
        ObjectId::Lm4,
    ];

    /// The static objects usable for self-localisation.
    pub const LANDMARKS: [ObjectId; 6] = [
        ObjectId::Net1,
        ObjectId::Net2,
        ObjectId::Lm1,
        ObjectId::Lm2,
        ObjectId::Lm3,
        ObjectId::Lm4,
    ];

    pub const COUNT: usize = 7;

    /// Dense index 0..7 for arrays.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The constant exposed to Lua (`BALL` = 1, …, `LM4` = 7).
    pub const fn lua_index(self) -> i64 {
        self as i64 + 1
    }

    pub fn from_lua_index(i: i64) -> Option<ObjectId> {
        usize::try_from(i - 1)
            .ok()
            .and_then(|k| Self::ALL.get(k).copied())
    }

    /// The Lua constant's name.
    pub const fn name(self) -> &'static str {
        match self {
            ObjectId::Ball => "BALL",
            ObjectId::Net1 => "NET1",
            ObjectId::Net2 => "NET2",
            ObjectId::Lm1 => "LM1",
            ObjectId::Lm2 => "LM2",
            ObjectId::Lm3 => "LM3",
            ObjectId::Lm4 => "LM4",
        }
    }

    pub const fn class(self) -> ObjectClass {
        match self {
            ObjectId::Ball => ObjectClass::Ball,
            ObjectId::Net1 | ObjectId::Net2 => ObjectClass::Net,
            _ => ObjectClass::Beacon,
        }
    }

    /// The same object seen from the other team's field frame.
    pub const fn mirrored(self) -> ObjectId {
        match self {
            ObjectId::Ball => ObjectId::Ball,
            ObjectId::Net1 => ObjectId::Net2,
            ObjectId::Net2 => ObjectId::Net1,
            ObjectId::Lm1 => ObjectId::Lm4,
            ObjectId::Lm4 => ObjectId::Lm1,
            ObjectId::Lm2 => ObjectId::Lm3,
            ObjectId::Lm3 => ObjectId::Lm2,
        }
    }

    pub const fn is_static(self) -> bool {
        !matches!(self, ObjectId::Ball)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lua_indices_round_trip() {
        for o in ObjectId::ALL {
            assert_eq!(ObjectId::from_lua_index(o.lua_index()), Some(o));
        }
        assert_eq!(ObjectId::from_lua_index(0), None);
        assert_eq!(ObjectId::from_lua_index(8), None);
        assert_eq!(ObjectId::Ball.lua_index(), 1);
    }
}
