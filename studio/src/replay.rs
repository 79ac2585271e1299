//! Replaying a telemetry recording (the MCAP files `studio record` and the
//! window's Record write): the frames of every robot and the log lines,
//! indexed by receive time, a cursor that plays at a speed or is scrubbed,
//! and the moments worth jumping to (script errors, HFSM transitions).
//!
//! The monitor draws a replayed moment from the same slices it draws live:
//! the frames of the last [`FRAME_BOUNDS`] window up to the cursor.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use protocol::robot_to_studio::LogLine;
use protocol::telemetry::TelemetryView;

use crate::history::{Bounds, FRAME_BOUNDS, LOG_BOUNDS, LogEntry, Sample};

use crate::bookmarks::Bookmark;
pub use crate::marks::Mark;

#[derive(Debug, Clone)]
pub struct Recording {
    pub path: PathBuf,
    /// Frames per robot, by receive time. A robot is keyed by its id; a
    /// second robot with the same id (another address) gets a key of its
    /// own above every id (see `labels`).
    pub robots: BTreeMap<u32, Vec<Sample>>,
    /// The robots whose key is not their id: key → `id@address`.
    pub labels: BTreeMap<u32, String>,
    /// The team and player of each robot whose frames say them
    /// ("home player 2"): how the window names it.
    pub players: BTreeMap<u32, String>,
    /// Why the end of the file could not be read (a recorder that was
    /// killed): what came before it is all there.
    pub damaged: Option<String>,
    /// Log lines of all robots, by receive time.
    pub logs: Vec<LogEntry>,
    pub start_ms: u64,
    pub end_ms: u64,
    /// (time, robot, what) of every automatic mark (see [`crate::marks`]).
    pub marks: Vec<(u64, u32, Mark)>,
    /// The user's bookmarks, as saved in the file (and added since).
    pub bookmarks: Vec<Bookmark>,
}

/// The robot of a topic `/robot/<id>[@<address>]/telemetry` or `…/log`:
/// (its name in the topic, its id, whether it is the log).
fn topic_robot(topic: &str) -> Option<(&str, u32, bool)> {
    let rest = topic.strip_prefix("/robot/")?;
    let (name, kind) = rest.rsplit_once('/')?;
    let id = name
        .split_once('@')
        .map_or(name, |(id, _)| id)
        .parse()
        .ok()?;
    match kind {
        "telemetry" => Some((name, id, false)),
        "log" => Some((name, id, true)),
        _ => None,
    }
}

/// Keys for the robots of a recording: the id, or for `id@address` a
/// key above every id.
#[derive(Default)]
struct Keys {
    by_name: BTreeMap<String, u32>,
    labels: BTreeMap<u32, String>,
}

impl Keys {
    fn key(&mut self, name: &str, id: u32) -> u32 {
        if !name.contains('@') {
            return id;
        }
        if let Some(&k) = self.by_name.get(name) {
            return k;
        }
        let k = u32::MAX - self.by_name.len() as u32;
        self.by_name.insert(name.to_owned(), k);
        self.labels.insert(k, name.to_owned());
        k
    }
}

/// Why a recording cannot be replayed; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{} is not an MCAP recording ({why}); record one with Record or `studio record`", path.display())]
    NotMcap { path: PathBuf, why: String },
    #[error("{}: damaged recording: {why}", path.display())]
    Damaged { path: PathBuf, why: String },
    #[error("{} holds no telemetry ({skipped} other message(s)): record one with Record or `studio record`", path.display())]
    NoTelemetry { path: PathBuf, skipped: usize },
}

impl Recording {
    /// How the window names a robot of the recording: by its team and
    /// player when its frames say them, with its name in the topics
    /// ("home player 2 (robot 3)", "robot 3@127.0.0.1:5000").
    pub fn robot_name(&self, key: u32) -> String {
        let topic = self
            .labels
            .get(&key)
            .map_or_else(|| key.to_string(), Clone::clone);
        match self.players.get(&key) {
            Some(who) => format!("{who} (robot {topic})"),
            None => format!("robot {topic}"),
        }
    }

    /// A recording's bytes, once they are MCAP and decompressing them
    /// costs what such a file may (see
    /// [`runtime::recording::read::check_decompression`]).
    fn read_checked(path: &Path) -> Result<Vec<u8>, OpenError> {
        let bytes = std::fs::read(path).map_err(|source| OpenError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(OpenError::NotMcap {
                path: path.to_path_buf(),
                why: "it does not start with the MCAP magic".into(),
            });
        }
        runtime::recording::read::check_decompression(&bytes).map_err(|why| {
            OpenError::Damaged {
                path: path.to_path_buf(),
                why,
            }
        })?;
        Ok(bytes)
    }

    /// Read a recording; errors name the file and what is wrong with it.
    pub fn open(path: &Path) -> Result<Recording, OpenError> {
        let bytes = Self::read_checked(path)?;
        let stream = mcap::MessageStream::new(&bytes).map_err(|e| OpenError::NotMcap {
            path: path.to_path_buf(),
            why: e.to_string(),
        })?;
        let mut robots: BTreeMap<u32, Vec<Sample>> = BTreeMap::new();
        let mut logs = Vec::new();
        let mut skipped = 0usize;
        let mut keys = Keys::default();
        let mut damaged = None;
        for m in stream {
            let m = match m {
                Ok(m) => m,
                // A recorder killed mid-chunk: keep what came before.
                Err(e) if !robots.is_empty() => {
                    damaged = Some(format!(
                        "the end of the file is damaged ({e}); everything before it was read"
                    ));
                    break;
                }
                Err(e) => {
                    return Err(OpenError::Damaged {
                        path: path.to_path_buf(),
                        why: e.to_string(),
                    });
                }
            };
            let Some((name, id, is_log)) = topic_robot(&m.channel.topic) else {
                skipped += 1;
                continue;
            };
            let robot = keys.key(name, id);
            let received_ms = m.log_time / 1_000_000;
            if is_log {
                match serde_json::from_slice::<LogLine>(&m.data) {
                    Ok(line) => logs.push(LogEntry {
                        received_ms,
                        robot,
                        line,
                    }),
                    Err(_) => skipped += 1,
                }
            } else {
                match serde_json::from_slice::<TelemetryView>(&m.data) {
                    Ok(view) => robots.entry(robot).or_default().push(Sample {
                        received_ms,
                        frame: Arc::new(view),
                    }),
                    Err(_) => skipped += 1,
                }
            }
        }
        if robots.is_empty() {
            return Err(OpenError::NoTelemetry {
                path: path.to_path_buf(),
                skipped,
            });
        }
        for frames in robots.values_mut() {
            frames.sort_by_key(|s| s.received_ms);
        }
        logs.sort_by_key(|l| l.received_ms);
        let start_ms = robots
            .values()
            .filter_map(|f| f.first())
            .map(|s| s.received_ms)
            .min()
            .unwrap_or(0);
        let end_ms = robots
            .values()
            .filter_map(|f| f.last())
            .map(|s| s.received_ms)
            .max()
            .unwrap_or(0);
        let marks = crate::marks::detect(&robots, &logs);
        let players = robots
            .iter()
            .filter_map(|(k, f)| Some((*k, f.iter().find_map(|s| s.frame.team_and_player())?)))
            .collect();
        let bookmarks = crate::bookmarks::read(&bytes);
        Ok(Recording {
            path: path.to_path_buf(),
            robots,
            labels: keys.labels,
            players,
            damaged,
            logs,
            start_ms,
            end_ms,
            marks,
            bookmarks,
        })
    }

    /// A robot's frames in the window that ends at `t_ms` (inclusive):
    /// what its live history held at that moment.
    pub fn frames_at(&self, robot: u32, t_ms: u64, bounds: Bounds) -> &[Sample] {
        let Some(frames) = self.robots.get(&robot) else {
            return &[];
        };
        let hi = frames.partition_point(|s| s.received_ms <= t_ms);
        let lo = frames[..hi].partition_point(|s| s.received_ms + bounds.window_ms < t_ms);
        let lo = lo.max(hi.saturating_sub(bounds.max_samples));
        &frames[lo..hi]
    }

    /// The log lines of the window ending at `t_ms`.
    pub fn logs_at(&self, t_ms: u64) -> &[LogEntry] {
        let hi = self.logs.partition_point(|l| l.received_ms <= t_ms);
        let lo = self.logs[..hi].partition_point(|l| l.received_ms + LOG_BOUNDS.window_ms < t_ms);
        &self.logs[lo.max(hi.saturating_sub(LOG_BOUNDS.max_samples))..hi]
    }

    /// The frame a robot showed at `t_ms`: the last one received by then.
    pub fn frame_at(&self, robot: u32, t_ms: u64) -> Option<&Sample> {
        self.frames_at(robot, t_ms, FRAME_BOUNDS).last()
    }

    /// Every mark's time and kind of `robot` (all robots: None),
    /// bookmarks among them, in time order.
    fn all_marks(&self, robot: Option<u32>) -> impl Iterator<Item = (u64, Mark)> + '_ {
        let mut all: Vec<(u64, Mark)> = self
            .marks
            .iter()
            .filter(|(_, who, _)| robot.is_none_or(|r| r == *who || *who == u32::MAX))
            .map(|(t, _, k)| (*t, *k))
            .chain(self.bookmarks.iter().map(|b| (b.t_ms, Mark::Bookmark)))
            .collect();
        all.sort_unstable();
        all.into_iter()
    }

    /// The first mark after `t_ms` (of `kind`, or of any kind).
    pub fn next_mark(&self, t_ms: u64, kind: Option<Mark>) -> Option<u64> {
        self.next_mark_of(t_ms, kind, None)
    }

    /// The first mark of `robot` (None: any robot) after `t_ms`.
    pub fn next_mark_of(&self, t_ms: u64, kind: Option<Mark>, robot: Option<u32>) -> Option<u64> {
        self.all_marks(robot)
            .find(|(at, k)| *at > t_ms && kind.is_none_or(|want| want == *k))
            .map(|m| m.0)
    }

    /// The last mark before `t_ms` (of `kind`, or of any kind).
    pub fn previous_mark(&self, t_ms: u64, kind: Option<Mark>) -> Option<u64> {
        self.previous_mark_of(t_ms, kind, None)
    }

    /// The last mark of `robot` (None: any robot) before `t_ms`.
    pub fn previous_mark_of(
        &self,
        t_ms: u64,
        kind: Option<Mark>,
        robot: Option<u32>,
    ) -> Option<u64> {
        self.all_marks(robot)
            .filter(|(at, k)| *at < t_ms && kind.is_none_or(|want| want == *k))
            .last()
            .map(|m| m.0)
    }

    /// Add a bookmark at `t_ms` (kept in order); saved by
    /// [`Recording::save_bookmarks`].
    pub fn bookmark(&mut self, t_ms: u64, name: &str) {
        self.bookmarks.push(Bookmark::new(t_ms, name));
        self.bookmarks.sort();
    }

    /// Write the bookmarks into the recording's file.
    pub fn save_bookmarks(&self) -> Result<usize, crate::bookmarks::BookmarkError> {
        crate::bookmarks::save(&self.path, &self.bookmarks)
    }

    pub fn frames(&self) -> usize {
        self.robots.values().map(Vec::len).sum()
    }
}

/// A recording being replayed: the cursor and how it moves.
#[derive(Debug)]
pub struct Replay {
    pub rec: Recording,
    pub cursor_ms: u64,
    pub playing: bool,
    /// 0.25× … 8×.
    pub speed: f64,
    last_tick: Option<Instant>,
    /// The kind of mark the timeline's arrows go to (None: any).
    pub filter: Option<Mark>,
    /// The name the next bookmark gets.
    pub bookmark_name: String,
    /// Bookmarks added or removed since the file was saved.
    pub bookmarks_changed: bool,
    /// Every robot's timeline lanes over the whole recording.
    pub timelines: Vec<(u32, Vec<crate::timeline::Lane>)>,
}

impl Replay {
    pub fn new(rec: Recording) -> Self {
        let timelines = rec
            .robots
            .iter()
            .map(|(id, frames)| (*id, crate::timeline::lanes(frames.iter())))
            .collect();
        Self {
            timelines,
            cursor_ms: rec.start_ms,
            rec,
            playing: false,
            speed: 1.0,
            last_tick: None,
            filter: None,
            bookmark_name: String::new(),
            bookmarks_changed: false,
        }
    }

    pub fn play(&mut self, on: bool) {
        self.playing = on;
        self.last_tick = None;
        if on && self.cursor_ms >= self.rec.end_ms {
            self.cursor_ms = self.rec.start_ms;
        }
    }

    pub fn seek(&mut self, t_ms: u64) {
        self.cursor_ms = t_ms.clamp(self.rec.start_ms, self.rec.end_ms);
        self.last_tick = None;
    }

    /// Advance by the wall time since the last tick, times the speed.
    pub fn tick(&mut self, now: Instant) {
        if !self.playing {
            self.last_tick = None;
            return;
        }
        if let Some(last) = self.last_tick {
            let dt = now.duration_since(last).as_secs_f64() * 1000.0 * self.speed;
            self.cursor_ms = (self.cursor_ms + dt.round() as u64).min(self.rec.end_ms);
            if self.cursor_ms >= self.rec.end_ms {
                self.playing = false;
            }
        }
        self.last_tick = Some(now);
    }

    /// Seconds from the start of the recording.
    pub fn position_s(&self) -> f64 {
        (self.cursor_ms - self.rec.start_ms) as f64 / 1000.0
    }

    pub fn duration_s(&self) -> f64 {
        (self.rec.end_ms - self.rec.start_ms) as f64 / 1000.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Recorder;
    use protocol::robot_to_studio::LogLevel;
    use protocol::telemetry::TelemetryFrame;

    fn view(robot: u32, cycle: u64, path: &str) -> TelemetryView {
        let f = TelemetryFrame {
            robot,
            seq: cycle,
            cycle,
            sent: 1_000_000 + cycle * 100,
            path: Some(path.to_owned()),
            lps: vec![[cycle as f64, 0.0, 0.5, 1.0, 0.0, 0.0]; 7],
            ..TelemetryFrame::default()
        };
        TelemetryView::from(&f)
    }

    #[test]
    fn the_next_mark_of_a_robot_is_its_own() {
        let dir = std::env::temp_dir().join(format!("replay-own-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.mcap");
        let mut rec = Recorder::create(&path).unwrap();
        // Robot 1 changes state once (at cycle 50); robot 2 every cycle.
        for c in 0..100u64 {
            let one = if c < 50 { "A/FaceBall" } else { "A/GoToBall" };
            let two = if c % 2 == 0 { "A/X" } else { "A/Y" };
            rec.telemetry("127.0.0.1:7700", &view(1, c, one), 1_000_000 + c * 100)
                .unwrap();
            rec.telemetry("127.0.0.1:7700", &view(2, c, two), 1_000_000 + c * 100)
                .unwrap();
        }
        rec.finish().unwrap();
        let r = Recording::open(&path).unwrap();
        let t = Some(Mark::Transition);
        assert_eq!(r.next_mark_of(1_000_000, t, Some(1)), Some(1_005_000));
        assert_eq!(r.next_mark_of(1_005_000, t, Some(1)), None);
        assert_eq!(r.previous_mark_of(1_009_900, t, Some(1)), Some(1_005_000));
        // Any robot's: the next cycle.
        assert_eq!(r.next_mark(1_000_000, t), Some(1_000_100));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_recorded_robot_is_named_by_its_team_and_player() {
        let dir = std::env::temp_dir().join(format!("replay-names-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.mcap");
        let mut rec = Recorder::create(&path).unwrap();
        for c in 0..3u64 {
            // Robot 0 of a match: home player 2, then robot 0 of another
            // process (same id, another address), then a robot with no team.
            let mut home = view(0, c, "A/FaceBall");
            home.side = Some("home".into());
            home.player = Some(2);
            rec.telemetry("127.0.0.1:7700", &home, 1_000_000 + c * 100)
                .unwrap();
            let mut away = view(0, c, "A/FaceBall");
            away.side = Some("away".into());
            away.player = Some(4);
            rec.telemetry("127.0.0.1:7701", &away, 1_000_000 + c * 100)
                .unwrap();
            rec.telemetry(
                "127.0.0.1:7702",
                &view(5, c, "A/FaceBall"),
                1_000_000 + c * 100,
            )
            .unwrap();
        }
        rec.finish().unwrap();
        let r = Recording::open(&path).unwrap();
        let names: Vec<String> = r.robots.keys().map(|k| r.robot_name(*k)).collect();
        assert_eq!(
            names,
            [
                "home player 2 (robot 0)",
                "robot 5",
                "away player 4 (robot 0@127.0.0.1:7701)"
            ]
        );
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_recording_reads_back_with_windows_and_marks() {
        let dir = std::env::temp_dir().join(format!("replay-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.mcap");
        let mut rec = Recorder::create(&path).unwrap();
        for c in 0..100u64 {
            let path = if c < 50 { "A/FaceBall" } else { "A/GoToBall" };
            for robot in [1, 2] {
                rec.telemetry("127.0.0.1:7700", &view(robot, c, path), 1_000_005 + c * 100)
                    .unwrap();
            }
            if c == 70 {
                let line = LogLine {
                    t_ms: c * 100,
                    level: LogLevel::Error,
                    behavior: Some("go2ball".into()),
                    text: "go2ball.lua:3: boom".into(),
                };
                rec.log("127.0.0.1:7700", 1, &line, 1_000_005 + c * 100)
                    .unwrap();
            }
        }
        rec.finish().unwrap();
        let r = Recording::open(&path).unwrap();
        assert_eq!(r.frames(), 200);
        assert_eq!((r.start_ms, r.end_ms), (1_000_005, 1_000_005 + 9900));
        // The frame at a time between two arrivals is the earlier one.
        let at = r.frame_at(2, 1_000_005 + 4250).unwrap();
        assert_eq!(at.frame.cycle, 42);
        assert_eq!(*at.frame, view(2, 42, "A/FaceBall"));
        // A short window holds the frames of its last second only.
        let w = r.frames_at(
            1,
            1_000_005 + 4250,
            Bounds {
                window_ms: 1000,
                max_samples: 1000,
            },
        );
        assert_eq!(w.len(), 10);
        assert_eq!(w[0].frame.cycle, 33);
        assert_eq!(
            r.next_mark(r.start_ms, Some(Mark::Transition)),
            Some(1_000_005 + 5000)
        );
        assert_eq!(
            r.next_mark(r.start_ms, Some(Mark::ScriptError)),
            Some(1_000_005 + 7000)
        );
        assert_eq!(r.next_mark(1_000_005 + 7000, Some(Mark::ScriptError)), None);
        assert_eq!(
            r.previous_mark(1_000_005 + 7000, None),
            Some(1_000_005 + 5000)
        );
        assert_eq!(r.logs_at(1_000_005 + 6999).len(), 0);
        assert_eq!(r.logs_at(1_000_005 + 7000).len(), 1);
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_file_that_is_not_a_recording_is_named_in_the_error() {
        let dir = std::env::temp_dir().join(format!("replay-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("notes.mcap");
        std::fs::write(&path, b"hello").unwrap();
        let e = Recording::open(&path).unwrap_err().to_string();
        assert!(e.contains("notes.mcap") && e.contains("not an MCAP"), "{e}");
        let e = Recording::open(&dir.join("missing.mcap"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.mcap"), "{e}");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn playing_moves_the_cursor_at_the_speed_and_stops_at_the_end() {
        let rec = Recording {
            path: PathBuf::new(),
            robots: BTreeMap::new(),
            labels: BTreeMap::new(),
            players: BTreeMap::new(),
            damaged: None,
            logs: Vec::new(),
            start_ms: 1000,
            end_ms: 5000,
            marks: Vec::new(),
            bookmarks: Vec::new(),
        };
        let mut r = Replay::new(rec);
        let t0 = Instant::now();
        r.play(true);
        r.speed = 2.0;
        r.tick(t0);
        r.tick(t0 + std::time::Duration::from_millis(500));
        assert_eq!(r.cursor_ms, 2000);
        r.tick(t0 + std::time::Duration::from_secs(10));
        assert_eq!(r.cursor_ms, 5000);
        assert!(!r.playing);
        r.seek(0);
        assert_eq!(r.cursor_ms, 1000);
    }

    #[test]
    fn bookmarks_survive_a_save_and_an_open_and_the_file_keeps_everything_else() {
        let dir = std::env::temp_dir().join(format!("replay-marks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("b.mcap");
        let mut rec = Recorder::create(&path).unwrap();
        for c in 0..50u64 {
            rec.telemetry(
                "127.0.0.1:7700",
                &view(3, c, "A/FaceBall"),
                2_000_000 + c * 100,
            )
            .unwrap();
        }
        rec.finish().unwrap();
        let mut r = Recording::open(&path).unwrap();
        assert!(r.bookmarks.is_empty());
        r.bookmark(2_000_000 + 1200, "missed kick");
        r.bookmark(2_000_000 + 300, "  ");
        assert_eq!(r.save_bookmarks().unwrap(), 2);
        let again = Recording::open(&path).unwrap();
        assert_eq!(again.frames(), 50, "every frame is still there");
        let names: Vec<(u64, &str)> = again
            .bookmarks
            .iter()
            .map(|b| (b.t_ms - 2_000_000, b.name.as_str()))
            .collect();
        assert_eq!(names, [(300, "bookmark"), (1200, "missed kick")]);
        assert_eq!(
            again.next_mark(again.start_ms + 400, Some(Mark::Bookmark)),
            Some(2_001_200)
        );
        // Any MCAP reader sees the record in the file's summary.
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        assert!(
            summary
                .metadata_indexes
                .iter()
                .any(|m| m.name == crate::bookmarks::METADATA_NAME)
        );
        // Telemetry, set-points and the scene.
        assert_eq!(summary.channels.len(), 3);
        // A second save replaces the bookmarks; it does not add a record.
        let mut again = again;
        again.bookmarks.clear();
        again.bookmark(2_000_000 + 4000, "only this");
        again.save_bookmarks().unwrap();
        let last = Recording::open(&path).unwrap();
        assert_eq!(last.bookmarks.len(), 1);
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        assert_eq!(summary.metadata_indexes.len(), 1);
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_damaged_recording_keeps_its_frames_when_bookmarks_are_saved() {
        let dir = std::env::temp_dir().join(format!("replay-cut-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cut.mcap");
        let mut rec = Recorder::create(&path).unwrap();
        for c in 0..30u64 {
            rec.telemetry(
                "127.0.0.1:7700",
                &view(1, c, "A/FaceBall"),
                3_000_000 + c * 100,
            )
            .unwrap();
        }
        rec.flush().unwrap();
        drop(rec); // killed: no summary, no end magic
        let r = Recording::open(&path).unwrap();
        let mut r = r;
        r.bookmark(3_000_000 + 500, "before the crash");
        r.save_bookmarks().unwrap();
        let back = Recording::open(&path).unwrap();
        assert_eq!(back.frames(), r.frames());
        assert_eq!(back.bookmarks.len(), 1);
        assert!(back.damaged.is_none(), "the rewritten file is whole");
        let _ = std::fs::remove_dir_all(dir);
    }
}
