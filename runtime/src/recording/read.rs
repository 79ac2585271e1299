//! Reading what a recording holds for re-running it: each robot's tapes,
//! the simulator's world snapshots, the robots' metadata and the attached
//! scripts. A damaged end (a recorder that was killed) keeps what came
//! before it and says so.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mcap::read::{LinearReader, Options};
use mcap::records::Record;
use protocol::tape::CycleTape;

use crate::recording::{ROBOT_METADATA, RobotInfo};
use crate::sim::snapshot::{WORLD_TOPIC, WorldSnapshot};

/// One robot's tapes, in recorded order.
#[derive(Debug, Clone, Default)]
pub struct RobotTapes {
    /// Its name in the topics (`3`, `3@address`).
    pub name: String,
    pub id: u32,
    /// (log time in ms, tape).
    pub tapes: Vec<(u64, CycleTape)>,
}

/// What a recording holds for a re-run.
#[derive(Debug, Clone, Default)]
pub struct TapeFile {
    pub path: PathBuf,
    /// By name in the topics.
    pub robots: BTreeMap<String, RobotTapes>,
    /// The simulator's true state, (log time ms, snapshot), when the
    /// recording came from the simulator.
    pub world: Vec<(u64, WorldSnapshot)>,
    pub infos: Vec<RobotInfo>,
    /// Attached files by name (`behaviors/go2ball.lua`, `projects/…`).
    pub attachments: BTreeMap<String, Vec<u8>>,
    /// Why the end of the file could not be read, if it could not.
    pub damaged: Option<String>,
    /// Tapes that could not be read (skipped).
    pub bad_tapes: usize,
    /// The first and the last log time in the file, ms (of the whole
    /// file, also when only a window of it was read).
    pub start_ms: u64,
    pub end_ms: u64,
}

/// Why a recording cannot be re-run; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{} is not an MCAP recording ({why})", path.display())]
    NotMcap { path: PathBuf, why: String },
    #[error("{} is refused: {why}", path.display())]
    TooCostly { path: PathBuf, why: String },
}

/// The most a chunk of a recording may say it holds uncompressed (the
/// recorder closes its chunks at 1 MiB).
pub const MAX_CHUNK_BYTES: u64 = 64 << 20;
/// The most all chunks of a recording may hold uncompressed, as a
/// multiple of the file's size (JSON telemetry compresses about tenfold),
/// beyond a floor of [`MAX_CHUNK_BYTES`].
pub const MAX_EXPANSION: u64 = 200;

/// Check what decompressing `bytes` (an MCAP file) would cost before any
/// of it is decompressed: every chunk's declared size within
/// [`MAX_CHUNK_BYTES`], all of them within [`MAX_EXPANSION`] times the
/// file. A recording comes from anywhere; a chunk of a few kilobytes can
/// declare gigabytes of zeros. Why not, if not.
pub fn check_decompression(bytes: &[u8]) -> Result<(), String> {
    let Ok(reader) = LinearReader::new_with_options(bytes, Options::IgnoreEndMagic.into()) else {
        return Ok(()); // not MCAP: the reader says so
    };
    let budget = (bytes.len() as u64)
        .saturating_mul(MAX_EXPANSION)
        .max(MAX_CHUNK_BYTES);
    let mut total = 0u64;
    for (k, record) in reader.enumerate() {
        let Ok(Record::Chunk { header, .. }) = record else {
            if record.is_err() {
                break; // damaged: the reader keeps what comes before
            }
            continue;
        };
        if header.uncompressed_size > MAX_CHUNK_BYTES {
            return Err(format!(
                "its record {} is a chunk that says it holds {} bytes uncompressed (at most {MAX_CHUNK_BYTES}): a damaged or hostile file",
                k + 1,
                header.uncompressed_size
            ));
        }
        total = total.saturating_add(header.uncompressed_size);
        if total > budget {
            return Err(format!(
                "its chunks say they hold over {budget} bytes uncompressed, more than {MAX_EXPANSION} times the file's {} bytes: a damaged or hostile file",
                bytes.len()
            ));
        }
    }
    Ok(())
}

/// The robot of a tape topic `/robot/<name>/tape`.
fn tape_robot(topic: &str) -> Option<&str> {
    topic.strip_prefix("/robot/")?.strip_suffix("/tape")
}

impl TapeFile {
    /// Read the tapes of the robots `want` accepts (by name in the
    /// topics), the world snapshots, metadata and attachments.
    pub fn open(path: &Path, want: impl Fn(&str) -> bool) -> Result<TapeFile, ReadError> {
        let bytes = std::fs::read(path).map_err(|source| ReadError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_bytes(path, &bytes, want)
    }

    /// Read only what lies between `from_s` and `to_s` seconds from the
    /// start of the recording (a moment needs a few seconds of it, not
    /// the whole of a long match).
    pub fn open_window(path: &Path, from_s: f64, to_s: f64) -> Result<TapeFile, ReadError> {
        let bytes = std::fs::read(path).map_err(|source| ReadError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let window = Some((
            (from_s.max(0.0) * 1000.0) as u64,
            (to_s.max(0.0) * 1000.0) as u64,
        ));
        Self::read(path, &bytes, &|_: &str| true, window)
    }

    pub fn from_bytes(
        path: &Path,
        bytes: &[u8],
        want: impl Fn(&str) -> bool,
    ) -> Result<TapeFile, ReadError> {
        Self::read(path, bytes, &want, None)
    }

    fn read(
        path: &Path,
        bytes: &[u8],
        want: &dyn Fn(&str) -> bool,
        window: Option<(u64, u64)>,
    ) -> Result<TapeFile, ReadError> {
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(ReadError::NotMcap {
                path: path.to_path_buf(),
                why: "it does not start with the MCAP magic".into(),
            });
        }
        check_decompression(bytes).map_err(|why| ReadError::TooCostly {
            path: path.to_path_buf(),
            why,
        })?;
        let mut file = TapeFile {
            path: path.to_path_buf(),
            start_ms: u64::MAX,
            ..TapeFile::default()
        };
        let stream = mcap::MessageStream::new_with_options(bytes, Options::IgnoreEndMagic.into())
            .map_err(|e| ReadError::NotMcap {
            path: path.to_path_buf(),
            why: e.to_string(),
        })?;
        for m in stream {
            let m = match m {
                Ok(m) => m,
                Err(e) => {
                    file.damaged = Some(e.to_string());
                    break;
                }
            };
            let t_ms = m.log_time / 1_000_000;
            file.start_ms = file.start_ms.min(t_ms);
            file.end_ms = file.end_ms.max(t_ms);
            if let Some((from, to)) = window {
                let since = t_ms.saturating_sub(file.start_ms);
                if since < from || since > to {
                    continue;
                }
            }
            if m.channel.topic == WORLD_TOPIC {
                match serde_json::from_slice(&m.data) {
                    Ok(s) => file.world.push((t_ms, s)),
                    Err(_) => file.bad_tapes += 1,
                }
                continue;
            }
            let Some(name) = tape_robot(&m.channel.topic) else {
                continue;
            };
            if !want(name) {
                continue;
            }
            match serde_json::from_slice::<CycleTape>(&m.data) {
                Ok(tape) => {
                    let entry = file
                        .robots
                        .entry(name.to_owned())
                        .or_insert_with(|| RobotTapes {
                            name: name.to_owned(),
                            id: tape.robot,
                            tapes: Vec::new(),
                        });
                    entry.tapes.push((t_ms, tape));
                }
                Err(_) => file.bad_tapes += 1,
            }
        }
        if file.start_ms == u64::MAX {
            file.start_ms = 0;
        }
        if let Ok(reader) = LinearReader::new_with_options(bytes, Options::IgnoreEndMagic.into()) {
            for record in reader {
                match record {
                    Ok(Record::Metadata(m)) if m.name == ROBOT_METADATA => {
                        file.infos.extend(RobotInfo::from_metadata(&m.metadata));
                    }
                    Ok(Record::Attachment { header, data, .. }) => {
                        file.attachments.insert(header.name, data.into_owned());
                    }
                    Ok(_) => {}
                    Err(_) => break,
                }
            }
        }
        Ok(file)
    }

    /// The robot named `name` or with id `name`; with None, the only
    /// robot (or the first, with the names to choose from).
    pub fn robot(&self, name: Option<&str>) -> Result<&RobotTapes, String> {
        let known = || self.robots.keys().cloned().collect::<Vec<_>>().join(", ");
        if self.robots.is_empty() {
            return Err(format!(
                "{} holds no tapes (record with `robot sim --record`, `robot match --record`, `studio record` or the window's Record, version 5 or later)",
                self.path.display()
            ));
        }
        match name {
            None => self
                .robots
                .values()
                .next()
                .ok_or_else(|| "no robot".to_owned()),
            Some(n) => self.robots.get(n).ok_or_else(|| {
                format!(
                    "{} has no robot {n} (it has {})",
                    self.path.display(),
                    known()
                )
            }),
        }
    }

    /// The metadata of the robot named `name`.
    pub fn info(&self, name: &str) -> Option<&RobotInfo> {
        self.infos.iter().find(|i| i.name == name)
    }

    /// The world snapshot at or just before `t_ms` (log time).
    pub fn world_at(&self, t_ms: u64) -> Option<&WorldSnapshot> {
        let i = self.world.partition_point(|(t, _)| *t <= t_ms);
        i.checked_sub(1).map(|i| &self.world[i].1)
    }
}
