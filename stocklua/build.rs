//! Build stock Lua 5.4 from the official sources (the `lua-src` crate,
//! its stock flavour)
//! with a small driver of our own (`src/driver.c`) into one executable:
//! `stocklua lua FILE [ARGS]` and `stocklua luac -p FILE...`.

use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-changed=src/driver.c");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    // The official sources untouched (not the robots' flavour).
    let lua = lua_src::Build::new().stock(true).build(lua_src::Lua54);
    let exe = out.join(if cfg!(windows) {
        "stocklua.exe"
    } else {
        "stocklua"
    });
    let compiler = cc::Build::new()
        .include(lua.include_dir())
        .warnings(false)
        .get_compiler();
    let mut cmd = compiler.to_command();
    cmd.arg("src/driver.c")
        .arg(format!("-I{}", lua.include_dir().display()))
        .arg("-O2")
        .arg("-o")
        .arg(&exe)
        .arg(format!("-L{}", lua.lib_dir().display()));
    for lib in lua.libs() {
        cmd.arg(format!("-l{lib}"));
    }
    if !cfg!(windows) {
        cmd.args(["-lm", "-ldl"]);
    }
    let status = cmd.status().expect("a C compiler (cc) to build stock Lua");
    assert!(status.success(), "building stock Lua failed: {cmd:?}");
    println!("cargo:rustc-env=STOCKLUA_EXE={}", exe.display());
}
