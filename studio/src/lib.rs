//! `ThinkingCap` Studio: the desktop app ([`app`]: the HFSM editor, the
//! HBM editor, the live monitor with record and replay) and its headless twins — checking projects and behavior
//! files, generating an HFSM's Lua, talking to robots. Depends on
//! `runtime` for the project model, validation and code generation (never
//! the other way round).

pub mod app;
pub mod bookmarks;
pub mod check;
pub mod gen_cmd;
pub mod history;
pub mod link;
pub mod marks;
pub mod record;
pub mod replay;
pub mod services;
pub mod terminal;
pub mod timeline;
pub mod whatif;
