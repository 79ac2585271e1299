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
        // The built program on `args`: (exit code, stdout, stderr).
        let built = |args: &[&std::ffi::OsStr]| {
            let out = Command::new(BUILT).args(args).output().unwrap();
            let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
            (out.status.code(), text(&out.stdout), text(&out.stderr))
        };
        let (lua, luac, p) = ("lua".as_ref(), "luac".as_ref(), "-p".as_ref());
        let (code, stdout, stderr) = built(&[lua, ok.as_ref(), "hello".as_ref()]);
        assert_eq!((code, stdout.as_str()), (Some(0), "hello 1 3"), "{stderr}");
        assert_eq!(built(&[luac, p, ok.as_ref()]).0, Some(0));
        let (code, _, err) = built(&[luac, p, bad.as_ref()]);
        assert_eq!(code, Some(1));
        assert!(
            err.starts_with(&format!("luac: {}:1:", bad.display())),
            "{err}"
        );
        assert_eq!(built(&[lua, bad.as_ref()]).0, Some(1));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
