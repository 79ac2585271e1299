//! Behavior scripts and the paper's three loading strategies (§3.2):
//! `reload` reads and interprets the file on every call, `source` keeps the
//! source in memory and interprets it on every call, `bytecode` compiles
//! once and runs the compiled function on every call.
//!
//! Whatever the strategy, replacement is atomic: a new version (changed on
//! disk, or pushed through [`ScriptStore::replace`]) that does not compile
//! is rejected and the last good version keeps running.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Arc;

use mlua::chunk::ChunkMode;
use serde::{Deserialize, Serialize};

use crate::fsutil::write_atomic;
use crate::hfsm::locate::SourceMap;
use crate::lua::error::{ScriptError, ScriptErrorKind};
use crate::lua::watch::{FileChange, ScriptWatcher};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum LoadStrategy {
    Reload,
    Source,
    #[default]
    Bytecode,
}

impl LoadStrategy {
    pub const ALL: [LoadStrategy; 3] = [
        LoadStrategy::Reload,
        LoadStrategy::Source,
        LoadStrategy::Bytecode,
    ];

    pub const fn name(self) -> &'static str {
        match self {
            LoadStrategy::Reload => "reload",
            LoadStrategy::Source => "source",
            LoadStrategy::Bytecode => "bytecode",
        }
    }
}

impl fmt::Display for LoadStrategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for LoadStrategy {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| format!("unknown script cache '{s}' (use reload, source or bytecode)"))
    }
}

/// Something that happened to a script outside a call.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum ScriptEvent {
    /// A new version is in place.
    Replaced { name: String, version: u32 },
    /// A new version was refused; the old one keeps running.
    Rejected { error: ScriptError },
    /// The file vanished from disk; the cached version keeps running.
    Removed { name: String },
}

impl ScriptEvent {
    /// How the event is said, on stderr and in the studio alike.
    pub fn text(&self) -> String {
        match self {
            ScriptEvent::Replaced { name, version } => format!("{name} v{version} in place"),
            ScriptEvent::Rejected { error } => format!("new version refused: {error}"),
            ScriptEvent::Removed { name } => {
                format!("{name}.lua was removed; the loaded version keeps running")
            }
        }
    }

    /// Whether it is bad news (a refused version).
    pub fn is_error(&self) -> bool {
        matches!(self, ScriptEvent::Rejected { .. })
    }
}

pub use tc_hfsm::syntax::content_hash;

struct Entry {
    /// The last version that compiled.
    source: Arc<str>,
    hash: u64,
    /// The compiled chunk (`bytecode` strategy only).
    function: Option<mlua::Function>,
    /// Hash of the last rejected content, so it is reported once.
    rejected: Option<u64>,
    version: u32,
    /// For a project: where the generated code came from.
    map: Option<Arc<SourceMap>>,
}

/// A script's Lua and, for a project, the map from its generated lines to
/// the project file (so runtime errors point where the code was written).
#[derive(Debug, Clone, PartialEq)]
pub struct Script {
    pub lua: String,
    pub map: Option<Arc<SourceMap>>,
}

impl Script {
    /// A Lua file's content.
    pub fn lua(lua: impl Into<String>) -> Script {
        Script {
            lua: lua.into(),
            map: None,
        }
    }
}

/// A pushed project: its file's content and the map of the Lua generated
/// from it (both made off the control loop).
#[derive(Debug, Clone, PartialEq)]
pub struct PushedProject {
    pub json: String,
    pub map: Arc<SourceMap>,
}

pub struct ScriptStore {
    dir: PathBuf,
    strategy: LoadStrategy,
    entries: HashMap<String, Entry>,
    watcher: Option<ScriptWatcher>,
    /// Scripts that live outside the directory: a Lua file, or an HFSM
    /// project (`.json`) whose generated Lua is the script.
    externals: HashMap<String, PathBuf>,
    /// The largest script file, bytes.
    max_bytes: usize,
    /// Projects under `reload`: the hash of the file last read and the Lua
    /// generated from it (generated again only when the file changes).
    generated: HashMap<String, (u64, Script)>,
    /// A copy made for later stores: they watch if this one was watching.
    wants_watch: bool,
}

/// Is `path` an HFSM project (its generated Lua is the script)?
pub fn is_project_path(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "json")
}

/// Read a script file for `name`: a Lua file as it is, a project as the
/// Lua generated from it. `None` when it is gone or unreadable; an error
/// when it is too large or the project does not generate.
pub fn read_script(
    name: &str,
    path: &Path,
    max_bytes: usize,
) -> Option<Result<Script, ScriptError>> {
    let file = path.display().to_string();
    let len = std::fs::metadata(path).ok()?.len();
    if len > max_bytes as u64 {
        return Some(Err(too_large(name, Some(file), len, max_bytes)));
    }
    let raw = std::fs::read_to_string(path).ok()?;
    if !is_project_path(path) {
        return Some(Ok(Script::lua(raw)));
    }
    Some(generate_project(name, &file, &raw))
}

/// The error for a script over the size limit.
pub fn too_large(name: &str, file: Option<String>, len: u64, max: usize) -> ScriptError {
    ScriptError::new(
        ScriptErrorKind::Io,
        name,
        file,
        format!(
            "too large: {}, limit {}",
            human_bytes(len),
            human_bytes(max as u64)
        ),
    )
}

/// `1.1 MB`, `1 MiB`, `640 B`.
pub use protocol::human_bytes;

/// The Lua of a project file's content and its map, or why there is none.
pub fn generate_project(name: &str, file: &str, raw: &str) -> Result<Script, ScriptError> {
    let project = crate::hfsm::Project::from_json(raw, file).map_err(|e| {
        let mut err = ScriptError::new(
            ScriptErrorKind::Syntax,
            name,
            Some(file.to_owned()),
            e.to_string(),
        );
        err.line = u32::try_from(e.line).ok();
        err
    })?;
    let (lua, fragments) = crate::hfsm::codegen::generate_mapped(&project, file).map_err(|e| {
        let first = e
            .findings
            .iter()
            .find(|f| f.severity == crate::hfsm::Severity::Error)
            .map(|f| format!("{}: {}", f.location.describe(), f.message))
            .unwrap_or_default();
        ScriptError::new(
            ScriptErrorKind::Syntax,
            name,
            Some(file.to_owned()),
            format!("{e}: {first}"),
        )
    })?;
    Ok(Script {
        lua,
        map: Some(Arc::new(SourceMap::new(raw, &fragments))),
    })
}

/// Is `name` a valid behavior name (a file name, not a path)?
pub fn valid_name(name: &str) -> bool {
    tc_base::names::ScriptName::is_valid(name)
}

/// `name` as a behavior name, or the error saying what one is.
pub(crate) fn check_name(name: &str) -> Result<(), ScriptError> {
    tc_base::names::ScriptName::new(name)
        .map(|_| ())
        .map_err(|e| ScriptError::new(ScriptErrorKind::Io, name, None, e.to_string()))
}

/// The chunk name used in error messages for `name`.
/// The compiler's own work one script may cost, in instruction
/// equivalents (see [`crate::lua::work`]): ordinary code of a megabyte
/// costs a small part of it; only long jump lists and many gotos in one
/// function count.
pub const COMPILE_WORK: u64 = 16_000_000;

pub fn chunk_name(name: &str) -> String {
    format!("{name}.lua")
}

impl ScriptStore {
    pub fn new(dir: impl Into<PathBuf>, strategy: LoadStrategy) -> Self {
        Self {
            dir: dir.into(),
            strategy,
            entries: HashMap::new(),
            watcher: None,
            externals: HashMap::new(),
            max_bytes: 1 << 20,
            generated: HashMap::new(),
            wants_watch: false,
        }
    }

    /// The largest script file accepted, bytes.
    pub fn set_max_bytes(&mut self, max: usize) {
        self.max_bytes = max;
    }

    /// A copy of the configuration (directory, strategy, external
    /// scripts, size limit, whether to watch) that loads and watches
    /// nothing itself: what [`ScriptStore::fresh`] makes stores from.
    pub fn template(&self) -> ScriptStore {
        let mut store = ScriptStore::new(&self.dir, self.strategy);
        store.externals.clone_from(&self.externals);
        store.max_bytes = self.max_bytes;
        store.wants_watch = self.wants_watch || self.watcher.is_some();
        store
    }

    /// A new store over the same files with nothing loaded, watching if
    /// this one watches (or is a template of one that did): for a fresh
    /// Lua state.
    pub fn fresh(&self) -> notify::Result<ScriptStore> {
        let mut store = self.template();
        if store.wants_watch {
            store.watch()?;
        }
        Ok(store)
    }

    /// Make `name` the script in `path` (outside the directory). A `.json`
    /// path is an HFSM project: its generated Lua is the script, and a
    /// change of the project is generated again. Register before `watch`.
    pub fn register_external(&mut self, name: &str, path: PathBuf) {
        self.externals.insert(name.to_owned(), path);
    }

    fn is_project(&self, name: &str) -> bool {
        self.externals.get(name).is_some_and(|p| is_project_path(p))
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    pub fn strategy(&self) -> LoadStrategy {
        self.strategy
    }

    pub fn path_of(&self, name: &str) -> PathBuf {
        self.externals
            .get(name)
            .cloned()
            .unwrap_or_else(|| self.dir.join(chunk_name(name)))
    }

    /// Start watching the directory for changes (needed for `source` and
    /// `bytecode`; `reload` reads the file on every call anyway).
    pub fn watch(&mut self) -> notify::Result<()> {
        let externals: Vec<(PathBuf, String)> = self
            .externals
            .iter()
            .map(|(name, path)| (path.clone(), name.clone()))
            .collect();
        self.watcher = Some(ScriptWatcher::start(&self.dir, &externals, self.max_bytes)?);
        Ok(())
    }

    pub fn is_watching(&self) -> bool {
        self.watcher.is_some()
    }

    /// The current (last good) source of a loaded behavior.
    pub fn source_of(&self, name: &str) -> Option<Arc<str>> {
        self.entries.get(name).map(|e| Arc::clone(&e.source))
    }

    pub fn version_of(&self, name: &str) -> Option<u32> {
        self.entries.get(name).map(|e| e.version)
    }

    /// Behavior names of the `.lua` files in the directory, sorted (the
    /// HBM terms file is not a behavior).
    pub fn names_on_disk(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.dir)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| crate::lua::watch::behavior_name(&e.path()))
            .filter(|n| valid_name(n) && n != tc_fuzzy::terms::TERMS_FILE)
            .collect();
        names.sort();
        names
    }

    fn file_label(&self, name: &str) -> String {
        self.path_of(name).display().to_string()
    }

    fn compile(
        &self,
        lua: &mlua::Lua,
        name: &str,
        source: &str,
    ) -> Result<mlua::Function, ScriptError> {
        let chunk = chunk_name(name);
        // As `lua` reads a file: no byte-order mark, no shebang line. The
        // compiler's work is bounded by a budget of its own (not the
        // cycle's: a version is never refused for when it came).
        let (compiled, tripped) =
            crate::lua::limits::with_own_budget(lua, COMPILE_WORK, None, || {
                lua.load(crate::lua::syntax::file_text(source))
                    .set_name(format!("@{chunk}"))
                    .set_mode(ChunkMode::Text)
                    .into_function()
            });
        compiled.map_err(|e| {
            let mut error = ScriptError::from_lua(
                &e,
                Some(ScriptErrorKind::Syntax),
                name,
                Some(self.file_label(name)),
                &chunk,
            );
            if tripped.is_some() {
                error.line = None;
                error.message = format!(
                    "too costly to compile (more than {COMPILE_WORK} steps of the compiler's own work: thousands of elseif branches, `and`/`or` terms or gotos in one function?); split the code into functions"
                );
            }
            error
        })
    }

    fn read(&mut self, name: &str) -> Result<Script, ScriptError> {
        check_name(name)?;
        let path = self.path_of(name);
        let file = self.file_label(name);
        let unreadable = |e: String| {
            ScriptError::new(
                ScriptErrorKind::Io,
                name,
                Some(file.clone()),
                format!(
                    "cannot read behavior '{name}': {e} (is it in {}?)",
                    path.parent().unwrap_or(&self.dir).display()
                ),
            )
        };
        let len = std::fs::metadata(&path)
            .map_err(|e| unreadable(e.to_string()))?
            .len();
        if len > self.max_bytes as u64 {
            return Err(too_large(name, Some(file), len, self.max_bytes));
        }
        let raw = std::fs::read_to_string(&path).map_err(|e| unreadable(e.to_string()))?;
        if !self.is_project(name) {
            return Ok(Script::lua(raw));
        }
        // A project is generated again only when its file changed.
        let hash = content_hash(&raw);
        if let Some((h, script)) = self.generated.get(name)
            && *h == hash
        {
            return Ok(script.clone());
        }
        let script = generate_project(name, &file, &raw)?;
        self.generated
            .insert(name.to_owned(), (hash, script.clone()));
        Ok(script)
    }

    fn install(&mut self, lua: &mlua::Lua, name: &str, script: Script) -> Result<u32, ScriptError> {
        let Script { lua: source, map } = script;
        let function = self.compile(lua, name, &source)?;
        let keep = matches!(self.strategy, LoadStrategy::Bytecode).then_some(function);
        let version = self.entries.get(name).map_or(1, |e| e.version + 1);
        self.entries.insert(
            name.to_owned(),
            Entry {
                hash: content_hash(&source),
                source: source.into(),
                function: keep,
                rejected: None,
                version,
                map,
            },
        );
        Ok(version)
    }

    /// Point a runtime error of project `name` at the project file: the
    /// line and column where the failing line of a state's or
    /// transition's code is written, or no line when the error is not in
    /// such code (a line of the generated engine means nothing there).
    pub fn place_error(&self, name: &str, error: &mut ScriptError) {
        let Some(map) = self.entries.get(name).and_then(|e| e.map.as_ref()) else {
            return;
        };
        match error.line.and_then(|l| map.place(l)) {
            Some((line, column)) => {
                error.line = Some(line);
                error.column = Some(column);
            }
            None => {
                error.line = None;
                error.column = None;
            }
        }
    }

    /// A new version offered for `name` (from disk or a push): install it,
    /// or reject it and keep the old one. `None` when nothing changed.
    fn offer(&mut self, lua: &mlua::Lua, name: &str, source: Script) -> Option<ScriptEvent> {
        let hash = content_hash(&source.lua);
        let entry = self.entries.get(name)?;
        if entry.hash == hash || entry.rejected == Some(hash) {
            return None;
        }
        Some(match self.install(lua, name, source) {
            Ok(version) => ScriptEvent::Replaced {
                name: name.to_owned(),
                version,
            },
            Err(error) => {
                if let Some(e) = self.entries.get_mut(name) {
                    e.rejected = Some(hash);
                }
                ScriptEvent::Rejected { error }
            }
        })
    }

    /// The function to call for one run of `name`, per the strategy, and
    /// any event the call caused (a rejected new version under `reload`).
    pub fn chunk(
        &mut self,
        lua: &mlua::Lua,
        name: &str,
    ) -> Result<(mlua::Function, Option<ScriptEvent>), ScriptError> {
        if !self.entries.contains_key(name) {
            let source = self.read(name)?;
            self.install(lua, name, source)?;
        }
        let mut event = None;
        if self.strategy == LoadStrategy::Reload {
            // Read and interpret on every call.
            // Vanished or unreadable: keep running the last good one.
            if let Ok(source) = self.read(name) {
                event = self.offer(lua, name, source);
            }
        }
        let entry = self.entries.get(name).ok_or_else(|| {
            ScriptError::new(ScriptErrorKind::Io, name, None, "behavior not loaded")
        })?;
        let function = if let Some(f) = &entry.function {
            f.clone()
        } else {
            let source = Arc::clone(&entry.source);
            self.compile(lua, name, &source)?
        };
        Ok((function, event))
    }

    /// Apply file changes reported by the watcher (non-blocking).
    pub fn apply_changes(&mut self, lua: &mlua::Lua) -> Vec<ScriptEvent> {
        let changes: Vec<FileChange> = self
            .watcher
            .as_ref()
            .map(ScriptWatcher::drain)
            .unwrap_or_default();
        let mut events = Vec::new();
        for change in changes {
            // Under `reload` the next call would read the file anyway; offering
            // it here as well reports a broken version at once.
            match change.content {
                Some(Ok(source)) => events.extend(self.offer(lua, &change.name, source)),
                Some(Err(error)) if self.entries.contains_key(&change.name) => {
                    events.push(ScriptEvent::Rejected { error });
                }
                None if self.entries.contains_key(&change.name)
                    && !self.path_of(&change.name).exists() =>
                {
                    events.push(ScriptEvent::Removed { name: change.name });
                }
                Some(Err(_)) | None => {}
            }
        }
        events
    }

    /// Where a pushed project `name` is kept: its registered file, else
    /// `<name>.hfsm.json` in the behaviors directory.
    pub fn project_path(&self, name: &str) -> PathBuf {
        match self.externals.get(name) {
            Some(p) if is_project_path(p) => p.clone(),
            _ => self.dir.join(format!("{name}.hfsm.json")),
        }
    }

    /// Replace the HFSM project `name` (a network push): `lua` is what it
    /// generated (validated off the control loop), `project` the file.
    /// The Lua is compiled first; on success the project file is written
    /// atomically and the Lua runs from the next call. On failure nothing
    /// changes, on disk or in memory. Returns the version and the path.
    pub fn replace_project(
        &mut self,
        lua: &mlua::Lua,
        name: &str,
        source: &str,
        project: &PushedProject,
    ) -> Result<(u32, PathBuf), ScriptError> {
        check_name(name)?;
        if project.json.len() > self.max_bytes {
            return Err(too_large(
                name,
                None,
                project.json.len() as u64,
                self.max_bytes,
            ));
        }
        let behavior = self.dir.join(format!("{name}.lua"));
        if !self.is_project(name) && behavior.is_file() {
            // It would stand in for the behavior (every `fuzzy.use` and
            // `setBehavior` of it), and the behavior could not be pushed
            // back until the robot restarted.
            return Err(ScriptError::new(
                ScriptErrorKind::Io,
                name,
                Some(format!("{name}.hfsm.json")),
                format!(
                    "a project cannot be named {name}: this robot has a behavior of that name ({}); rename the project file",
                    behavior.display()
                ),
            ));
        }
        self.compile(lua, name, source)?;
        let path = self.project_path(name);
        write_atomic(&path, project.json.as_bytes()).map_err(|e| {
            ScriptError::new(
                ScriptErrorKind::Io,
                name,
                Some(path.display().to_string()),
                format!("cannot write the project: {e}"),
            )
        })?;
        self.externals.insert(name.to_owned(), path.clone());
        let script = Script {
            lua: source.to_owned(),
            map: Some(Arc::clone(&project.map)),
        };
        self.generated.insert(
            name.to_owned(),
            (content_hash(&project.json), script.clone()),
        );
        let version = self.install(lua, name, script)?;
        Ok((version, path))
    }

    /// Replace `name` with `source` (a network push): compiled first; on
    /// success written to the behaviors directory atomically and used from
    /// the next call. On failure nothing changes.
    pub fn replace(
        &mut self,
        lua: &mlua::Lua,
        name: &str,
        source: &str,
    ) -> Result<u32, ScriptError> {
        check_name(name)?;
        if source.len() > self.max_bytes {
            return Err(too_large(name, None, source.len() as u64, self.max_bytes));
        }
        if self.is_project(name) {
            return Err(ScriptError::new(
                ScriptErrorKind::Io,
                name,
                Some(self.file_label(name)),
                format!(
                    "{name} is this robot's HFSM project ({}): push the project (.hfsm.json), not Lua generated from it",
                    self.file_label(name)
                ),
            ));
        }
        self.compile(lua, name, source)?;
        write_atomic(&self.path_of(name), source.as_bytes()).map_err(|e| {
            ScriptError::new(
                ScriptErrorKind::Io,
                name,
                Some(self.file_label(name)),
                format!("cannot write behavior '{name}': {e}"),
            )
        })?;
        self.install(lua, name, Script::lua(source))
    }
}

/// The script name an HFSM file runs under: its file name without
/// `.hfsm.json` or `.lua` (`attacker.hfsm.json` → `attacker`), reduced to
/// behavior-name characters.
pub fn hfsm_script_name(path: &std::path::Path) -> String {
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = file
        .strip_suffix(".hfsm.json")
        .or_else(|| file.strip_suffix(".json"))
        .or_else(|| file.strip_suffix(".lua"))
        .unwrap_or(&file);
    tc_base::names::ScriptName::sanitized(stem, "hfsm").into_string()
}
