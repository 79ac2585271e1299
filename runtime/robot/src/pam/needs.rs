//! The perceptual needs array: reset every cycle, combined by max.

use serde::{Deserialize, Serialize};

use crate::objects::ObjectId;

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Needs([f64; ObjectId::COUNT]);

impl Needs {
    /// Assert a need in [0, 1] (clamped; NaN counts as 0); the strongest
    /// assertion of the cycle wins.
    pub fn assert(&mut self, object: ObjectId, value: f64) {
        let v = if value.is_nan() {
            0.0
        } else {
            value.clamp(0.0, 1.0)
        };
        let slot = &mut self.0[object.index()];
        *slot = slot.max(v);
    }

    pub fn get(&self, object: ObjectId) -> f64 {
        self.0[object.index()]
    }

    /// Start of a cycle: nobody needs anything yet.
    pub fn reset(&mut self) {
        self.0 = [0.0; ObjectId::COUNT];
    }

    /// Combine with another needs array by max.
    pub fn merge(&mut self, other: &Needs) {
        for o in ObjectId::ALL {
            self.assert(o, other.get(o));
        }
    }

    pub fn values(&self) -> [f64; ObjectId::COUNT] {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combined_by_max_clamped_and_reset() {
        let mut n = Needs::default();
        n.assert(ObjectId::Ball, 0.4);
        n.assert(ObjectId::Ball, 0.9);
        n.assert(ObjectId::Ball, 0.2);
        n.assert(ObjectId::Net1, 7.0);
        n.assert(ObjectId::Net2, f64::NAN);
        assert_eq!(n.get(ObjectId::Ball), 0.9);
        assert_eq!(n.get(ObjectId::Net1), 1.0);
        assert_eq!(n.get(ObjectId::Net2), 0.0);
        n.reset();
        assert!(ObjectId::ALL.iter().all(|&o| n.get(o) == 0.0));
    }
}
