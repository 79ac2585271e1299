//! The recorder of a studio session: one MCAP file fed by every
//! connection's worker (on the network threads, so a recording does not
//! depend on the window being drawn). The lock is taken per message by a
//! worker and briefly by the window for the status line, never while
//! drawing.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use protocol::robot_to_studio::LogLine;
use protocol::telemetry::TelemetryView;

use crate::record::{RecordError, Recorder};

/// A recording in progress.
struct Sink {
    recorder: Recorder,
    path: PathBuf,
    started: Instant,
    /// The first write error; it ends the recording's writes.
    error: Option<String>,
}

/// What the status line shows about the recording.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingStatus {
    pub path: PathBuf,
    pub elapsed: Duration,
    pub messages: u64,
    pub error: Option<String>,
}

/// A finished recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    pub path: PathBuf,
    pub messages: u64,
    pub seconds: f64,
}

impl fmt::Display for Recorded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "recorded {} message(s) in {:.0} s to {}",
            self.messages,
            self.seconds,
            self.path.display()
        )
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    #[error("already recording to {}", .0.display())]
    AlreadyRecording(PathBuf),
    #[error("not recording")]
    NotRecording,
    #[error("cannot create the folder {}: {source}", path.display())]
    Folder {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{0}")]
    Create(RecordError),
    #[error("cannot finish {}: {source}", path.display())]
    Finish { path: PathBuf, source: RecordError },
    /// A write failed during the recording (the file has what came before).
    #[error("{0}")]
    Write(String),
}

/// The session's recorder, shared by the fleet and its workers (cheap to
/// clone: every clone is the same recorder).
#[derive(Clone, Default)]
pub struct Recording {
    sink: Arc<Mutex<Option<Sink>>>,
}

impl Recording {
    fn lock(&self) -> MutexGuard<'_, Option<Sink>> {
        self.sink.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Start recording to `path` (its folder is created).
    pub fn start(&self, path: &Path) -> Result<(), RecordingError> {
        let mut guard = self.lock();
        if let Some(s) = guard.as_ref() {
            return Err(RecordingError::AlreadyRecording(s.path.clone()));
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| RecordingError::Folder {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        let recorder = Recorder::create(path).map_err(RecordingError::Create)?;
        *guard = Some(Sink {
            recorder,
            path: path.to_path_buf(),
            started: Instant::now(),
            error: None,
        });
        Ok(())
    }

    /// Finish the recording; what was written, or the write error that
    /// cut it short.
    pub fn stop(&self) -> Result<Recorded, RecordingError> {
        let sink = self.lock().take().ok_or(RecordingError::NotRecording)?;
        let Sink {
            recorder,
            path,
            started,
            error,
        } = sink;
        let messages = recorder.messages;
        recorder.finish().map_err(|source| RecordingError::Finish {
            path: path.clone(),
            source,
        })?;
        if let Some(e) = error {
            return Err(RecordingError::Write(e));
        }
        Ok(Recorded {
            path,
            messages,
            seconds: started.elapsed().as_secs_f64(),
        })
    }

    pub fn status(&self) -> Option<RecordingStatus> {
        self.lock().as_ref().map(|s| RecordingStatus {
            path: s.path.clone(),
            elapsed: s.started.elapsed(),
            messages: s.recorder.messages,
            error: s.error.clone(),
        })
    }

    /// Bookmark this moment of the recording (saved in the file when it
    /// ends); the moment, ms since the Unix epoch.
    pub fn bookmark(&self, name: &str) -> Result<u64, RecordingError> {
        let mut guard = self.lock();
        let sink = guard.as_mut().ok_or(RecordingError::NotRecording)?;
        let now = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_millis() as u64);
        sink.recorder.bookmark(now, name);
        Ok(now)
    }

    pub fn is_recording(&self) -> bool {
        self.lock().is_some()
    }

    /// A frame from the robot at `from`, if a recording runs.
    pub fn telemetry(&self, from: &str, view: &TelemetryView, received_ms: u64) {
        self.write(|r| r.telemetry(from, view, received_ms));
    }

    /// A cycle's tape from the robot at `from`, if a recording runs.
    pub fn tape(&self, from: &str, tape: &protocol::tape::CycleTape, received_ms: u64) {
        self.write(|r| r.tape(from, tape, received_ms));
    }

    /// A log line of robot `robot` at `from`, if a recording runs.
    pub fn log(&self, from: &str, robot: u32, line: &LogLine, received_ms: u64) {
        self.write(|r| r.log(from, robot, line, received_ms));
    }

    /// A write error ends the recording's writes and is shown.
    fn write(&self, f: impl FnOnce(&mut Recorder) -> Result<(), RecordError>) {
        let mut guard = self.lock();
        if let Some(sink) = guard.as_mut()
            && sink.error.is_none()
            && let Err(e) = f(&mut sink.recorder)
        {
            sink.error = Some(format!("cannot write {}: {e}", sink.path.display()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use protocol::robot_to_studio::LogLevel;
    use protocol::telemetry::TelemetryFrame;

    fn line(text: &str) -> LogLine {
        LogLine {
            t_ms: 1,
            level: LogLevel::Print,
            behavior: None,
            text: text.into(),
        }
    }

    #[test]
    fn a_recording_counts_what_it_wrote_and_refuses_a_second_start() {
        let dir = std::env::temp_dir().join(format!("tc-recording-{}", std::process::id()));
        let path = dir.join("nested").join("r.mcap");
        let rec = Recording::default();
        assert!(matches!(rec.stop(), Err(RecordingError::NotRecording)));
        rec.log("x", 1, &line("ignored"), 5);
        rec.start(&path).unwrap();
        assert!(matches!(
            rec.start(&path),
            Err(RecordingError::AlreadyRecording(p)) if p == path
        ));
        let frame = TelemetryFrame {
            robot: 1,
            lps: vec![[0.0; 6]; 7],
            ..TelemetryFrame::default()
        };
        rec.telemetry("127.0.0.1:1", &TelemetryView::from(&frame), 9);
        rec.log("127.0.0.1:1", 1, &line("a"), 10);
        rec.log("127.0.0.1:1", 1, &line("b"), 11);
        // A frame is its telemetry, its set-points and the robot in the
        // scene (the first one draws the field too): 4, and 2 log lines.
        assert_eq!(rec.status().map(|s| s.messages), Some(6));
        let at = rec.bookmark("the keeper dives").unwrap();
        let done = rec.stop().unwrap();
        assert_eq!(done.messages, 6);
        assert!(done.to_string().starts_with("recorded 6 message(s)"));
        assert!(!rec.is_recording());
        let r = crate::replay::Recording::open(&path).unwrap();
        assert_eq!(r.frames(), 1);
        assert_eq!(r.logs_at(11).len(), 2);
        // A bookmark made while recording is in the file.
        assert_eq!(r.bookmarks.len(), 1);
        assert_eq!(
            (r.bookmarks[0].t_ms, r.bookmarks[0].name.as_str()),
            (at, "the keeper dives")
        );
        assert!(matches!(
            rec.bookmark("x"),
            Err(RecordingError::NotRecording)
        ));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_recording_where_no_file_can_be_made_says_why() {
        let rec = Recording::default();
        let e = rec
            .start(Path::new("/proc/no/such/dir/r.mcap"))
            .unwrap_err();
        assert!(e.to_string().contains("/proc/no/such/dir"), "{e}");
        assert!(!rec.is_recording());
    }
}
