//! The `studio` command line end to end: `check` and `gen`.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn studio(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_studio"))
        .args(args)
        .output()
        .unwrap()
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("studio-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

#[test]
fn the_shipped_projects_and_behaviors_are_clean() {
    let r = root();
    let out = studio(&[
        "check",
        r.join("projects").to_str().unwrap(),
        r.join("behaviors").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    assert_eq!(text(&out.stdout), "", "no findings");
}

/// A copy of the attacker project with one transition's code replaced.
fn broken_project(dir: &Path, code: &str) -> PathBuf {
    let src = std::fs::read_to_string(root().join("projects/attacker.hfsm.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&src).unwrap();
    v["machines"][1]["transitions"][0]["code"] = serde_json::json!(code);
    let p = dir.join("broken.hfsm.json");
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap() + "\n").unwrap();
    p
}

#[test]
fn a_syntax_error_is_reported_at_its_file_line_and_column() {
    let dir = temp("syntax");
    let p = broken_project(
        &dir,
        "local b = chaos.lps_getLpo(BALL)\nreturn b.rho < < 600",
    );
    let out = studio(&[
        "check",
        p.to_str().unwrap(),
        "--behaviors",
        root().join("behaviors").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    let line = stdout.lines().find(|l| l.contains("syntax error")).unwrap();
    assert!(
        line.contains(": error: transition Score/Misaligned line 2:16: Lua syntax error"),
        "{line}"
    );
    // The file position points at the offending '<' inside the JSON string.
    let (file_line, file_col) = {
        let rest = line.strip_prefix(&format!("{}:", p.display())).unwrap();
        let mut it = rest.split(':');
        (
            it.next().unwrap().parse::<usize>().unwrap(),
            it.next().unwrap().parse::<usize>().unwrap(),
        )
    };
    let json = std::fs::read_to_string(&p).unwrap();
    let at = json.lines().nth(file_line - 1).unwrap();
    assert_eq!(&at[file_col - 1..file_col + 4], "< 600", "{at}");
    // --json carries the same finding with its location.
    let out = studio(&["check", "--json", p.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = v
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["message"].as_str().unwrap().contains("syntax"))
        .unwrap();
    assert_eq!(f["severity"], "error");
    assert_eq!(f["location"]["transition"], "Misaligned");
    assert_eq!(f["location"]["line"], 2);
    assert_eq!(f["location"]["column"], 16);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_malformed_project_names_the_line_and_json_path() {
    let dir = temp("malformed");
    let p = dir.join("bad.hfsm.json");
    std::fs::write(&p, "{\n  \"format\": \"hfsm-project/1\",\n  \"name\": 7,\n  \"root\": \"A\",\n  \"machines\": []\n}\n").unwrap();
    let out = studio(&["check", p.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let s = text(&out.stdout);
    assert!(
        s.starts_with(&format!("{}:3:", p.display())) && s.contains("(at name)"),
        "{s}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn text_after_the_project_is_refused_by_check_and_gen() {
    let dir = temp("trailing");
    let good = std::fs::read_to_string(root().join("projects/attacker.hfsm.json")).unwrap();
    let p = dir.join("attacker.hfsm.json");
    let lines = good.trim_end().lines().count();
    // A bad merge left a second copy of the closing of the file behind.
    std::fs::write(&p, format!("{}\n}}\n", good.trim_end())).unwrap();
    for cmd in ["check", "gen"] {
        let out = studio(
            &[cmd, p.to_str().unwrap(), "-o", "/dev/null"][..if cmd == "gen" { 4 } else { 2 }],
        );
        assert_eq!(out.status.code(), Some(1), "{cmd}");
        let all = format!("{}{}", text(&out.stdout), text(&out.stderr));
        assert!(
            all.contains(&format!("{}:{}:", p.display(), lines + 1))
                && all.contains("text after the end of the project"),
            "{cmd}: {all}"
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn gen_writes_the_file_next_to_the_project_deterministically_and_refuses_errors() {
    let dir = temp("gen");
    let project = dir.join("attacker.hfsm.json");
    std::fs::copy(root().join("projects/attacker.hfsm.json"), &project).unwrap();
    let b = root().join("behaviors");
    let out = studio(&[
        "gen",
        project.to_str().unwrap(),
        "--behaviors",
        b.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = dir.join("attacker.lua");
    assert_eq!(text(&out.stdout).trim(), written.display().to_string());
    let first = std::fs::read_to_string(&written).unwrap();
    let other = dir.join("again.lua");
    studio(&[
        "gen",
        project.to_str().unwrap(),
        "-o",
        other.to_str().unwrap(),
        "--behaviors",
        b.to_str().unwrap(),
    ]);
    assert_eq!(
        first,
        std::fs::read_to_string(&other).unwrap(),
        "same project, same bytes"
    );
    // Errors: nothing written, exit 1.
    let broken = broken_project(&dir, "return");
    std::fs::remove_file(&other).unwrap();
    let broken_text = std::fs::read_to_string(&broken)
        .unwrap()
        .replace("alignbnet1", "alignbnet2");
    std::fs::write(&broken, broken_text).unwrap();
    let out = studio(&[
        "gen",
        broken.to_str().unwrap(),
        "-o",
        other.to_str().unwrap(),
        "--behaviors",
        b.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("no behavior alignbnet2.lua"),
        "{}",
        text(&out.stderr)
    );
    assert!(!other.exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn studio_check_and_luac_agree_on_lua_syntax() {
    let snippets = [
        ("ok_call", "chaos.setVlin(100)"),
        (
            "ok_function",
            "local function f(x) return x * 2 end\nreturn f(2)",
        ),
        (
            "ok_goto",
            "for i = 1, 3 do\n  if i == 2 then goto continue end\n  ::continue::\nend",
        ),
        ("ok_int_div", "local a = 7 // 2\nlocal b = 1 << 4"),
        ("ok_attrib", "local x <const> = 5\nreturn x"),
        ("bad_paren", "chaos.setVlin(100"),
        ("bad_end", "if x then\n  y()\n"),
        ("bad_op", "return a < < b"),
        ("bad_string", "local s = \"unfinished\nreturn s"),
        ("bad_return", "return 1\nlocal y = 2"),
        ("bad_goto", "goto nowhere"),
        ("bad_attrib", "local x <mutable> = 1"),
        ("bad_assign_const", "local x <const> = 1\nx = 2"),
    ];
    let dir = temp("luac");
    for (name, src) in snippets {
        let p = dir.join(format!("{name}.lua"));
        std::fs::write(&p, src).unwrap();
        let luac = stocklua::luac_parse()
            .arg(&p)
            .output()
            .unwrap_or_else(|e| panic!("{}: {e}", stocklua::describe()));
        let ours = studio(&["check", p.to_str().unwrap()]);
        assert_eq!(
            luac.status.success(),
            ours.status.success(),
            "{name}: luac says {} / studio says {}",
            text(&luac.stderr),
            text(&ours.stdout)
        );
        assert_eq!(luac.status.success(), name.starts_with("ok_"), "{name}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}
