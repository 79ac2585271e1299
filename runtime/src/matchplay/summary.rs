//! What `robot match` prints, and the counters behind it.

use serde::{Deserialize, Serialize};

use crate::game::Team;

#[derive(Debug, Clone, Copy, Serialize, Deserialize, Default, PartialEq, Eq)]
pub struct PerTeam<T> {
    pub home: T,
    pub away: T,
}

impl<T> PerTeam<T> {
    pub fn get(&self, t: Team) -> &T {
        match t {
            Team::Home => &self.home,
            Team::Away => &self.away,
        }
    }

    pub fn get_mut(&mut self, t: Team) -> &mut T {
        match t {
            Team::Home => &mut self.home,
            Team::Away => &mut self.away,
        }
    }

    pub fn map<U>(&self, f: impl Fn(&T) -> U) -> PerTeam<U> {
        PerTeam {
            home: f(&self.home),
            away: f(&self.away),
        }
    }
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RobotSummary {
    pub team: &'static str,
    pub player: u8,
    pub cycle_us_median: u64,
    pub cycle_us_max: u64,
    pub role_switches: u64,
    pub messages_sent: u64,
    pub script_errors: u64,
    /// Penalties the built-in referee called against it.
    pub penalties: u64,
    /// Localisation while playing: median distance of the GM pose from the
    /// truth (mm), and median pose quality.
    pub pose_error_mm_median: f64,
    pub pose_quality_median: f64,
    /// Median distance of the global ball from the truth while known (mm),
    /// and the share of playing cycles it came from teammates alone.
    pub ball_error_mm_median: f64,
    pub team_ball_share: f64,
}

/// Playing cycles with a conflict (zero or two attackers, two holders):
/// how many, and the longest run of them in a row.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Conflicts {
    pub(super) cycles: u64,
    run: u64,
    pub(super) longest: u64,
}

impl Conflicts {
    pub(super) fn cycle(&mut self, conflict: bool) {
        if conflict {
            self.cycles += 1;
            self.run += 1;
            self.longest = self.longest.max(self.run);
        } else {
            self.run = 0;
        }
    }

    /// Play stopped: a run ends.
    pub(super) fn pause(&mut self) {
        self.run = 0;
    }
}

pub(super) fn median(v: &[f32]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f32::total_cmp);
    v.get(v.len() / 2).map_or(0.0, |&x| f64::from(x))
}

/// What a run was played with, besides the seed and the options printed
/// beside it: enough to compare two results and explain a difference.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct RunWith {
    /// The binary: its version and the commit it was built from.
    pub binary: String,
    /// Each side's scripts as one hash ([`super::TeamScripts::content_hash`]).
    pub team_hashes: PerTeam<String>,
    /// Share of team messages lost (seeded), and the wall-clock time
    /// limit (s), if any.
    pub loss: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit_s: Option<u64>,
}

/// The binary that runs: its version and the commit it was built from.
pub fn binary() -> String {
    format!(
        "robot {} ({})",
        env!("CARGO_PKG_VERSION"),
        env!("TC_BUILD_COMMIT")
    )
}

/// What `robot match` prints.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MatchSummary {
    pub seed: u64,
    /// Each side's team (its folder, or its field players' project), the
    /// minutes of the match and the robots per team: with the seed, all
    /// a match is a function of.
    pub teams: PerTeam<String>,
    pub minutes: f64,
    pub players: u8,
    /// Whether the built-in referee called penalties.
    pub referee_penalties: bool,
    pub sim_seconds: f64,
    pub wall_seconds: f64,
    pub score: PerTeam<u32>,
    /// Share of cycles in which a robot of the side was nearest the ball.
    pub possession: PerTeam<f64>,
    /// Kicks that touched the ball.
    pub shots: PerTeam<u64>,
    /// Of those, kicks that sent the ball into the opponent's goal mouth
    /// fast enough to reach the line, had nothing been in the way.
    pub on_target: PerTeam<u64>,
    pub role_switches: PerTeam<u64>,
    /// Of those, between defender and supporter.
    pub defender_supporter_switches: PerTeam<u64>,
    /// Share of playing cycles with zero or two or more attackers.
    pub attacker_conflicts: PerTeam<f64>,
    /// The longest stretch with zero or two attackers, ms.
    pub attacker_conflict_max_ms: PerTeam<u64>,
    /// Cycles in which two robots of a side both held the ball, and the
    /// longest such stretch (ms).
    pub booking_conflicts: PerTeam<u64>,
    pub booking_overlap_max_ms: PerTeam<u64>,
    /// Cycles in which a robot of the side held the ball.
    pub booked_cycles: PerTeam<u64>,
    /// Script errors of each side's robots (a team whose scripts offend
    /// pays for it in its own play, and it shows here).
    pub script_errors: PerTeam<u64>,
    /// Team messages sent, and the share of the SPL budget (1200) used.
    pub messages: PerTeam<u64>,
    pub budget_used: PerTeam<f64>,
    pub gamecontroller_packets: u64,
    /// Kick-offs (both halves and after goals), balls put back after
    /// leaving the field, and the seconds actually played.
    pub kick_offs: u64,
    /// Robots the referee placed at a kick-off (not in a legal spot).
    pub placements: u64,
    /// Penalties the built-in referee called (each a 30 s removal), per
    /// side: all of them, and by rule.
    pub penalties: PerTeam<u64>,
    pub illegal_defender: PerTeam<u64>,
    pub leaving_the_field: PerTeam<u64>,
    pub ball_outs: u64,
    pub playing_seconds: f64,
    /// Over every robot's playing cycles: median pose error (mm), the share
    /// of cycles with an error above 500 mm (lost), and the median global
    /// ball error (mm).
    pub pose_error_mm_median: f64,
    pub lost_share: f64,
    pub ball_error_mm_median: f64,
    pub robots: Vec<RobotSummary>,
    /// Whether the match was a function of its inputs alone (the same
    /// teams, seed and options give the same summary, wall-clock fields
    /// aside); if not, why not, robot by robot.
    pub reproducible: bool,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub not_reproducible: Vec<String>,
    /// Why the match was stopped before its end, if it was: it counts
    /// for nothing (a tournament reports it as void).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub void: Option<String>,
    pub run_with: RunWith,
}
