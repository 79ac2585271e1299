//! Shared set-up of the UI tests.

use std::path::{Path, PathBuf};

/// A workspace of our own: copies of `projects/` and `behaviors/`, so the
/// tests never write into the source tree.
pub fn workspace(tag: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::temp_dir().join(format!("studio-ui-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for sub in ["projects", "behaviors"] {
        std::fs::create_dir_all(dir.join(sub)).expect("a temporary folder");
        for e in std::fs::read_dir(root.join(sub))
            .expect("the source tree")
            .flatten()
        {
            let n = e.file_name().to_string_lossy().into_owned();
            if [".lua", ".hfsm.json"].iter().any(|x| n.ends_with(x)) {
                std::fs::copy(e.path(), dir.join(sub).join(&n)).expect("a copy");
            }
        }
    }
    dir
}
