//! Helpers for the end-to-end tests in `tests/tests/`: a lossy UDP proxy
//! between a studio client and a robot.

pub mod proxy;
