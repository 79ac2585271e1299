//! Fork, closed loop: the simulator put in a recorded moment's state,
//! then two arms run for the same seconds with the same seed — the
//! recorded scripts (`base`) and the given ones for the chosen robot
//! (`fork`) — and their outcomes are compared (`robot fork`, the
//! window's "Fork from here"). Unlike a replay, here the world reacts.
//!
//! The recorded scripts are the ones the recording carries as
//! attachments (`robot sim|match --record` attaches them); a recording
//! without them runs the working copy's in the base arm, and says so.

use std::path::{Path, PathBuf};
use std::time::Instant;

use protocol::tape::TapeDecision;
use serde::{Deserialize, Serialize};

use crate::game::Team;
use crate::recording::read::TapeFile;
use crate::runner::SimRunner;
use crate::sim::WorldEvent;
use crate::whatif::moment::{Moment, MomentError, Scripts, moment_at, start};

/// What to fork.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ForkOptions {
    /// Seconds from the start of the recording.
    pub at_s: f64,
    /// The robot whose scripts change (its name in the recording; None:
    /// the first).
    pub robot: Option<String>,
    /// Simulated seconds each arm runs.
    pub seconds: f64,
    /// The fork arm's HFSM project and behaviors (None: the recorded ones).
    pub hfsm: Option<PathBuf>,
    pub behaviors: Option<PathBuf>,
    pub seed: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseOut {
    pub side: Team,
    pub player: u8,
    pub x: f64,
    pub y: f64,
    /// Degrees.
    pub theta: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldOut {
    pub robots: Vec<PoseOut>,
    /// x, y, mm (home frame).
    pub ball: [f64; 2],
}

/// One arm's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmSummary {
    /// Goals scored during the arm.
    pub goals: crate::runner::Goals,
    /// Cycles in which the forked robot saw the ball.
    pub ball_seen_cycles: u64,
    /// Seconds to the forked robot's first kick.
    pub first_kick_s: Option<f64>,
    pub script_errors: u64,
    /// The forked robot's HFSM path at the end.
    pub hfsm_path: Option<String>,
    pub start: WorldOut,
    #[serde(rename = "final")]
    pub final_world: WorldOut,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FirstDifference {
    /// Cycles after the fork (1 = its first).
    pub cycle: u64,
    pub after_s: f64,
    /// `pose` (the forked robot moved elsewhere, > 1 mm) and/or the
    /// decision fields that differ.
    pub what: Vec<String>,
}

/// What `robot fork --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForkReport {
    pub recording: String,
    pub at_s: f64,
    pub robot: String,
    pub seconds: f64,
    pub seed: u64,
    /// The start is the simulator's truth (else the robots' estimates).
    pub truth: bool,
    /// Where the base arm's scripts came from.
    pub base_scripts: String,
    pub base: ArmSummary,
    pub fork: ArmSummary,
    pub first_difference: Option<FirstDifference>,
    /// From opening the recording to both arms ready, ms.
    pub startup_ms: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum ForkError {
    #[error(transparent)]
    Moment(#[from] MomentError),
    #[error("cannot unpack the recorded scripts into {}: {source}", dir.display())]
    Unpack {
        dir: PathBuf,
        source: std::io::Error,
    },
    #[error("--seconds must be above 0 and at most 600, not {0}")]
    Seconds(f64),
    #[error("{0}")]
    Project(String),
}

/// The recorded scripts unpacked into a folder of their own (removed when
/// dropped).
pub struct Unpacked {
    pub dir: PathBuf,
    pub behaviors: PathBuf,
    pub projects: PathBuf,
    pub count: usize,
}

impl Unpacked {
    /// Keep the folder (someone else removes it): its path.
    pub fn keep(mut self) -> PathBuf {
        std::mem::take(&mut self.dir)
    }
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        if !self.dir.as_os_str().is_empty() {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// A plain file name: no folders, no `..`, letters, digits, `_`, `-`, `.`.
fn plain_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 128
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

fn has_extension(name: &str, ext: &str) -> bool {
    Path::new(name)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

/// Unpack `file`'s attached scripts (`behaviors/*.lua`, `projects/*.json`)
/// into a fresh folder; names that are not plain file names are skipped
/// (an attachment never writes outside the folder).
pub fn unpack_scripts(file: &TapeFile) -> Result<Unpacked, ForkError> {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!("tc-fork-{}-{nanos}", std::process::id()));
    let mut unpacked = Unpacked {
        behaviors: dir.join("behaviors"),
        projects: dir.join("projects"),
        dir,
        count: 0,
    };
    let folder = unpacked.dir.clone();
    let err = |source| ForkError::Unpack {
        dir: folder.clone(),
        source,
    };
    std::fs::create_dir_all(&unpacked.behaviors).map_err(err)?;
    std::fs::create_dir_all(&unpacked.projects).map_err(err)?;
    let mut count = 0;
    for (name, data) in &file.attachments {
        let (folder, file_name) = match name.split_once('/') {
            Some(("behaviors", f)) if plain_name(f) && has_extension(f, "lua") => {
                (&unpacked.behaviors, f)
            }
            Some(("projects", f)) if plain_name(f) && has_extension(f, "json") => {
                (&unpacked.projects, f)
            }
            _ => continue,
        };
        std::fs::write(folder.join(file_name), data).map_err(err)?;
        count += 1;
    }
    unpacked.count = count;
    Ok(unpacked)
}

fn world_out(sim: &SimRunner) -> WorldOut {
    let w = sim.world();
    WorldOut {
        robots: w
            .robots
            .iter()
            .map(|r| PoseOut {
                side: r.team,
                player: r.player,
                x: r.pose.x,
                y: r.pose.y,
                theta: r.pose.theta.to_degrees(),
            })
            .collect(),
        ball: [w.ball.position.x, w.ball.position.y],
    }
}

/// An arm's run: its summary and, per cycle, the forked robot's
/// decisions and true position.
struct Arm {
    summary: ArmSummary,
    cycles: Vec<(Option<TapeDecision>, (f64, f64))>,
}

fn run_arm(mut sim: SimRunner, seconds: f64) -> Result<Arm, MomentError> {
    let start = world_out(&sim);
    let t0 = sim.world().time_ms();
    let (home0, away0) = (
        sim.world().referee.home_score,
        sim.world().referee.away_score,
    );
    let me = sim.robot_index() as u32;
    let errors0 = sim.controller().script_errors();
    let seen0 = sim.controller().ball_seen_cycles();
    sim.robot_mut().set_recording(true);
    let mut first_kick = None;
    let mut cycles = Vec::new();
    for _ in 0..(seconds * 10.0).round() as u64 {
        let (record, _) = sim.step()?;
        let t = sim.world().time_ms() - t0;
        for e in sim.step_events() {
            if let WorldEvent::Kick { robot, .. } = e
                && *robot == me
            {
                first_kick.get_or_insert(t as f64 / 1000.0);
            }
        }
        let pose = sim.world().robots[me as usize].pose;
        cycles.push((record.tape.map(|t| t.out), (pose.x, pose.y)));
    }
    let r = &sim.world().referee;
    let summary = ArmSummary {
        goals: crate::runner::Goals {
            home: r.home_score - home0,
            away: r.away_score - away0,
        },
        ball_seen_cycles: sim.controller().ball_seen_cycles() - seen0,
        first_kick_s: first_kick,
        script_errors: sim.controller().script_errors() - errors0,
        hfsm_path: sim.summary().hfsm_path,
        start,
        final_world: world_out(&sim),
    };
    Ok(Arm { summary, cycles })
}

fn first_difference(base: &Arm, fork: &Arm) -> Option<FirstDifference> {
    for (k, ((bd, bp), (fd, fp))) in base.cycles.iter().zip(&fork.cycles).enumerate() {
        let mut what = Vec::new();
        if (bp.0 - fp.0).hypot(bp.1 - fp.1) > 1.0 {
            what.push("pose".to_owned());
        }
        if let (Some(b), Some(f)) = (bd, fd) {
            what.extend(b.differences(f).into_iter().map(str::to_owned));
        }
        if !what.is_empty() {
            return Some(FirstDifference {
                cycle: k as u64 + 1,
                after_s: (k as f64 + 1.0) / 10.0,
                what,
            });
        }
    }
    None
}

/// Build both arms at `moment` (without running them).
pub fn arms(
    moment: &Moment,
    options: &ForkOptions,
    recorded: &Scripts,
) -> Result<(SimRunner, SimRunner), MomentError> {
    let given = Scripts {
        behaviors: options
            .behaviors
            .clone()
            .unwrap_or_else(|| recorded.behaviors.clone()),
        projects: recorded.projects.clone(),
        project: options.hfsm.clone(),
    };
    let (base, _) = start(moment, options.seed, options.seconds, recorded, recorded)?;
    let (fork, _) = start(moment, options.seed, options.seconds, &given, recorded)?;
    Ok((base, fork))
}

/// The recorded scripts of `file`: unpacked when it carries them, else
/// the working copy's (and which it is, in words).
pub fn recorded_scripts(file: &TapeFile) -> Result<(Scripts, Option<Unpacked>, String), ForkError> {
    let unpacked = unpack_scripts(file)?;
    if unpacked.count > 0 {
        let scripts = Scripts {
            behaviors: unpacked.behaviors.clone(),
            projects: unpacked.projects.clone(),
            project: None,
        };
        let words = format!("recorded ({} files attached)", unpacked.count);
        return Ok((scripts, Some(unpacked), words));
    }
    let scripts = Scripts {
        behaviors: crate::scenario::default_behaviors_dir(),
        projects: crate::scenario::default_projects_dir(),
        project: None,
    };
    Ok((
        scripts,
        None,
        "working copy (the recording carries no scripts)".into(),
    ))
}

/// Fork the recording at `path`.
pub fn fork(path: &Path, options: &ForkOptions) -> Result<ForkReport, ForkError> {
    if !(options.seconds > 0.0 && options.seconds <= 600.0) {
        return Err(ForkError::Seconds(options.seconds));
    }
    if let Some(p) = options
        .hfsm
        .as_ref()
        .filter(|p| crate::lua::scripts::is_project_path(p))
    {
        crate::hfsm::model::Project::load(p).map_err(|e| {
            ForkError::Project(format!(
                "{}: {e} (check it with `studio check`)",
                p.display()
            ))
        })?;
    }
    let started = Instant::now();
    let file = crate::whatif::moment::open_at(path, options.at_s)?;
    let moment = moment_at(&file, options.at_s, options.robot.as_deref())?;
    let (recorded, _unpacked, base_scripts) = recorded_scripts(&file)?;
    let (base, fork) = arms(&moment, options, &recorded)?;
    let startup_ms = started.elapsed().as_secs_f64() * 1000.0;
    let seconds = options.seconds;
    // The two arms on two threads (each has its own Lua states).
    let (base, fork) = std::thread::scope(|s| {
        let b = s.spawn(move || run_arm(base, seconds));
        let f = run_arm(fork, seconds);
        (b.join(), f)
    });
    let base = base.map_err(|_| MomentError::Start("the base arm's thread died".into()))??;
    let fork = fork?;
    Ok(ForkReport {
        recording: path.display().to_string(),
        at_s: moment.at_s,
        robot: moment.subject.clone(),
        seconds,
        seed: options.seed,
        truth: moment.truth,
        base_scripts,
        first_difference: first_difference(&base, &fork),
        base: base.summary,
        fork: fork.summary,
        startup_ms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attachments_never_unpack_outside_their_folder() {
        let mut file = TapeFile::default();
        for (name, data) in [
            ("behaviors/go2ball.lua", "-- fine"),
            ("projects/attacker.hfsm.json", "{}"),
            ("behaviors/../../escaped.lua", "-- no"),
            ("behaviors/sub/dir.lua", "-- no"),
            ("projects/../x.json", "{}"),
            ("behaviors/.hidden.lua", "-- no"),
            ("/etc/passwd", "no"),
            ("behaviors/notlua.sh", "no"),
            ("other/thing.lua", "no"),
        ] {
            file.attachments
                .insert(name.to_owned(), data.as_bytes().to_vec());
        }
        let unpacked = unpack_scripts(&file).unwrap();
        assert_eq!(unpacked.count, 2);
        let mut found: Vec<String> = Vec::new();
        for sub in ["behaviors", "projects"] {
            for e in std::fs::read_dir(unpacked.dir.join(sub)).unwrap() {
                found.push(format!(
                    "{sub}/{}",
                    e.unwrap().file_name().to_string_lossy()
                ));
            }
        }
        found.sort();
        assert_eq!(
            found,
            ["behaviors/go2ball.lua", "projects/attacker.hfsm.json"]
        );
        let top: Vec<_> = std::fs::read_dir(&unpacked.dir).unwrap().collect();
        assert_eq!(top.len(), 2, "only the two folders");
        let parent = unpacked.dir.parent().unwrap().to_path_buf();
        assert!(!parent.join("escaped.lua").exists());
        let dir = unpacked.dir.clone();
        drop(unpacked);
        assert!(!dir.exists(), "the folder goes with the arms");
    }
}
