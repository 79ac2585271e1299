//! "Replay with my edits" without UI: the window's open project and
//! behaviors (saved or not) written into a folder of their own, re-run on
//! a recording's tapes on a worker thread ([`runtime::whatif::replay`]),
//! and what the timeline and the monitor need of the result — the
//! replayed decisions as lanes, the divergences, the recorded and the
//! replayed decision at a moment. Open loop: the recorded world does not
//! react to the replayed decisions.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;

use protocol::tape::TapeDecision;
use runtime::whatif::replay::{ReplayOptions, ReplayReport, replay_diff};

use crate::timeline::{GAP_MS, Lane, drop_empty, extend};

/// The working copy, written for a replay (removed when dropped).
pub struct WorkingCopy {
    pub dir: PathBuf,
    pub behaviors: PathBuf,
    pub project: PathBuf,
}

impl WorkingCopy {
    /// Keep the folder (someone else removes it): its path.
    pub fn keep(mut self) -> PathBuf {
        std::mem::take(&mut self.dir)
    }
}

impl Drop for WorkingCopy {
    fn drop(&mut self) {
        if !self.dir.as_os_str().is_empty() {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// Write `project_json` (as `project_file`) and the behaviors of
/// `behaviors_dir`, with `unsaved` (name, text) in place of their files,
/// into a fresh folder.
pub fn working_copy(
    project_file: &str,
    project_json: &str,
    behaviors_dir: &Path,
    unsaved: &[(String, String)],
) -> Result<WorkingCopy, String> {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!("tc-whatif-{}-{nanos}", std::process::id()));
    let copy = WorkingCopy {
        behaviors: dir.join("behaviors"),
        project: dir.join(project_file),
        dir,
    };
    runtime::embedded::copy_behaviors(behaviors_dir, &copy.behaviors).map_err(|e| {
        format!(
            "cannot copy the behaviors of {} for the replay: {e}",
            behaviors_dir.display()
        )
    })?;
    for (name, text) in unsaved {
        std::fs::write(copy.behaviors.join(format!("{name}.lua")), text)
            .map_err(|e| format!("cannot write {name}.lua for the replay: {e}"))?;
    }
    std::fs::write(&copy.project, project_json)
        .map_err(|e| format!("cannot write {project_file} for the replay: {e}"))?;
    Ok(copy)
}

/// One replayed cycle, beside the recorded one.
#[derive(Debug, Clone, PartialEq)]
pub struct Compared {
    /// Log time in the recording, ms.
    pub at_ms: u64,
    pub cycle: u64,
    pub recorded: TapeDecision,
    pub replayed: TapeDecision,
    pub differs: Vec<&'static str>,
}

/// A finished replay with the user's edits.
#[derive(Debug, Clone)]
pub struct WhatIf {
    /// The replayed robot's key in the recording.
    pub robot: u32,
    pub report: ReplayReport,
    pub cycles: Vec<Compared>,
    /// The replayed decisions as lanes: HFSM levels, behavior, and where
    /// they part from the recorded ones.
    pub lanes: Vec<Lane>,
    /// Where a stretch of divergence starts (log time, ms).
    pub divergences: Vec<u64>,
}

/// A replay running on its worker thread.
pub struct WhatIfJob {
    pub robot: u32,
    pub done: Arc<AtomicU64>,
    pub total: u64,
    result: mpsc::Receiver<Result<WhatIf, String>>,
}

impl WhatIfJob {
    /// Start replaying robot `name` (key `robot`) of `recording` with the
    /// working copy.
    pub fn start(
        recording: &Path,
        robot: u32,
        name: &str,
        copy: WorkingCopy,
    ) -> Result<WhatIfJob, String> {
        let want = name.to_owned();
        let file = runtime::recording::read::TapeFile::open(recording, |n| n == want)
            .map_err(|e| e.to_string())?;
        let tapes = file.robot(Some(name))?;
        let total = tapes.tapes.len() as u64;
        let done = Arc::new(AtomicU64::new(0));
        let (tx, result) = mpsc::channel();
        let counter = Arc::clone(&done);
        let name = name.to_owned();
        std::thread::Builder::new()
            .name("what-if".into())
            .spawn(move || {
                let options = ReplayOptions {
                    hfsm: Some(copy.project.clone()),
                    behaviors: copy.behaviors.clone(),
                    robot: Some(name.clone()),
                    from_s: None,
                    to_s: None,
                };
                let recorded = file
                    .robots
                    .get(&name)
                    .map(|r| r.tapes.clone())
                    .unwrap_or_default();
                let mut cycles = Vec::new();
                let mut k = 0;
                let outcome = replay_diff(&file, &options, |c| {
                    // The replayed cycles come in the recorded order.
                    while k < recorded.len() && recorded[k].0 < c.log_ms {
                        k += 1;
                    }
                    if let Some((_, tape)) = recorded.get(k) {
                        cycles.push(Compared {
                            at_ms: c.log_ms,
                            cycle: c.cycle,
                            recorded: tape.out.clone(),
                            replayed: c.replayed,
                            differs: c.differs,
                        });
                    }
                    counter.fetch_add(1, Ordering::Relaxed);
                });
                let _ = tx.send(
                    outcome
                        .map(|report| finish(robot, report, cycles))
                        .map_err(|e| e.to_string()),
                );
                drop(copy);
            })
            .map_err(|e| format!("cannot start the replay's thread: {e}"))?;
        Ok(WhatIfJob {
            robot,
            done,
            total,
            result,
        })
    }

    /// The result, once there is one.
    pub fn poll(&self) -> Option<Result<WhatIf, String>> {
        match self.result.try_recv() {
            Ok(r) => Some(r),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => {
                Some(Err("the replay's thread ended without a result".into()))
            }
        }
    }
}

fn finish(robot: u32, report: ReplayReport, cycles: Vec<Compared>) -> WhatIf {
    let levels = cycles
        .iter()
        .filter_map(|c| c.replayed.hfsm_path.as_deref())
        .map(|p| p.split('/').count().saturating_sub(1))
        .max()
        .unwrap_or(0)
        .min(crate::timeline::MAX_LEVELS);
    let mut lanes: Vec<Lane> = (1..=levels)
        .map(|l| Lane {
            name: format!("edits: HFSM {l}"),
            segments: Vec::new(),
        })
        .collect();
    lanes.push(Lane {
        name: "edits: behavior".into(),
        segments: Vec::new(),
    });
    lanes.push(Lane {
        name: "edits differ in".into(),
        segments: Vec::new(),
    });
    let mut divergences = Vec::new();
    let mut was_diverging = false;
    let mut last_at: Option<u64> = None;
    for c in &cycles {
        let gap = last_at.is_some_and(|l| c.at_ms > l + GAP_MS);
        last_at = Some(c.at_ms);
        let path: Vec<&str> = c
            .replayed
            .hfsm_path
            .as_deref()
            .map(|p| p.split('/').skip(1).collect())
            .unwrap_or_default();
        for (l, lane) in lanes.iter_mut().take(levels).enumerate() {
            let value = path.get(l).copied().unwrap_or_default().to_owned();
            extend(lane, c.at_ms, gap, value);
        }
        extend(
            &mut lanes[levels],
            c.at_ms,
            gap,
            c.replayed.behavior.clone(),
        );
        extend(&mut lanes[levels + 1], c.at_ms, gap, c.differs.join(", "));
        let diverging = !c.differs.is_empty();
        if diverging && !was_diverging {
            divergences.push(c.at_ms);
        }
        was_diverging = diverging;
    }
    // Agreement is no segment in the last lane.
    drop_empty(&mut lanes);
    WhatIf {
        robot,
        report,
        cycles,
        lanes,
        divergences,
    }
}

impl WhatIf {
    /// The cycle shown at `t_ms`: the last one by then.
    pub fn at(&self, t_ms: u64) -> Option<&Compared> {
        let i = self.cycles.partition_point(|c| c.at_ms <= t_ms);
        i.checked_sub(1).map(|i| &self.cycles[i])
    }
}

/// The two arms of a fork, ready to run: the recorded scripts and the
/// working copy's, each a simulator put in the recorded moment's state.
pub struct ForkArms {
    pub base: Box<runtime::runner::SimRunner>,
    pub edits: Box<runtime::runner::SimRunner>,
    /// The folders the arms' scripts are in (removed with the arms).
    pub base_dir: PathBuf,
    pub edits_dir: PathBuf,
    /// Seconds into the recording, and the robot's name in it.
    pub at_s: f64,
    pub robot: String,
}

/// Prepare a fork of robot `name` of `recording` at `at_s` seconds into it
/// with the working copy for that robot.
pub fn fork_arms(
    recording: &Path,
    at_s: f64,
    name: &str,
    copy: WorkingCopy,
    seed: u64,
) -> Result<ForkArms, String> {
    use runtime::whatif::fork::{ForkOptions, arms, recorded_scripts};
    let file = runtime::whatif::moment::open_at(recording, at_s).map_err(|e| e.to_string())?;
    let moment =
        runtime::whatif::moment::moment_at(&file, at_s, Some(name)).map_err(|e| e.to_string())?;
    let (recorded, unpacked, _) = recorded_scripts(&file).map_err(|e| e.to_string())?;
    let options = ForkOptions {
        at_s,
        robot: Some(name.to_owned()),
        seconds: f64::INFINITY,
        hfsm: Some(copy.project.clone()),
        behaviors: Some(copy.behaviors.clone()),
        seed,
    };
    let (base, edits) = arms(&moment, &options, &recorded).map_err(|e| e.to_string())?;
    Ok(ForkArms {
        base: Box::new(base),
        edits: Box::new(edits),
        base_dir: unpacked
            .map(runtime::whatif::fork::Unpacked::keep)
            .unwrap_or_default(),
        edits_dir: copy.keep(),
        at_s: moment.at_s,
        robot: moment.subject,
    })
}
