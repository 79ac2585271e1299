//! What if: re-running edited scripts on a recording ([`replay`], open
//! loop), forking the simulation from a recorded moment ([`fork`],
//! closed loop), and turning a recorded moment into a scenario file
//! ([`moment`]).

pub mod fork;
pub mod moment;
pub mod replay;
