//! `studio check` and stock `luac5.4 -p` agree on what is Lua and where
//! the first error is: on every file of Lua's own test suite (`testes/`,
//! when `TCS_LUA_TESTES` names that directory, as `.ci/run` does) or else
//! on the repository's Lua files and files written to catch the reading
//! rules (shebang, byte-order mark, bytes that are not UTF-8), and on
//! seeded mutants of each.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use runtime::lua::syntax::check_file;
use runtime::rng::Rng;
use std::path::{Path, PathBuf};

/// What luac says of a file: `None` when it compiles, else the error line.
fn luac(path: &Path) -> Option<u32> {
    let out = stocklua::luac_parse()
        .arg(path)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", stocklua::describe()));
    if out.status.success() {
        return None;
    }
    // "luac5.4: <path>:<line>: <message>" (or "luac: …" from the built one)
    let err = String::from_utf8_lossy(&out.stderr);
    let after = err
        .split_once(&format!("{}:", path.display()))
        .map(|(_, r)| r);
    Some(
        after
            .and_then(|r| r.split_once(':'))
            .and_then(|(l, _)| l.parse().ok())
            .unwrap_or(0),
    )
}

fn ours(bytes: &[u8]) -> Option<u32> {
    check_file(bytes).err().map(|e| e.line)
}

fn lua_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            lua_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "lua") {
            out.push(p);
        }
    }
}

/// A small change that often breaks the syntax (and sometimes does not).
fn mutate(rng: &mut Rng, src: &[u8]) -> Vec<u8> {
    const TOKENS: &[&[u8]] = &[
        b"(",
        b")",
        b"[",
        b"]",
        b"{",
        b"}",
        b"=",
        b",",
        b".",
        b";",
        b":",
        b"'",
        b"\"",
        b"\n",
        b"#",
        b"--",
        b"end",
        b"then",
        b"local",
        b"function",
        b"goto x",
        b"::",
        b"[[",
        b"]]",
        b"<const>",
        b"...",
        b"0x",
        b"1e",
        b"\\",
        b"\xff",
    ];
    let mut m = src.to_vec();
    if m.is_empty() {
        m.extend_from_slice(TOKENS[rng.index(TOKENS.len())]);
        return m;
    }
    let at = rng.index(m.len());
    match rng.index(4) {
        0 => {
            let n = (1 + rng.index(3)).min(m.len() - at);
            m.drain(at..at + n);
        }
        1 => {
            let t = TOKENS[rng.index(TOKENS.len())];
            m.splice(at..at, t.iter().copied());
        }
        2 if at + 1 < m.len() => m.swap(at, at + 1),
        _ => {
            // Duplicate the line around `at`.
            let start = m[..at]
                .iter()
                .rposition(|&c| c == b'\n')
                .map_or(0, |i| i + 1);
            let end = m[at..]
                .iter()
                .position(|&c| c == b'\n')
                .map_or(m.len(), |i| at + i + 1);
            let line = m[start..end].to_vec();
            m.splice(start..start, line);
        }
    }
    m
}

#[test]
fn studio_check_agrees_with_luac_on_lua_test_suite_files_and_their_mutants() {
    let dir = std::env::temp_dir().join(format!("luac-agreement-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut corpus: Vec<(String, Vec<u8>)> = Vec::new();
    let mutants_per_file;
    if let Some(testes) = std::env::var_os("TCS_LUA_TESTES") {
        let mut files = Vec::new();
        lua_files(Path::new(&testes), &mut files);
        assert!(
            files.len() >= 30,
            "TCS_LUA_TESTES={} holds {} Lua files; point it at Lua 5.4's testes/",
            Path::new(&testes).display(),
            files.len()
        );
        for f in files {
            corpus.push((f.display().to_string(), std::fs::read(&f).unwrap()));
        }
        mutants_per_file = 12;
    } else {
        eprintln!(
            "TCS_LUA_TESTES is not set: checking the repository's Lua files (set it to Lua 5.4's testes/ for the full agreement test)"
        );
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut files = Vec::new();
        lua_files(&root.join("behaviors"), &mut files);
        lua_files(&root.join("runtime/hfsm/testdata"), &mut files);
        for f in files {
            corpus.push((f.display().to_string(), std::fs::read(&f).unwrap()));
        }
        mutants_per_file = 40;
    }
    // The reading rules, in files of their own.
    for (name, text) in [
        ("shebang", &b"#!/usr/bin/env lua\nprint(#arg)\n"[..]),
        ("shebang-error", b"#!lua\nlocal = 1\n"),
        ("bom", b"\xEF\xBB\xBFreturn 1\n"),
        ("bom-shebang", b"\xEF\xBB\xBF#!lua\nreturn 1\n"),
        ("hash-later", b"return 1\n#x\n"),
        ("latin1", b"return '\xe9t\xe9'\n"),
        ("empty", b""),
    ] {
        corpus.push((name.to_owned(), text.to_vec()));
    }
    let mut rng = Rng::new(2007);
    let mut disagreements = Vec::new();
    let (mut checked, mut broken) = (0, 0);
    for (k, (name, bytes)) in corpus.iter().enumerate() {
        let mut versions = vec![(name.clone(), bytes.clone())];
        for m in 0..mutants_per_file {
            versions.push((format!("{name} (mutant {m})"), mutate(&mut rng, bytes)));
        }
        for (label, text) in versions {
            let path = dir.join(format!("f{k}.lua"));
            std::fs::write(&path, &text).unwrap();
            let (theirs, mine) = (luac(&path), ours(&text));
            checked += 1;
            broken += usize::from(theirs.is_some());
            if theirs != mine {
                disagreements.push(format!("{label}: luac {theirs:?}, studio check {mine:?}"));
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        disagreements.is_empty(),
        "{} of {checked} files disagree:\n{}",
        disagreements.len(),
        disagreements.join("\n")
    );
    // The mutants exercise both answers.
    assert!(
        broken > checked / 4 && broken < checked,
        "{broken} of {checked} broken"
    );
    eprintln!(
        "{checked} files, {broken} with syntax errors: all agree with {}",
        stocklua::describe()
    );
}
