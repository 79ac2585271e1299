//! Stock Lua 5.4 for the tests, the independent reference for syntax
//! checking and for running generated HFSM code: `lua5.4` and `luac5.4`
//! from PATH (Debian's `lua5.4` package), or, where they are not
//! installed, the same programs built from the official Lua 5.4 sources
//! with this crate (so `cargo test` needs nothing but the Rust toolchain
//! and a C compiler, which building mlua's vendored Lua needs anyway).
//!
//! `TCS_STOCK_LUA=built` uses the built ones even when PATH has others;
//! `TCS_STOCK_LUA=system` insists on PATH.

use std::path::PathBuf;
use std::process::Command;

/// The built executable (`stocklua lua …`, `stocklua luac -p …`).
pub const BUILT: &str = env!("STOCKLUA_EXE");

fn on_path(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(program))
        .find(|p| p.is_file())
}

/// Which Lua the tests use: the program on PATH, or `None` for the built one.
fn system(program: &str) -> Option<PathBuf> {
    match std::env::var("TCS_STOCK_LUA").as_deref() {
        Ok("built") => None,
        Ok("system") => Some(on_path(program).unwrap_or_else(|| {
            panic!("TCS_STOCK_LUA=system but {program} is not on PATH: install the lua5.4 package")
        })),
        _ => on_path(program),
    }
}

/// `lua5.4`: add the script and its arguments.
pub fn lua() -> Command {
    match system("lua5.4") {
        Some(p) => Command::new(p),
        None => {
            let mut c = Command::new(BUILT);
            c.arg("lua");
            c
        }
    }
}

/// `luac5.4 -p`: add the files.
pub fn luac_parse() -> Command {
    let mut c = match system("luac5.4") {
        Some(p) => Command::new(p),
        None => {
            let mut c = Command::new(BUILT);
            c.arg("luac");
            c
        }
    };
    c.arg("-p");
    c
}

/// What the tests run, for their messages.
pub fn describe() -> String {
    match system("luac5.4") {
        Some(p) => format!("{} (from PATH)", p.display()),
        None => format!("{BUILT} (built from the official Lua 5.4 sources)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_lua_runs_scripts_and_checks_syntax_like_the_official_programs() {
        let dir = std::env::temp_dir().join(format!("stocklua-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ok = dir.join("ok.lua");
        std::fs::write(
            &ok,
            "#!/usr/bin/lua\nio.write(arg[1], ' ', select('#', ...), ' ', 7 // 2)\n",
        )
        .unwrap();
        let bad = dir.join("bad.lua");
        std::fs::write(&bad, "local x = = 1\n").unwrap();
        let out = Command::new(BUILT)
            .args(["lua"])
            .arg(&ok)
            .arg("hello")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(String::from_utf8_lossy(&out.stdout), "hello 1 3");
        let out = Command::new(BUILT)
            .args(["luac", "-p"])
            .arg(&ok)
            .output()
            .unwrap();
        assert!(out.status.success());
        let out = Command::new(BUILT)
            .args(["luac", "-p"])
            .arg(&bad)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with(&format!("luac: {}:1:", bad.display())),
            "{err}"
        );
        let out = Command::new(BUILT)
            .args(["lua"])
            .arg(&bad)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
