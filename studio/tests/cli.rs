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

#[test]
fn fmt_rewrites_projects_in_canonical_form_and_check_names_the_others() {
    // The shipped projects are canonical.
    let shipped: Vec<String> = ["attacker", "goalie", "fieldplayer"]
        .iter()
        .map(|p| {
            root()
                .join(format!("projects/{p}.hfsm.json"))
                .display()
                .to_string()
        })
        .collect();
    let mut args = vec!["fmt", "--check"];
    args.extend(shipped.iter().map(String::as_str));
    let out = studio(&args);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    // A copy written compactly, with a fraction in a position and an
    // unknown field, is not.
    let dir = temp("fmt");
    let original = std::fs::read_to_string(root().join("projects/attacker.hfsm.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&original).unwrap();
    v["x-reviewed-by"] = "keeper team".into();
    let compact = serde_json::to_string(&v).unwrap().replace("340,", "340.0,");
    let path = dir.join("attacker.hfsm.json");
    std::fs::write(&path, &compact).unwrap();
    let p = path.display().to_string();
    let out = studio(&["fmt", "--check", &p]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(text(&out.stdout).trim(), p);
    assert!(text(&out.stderr).contains("not in canonical form"));
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        compact,
        "--check wrote"
    );
    let out = studio(&["fmt", &p]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let formatted = std::fs::read_to_string(&path).unwrap();
    assert!(formatted.contains("\"x-reviewed-by\": \"keeper team\""));
    assert!(!formatted.contains("340.0"));
    assert!(studio(&["fmt", "--check", &p]).status.success());
    // Formatting changes the form only: the project is the same.
    let a = runtime::hfsm::Project::from_json(&formatted, "a").unwrap();
    let b = runtime::hfsm::Project::from_json(&compact, "b").unwrap();
    assert_eq!(a, b);
    // Not a project: 2, with the file and line.
    let bad = dir.join("bad.hfsm.json");
    std::fs::write(&bad, "{\n  \"format\": 3\n}\n").unwrap();
    let out = studio(&["fmt", &bad.display().to_string()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("bad.hfsm.json:"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn diff_reports_what_changed_between_two_projects_as_diff_does() {
    let dir = temp("diff");
    let a = root().join("projects/attacker.hfsm.json");
    let a_s = a.display().to_string();
    let original = std::fs::read_to_string(&a).unwrap();
    // B renames a state (its transitions follow), changes a guard's code
    // and moves a node.
    let b = dir.join("attacker.hfsm.json");
    let changed = original
        .replace("\"GoToBall\"", "\"ChaseBall\"")
        .replace("rho < 500", "rho < 450")
        .replace("340,", "350,");
    std::fs::write(&b, &changed).unwrap();
    let b_s = b.display().to_string();
    let out = studio(&["diff", &a_s, &a_s]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.is_empty());
    let out = studio(&["diff", &a_s, &b_s]);
    assert_eq!(out.status.code(), Some(1), "{}", text_of(&out));
    let words = text_of(&out);
    assert!(
        words.contains("state Attacker/GoToBall renamed to ChaseBall"),
        "{words}"
    );
    assert!(
        words.contains("transition Attacker/BallClose changed"),
        "{words}"
    );
    assert!(
        words.contains("-return chaos.lps_getLpo(BALL).rho < 500"),
        "{words}"
    );
    assert!(
        words.contains("+return chaos.lps_getLpo(BALL).rho < 450"),
        "{words}"
    );
    assert!(!words.contains("pos"), "positions are ignored: {words}");
    let out = studio(&["diff", &a_s, &b_s, "--positions", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["equal"], false);
    let changes = v["changes"].as_array().unwrap();
    assert!(
        changes
            .iter()
            .any(|c| c["kind"] == "renamed" && c["was"] == "GoToBall")
    );
    assert!(
        changes
            .iter()
            .flat_map(|c| c["fields"].as_array().cloned().unwrap_or_default())
            .any(|f| f["field"] == "pos")
    );
    // As git's external diff driver: seven arguments, exit 0.
    let out = studio(&[
        "diff",
        "attacker.hfsm.json",
        &a_s,
        "abc",
        "100644",
        &b_s,
        "def",
        "100644",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text_of(&out).starts_with("studio diff attacker.hfsm.json\n"));
    // An unreadable side: 2, naming it.
    let out = studio(&["diff", &a_s, "/nonexistent/x.hfsm.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("/nonexistent/x.hfsm.json"));
}

fn text_of(o: &Output) -> String {
    text(&o.stdout)
}
