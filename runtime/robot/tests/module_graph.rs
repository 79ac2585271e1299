//! The modules of the robot's control software form no circle: each
//! layer uses only the ones below it (core types, PAM, GM, the Lua host,
//! the HBM step, the watchdog, the cycle, the robot). Read from the
//! sources: every `crate::module` a non-test, non-comment line names.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("read src").flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module each source file belongs to, and the modules it uses.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in files {
        let rel = f.strip_prefix(&src).expect("under src");
        let name = rel.to_string_lossy();
        if name.contains("test") || name == "lib.rs" {
            continue;
        }
        let top = rel
            .components()
            .next()
            .map(|c| {
                c.as_os_str()
                    .to_string_lossy()
                    .trim_end_matches(".rs")
                    .to_owned()
            })
            .expect("a module");
        let text = std::fs::read_to_string(&f).expect("read source");
        // Inline test modules come last in a file.
        let code = text.split("#[cfg(test)]\nmod tests").next().unwrap_or("");
        let uses = edges.entry(top.clone()).or_default();
        for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
            for part in line.split("crate::").skip(1) {
                let m: String = part
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if !m.is_empty() && m != top {
                    uses.insert(m);
                }
            }
        }
    }
    edges
}

/// Depth-first search for a back edge: the circle, if any.
fn visit(
    m: &str,
    edges: &BTreeMap<String, BTreeSet<String>>,
    path: &mut Vec<String>,
    done: &mut BTreeSet<String>,
) -> Option<Vec<String>> {
    if let Some(i) = path.iter().position(|p| p == m) {
        let mut circle = path[i..].to_vec();
        circle.push(m.to_owned());
        return Some(circle);
    }
    if done.contains(m) {
        return None;
    }
    path.push(m.to_owned());
    for d in edges.get(m).into_iter().flatten() {
        if let Some(c) = visit(d, edges, path, done) {
            return Some(c);
        }
    }
    path.pop();
    done.insert(m.to_owned());
    None
}

#[test]
fn the_control_software_modules_form_no_circle() {
    let edges = graph();
    assert!(edges.contains_key("cycle") && edges.contains_key("lua"));
    let mut done = BTreeSet::new();
    for m in edges.keys() {
        if let Some(circle) = visit(m, &edges, &mut Vec::new(), &mut done) {
            panic!("an import circle: {}", circle.join(" → "));
        }
    }
}
