//! Recording telemetry in the MCAP container: one channel per robot
//! (`/robot/<id>/telemetry`, JSON messages with a JSON-Schema, receive time
//! as log time and send time as publish time) and one for its log lines,
//! so recordings open in Foxglove, Lichtblick and `PlotJuggler` too.
//!
//! A robot is its address and its id: each channel's metadata holds the
//! address, and a second robot with an id already recorded (from another
//! address) gets its own topics, `/robot/<id>@<address>/…`. Messages go
//! in chunks, and the open chunk is closed and written at least once a
//! second, so a recorder that is killed loses at most its last second.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::time::{Duration, Instant};

use mcap::records::MessageHeader;
use protocol::robot_to_studio::LogLine;
use protocol::telemetry::TelemetryView;

/// JSON-Schema of the telemetry messages ([`TelemetryView`]).
pub const TELEMETRY_SCHEMA: &str = include_str!("telemetry.schema.json");
pub const LOG_SCHEMA: &str = r#"{"type":"object","properties":{"t_ms":{"type":"integer"},"level":{"type":"string","enum":["print","error","info"]},"behavior":{"type":"string"},"text":{"type":"string"}},"required":["t_ms","level","text"]}"#;

pub struct Recorder {
    writer: mcap::Writer<BufWriter<File>>,
    telemetry_schema: u16,
    log_schema: u16,
    /// By (address, robot id, is log).
    channels: BTreeMap<(String, u32, bool), u16>,
    /// Robot ids seen, with the address that has the plain topic.
    ids: BTreeMap<u32, String>,
    sequence: u32,
    flushed: Instant,
    pub messages: u64,
    /// Moments bookmarked while recording.
    bookmarks: Vec<crate::bookmarks::Bookmark>,
}

/// Why a recording cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("cannot create {}: {source}", path.display())]
    Create {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    #[error("cannot encode a message: {0}")]
    Encode(#[from] serde_json::Error),
}

/// How often the open chunk is written out at least.
const FLUSH_EVERY: Duration = Duration::from_secs(1);

impl Recorder {
    pub fn create(path: &Path) -> Result<Recorder, RecordError> {
        let file = File::create(path).map_err(|source| RecordError::Create {
            path: path.to_path_buf(),
            source,
        })?;
        let mut writer = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .use_chunks(true)
            .chunk_size(Some(256 << 10))
            .create(BufWriter::new(file))?;
        let telemetry_schema = writer.add_schema(
            "thinkingcap.Telemetry",
            "jsonschema",
            TELEMETRY_SCHEMA.as_bytes(),
        )?;
        let log_schema =
            writer.add_schema("thinkingcap.LogLine", "jsonschema", LOG_SCHEMA.as_bytes())?;
        Ok(Recorder {
            writer,
            telemetry_schema,
            log_schema,
            channels: BTreeMap::new(),
            ids: BTreeMap::new(),
            sequence: 0,
            flushed: Instant::now(),
            messages: 0,
            bookmarks: Vec::new(),
        })
    }

    fn channel(&mut self, address: &str, robot: u32, log: bool) -> Result<u16, RecordError> {
        let key = (address.to_owned(), robot, log);
        if let Some(&c) = self.channels.get(&key) {
            return Ok(c);
        }
        let owner = self.ids.entry(robot).or_insert_with(|| address.to_owned());
        let name = if owner == address {
            robot.to_string()
        } else {
            format!("{robot}@{address}")
        };
        let (topic, schema) = if log {
            (format!("/robot/{name}/log"), self.log_schema)
        } else {
            (format!("/robot/{name}/telemetry"), self.telemetry_schema)
        };
        let metadata = BTreeMap::from([
            ("address".to_owned(), address.to_owned()),
            ("robot_id".to_owned(), robot.to_string()),
        ]);
        let c = self.writer.add_channel(schema, &topic, "json", &metadata)?;
        self.channels.insert(key, c);
        Ok(c)
    }

    fn write(
        &mut self,
        channel: u16,
        log_time_ns: u64,
        publish_time_ns: u64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        self.sequence += 1;
        self.writer.write_to_known_channel(
            &MessageHeader {
                channel_id: channel,
                sequence: self.sequence,
                log_time: log_time_ns,
                publish_time: publish_time_ns,
            },
            data,
        )?;
        self.messages += 1;
        if self.flushed.elapsed() >= FLUSH_EVERY {
            self.flush()?;
        }
        Ok(())
    }

    /// Close the open chunk and write it to the file.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.writer.flush()?;
        self.flushed = Instant::now();
        Ok(())
    }

    /// A frame as received from `address` (`received_ms` since the Unix epoch).
    pub fn telemetry(
        &mut self,
        address: &str,
        view: &TelemetryView,
        received_ms: u64,
    ) -> Result<(), RecordError> {
        let c = self.channel(address, view.robot, false)?;
        let data = serde_json::to_vec(view)?;
        self.write(c, received_ms * 1_000_000, view.sent_ms * 1_000_000, &data)
    }

    pub fn log(
        &mut self,
        address: &str,
        robot: u32,
        line: &LogLine,
        received_ms: u64,
    ) -> Result<(), RecordError> {
        let c = self.channel(address, robot, true)?;
        let data = serde_json::to_vec(line)?;
        self.write(c, received_ms * 1_000_000, received_ms * 1_000_000, &data)
    }

    /// Bookmark a moment (`t_ms` since the Unix epoch); the bookmarks go
    /// into the file's metadata when it is finished.
    pub fn bookmark(&mut self, t_ms: u64, name: &str) {
        if self.bookmarks.len() < crate::bookmarks::MAX_BOOKMARKS {
            self.bookmarks
                .push(crate::bookmarks::Bookmark::new(t_ms, name));
        }
    }

    pub fn finish(mut self) -> Result<(), RecordError> {
        if !self.bookmarks.is_empty() {
            self.bookmarks.sort();
            self.writer
                .write_metadata(&crate::bookmarks::to_metadata(&self.bookmarks))?;
        }
        self.writer.finish()?;
        Ok(())
    }
}
