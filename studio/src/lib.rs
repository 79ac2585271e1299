//! `ThinkingCap` Studio. Today: the headless commands that the editors will
//! share — checking projects and behavior files, generating an HFSM's Lua.
//! Depends on `runtime` for the project model, validation and code
//! generation (never the other way round).

pub mod check;
pub mod gen_cmd;
pub mod link;
pub mod record;
pub mod robot_cmd;
