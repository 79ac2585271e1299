//! Tournaments: one match per seed between two teams, on several worker
//! threads of this process, or — through a plan of one self-contained
//! command line per match — on any engine that runs command lines
//! (GNU parallel over hosts, a Slurm job array), merged afterwards.
//!
//! A match is a pure function of the two teams, the seed, the minutes and
//! the players: the same seed gives the same result in any process, on a
//! quiet machine or a loaded one, so results of a plan run elsewhere merge
//! into the summary an in-process tournament gives. A match that says it
//! was not (the stuck guard stopped a script, it went over its time
//! limit) is void: listed with why, counted for nothing.

use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::game::Team;
use crate::matchplay::{Match, MatchConfig, MatchSummary, PerTeam, TeamError, TeamScripts};
use crate::runner::RunError;

/// What a tournament plays.
#[derive(Debug, Clone, PartialEq)]
pub struct TournamentConfig {
    /// The team folders (see [`TeamScripts::folder`]).
    pub home: PathBuf,
    pub away: PathBuf,
    pub seeds: RangeInclusive<u64>,
    pub minutes: f64,
    pub players: u8,
    /// The built-in referee calls penalties.
    pub penalties: bool,
    /// Matches played at once (worker threads).
    pub jobs: usize,
    /// A match that takes longer (wall clock) is stopped and void.
    pub time_limit: Option<Duration>,
}

/// The default time limit of a tournament's match: generous for a loaded
/// machine (a 10-minute 4 v 4 takes a few seconds on a quiet one), short
/// enough that a team whose scripts make the simulation crawl costs its
/// own matches, not the day.
pub fn default_time_limit(minutes: f64) -> Duration {
    Duration::from_secs_f64((minutes * 30.0).max(60.0))
}

impl TournamentConfig {
    /// The match of `seed`. With several jobs each match thinks on one
    /// thread (the jobs take the cores).
    pub fn match_config(&self, seed: u64) -> MatchConfig {
        let mut c = MatchConfig::of_teams(
            TeamScripts::folder(&self.home),
            TeamScripts::folder(&self.away),
        );
        c.seed = seed;
        c.minutes = self.minutes;
        c.players = self.players;
        c.penalties = self.penalties;
        c.time_limit = self.time_limit;
        if self.jobs > 1 {
            c.thinkers = Some(1);
        }
        c
    }

    pub fn matches(&self) -> u64 {
        (self.seeds.end() + 1).saturating_sub(*self.seeds.start())
    }
}

/// One match's result: what it was a function of, and how it ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatchResult {
    pub seed: u64,
    pub teams: PerTeam<String>,
    pub minutes: f64,
    pub players: u8,
    /// Whether the referee called penalties.
    #[serde(default)]
    pub referee_penalties: bool,
    pub score: PerTeam<u32>,
    pub shots: PerTeam<u64>,
    /// Shots on target per side.
    #[serde(default)]
    pub on_target: PerTeam<u64>,
    /// Penalties called per side.
    #[serde(default)]
    pub penalties: PerTeam<u64>,
    /// Role changes per side, and the share of playing time a side had
    /// zero or two or more attackers (absent from older results: 0).
    #[serde(default)]
    pub role_switches: PerTeam<u64>,
    /// Of those, the switches between defender and supporter.
    #[serde(default)]
    pub defender_supporter_switches: PerTeam<u64>,
    #[serde(default)]
    pub attacker_conflicts: PerTeam<f64>,
    /// Script errors per side (absent from older results: 0).
    #[serde(default)]
    pub script_errors: PerTeam<u64>,
    /// Why the match counts for nothing, if it does: it was stopped
    /// before its end, or was not a function of its inputs alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub void: Option<String>,
    /// What it was played with (absent from older results).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run_with: Option<crate::matchplay::RunWith>,
    /// Why it was not reproducible, as `robot match` printed it (the
    /// reasons of a void match).
    #[serde(default, skip_serializing)]
    not_reproducible: Vec<String>,
    #[serde(default = "reproducible_unless_told", skip_serializing)]
    reproducible: bool,
}

fn reproducible_unless_told() -> bool {
    true
}

impl MatchResult {
    /// A result of a line `robot match` printed: void when the match
    /// says it was not reproducible.
    fn settled(mut self) -> Self {
        if self.void.is_none() && !self.reproducible {
            self.void = Some(format!(
                "not reproducible: {}",
                self.not_reproducible.join("; ")
            ));
        }
        self
    }
}

impl From<&MatchSummary> for MatchResult {
    fn from(s: &MatchSummary) -> Self {
        MatchResult {
            seed: s.seed,
            teams: s.teams.clone(),
            minutes: s.minutes,
            players: s.players,
            referee_penalties: s.referee_penalties,
            score: s.score,
            shots: s.shots,
            on_target: s.on_target,
            penalties: s.penalties,
            role_switches: s.role_switches,
            defender_supporter_switches: s.defender_supporter_switches,
            attacker_conflicts: s.attacker_conflicts,
            script_errors: s.script_errors,
            void: s.void.clone(),
            run_with: Some(s.run_with.clone()),
            not_reproducible: s.not_reproducible.clone(),
            reproducible: s.reproducible,
        }
        .settled()
    }
}

/// A match that counts for nothing, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VoidMatch {
    pub seed: u64,
    pub why: String,
}

/// What `robot tournament` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TournamentSummary {
    pub teams: PerTeam<String>,
    pub minutes: f64,
    pub players: u8,
    /// Matches that count (the void ones aside).
    pub matches: u64,
    /// Matches that count for nothing (stopped, or not reproducible),
    /// with why: their results are in no figure below.
    pub void: Vec<VoidMatch>,
    pub home_wins: u64,
    pub draws: u64,
    pub away_wins: u64,
    pub goals: PerTeam<u64>,
    /// Penalties called per side, over all matches.
    pub penalties: PerTeam<u64>,
    /// Script errors per side, over all matches: a side whose scripts
    /// offend (a hostile or broken team) shows it here.
    pub script_errors: PerTeam<u64>,
    /// Shots (kicks that touched the ball) and shots on target per side,
    /// over all matches.
    pub shots: PerTeam<u64>,
    pub on_target: PerTeam<u64>,
    /// Home goals minus away goals per match: the mean, and its 95 %
    /// confidence interval (Student's t; none for a single match).
    pub goal_difference_mean: f64,
    pub goal_difference_ci95: Option<[f64; 2]>,
    /// The shares of matches the home side and the away side won, each
    /// with its 95 % confidence interval (Wilson's score interval): how
    /// far the record of these seeds says about the teams in general.
    pub home_win_share_ci95: [f64; 2],
    pub away_win_share_ci95: [f64; 2],
    /// How calm each side's roles were: role switches a match (median
    /// and most) and the share of playing time with zero or two or more
    /// attackers (median and most), over the matches.
    pub role_switches_median: PerTeam<f64>,
    pub role_switches_max: PerTeam<u64>,
    /// Of the role switches, those between defender and supporter (the
    /// others gain or lose the attacker): median and most.
    pub defender_supporter_switches_median: PerTeam<f64>,
    pub defender_supporter_switches_max: PerTeam<u64>,
    pub attacker_conflicts_median: PerTeam<f64>,
    pub attacker_conflicts_max: PerTeam<f64>,
    /// Every match, by seed.
    pub results: Vec<MatchResult>,
}

/// Why results do not make one summary.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SummaryError {
    #[error("no match results")]
    Empty,
    #[error(
        "{file}:{line}: not a match result ({why}); a results file holds the lines `robot match` prints"
    )]
    Line {
        file: String,
        line: usize,
        why: String,
    },
    #[error("seed {seed} is there twice, with {first} and {second}: a seed's match is played once")]
    Duplicate {
        seed: u64,
        first: String,
        second: String,
    },
    #[error(
        "seed {seed} was played as {got}, the others as {want}: results of different tournaments do not merge"
    )]
    Mixed {
        seed: u64,
        got: String,
        want: String,
    },
}

/// Why a tournament could not be played.
#[derive(Debug, thiserror::Error)]
pub enum TournamentError {
    #[error("the {side} team cannot play: {source}")]
    Team {
        side: &'static str,
        #[source]
        source: TeamError,
    },
    #[error("the match of seed {seed}: {source}")]
    Match {
        seed: u64,
        #[source]
        source: Box<RunError>,
    },
    #[error("stopped after {done} of {total} matches")]
    Interrupted { done: u64, total: u64 },
    #[error("{0}")]
    Summary(#[from] SummaryError),
}

/// How far a running tournament is.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    pub done: u64,
    pub total: u64,
    pub elapsed: Duration,
    /// Estimated time left (from the matches done so far).
    pub eta: Duration,
    /// Wins, draws, losses of the home team so far.
    pub record: (u64, u64, u64),
}

impl Progress {
    /// One line for a terminal.
    pub fn line(&self) -> String {
        let (w, d, l) = self.record;
        format!(
            "tournament: {}/{} matches ({w} won, {d} drawn, {l} lost by home), {} elapsed, ETA {}",
            self.done,
            self.total,
            clock(self.elapsed),
            clock(self.eta)
        )
    }
}

/// `1m05s`, `42s`.
fn clock(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

/// Check both teams before any match starts: a team that cannot play is
/// refused with its file named.
pub fn check_teams(home: &TeamScripts, away: &TeamScripts) -> Result<(), TournamentError> {
    home.check().map_err(|source| TournamentError::Team {
        side: "home",
        source,
    })?;
    away.check().map_err(|source| TournamentError::Team {
        side: "away",
        source,
    })
}

/// Play every seed's match on `config.jobs` threads, telling `progress`
/// after each; the summary.
pub fn run(
    config: &TournamentConfig,
    progress: impl Fn(&Progress) + Sync,
) -> Result<TournamentSummary, TournamentError> {
    check_teams(
        &TeamScripts::folder(&config.home),
        &TeamScripts::folder(&config.away),
    )?;
    let total = config.matches();
    let next = AtomicU64::new(*config.seeds.start());
    let results: Mutex<Vec<MatchResult>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<TournamentError>> = Mutex::new(None);
    let started = Instant::now();
    let work = || {
        loop {
            if crate::interrupt::requested() || failure.lock().map_or(true, |f| f.is_some()) {
                return;
            }
            let seed = next.fetch_add(1, Ordering::Relaxed);
            if seed > *config.seeds.end() {
                return;
            }
            let played = Match::new(config.match_config(seed)).map(|mut m| m.run());
            match played {
                Ok(summary) => {
                    let Ok(mut r) = results.lock() else { return };
                    r.push(MatchResult::from(&summary));
                    let done = r.len() as u64;
                    let elapsed = started.elapsed();
                    let eta = elapsed.mul_f64((total - done) as f64 / done as f64);
                    let p = Progress {
                        done,
                        total,
                        elapsed,
                        eta,
                        record: record(&r),
                    };
                    drop(r);
                    progress(&p);
                }
                Err(source) => {
                    if let Ok(mut f) = failure.lock() {
                        f.get_or_insert(TournamentError::Match {
                            seed,
                            source: Box::new(source),
                        });
                    }
                    return;
                }
            }
        }
    };
    std::thread::scope(|s| {
        for _ in 1..config.jobs.max(1) {
            s.spawn(work);
        }
        work();
    });
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    let results = results.into_inner().unwrap_or_default();
    if (results.len() as u64) < total {
        return Err(TournamentError::Interrupted {
            done: results.len() as u64,
            total,
        });
    }
    Ok(summarize(results)?)
}

/// Wins, draws and losses of the home team.
fn record(results: &[MatchResult]) -> (u64, u64, u64) {
    results.iter().fold((0, 0, 0), |(w, d, l), r| {
        match r.score.home.cmp(&r.score.away) {
            std::cmp::Ordering::Greater => (w + 1, d, l),
            std::cmp::Ordering::Equal => (w, d + 1, l),
            std::cmp::Ordering::Less => (w, d, l + 1),
        }
    })
}

/// The summary of match results (any order): one tournament's, each seed
/// once.
pub fn summarize(mut results: Vec<MatchResult>) -> Result<TournamentSummary, SummaryError> {
    results.sort_by_key(|r| r.seed);
    let first = results.first().ok_or(SummaryError::Empty)?.clone();
    one_tournament(&results, &first)?;
    let (void, results): (Vec<MatchResult>, Vec<MatchResult>) =
        results.into_iter().partition(|r| r.void.is_some());
    let void = void
        .into_iter()
        .map(|r| VoidMatch {
            seed: r.seed,
            why: r.void.unwrap_or_default(),
        })
        .collect();
    let (home_wins, draws, away_wins) = record(&results);
    let diffs: Vec<f64> = results
        .iter()
        .map(|r| f64::from(r.score.home) - f64::from(r.score.away))
        .collect();
    let (mean, ci) = mean_and_ci95(&diffs);
    Ok(TournamentSummary {
        teams: first.teams.clone(),
        minutes: first.minutes,
        players: first.players,
        matches: results.len() as u64,
        void,
        home_wins,
        draws,
        away_wins,
        goals: PerTeam {
            home: results.iter().map(|r| u64::from(r.score.home)).sum(),
            away: results.iter().map(|r| u64::from(r.score.away)).sum(),
        },
        penalties: total(&results, |r| &r.penalties),
        script_errors: total(&results, |r| &r.script_errors),
        shots: total(&results, |r| &r.shots),
        on_target: total(&results, |r| &r.on_target),
        goal_difference_mean: mean,
        goal_difference_ci95: ci,
        home_win_share_ci95: wilson_ci95(home_wins, results.len() as u64),
        away_win_share_ci95: wilson_ci95(away_wins, results.len() as u64),
        role_switches_median: per_team(|t| median_of(&results, |r| *r.role_switches.get(t))),
        role_switches_max: per_team(|t| most_of(&results, |r| *r.role_switches.get(t))),
        defender_supporter_switches_median: per_team(|t| {
            median_of(&results, |r| *r.defender_supporter_switches.get(t))
        }),
        defender_supporter_switches_max: per_team(|t| {
            most_of(&results, |r| *r.defender_supporter_switches.get(t))
        }),
        attacker_conflicts_median: per_team(|t| {
            median(results.iter().map(|r| *r.attacker_conflicts.get(t)))
        }),
        attacker_conflicts_max: per_team(|t| {
            results
                .iter()
                .map(|r| *r.attacker_conflicts.get(t))
                .fold(0.0, f64::max)
        }),
        results,
    })
}

/// Check that `results` (sorted by seed) are of one tournament: each seed
/// once, the same teams, options, scripts and binary as `first`.
fn one_tournament(results: &[MatchResult], first: &MatchResult) -> Result<(), SummaryError> {
    let what = |r: &MatchResult| {
        let built = r
            .run_with
            .as_ref()
            .map(|w| {
                format!(
                    ", scripts {} vs {}, {}",
                    w.team_hashes.home, w.team_hashes.away, w.binary
                )
            })
            .unwrap_or_default();
        format!(
            "{} vs {}, {} min, {} players{}{built}",
            r.teams.home,
            r.teams.away,
            r.minutes,
            r.players,
            if r.referee_penalties {
                ", penalties called"
            } else {
                ""
            }
        )
    };
    // Results played with other scripts or another binary do not merge
    // (older results, without `run_with`, are taken as they are).
    let same_build = |r: &MatchResult| match (&r.run_with, &first.run_with) {
        (Some(a), Some(b)) => a.team_hashes == b.team_hashes && a.binary == b.binary,
        _ => true,
    };
    for pair in results.windows(2) {
        if pair[0].seed == pair[1].seed {
            return Err(SummaryError::Duplicate {
                seed: pair[0].seed,
                first: score(&pair[0]),
                second: score(&pair[1]),
            });
        }
    }
    if let Some(r) = results.iter().find(|r| {
        r.teams != first.teams
            || r.minutes != first.minutes
            || r.players != first.players
            || r.referee_penalties != first.referee_penalties
            || !same_build(r)
    }) {
        return Err(SummaryError::Mixed {
            seed: r.seed,
            got: what(r),
            want: what(first),
        });
    }
    Ok(())
}

/// A count summed over the matches, per side.
fn total(results: &[MatchResult], count: impl Fn(&MatchResult) -> &PerTeam<u64>) -> PerTeam<u64> {
    per_team(|t| results.iter().map(|r| *count(r).get(t)).sum())
}

/// The median of a count over the matches.
fn median_of(results: &[MatchResult], count: impl Fn(&MatchResult) -> u64) -> f64 {
    median(results.iter().map(|r| count(r) as f64))
}

/// The most of a count over the matches.
fn most_of(results: &[MatchResult], count: impl Fn(&MatchResult) -> u64) -> u64 {
    results.iter().map(count).max().unwrap_or(0)
}

/// A figure for each side.
fn per_team<T>(f: impl Fn(Team) -> T) -> PerTeam<T> {
    PerTeam {
        home: f(Team::Home),
        away: f(Team::Away),
    }
}

/// The median of `x` (the mean of the middle two for an even count; 0
/// for none).
fn median(x: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = x.collect();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

fn score(r: &MatchResult) -> String {
    format!("{}:{}", r.score.home, r.score.away)
}

/// The mean of `x` and its 95 % confidence interval (Student's t with
/// n − 1 degrees of freedom); no interval for fewer than two values.
pub fn mean_and_ci95(x: &[f64]) -> (f64, Option<[f64; 2]>) {
    let n = x.len();
    if n == 0 {
        return (0.0, None);
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, None);
    }
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let half = t_975(n - 1) * (var / n as f64).sqrt();
    (mean, Some([mean - half, mean + half]))
}

/// Wilson's 95 % score interval for a share of `k` in `n` (it stays inside
/// [0, 1] and is sound near 0 and 1, where the normal approximation is
/// not); [0, 1] for no trials.
pub fn wilson_ci95(k: u64, n: u64) -> [f64; 2] {
    const Z: f64 = 1.959_964;
    if n == 0 {
        return [0.0, 1.0];
    }
    let (k, n) = (k.min(n) as f64, n as f64);
    let p = k / n;
    let z2 = Z * Z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

/// The 97.5 % quantile of Student's t with `df` degrees of freedom: the
/// table up to 30, then the Cornish–Fisher expansion around the normal's.
fn t_975(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    if let Some(t) = df.checked_sub(1).and_then(|k| TABLE.get(k)) {
        return *t;
    }
    let z: f64 = 1.959_964;
    let d = df as f64;
    z + (z.powi(3) + z) / (4.0 * d)
        + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * d * d)
}

/// Parse results: one JSON line per match (what `robot match` prints);
/// blank lines are skipped. `file` names the source in errors.
pub fn parse_results(text: &str, file: &str) -> Result<Vec<MatchResult>, SummaryError> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str::<MatchResult>(l)
                .map(MatchResult::settled)
                .map_err(|e| SummaryError::Line {
                    file: file.to_owned(),
                    line: i + 1,
                    why: e.to_string(),
                })
        })
        .collect()
}

/// One self-contained command line per match: `robot` (this binary,
/// `robot`) playing the seed's match with absolute team folders and
/// printing its one JSON line.
pub fn plan(config: &TournamentConfig, robot: &Path) -> Vec<String> {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let (home, away) = (abs(&config.home), abs(&config.away));
    config
        .seeds
        .clone()
        .map(|seed| {
            format!(
                "{} match --home-team {} --away-team {} --seed {seed} --minutes {} --players {}{}{}",
                quote(robot),
                quote(&home),
                quote(&away),
                config.minutes,
                config.players,
                if config.penalties {
                    ""
                } else {
                    " --no-penalties"
                },
                config
                    .time_limit
                    .map(|d| format!(" --time-limit {}", d.as_secs()))
                    .unwrap_or_default()
            )
        })
        .collect()
}

/// A path for a POSIX shell: single-quoted, a quote inside closed and
/// escaped.
fn quote(p: &Path) -> String {
    let s = p.display().to_string();
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// Parse `A-B` (inclusive) or `A`.
pub fn parse_seeds(text: &str) -> Result<RangeInclusive<u64>, String> {
    let bad = || format!("--seeds {text:?}: give a range FIRST-LAST, e.g. 1-40, or one seed");
    let (a, b) = text.split_once('-').unwrap_or((text, text));
    let a: u64 = a.trim().parse().map_err(|_| bad())?;
    let b: u64 = b.trim().parse().map_err(|_| bad())?;
    if b < a {
        return Err(format!("--seeds {text}: the last seed is below the first"));
    }
    Ok(a..=b)
}

/// The summary for a terminal: the teams, the record, the goals, the
/// goal difference and every match.
pub fn report(s: &TournamentSummary) -> String {
    use std::fmt::Write as _;
    let n = s.matches.max(1) as f64;
    let pct = |k: u64| 100.0 * k as f64 / n;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} (home) vs {} (away): {} matches of {} min, {} robots a side{}",
        s.teams.home,
        s.teams.away,
        s.matches,
        s.minutes,
        s.players,
        if s.void.is_empty() {
            String::new()
        } else {
            format!(" ({} more void, listed at the end)", s.void.len())
        }
    );
    let _ = writeln!(
        out,
        "home wins {} ({:.0} %), draws {} ({:.0} %), away wins {} ({:.0} %)",
        s.home_wins,
        pct(s.home_wins),
        s.draws,
        pct(s.draws),
        s.away_wins,
        pct(s.away_wins)
    );
    let [hl, hh] = s.home_win_share_ci95;
    let [al, ah] = s.away_win_share_ci95;
    let _ = writeln!(
        out,
        "95 % confidence intervals of the win shares: home {:.0}–{:.0} %, away {:.0}–{:.0} %",
        hl * 100.0,
        hh * 100.0,
        al * 100.0,
        ah * 100.0
    );
    let per_match = |out: &mut String, what: &str, t: &PerTeam<u64>| {
        let _ = writeln!(
            out,
            "{what} {}:{} ({:.2}:{:.2} a match)",
            t.home,
            t.away,
            t.home as f64 / n,
            t.away as f64 / n
        );
    };
    per_match(&mut out, "goals", &s.goals);
    let _ = match s.goal_difference_ci95 {
        Some([lo, hi]) => writeln!(
            out,
            "goal difference {:+.2} a match, 95 % confidence interval [{lo:+.2}, {hi:+.2}]",
            s.goal_difference_mean
        ),
        None => writeln!(out, "goal difference {:+.2}", s.goal_difference_mean),
    };
    per_match(&mut out, "penalties", &s.penalties);
    if s.script_errors.home + s.script_errors.away > 0 {
        per_match(&mut out, "script errors", &s.script_errors);
    }
    let _ = writeln!(
        out,
        "shots {}:{}, on target {}:{}",
        s.shots.home, s.shots.away, s.on_target.home, s.on_target.away
    );
    for (what, median, most) in [
        (
            "role switches a match",
            &s.role_switches_median,
            &s.role_switches_max,
        ),
        (
            "  of them between defender and supporter",
            &s.defender_supporter_switches_median,
            &s.defender_supporter_switches_max,
        ),
    ] {
        let _ = writeln!(
            out,
            "{what}: home median {:.1} (most {}), away median {:.1} (most {})",
            median.home, most.home, median.away, most.away
        );
    }
    let _ = writeln!(
        out,
        "attacker conflicts (share of playing time): home median {:.2} % (most {:.2} %), away median {:.2} % (most {:.2} %)",
        100.0 * s.attacker_conflicts_median.home,
        100.0 * s.attacker_conflicts_max.home,
        100.0 * s.attacker_conflicts_median.away,
        100.0 * s.attacker_conflicts_max.away
    );
    results_table(&mut out, &s.results);
    for v in &s.void {
        let _ = writeln!(out, "seed {} void: {}", v.seed, v.why);
    }
    out
}

/// One line a match: score, shots, on target, penalties, role switches and
/// attacker conflicts of each side.
fn results_table(out: &mut String, results: &[MatchResult]) {
    use std::fmt::Write as _;
    let _ = writeln!(
        out,
        "seed  score  shots  on target  penalties  role switches  conflicts %"
    );
    for r in results {
        let _ = writeln!(
            out,
            "{:<5} {:>2}:{:<2}  {:>2}:{:<2}  {:>2}:{:<2}      {:>2}:{:<2}      {:>3}:{:<3}      {:.2}:{:.2}",
            r.seed,
            r.score.home,
            r.score.away,
            r.shots.home,
            r.shots.away,
            r.on_target.home,
            r.on_target.away,
            r.penalties.home,
            r.penalties.away,
            r.role_switches.home,
            r.role_switches.away,
            100.0 * r.attacker_conflicts.home,
            100.0 * r.attacker_conflicts.away
        );
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // a failure is the test failing
    use super::*;

    fn result(seed: u64, home: u32, away: u32) -> MatchResult {
        MatchResult {
            seed,
            teams: PerTeam {
                home: "a".into(),
                away: "b".into(),
            },
            minutes: 10.0,
            players: 4,
            referee_penalties: false,
            score: PerTeam { home, away },
            shots: PerTeam { home: 5, away: 3 },
            on_target: PerTeam { home: 2, away: 1 },
            penalties: PerTeam { home: 1, away: 0 },
            role_switches: PerTeam {
                home: seed * 10,
                away: 7,
            },
            defender_supporter_switches: PerTeam {
                home: seed * 2,
                away: 3,
            },
            attacker_conflicts: PerTeam {
                home: 0.001 * seed as f64,
                away: 0.0,
            },
            script_errors: PerTeam::default(),
            void: None,
            run_with: None,
            not_reproducible: Vec::new(),
            reproducible: true,
        }
    }

    #[test]
    fn a_void_match_is_listed_with_why_and_counts_in_no_figure() {
        let mut stuck = result(2, 9, 0);
        stuck.reproducible = false;
        stuck.not_reproducible = vec!["away player 3: go2ball.lua:1 was stuck".into()];
        let stuck = stuck.settled();
        let mut late = result(3, 0, 9);
        late.void = Some("the match went over its time limit of 60 s".into());
        let s = summarize(vec![result(1, 1, 0), stuck, late]).unwrap();
        assert_eq!(s.matches, 1);
        assert_eq!((s.home_wins, s.draws, s.away_wins), (1, 0, 0));
        assert_eq!(s.goals, PerTeam { home: 1, away: 0 });
        assert_eq!(s.results.len(), 1);
        let void: Vec<(u64, &str)> = s.void.iter().map(|v| (v.seed, v.why.as_str())).collect();
        assert_eq!(
            void,
            [
                (
                    2,
                    "not reproducible: away player 3: go2ball.lua:1 was stuck"
                ),
                (3, "the match went over its time limit of 60 s")
            ]
        );
        let text = report(&s);
        assert!(text.contains("1 matches of 10 min, 4 robots a side (2 more void"));
        assert!(text.contains("seed 3 void: the match went over its time limit of 60 s"));
    }

    #[test]
    fn results_of_other_scripts_or_another_binary_do_not_merge() {
        let with = |seed, hash: &str, binary: &str| {
            let mut r = result(seed, 1, 1);
            r.run_with = Some(crate::matchplay::RunWith {
                binary: binary.into(),
                team_hashes: PerTeam {
                    home: hash.into(),
                    away: "b".into(),
                },
                ..crate::matchplay::RunWith::default()
            });
            r
        };
        assert!(summarize(vec![with(1, "a", "robot 1"), with(2, "a", "robot 1")]).is_ok());
        for other in [with(2, "c", "robot 1"), with(2, "a", "robot 2")] {
            let e = summarize(vec![with(1, "a", "robot 1"), other]).unwrap_err();
            assert!(matches!(e, SummaryError::Mixed { seed: 2, .. }), "{e}");
        }
        // An older result, without what it was played with, still merges.
        assert!(summarize(vec![with(1, "a", "robot 1"), result(2, 0, 0)]).is_ok());
    }

    #[test]
    fn the_summary_reports_how_calm_each_side_s_roles_were() {
        let s = summarize(vec![
            result(3, 0, 1),
            result(1, 2, 0),
            result(2, 1, 1),
            result(4, 0, 0),
        ])
        .unwrap();
        // Home switches 10, 20, 30, 40; conflicts 0.1 … 0.4 %.
        assert_eq!(s.role_switches_median.home, 25.0);
        assert_eq!(s.role_switches_max.home, 40);
        assert_eq!(
            (s.role_switches_median.away, s.role_switches_max.away),
            (7.0, 7)
        );
        // Of them between defender and supporter: 2, 4, 6, 8 and 3.
        assert_eq!(s.defender_supporter_switches_median.home, 5.0);
        assert_eq!(s.defender_supporter_switches_max.home, 8);
        assert_eq!(s.defender_supporter_switches_median.away, 3.0);
        assert!((s.attacker_conflicts_median.home - 0.0025).abs() < 1e-12);
        assert!((s.attacker_conflicts_max.home - 0.004).abs() < 1e-12);
        let text = report(&s);
        assert!(
            text.contains(
                "role switches a match: home median 25.0 (most 40), away median 7.0 (most 7)"
            ),
            "{text}"
        );
        assert!(text.contains("home median 0.25 % (most 0.40 %)"), "{text}");
        assert!(
            text.contains(
                "of them between defender and supporter: home median 5.0 (most 8), away median 3.0 (most 3)"
            ),
            "{text}"
        );
        // A result line of an older robot has no role figures: 0.
        let old = parse_results(
            r#"{"seed":1,"teams":{"home":"a","away":"b"},"minutes":10.0,"players":4,"score":{"home":1,"away":0},"shots":{"home":1,"away":0}}"#,
            "old.jsonl",
        )
        .unwrap();
        assert_eq!(old[0].role_switches, PerTeam::default());
        assert_eq!(old[0].defender_supporter_switches, PerTeam::default());
    }

    #[test]
    fn the_summary_counts_the_record_and_the_goal_difference_s_interval() {
        let s = summarize(vec![result(3, 0, 1), result(1, 2, 0), result(2, 1, 1)]).unwrap();
        assert_eq!(
            s.results.iter().map(|r| r.seed).collect::<Vec<_>>(),
            [1, 2, 3]
        );
        assert_eq!((s.home_wins, s.draws, s.away_wins), (1, 1, 1));
        assert_eq!((s.goals.home, s.goals.away), (3, 2));
        // Differences 2, 0, -1: mean 1/3, s = 1.528, t(2) = 4.303.
        assert!((s.goal_difference_mean - 1.0 / 3.0).abs() < 1e-12);
        let [lo, hi] = s.goal_difference_ci95.unwrap();
        let half = 4.303 * (7.0f64 / 3.0 / 3.0).sqrt();
        assert!((hi - lo - 2.0 * half).abs() < 1e-9, "{lo} {hi}");
        assert!(
            summarize(vec![result(1, 1, 0)])
                .unwrap()
                .goal_difference_ci95
                .is_none()
        );
    }

    #[test]
    fn the_win_shares_carry_wilson_s_interval() {
        // Reference values from the closed form, computed apart:
        // 27 of 40 -> [0.52018, 0.79915]; 0 of 10 -> [0, 0.27753];
        // 10 of 10 -> [0.72247, 1].
        let close = |got: [f64; 2], want: [f64; 2]| {
            assert!(
                (got[0] - want[0]).abs() < 5e-5 && (got[1] - want[1]).abs() < 5e-5,
                "{got:?} against {want:?}"
            );
        };
        close(wilson_ci95(27, 40), [0.52018, 0.79915]);
        close(wilson_ci95(0, 10), [0.0, 0.27753]);
        close(wilson_ci95(10, 10), [0.72247, 1.0]);
        assert_eq!(wilson_ci95(0, 0), [0.0, 1.0]);
        let s = summarize(vec![result(3, 0, 1), result(1, 2, 0), result(2, 1, 1)]).unwrap();
        close(s.home_win_share_ci95, wilson_ci95(1, 3));
        close(s.away_win_share_ci95, wilson_ci95(1, 3));
        let text = report(&s);
        assert!(
            text.contains("win shares: home 6–79 %, away 6–79 %"),
            "{text}"
        );
    }

    #[test]
    fn results_of_another_tournament_or_a_seed_twice_are_refused() {
        let mut other = result(2, 0, 0);
        other.minutes = 5.0;
        let e = summarize(vec![result(1, 0, 0), other]).unwrap_err();
        assert!(matches!(e, SummaryError::Mixed { seed: 2, .. }), "{e}");
        let e = summarize(vec![result(1, 0, 0), result(1, 2, 0)]).unwrap_err();
        assert!(e.to_string().contains("seed 1 is there twice"), "{e}");
        assert_eq!(summarize(Vec::new()).unwrap_err(), SummaryError::Empty);
        let e = parse_results("\n{\"seed\": 1}\n", "r.jsonl").unwrap_err();
        assert!(
            e.to_string().starts_with("r.jsonl:2: not a match result"),
            "{e}"
        );
    }

    #[test]
    fn seeds_are_a_range_or_one() {
        assert_eq!(parse_seeds("1-40").unwrap(), 1..=40);
        assert_eq!(parse_seeds("7").unwrap(), 7..=7);
        assert!(parse_seeds("5-1").is_err());
        assert!(parse_seeds("a-b").unwrap_err().contains("FIRST-LAST"));
    }

    #[test]
    fn t_quantiles_are_student_s() {
        assert!((t_975(1) - 12.706).abs() < 1e-9);
        assert!((t_975(30) - 2.042).abs() < 1e-9);
        // 40 degrees of freedom: 2.021; 120: 1.980.
        assert!((t_975(40) - 2.021).abs() < 2e-3, "{}", t_975(40));
        assert!((t_975(120) - 1.980).abs() < 1e-3, "{}", t_975(120));
    }

    #[test]
    fn a_plan_line_quotes_its_paths() {
        let config = TournamentConfig {
            home: "/tmp/it's a team".into(),
            away: "/b".into(),
            seeds: 3..=4,
            minutes: 2.0,
            players: 2,
            penalties: false,
            jobs: 1,
            time_limit: None,
        };
        let lines = plan(&config, Path::new("/bin/robot"));
        assert_eq!(
            lines[0],
            "'/bin/robot' match --home-team '/tmp/it'\\''s a team' --away-team '/b' --seed 3 --minutes 2 --players 2 --no-penalties"
        );
        assert_eq!(lines.len(), 2);
        // Penalties are the match's default: no flag.
        let called = plan(
            &TournamentConfig {
                penalties: true,
                ..config.clone()
            },
            Path::new("/bin/robot"),
        );
        assert!(
            called[1].ends_with("--seed 4 --minutes 2 --players 2"),
            "{}",
            called[1]
        );
        // A time limit goes with every line.
        let limited = plan(
            &TournamentConfig {
                time_limit: Some(Duration::from_secs(90)),
                ..config
            },
            Path::new("/bin/robot"),
        );
        assert!(limited[0].ends_with(" --time-limit 90"), "{}", limited[0]);
    }
}
