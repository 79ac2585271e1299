//! One robot's view of its team, without any I/O: teammates' messages
//! (aged), dynamic roles, the ball booking, and when to send — the
//! transport only carries the messages in and out.
//!
//! **Ball booking** is a distributed mutual exclusion. A robot that asks
//! is *requesting* from its request time; it *holds* the ball once it has
//! waited two message periods and has, within those two periods, heard
//! every teammate it believes alive, none of them holding and none
//! requesting with priority (the earlier request; the lower player number
//! on a tie). A holder that hears an earlier holder yields. A teammate
//! silent for the mate timeout is no longer alive: its hold lapses.
//!
//! **Roles**: player 1 keeps goal. Of the other players that are alive and
//! not penalised, the attacker is the one nearest the ball, except that
//! the robot that already claims the attacker keeps it unless another has
//! been nearer by the hysteresis margin for the takeover time; the one
//! furthest back defends, except that the robot that already defends keeps
//! it unless another is further back by the (wider) defender margin; the
//! rest support. Every robot computes this from the same shared data, and
//! on what it told the team of itself: when its own figures have moved by
//! more than the margin since, it tells the team before it changes role
//! (a robot that decided on stale figures took a role and handed it back
//! a cycle later). The roles hold while the game stands for a kick-off
//! (READY, SET): the robots walk to their spots by role.
//! Until it has heard a teammate, a robot keeps the role its number gives
//! (2 defends, 3 supports, the others attack), for at most the mate
//! timeout: a team that starts together starts with one attacker.

use std::collections::BTreeMap;

use super::message::{BALL_UNKNOWN, BookingState, TeamMessage};
use crate::geometry::Point;
use crate::role::Role;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TcmConfig {
    pub team: u8,
    pub player: u8,
    /// A message every this often (ms).
    pub period_ms: u64,
    /// A change of booking is sent at once, but never faster than this.
    pub min_gap_ms: u64,
    /// A teammate not heard for this long is gone.
    pub mate_timeout_ms: u64,
    /// How much nearer another robot must be to take over the attacker.
    pub role_hysteresis_mm: f64,
    /// How much further back another robot must be to take over the
    /// defender (wider than the attacker's: the back line is calm).
    pub defender_hysteresis_mm: f64,
    /// Two requests within this are a tie (broken by player number).
    pub tie_ms: u64,
    /// How long another robot must stay nearer by the margin before it
    /// takes the attacker over (ms).
    pub takeover_ms: u64,
    /// The team's player numbers are 1 to this: a message claiming any
    /// other is not a teammate's (a match sets its team size; the SPL
    /// `GameController` knows at most 20).
    pub players: u8,
}

impl TcmConfig {
    pub fn new(team: u8, player: u8) -> Self {
        Self {
            team,
            player,
            period_ms: 500,
            min_gap_ms: 100,
            mate_timeout_ms: 3000,
            role_hysteresis_mm: 800.0,
            defender_hysteresis_mm: 1200.0,
            tie_ms: 50,
            takeover_ms: 1000,
            players: crate::gamecontroller::packet::MAX_PLAYERS as u8,
        }
    }
}

/// What this robot knows of itself, each cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OwnState {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub pose_quality: f64,
    /// Global ball x, y (mm), age (ms), quality; None if never seen.
    pub ball: Option<(f64, f64, u64, f64)>,
    /// Own ball velocity, field frame, mm/s.
    pub ball_velocity: (f64, f64),
    /// Distance to the ball, mm (None: unknown).
    pub ball_distance: Option<f64>,
    pub penalized: bool,
    /// The game stands for a kick-off (READY, SET): the robots walk to
    /// their kick-off spots by role, so the roles hold.
    pub stopped: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mate {
    pub msg: TeamMessage,
    /// Our robot time when it arrived, ms.
    pub heard_ms: u64,
}

impl Mate {
    /// Its request time on our clock (its message says how long ago).
    fn request_at(&self) -> u64 {
        let ago = u64::from(self.msg.t_ms.saturating_sub(self.msg.booking_stamp));
        self.heard_ms.saturating_sub(ago)
    }
}

/// Counters for the summary and the tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TcmStats {
    pub sent: u64,
    pub received: u64,
    /// Messages of other teams, or our own echo.
    pub ignored: u64,
    pub role_switches: u64,
    /// Of those, the switches between defender and supporter (the
    /// others gain or lose the attacker, or are the goalkeeper's).
    pub defender_supporter_switches: u64,
    /// Times this robot yielded a hold to an earlier holder.
    pub yields: u64,
}

#[derive(Debug, Clone)]
pub struct TeamState {
    pub config: TcmConfig,
    mates: BTreeMap<u8, Mate>,
    seq: u16,
    last_sent: Option<u64>,
    changed: bool,
    /// Gained or lost the attacker role since the last message: the team
    /// must know at once, or it runs with zero or two attackers.
    urgent: bool,
    /// An urgent message is sent twice (a lost one would leave the team
    /// wrong for a whole period): when the repeat is due.
    repeat_at: Option<u64>,
    booking: BookingState,
    stamp: u64,
    role: Role,
    role_since_ms: u64,
    /// Team messages the team may still send, and seconds left (from the
    /// `GameController`), if known.
    budget: Option<(u32, u32)>,
    /// What our last message said about us: the roles are decided on
    /// what every teammate has been told, so that all decide alike.
    told: Option<OwnState>,
    /// The `GameController`'s last count (to notice a new one).
    gc_budget: Option<u32>,
    /// When this robot first updated its team view: until a teammate is
    /// heard (or the mate timeout has passed) it keeps its starting role.
    started_ms: Option<u64>,
    /// The robot the allocation would make attacker instead of the one
    /// that claims it, and since when (see `takeover_ms`).
    challenger: Option<(u8, u64)>,
    pub stats: TcmStats,
}

impl TeamState {
    pub fn new(config: TcmConfig) -> Self {
        Self {
            config,
            mates: BTreeMap::new(),
            seq: 0,
            last_sent: None,
            changed: false,
            urgent: false,
            repeat_at: None,
            booking: BookingState::Idle,
            stamp: 0,
            role: starting_role(config.player),
            role_since_ms: 0,
            budget: None,
            told: None,
            gc_budget: None,
            started_ms: None,
            challenger: None,
            stats: TcmStats::default(),
        }
    }

    /// A teammate's message, arrived at `now_ms` (our clock).
    pub fn receive(&mut self, msg: TeamMessage, now_ms: u64) {
        if msg.team != self.config.team
            || msg.player == self.config.player
            || !(1..=self.config.players).contains(&msg.player)
        {
            self.stats.ignored += 1;
            return;
        }
        self.stats.received += 1;
        if let Some((left, _)) = &mut self.budget {
            *left = left.saturating_sub(1);
        }
        self.mates.insert(
            msg.player,
            Mate {
                msg,
                heard_ms: now_ms,
            },
        );
    }

    /// The message period the budget allows now (ms; the configured one
    /// when the budget is unknown or spent).
    fn period(&self) -> u64 {
        self.period_now().unwrap_or(self.config.period_ms)
    }

    /// How long a teammate counts as alive: the timeout, or three of the
    /// team's message periods when the budget stretches them further.
    /// Once the budget is spent the team is silent by rule, not gone: its
    /// last news stands (and, with no fresh news, no booking is granted).
    fn alive_ms(&self) -> u64 {
        if self.period_now().is_none() {
            return u64::MAX;
        }
        self.config.mate_timeout_ms.max(3 * self.period())
    }

    /// Teammates heard recently enough to count (see `alive_ms`).
    pub fn mates(&self, now_ms: u64) -> impl Iterator<Item = &Mate> {
        let timeout = self.alive_ms();
        self.mates
            .values()
            .filter(move |m| now_ms.saturating_sub(m.heard_ms) < timeout)
    }

    /// What the live teammates saw of the ball, aged to `now_ms`, for the
    /// GM's team ball (penalised robots and unknown balls left out).
    pub fn ball_reports(&self, now_ms: u64) -> Vec<crate::gm::BallReport> {
        self.mates(now_ms)
            .filter(|m| !m.msg.penalized && m.msg.ball_age_ms != BALL_UNKNOWN)
            .map(|m| crate::gm::BallReport {
                position: Point::new(f64::from(m.msg.ball_x), f64::from(m.msg.ball_y)),
                velocity: crate::geometry::Vector::new(
                    f64::from(m.msg.ball_vx),
                    f64::from(m.msg.ball_vy),
                ),
                age_ms: u64::from(m.msg.ball_age_ms) + now_ms.saturating_sub(m.heard_ms),
                quality: f64::from(m.msg.ball_quality),
            })
            .collect()
    }

    pub fn role(&self) -> Role {
        self.role
    }

    pub fn role_since_ms(&self) -> u64 {
        self.role_since_ms
    }

    pub fn booking(&self) -> BookingState {
        self.booking
    }

    /// `chaos.bookBall()`: ask for the ball (already asking or holding:
    /// nothing changes).
    pub fn book(&mut self, now_ms: u64) {
        if self.booking == BookingState::Idle {
            self.booking = BookingState::Requesting;
            self.stamp = now_ms;
            self.changed = true;
        }
    }

    /// `chaos.releaseBookedBall()`.
    pub fn release(&mut self) {
        if self.booking != BookingState::Idle {
            self.booking = BookingState::Idle;
            self.changed = true;
        }
    }

    /// Who holds the ball as far as this robot knows (its player number).
    pub fn holder(&self, now_ms: u64) -> Option<u8> {
        if self.booking == BookingState::Holding {
            return Some(self.config.player);
        }
        self.mates(now_ms)
            .find(|m| m.msg.booking == BookingState::Holding)
            .map(|m| m.msg.player)
    }

    /// Whether `(at, player)` asked before us.
    fn before_us(&self, at: u64, player: u8) -> bool {
        let tie = self.config.tie_ms;
        if at + tie < self.stamp {
            true
        } else if self.stamp + tie < at {
            false
        } else {
            player < self.config.player
        }
    }

    /// The `GameController`'s count of the team's messages left. Between
    /// two of its updates every message sent or heard counts down our own
    /// estimate, so the team does not overshoot while the count lags.
    pub fn set_budget(&mut self, messages_left: u32, secs_left: u32) {
        let est = match (self.budget, self.gc_budget) {
            (Some((est, _)), Some(last)) if last == messages_left => est.min(messages_left),
            _ => messages_left,
        };
        self.gc_budget = Some(messages_left);
        self.budget = Some((est, secs_left));
    }

    /// Booking and roles after this cycle's perception.
    pub fn update(&mut self, now_ms: u64, own: &OwnState) {
        self.update_booking(now_ms, own);
        self.update_role(now_ms, own);
    }

    fn update_booking(&mut self, now_ms: u64, own: &OwnState) {
        if own.penalized {
            self.release();
            return;
        }
        let recent = 2 * self.period();
        match self.booking {
            BookingState::Idle => {}
            BookingState::Requesting => {
                if now_ms < self.stamp + recent {
                    return;
                }
                let clear = self.mates(now_ms).all(|m| {
                    now_ms.saturating_sub(m.heard_ms) <= recent
                        && match m.msg.booking {
                            BookingState::Idle => true,
                            BookingState::Holding => false,
                            BookingState::Requesting => {
                                !self.before_us(m.request_at(), m.msg.player)
                            }
                        }
                });
                if clear {
                    self.booking = BookingState::Holding;
                    self.changed = true;
                }
            }
            BookingState::Holding => {
                let earlier = self.mates(now_ms).any(|m| {
                    m.msg.booking == BookingState::Holding
                        && self.before_us(m.request_at(), m.msg.player)
                });
                if earlier {
                    self.booking = BookingState::Requesting;
                    self.stats.yields += 1;
                    self.changed = true;
                }
            }
        }
    }

    fn update_role(&mut self, now_ms: u64, own: &OwnState) {
        let started = *self.started_ms.get_or_insert(now_ms);
        // Before anyone is heard, every robot would count itself alone and
        // attack: the team starts from its numbers' roles instead.
        if self.mates.is_empty() && now_ms < started + self.config.mate_timeout_ms {
            return;
        }
        if own.stopped {
            return;
        }
        // What the team was told of us is out of date by more than a margin
        // (a kick sent the ball away): tell them first, and decide on what
        // they will all know, or the robot takes a role on stale figures
        // and hands it back a cycle later.
        if !own.penalized && self.told_is_stale(own) {
            self.changed = true;
            return;
        }
        let role = self.allocate(now_ms, own);
        if role != self.role {
            if role == Role::Attacker || self.role == Role::Attacker {
                self.urgent = true;
            }
            let back_line = |r: Role| matches!(r, Role::Defender | Role::Supporter);
            if back_line(role) && back_line(self.role) {
                self.stats.defender_supporter_switches += 1;
            }
            self.role = role;
            self.role_since_ms = now_ms;
            self.stats.role_switches += 1;
            self.changed = true;
        }
    }

    fn told_is_stale(&self, fresh: &OwnState) -> bool {
        let Some(told) = self.told else {
            return false;
        };
        match (told.ball_distance, fresh.ball_distance) {
            (Some(a), Some(b)) => (a - b).abs() > self.config.role_hysteresis_mm,
            (None, None) => false,
            _ => true,
        }
    }

    fn allocate(&mut self, now_ms: u64, fresh: &OwnState) -> Role {
        type Entry = (u8, f64, f64, bool, bool);
        const FAR: f64 = 1.0e6;
        if self.config.player == 1 {
            return Role::Goalkeeper;
        }
        // Our own figures as the team knows them (a penalty counts at once).
        let own = &OwnState {
            penalized: fresh.penalized,
            ..self.told.unwrap_or(*fresh)
        };
        // (player, ball cost, x, claims attacker, claims defender) of the
        // field players.
        let mut field: Vec<Entry> = Vec::new();
        if !own.penalized {
            field.push((
                self.config.player,
                own.ball_distance.unwrap_or(FAR),
                own.x,
                self.role == Role::Attacker,
                self.role == Role::Defender,
            ));
        }
        for m in self.mates(now_ms) {
            if m.msg.player == 1 || m.msg.penalized {
                continue;
            }
            // The distance says whether the sender knows where the ball is
            // (its own sighting may be old while the team ball is fresh).
            let cost = if m.msg.ball_distance == u16::MAX {
                FAR
            } else {
                f64::from(m.msg.ball_distance)
            };
            field.push((
                m.msg.player,
                cost,
                f64::from(m.msg.x),
                m.msg.role == Some(Role::Attacker),
                m.msg.role == Some(Role::Defender),
            ));
        }
        if own.penalized || field.is_empty() {
            return self.role;
        }
        let by_cost = |a: &&Entry, b: &&Entry| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0));
        let Some(best) = field.iter().min_by(by_cost) else {
            return self.role;
        };
        let claimant = field.iter().filter(|f| f.3).min_by(by_cost);
        let mut attacker = claimant
            .filter(|c| c.1 <= best.1 + self.config.role_hysteresis_mm)
            .unwrap_or(best)
            .0;
        // A challenger must stay ahead for a while before it takes over.
        match claimant {
            Some(c) if c.0 != attacker => {
                let since = match self.challenger {
                    Some((p, t)) if p == attacker => t,
                    _ => now_ms,
                };
                self.challenger = Some((attacker, since));
                if now_ms < since + self.config.takeover_ms {
                    attacker = c.0;
                }
            }
            _ => self.challenger = None,
        }
        if attacker == self.config.player {
            return Role::Attacker;
        }
        // The one furthest back defends; the robot that already defends
        // keeps it unless another is further back by the margin (two
        // supporters level with each other would swap every cycle).
        let rest = || field.iter().filter(|f| f.0 != attacker);
        let back = rest().min_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)));
        let defender = rest()
            .filter(|f| f.4)
            .find(|f| back.is_some_and(|b| f.2 <= b.2 + self.config.defender_hysteresis_mm))
            .or(back)
            .map(|f| f.0);
        if defender == Some(self.config.player) {
            Role::Defender
        } else {
            Role::Supporter
        }
    }

    /// The gap between two messages that the budget allows (ms).
    fn period_now(&self) -> Option<u64> {
        let players = 1 + self.mates.len() as u64;
        match self.budget {
            // The GameController's count lags: keep two messages a robot
            // in reserve so the team never goes over.
            Some((left, _)) if u64::from(left) <= 2 * players => None,
            Some((left, secs)) => {
                // The regular messages are planned on four fifths of what
                // is left: the rest is headroom for the early ones (a role
                // or booking change), so the team is never silenced before
                // the end (the plan stays proportional, and the headroom
                // shrinks with the budget, so little is left unused).
                let per_robot = u64::from(left) * 4 / 5 / players.max(1);
                let spread = u64::from(secs) * 1000 / per_robot.max(1);
                Some(self.config.period_ms.max(spread))
            }
            None => Some(self.config.period_ms),
        }
    }

    /// The message to send now, if one is due: every period, or at once
    /// (but not faster than the minimum gap) when the booking or the role
    /// changed. None when the budget is spent.
    pub fn outgoing(&mut self, now_ms: u64, own: &OwnState) -> Option<TeamMessage> {
        let period = self.period_now()?;
        let since = self.last_sent.map(|t| now_ms.saturating_sub(t));
        let due = match since {
            None => true,
            // A change goes out early, but at most at twice the rate the
            // budget allows: a robot whose booking flickers must not spend
            // its teammates' share.
            Some(s) => {
                s >= period
                    || (self.urgent && s >= self.config.min_gap_ms)
                    || self.repeat_at.is_some_and(|t| now_ms >= t)
                    || (self.changed && s >= self.config.min_gap_ms.max(period / 2))
            }
        };
        if !due {
            return None;
        }
        self.last_sent = Some(now_ms);
        self.told = Some(*own);
        self.changed = false;
        self.repeat_at = if self.urgent {
            Some(now_ms + 3 * self.config.min_gap_ms)
        } else {
            None
        };
        self.urgent = false;
        self.seq = self.seq.wrapping_add(1);
        self.stats.sent += 1;
        if let Some((left, _)) = &mut self.budget {
            *left = left.saturating_sub(1);
        }
        let clamp16 = |v: f64| v.round().clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16;
        let (ball_x, ball_y, age, quality) = own.ball.unwrap_or((0.0, 0.0, u64::MAX, 0.0));
        Some(TeamMessage {
            team: self.config.team,
            player: self.config.player,
            penalized: own.penalized,
            seq: self.seq,
            t_ms: now_ms as u32,
            x: clamp16(own.x),
            y: clamp16(own.y),
            theta: own.theta as f32,
            pose_quality: own.pose_quality as f32,
            role: Some(self.role),
            ball_x: clamp16(ball_x),
            ball_y: clamp16(ball_y),
            // A known ball seen long ago saturates; only "never" is unknown.
            ball_age_ms: if own.ball.is_some() {
                u16::try_from(age).unwrap_or(BALL_UNKNOWN - 1)
            } else {
                BALL_UNKNOWN
            },
            ball_quality: quality as f32,
            ball_vx: clamp16(own.ball_velocity.0),
            ball_vy: clamp16(own.ball_velocity.1),
            ball_distance: own
                .ball_distance
                .map_or(u16::MAX, |d| d.round().clamp(0.0, 65_000.0) as u16),
            booking: self.booking,
            booking_stamp: self.stamp as u32,
        })
    }
}

/// The role a robot plays until it has heard its team: player 1 keeps
/// goal, 2 defends, 3 supports, the others attack (the usual numbering,
/// and the kick-off spots follow the roles), so a team that starts
/// together starts with one attacker.
fn starting_role(player: u8) -> Role {
    match player {
        1 => Role::Goalkeeper,
        2 => Role::Defender,
        3 => Role::Supporter,
        _ => Role::Attacker,
    }
}

#[cfg(test)]
mod tests;
