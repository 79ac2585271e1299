//! Recording in the MCAP container: the layout is the runtime's
//! ([`runtime::recording`]: telemetry, log lines, tapes, set-points and
//! the Foxglove scene per robot); this adds the user's bookmarks, written
//! into the file's metadata when it is finished.

use std::path::Path;

use protocol::robot_to_studio::LogLine;
use protocol::tape::CycleTape;
use protocol::telemetry::TelemetryView;

pub use runtime::recording::{LOG_SCHEMA, RecordError, TELEMETRY_SCHEMA};

pub struct Recorder {
    inner: runtime::recording::Recorder,
    pub messages: u64,
    /// Moments bookmarked while recording.
    bookmarks: Vec<crate::bookmarks::Bookmark>,
}

impl Recorder {
    pub fn create(path: &Path) -> Result<Recorder, RecordError> {
        Ok(Recorder {
            inner: runtime::recording::Recorder::create(path)?,
            messages: 0,
            bookmarks: Vec::new(),
        })
    }

    /// Close the open chunk and write it to the file.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.inner.flush()
    }

    /// A frame as received from `address` (`received_ms` since the Unix epoch).
    pub fn telemetry(
        &mut self,
        address: &str,
        view: &TelemetryView,
        received_ms: u64,
    ) -> Result<(), RecordError> {
        let r = self.inner.telemetry(address, view, received_ms);
        self.messages = self.inner.messages;
        r
    }

    pub fn log(
        &mut self,
        address: &str,
        robot: u32,
        line: &LogLine,
        received_ms: u64,
    ) -> Result<(), RecordError> {
        let r = self.inner.log(address, robot, line, received_ms);
        self.messages = self.inner.messages;
        r
    }

    /// A cycle's tape as received from `address`.
    pub fn tape(
        &mut self,
        address: &str,
        tape: &CycleTape,
        received_ms: u64,
    ) -> Result<(), RecordError> {
        let r = self.inner.tape(address, tape, received_ms);
        self.messages = self.inner.messages;
        r
    }

    /// The runtime's recorder (robot metadata, attachments).
    pub fn inner_mut(&mut self) -> &mut runtime::recording::Recorder {
        &mut self.inner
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
            self.inner
                .metadata(&crate::bookmarks::to_metadata(&self.bookmarks))?;
        }
        self.inner.finish()
    }
}
