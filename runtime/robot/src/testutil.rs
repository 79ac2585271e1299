//! Helpers for tests: a temporary behaviors directory and a robot on the
//! simulated field driven cycle by cycle.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::cycle::{Controller, ControllerConfig, CycleRecord};
use crate::game::Team;
use crate::geometry::{Point, Pose};
use crate::lua::{LoadStrategy, ScriptStore};
use crate::sim::{SimConfig, World};

/// A directory removed when dropped.
pub struct TempDir(PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        static N: AtomicU64 = AtomicU64::new(0);
        let dir = std::env::temp_dir().join(format!(
            "tcs-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        Self(dir)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }

    /// Write a file whole (atomically, as the studio's push and editors'
    /// safe save do): a watcher never sees it half written.
    pub fn write(&self, name: &str, content: &str) {
        crate::fsutil::write_atomic(&self.0.join(name), content.as_bytes())
            .expect("write temp file");
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// One robot in a world, with behaviors from a temporary directory.
pub struct Rig {
    pub dir: TempDir,
    pub world: World,
    pub ctl: Controller,
}

pub struct RigOptions<'a> {
    pub files: &'a [(&'a str, &'a str)],
    pub behavior: &'a str,
    pub strategy: LoadStrategy,
    pub watch: bool,
    pub robot: Pose,
    pub ball: Point<crate::geometry::Field>,
    pub seed: u64,
    pub config: ControllerConfig,
    /// Play as player 1 (the goalkeeper).
    pub player_one: bool,
    /// An HFSM file (name, content) written to the directory and run as the
    /// high-level step.
    pub hfsm: Option<(&'a str, &'a str)>,
}

impl Default for RigOptions<'_> {
    fn default() -> Self {
        Self {
            files: &[],
            behavior: "b",
            strategy: LoadStrategy::Bytecode,
            watch: false,
            robot: Pose::new(-1000.0, 0.0, 0.0),
            ball: Point::new(0.0, 0.0),
            seed: 1,
            config: ControllerConfig::default(),
            player_one: false,
            hfsm: None,
        }
    }
}

impl Rig {
    pub fn new(opts: RigOptions<'_>) -> Self {
        let dir = TempDir::new("rig");
        for (name, content) in opts.files {
            dir.write(name, content);
        }
        let mut world = World::new(SimConfig::default(), opts.seed);
        // The rig's robot plays for the home team; its options are in that
        // team's field frame.
        let frame = Team::Home.frame();
        world.add_robot(Team::Home, 2, frame.pose_to_world(opts.robot));
        world.place_ball(frame.point_to_world(opts.ball));
        let mut store = ScriptStore::new(dir.path(), opts.strategy);
        let mut high_level = opts.config.high_level.clone();
        if let Some((file, content)) = opts.hfsm {
            dir.write(file, content);
            let path = dir.path().join(file);
            let name = crate::lua::scripts::hfsm_script_name(&path);
            store.register_external(&name, path);
            high_level = Some(name);
        }
        if opts.watch {
            store.watch().expect("watch");
        }
        let config = ControllerConfig {
            behavior: opts.behavior.to_owned(),
            seed: opts.seed,
            player: if opts.player_one {
                1
            } else {
                opts.config.player
            },
            high_level,
            ..opts.config
        };
        let ctl = Controller::new(config, store).expect("controller");
        Self { dir, world, ctl }
    }

    /// One control cycle, then one period of physics.
    pub fn cycle(&mut self) -> CycleRecord {
        let record = {
            let mut body = self.world.body(0);
            self.ctl.cycle(&mut body)
        };
        self.world
            .advance(self.ctl.config.period_ms as f64 / 1000.0);
        record
    }

    pub fn cycles(&mut self, n: usize) -> Vec<CycleRecord> {
        (0..n).map(|_| self.cycle()).collect()
    }
}

/// The repository's behaviors.
pub fn behaviors_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../behaviors")
}

/// `files` as the (name, content) pairs [`RigOptions::files`] takes.
pub fn borrowed(files: &[(String, String)]) -> Vec<(&str, &str)> {
    files
        .iter()
        .map(|(name, text)| (name.as_str(), text.as_str()))
        .collect()
}

/// Every `.lua` file of `dir`: its file name and content.
pub fn lua_files(dir: &Path) -> Vec<(String, String)> {
    let mut files: Vec<(String, String)> = std::fs::read_dir(dir)
        .expect("read the behaviors directory")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "lua"))
        .map(|p| {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            let text = std::fs::read_to_string(&p).expect("read a behavior");
            (name.unwrap_or_default(), text)
        })
        .collect();
    files.sort();
    files
}
