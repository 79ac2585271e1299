//! Recording telemetry in the MCAP container: one channel per robot
//! (`/robot/<id>/telemetry`, JSON messages with a JSON-Schema, receive time
//! as log time and send time as publish time) and one for its log lines,
//! so recordings open in Foxglove, Lichtblick and `PlotJuggler` too.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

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
    channels: BTreeMap<(u32, bool), u16>,
    sequence: u32,
    pub messages: u64,
}

impl Recorder {
    pub fn create(path: &Path) -> anyhow::Result<Recorder> {
        let file = File::create(path)
            .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", path.display()))?;
        let mut writer = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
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
            sequence: 0,
            messages: 0,
        })
    }

    fn channel(&mut self, robot: u32, log: bool) -> anyhow::Result<u16> {
        if let Some(&c) = self.channels.get(&(robot, log)) {
            return Ok(c);
        }
        let (topic, schema) = if log {
            (format!("/robot/{robot}/log"), self.log_schema)
        } else {
            (format!("/robot/{robot}/telemetry"), self.telemetry_schema)
        };
        let c = self
            .writer
            .add_channel(schema, &topic, "json", &BTreeMap::new())?;
        self.channels.insert((robot, log), c);
        Ok(c)
    }

    fn write(
        &mut self,
        channel: u16,
        log_time_ns: u64,
        publish_time_ns: u64,
        data: &[u8],
    ) -> anyhow::Result<()> {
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
        Ok(())
    }

    /// A frame as received (`received_ms` since the Unix epoch).
    pub fn telemetry(&mut self, view: &TelemetryView, received_ms: u64) -> anyhow::Result<()> {
        let c = self.channel(view.robot, false)?;
        let data = serde_json::to_vec(view)?;
        self.write(c, received_ms * 1_000_000, view.sent_ms * 1_000_000, &data)
    }

    pub fn log(&mut self, robot: u32, line: &LogLine, received_ms: u64) -> anyhow::Result<()> {
        let c = self.channel(robot, true)?;
        let data = serde_json::to_vec(line)?;
        self.write(c, received_ms * 1_000_000, received_ms * 1_000_000, &data)
    }

    pub fn finish(mut self) -> anyhow::Result<()> {
        self.writer.finish()?;
        Ok(())
    }
}
