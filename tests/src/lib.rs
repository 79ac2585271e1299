//! Helpers for the end-to-end tests in `tests/tests/`: a simulated robot
//! serving studios on loopback in a thread of its own, and a lossy UDP
//! proxy between a studio client and it.

pub mod proxy;
pub mod robot;
