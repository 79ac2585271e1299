//! `studio gen PROJECT.hfsm.json [-o OUT.lua]`: the single Lua file of an
//! HFSM project, written atomically; refused while the project has errors.

use std::path::{Path, PathBuf};

use runtime::hfsm::codegen::{GenError, generate};
use runtime::hfsm::{Project, Severity};

use crate::check::{FileFinding, check_project};

/// The default output: the project's path with `.hfsm.json` (or `.json`)
/// replaced by `.lua`.
pub fn default_output(project: &Path) -> PathBuf {
    let name = project
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = name
        .strip_suffix(".hfsm.json")
        .or_else(|| name.strip_suffix(".json"))
        .unwrap_or(&name);
    project.with_file_name(format!("{stem}.lua"))
}

/// The generated Lua of `project`, saved (or to be saved) at `path`; the
/// file name is the source named in the generated header.
pub fn generate_document(project: &Project, path: &Path) -> Result<String, GenError> {
    let source_label = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    generate(project, &source_label)
}

/// Outcome of `gen`: the file written, or the findings that prevent it.
pub enum GenOutcome {
    Written {
        path: PathBuf,
        warnings: Vec<FileFinding>,
    },
    Refused(Vec<FileFinding>),
}

pub fn gen_project(
    project_path: &Path,
    out: Option<&Path>,
    behaviors: Option<&Path>,
) -> std::io::Result<GenOutcome> {
    let findings = check_project(project_path, behaviors);
    if findings.iter().any(|f| f.severity == Severity::Error) {
        return Ok(GenOutcome::Refused(findings));
    }
    let project = Project::load(project_path).map_err(|e| std::io::Error::other(e.to_string()))?;
    let lua = generate_document(&project, project_path)
        .map_err(|e| std::io::Error::other(e.to_string()))?;
    let path = out.map_or_else(|| default_output(project_path), Path::to_path_buf);
    runtime::fsutil::write_atomic(&path, lua.as_bytes())?;
    Ok(GenOutcome::Written {
        path,
        warnings: findings,
    })
}
