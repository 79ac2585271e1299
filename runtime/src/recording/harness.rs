//! Recording robots the harness runs (`robot sim --record`, `robot match
//! --record`): per cycle each robot's telemetry, tape and log lines, and
//! the simulator's true state. A recording's clock is the wall clock at
//! its start plus the simulated time, so a match simulated in seconds
//! replays at the pace it was played.

use std::path::{Path, PathBuf};

use protocol::telemetry::TelemetryView;

use crate::cycle::CycleRecord;
use crate::recording::{RecordError, Recorder, RobotInfo};
use crate::robot::Robot;
use crate::sim::World;

/// The address harness robots are recorded under.
pub const SIM_ADDRESS: &str = "sim";

pub struct HarnessRecorder {
    rec: Recorder,
    path: PathBuf,
    start_unix_ms: u64,
}

/// Why a harness recording failed, naming the file.
#[derive(Debug, thiserror::Error)]
#[error("recording {}: {source}", path.display())]
pub struct HarnessRecordError {
    pub path: PathBuf,
    pub source: RecordError,
}

impl HarnessRecorder {
    /// Start a recording at `path` of the world's field, with the
    /// behaviors directory attached.
    pub fn create(
        path: &Path,
        world: &World,
        behaviors: &Path,
    ) -> Result<HarnessRecorder, HarnessRecordError> {
        let err = |source| HarnessRecordError {
            path: path.to_path_buf(),
            source,
        };
        let mut rec = Recorder::create(path).map_err(err)?;
        rec.set_field(world.config.field.clone());
        let start_unix_ms = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_millis() as u64);
        rec.attach_behaviors(behaviors, start_unix_ms)
            .map_err(err)?;
        Ok(HarnessRecorder {
            rec,
            path: path.to_path_buf(),
            start_unix_ms,
        })
    }

    fn err(&self, source: RecordError) -> HarnessRecordError {
        HarnessRecordError {
            path: self.path.clone(),
            source,
        }
    }

    /// Name a robot (with the project file it runs, attached).
    pub fn robot(
        &mut self,
        robot: &Robot,
        project: Option<&Path>,
    ) -> Result<(), HarnessRecordError> {
        let config = &robot.controller().config;
        let project = match project {
            Some(p) => Some(
                self.rec
                    .attach_project(p, self.start_unix_ms)
                    .map_err(|e| self.err(e))?,
            ),
            None => None,
        };
        let info = RobotInfo {
            name: config.id.to_string(),
            id: config.id,
            side: config.team.as_str().into(),
            player: config.player,
            project,
            behavior: config.behavior.clone(),
        };
        self.rec.robot(&info).map_err(|e| self.err(e))
    }

    fn at(&self, t_ms: u64) -> u64 {
        self.start_unix_ms + t_ms
    }

    /// One robot's cycle (the robot records: [`Robot::set_recording`]).
    pub fn cycle(&mut self, robot: &Robot, record: &CycleRecord) -> Result<(), HarnessRecordError> {
        let at = self.at(record.t_ms);
        if let Some(frame) = robot.last_frame() {
            let mut view = TelemetryView::from(frame);
            view.sent_ms = at;
            self.rec
                .telemetry(SIM_ADDRESS, &view, at)
                .map_err(|e| self.err(e))?;
        }
        if let Some(tape) = &record.tape {
            self.rec
                .tape(SIM_ADDRESS, tape, at)
                .map_err(|e| self.err(e))?;
        }
        for line in crate::link::frame::log_lines(record) {
            self.rec
                .log(SIM_ADDRESS, robot.controller().config.id, &line, at)
                .map_err(|e| self.err(e))?;
        }
        Ok(())
    }

    /// The world's true state now.
    pub fn world(&mut self, world: &World) -> Result<(), HarnessRecordError> {
        let snapshot = world.snapshot();
        let at = self.at(snapshot.t_ms);
        self.rec.world(&snapshot, at).map_err(|e| self.err(e))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn finish(self) -> Result<(), HarnessRecordError> {
        let path = self.path;
        self.rec
            .finish()
            .map_err(|source| HarnessRecordError { path, source })
    }
}
