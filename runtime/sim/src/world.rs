//! The simulated world: field, ball, any number of robots of two teams, a
//! referee; a fixed physics step finer than the control cycle.

use serde::{Deserialize, Serialize};

use crate::ball::{Ball, BallConfig, Wall, goal_walls};
use crate::camera::CameraConfig;
use crate::kick::KickTable;
use crate::referee::{Referee, RefereeAction, RefereeConfig};
use crate::walker::{OdometryNoise, Walker};
use tc_base::body::{Actuation, Body, Sensation, WalkLimits};
use tc_base::field::FieldConfig;
use tc_base::game::Team;
use tc_base::geometry::{Point, Pose, TeamFrame, Vector, WorldFrame};
use tc_base::objects::ObjectId;
use tc_base::rng::Rng;

/// Everything that parameterises a simulated world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimConfig {
    pub field: FieldConfig,
    pub ball: BallConfig,
    pub walk: WalkLimits,
    pub camera: CameraConfig,
    pub odometry: OdometryNoise,
    pub kicks: KickTable,
    pub referee: RefereeConfig,
    /// Physics step, s (finer than the 100 ms control cycle).
    pub physics_dt: f64,
    /// Robot body radius, mm.
    pub robot_radius: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            field: FieldConfig::default(),
            ball: BallConfig::default(),
            walk: WalkLimits::default(),
            camera: CameraConfig::default(),
            odometry: OdometryNoise::default(),
            kicks: KickTable::default(),
            referee: RefereeConfig::default(),
            physics_dt: 0.01,
            robot_radius: 110.0,
        }
    }
}

/// Things that happened during physics steps, collected until taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum WorldEvent {
    Goal {
        team: Team,
        time_ms: u64,
    },
    Kick {
        robot: u32,
        kick: tc_base::body::Kick,
        hit: bool,
        time_ms: u64,
    },
    /// The referee's kick-off: the ball is on the centre spot.
    KickOff {
        kicking: Team,
        time_ms: u64,
    },
    /// The ball left the field (not into a goal) and the referee put it
    /// back at `to`.
    BallOut {
        at: Point<WorldFrame>,
        to: Point<WorldFrame>,
        time_ms: u64,
    },
}

pub struct World {
    pub config: SimConfig,
    pub ball: Ball,
    pub robots: Vec<Walker>,
    pub referee: Referee,
    walls: Vec<Wall>,
    /// Physics steps taken.
    steps: u64,
    rng_camera: Rng,
    rng_odometry: Rng,
    rng_kick: Rng,
    rng_robots: Rng,
    events: Vec<WorldEvent>,
    /// Seconds the ball has been out of the field.
    ball_out_s: f64,
    /// The side whose robot touched the ball last.
    last_touch: Option<Team>,
}

impl World {
    pub fn new(config: SimConfig, seed: u64) -> Self {
        let walls = goal_walls(&config.field);
        Self {
            referee: Referee::new(config.referee),
            config,
            ball: Ball::default(),
            robots: Vec::new(),
            walls,
            steps: 0,
            rng_camera: Rng::fork(seed, "camera"),
            rng_odometry: Rng::fork(seed, "odometry"),
            rng_kick: Rng::fork(seed, "kick"),
            rng_robots: Rng::fork(seed, "robots"),
            events: Vec::new(),
            ball_out_s: 0.0,
            last_touch: None,
        }
    }

    /// Add a robot; returns its index (also its id).
    pub fn add_robot(&mut self, team: Team, player: u8, pose: Pose<WorldFrame>) -> usize {
        let id = self.robots.len();
        let walker = Walker::new(
            id as u32,
            team,
            player,
            pose,
            &mut self.rng_robots,
            &self.config.odometry,
        );
        self.robots.push(walker);
        id
    }

    /// Take robot `index` out of play (a penalty) to `at`, off the field:
    /// it stands there, does not walk or kick, and nothing collides with it.
    pub fn take_out(&mut self, index: usize, at: Pose<WorldFrame>) {
        if let Some(w) = self.robots.get_mut(index) {
            w.out_of_play = true;
            w.pose = at;
            w.vx = 0.0;
            w.vy = 0.0;
            w.omega = 0.0;
            w.kick = None;
        }
    }

    /// Put robot `index` back in play at `at`.
    pub fn put_back(&mut self, index: usize, at: Pose<WorldFrame>) {
        if let Some(w) = self.robots.get_mut(index) {
            w.out_of_play = false;
            w.pose = at;
        }
    }

    pub fn place_ball(&mut self, at: Point<WorldFrame>) {
        self.ball = Ball {
            position: at,
            velocity: Vector::default(),
        };
    }

    /// Simulated time, ms.
    pub fn time_ms(&self) -> u64 {
        (self.steps as f64 * self.config.physics_dt * 1000.0).round() as u64
    }

    /// Set the clock to `ms` (rounded to whole physics steps): a world
    /// restored to a recorded moment goes on from its time.
    pub fn set_time_ms(&mut self, ms: u64) {
        self.steps = (ms as f64 / 1000.0 / self.config.physics_dt).round() as u64;
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * self.config.physics_dt
    }

    /// Run physics for `seconds` (rounded to whole steps).
    pub fn advance(&mut self, seconds: f64) {
        let n = (seconds / self.config.physics_dt).round() as u64;
        for _ in 0..n {
            self.step();
        }
    }

    /// Events since the last call.
    pub fn take_events(&mut self) -> Vec<WorldEvent> {
        std::mem::take(&mut self.events)
    }

    /// The body handle of robot `index`, for one control cycle.
    pub fn body(&mut self, index: usize) -> SimBody<'_> {
        SimBody { world: self, index }
    }

    /// One physics step.
    pub fn step(&mut self) {
        let dt = self.config.physics_dt;
        let time_ms = self.time_ms();
        for i in 0..self.robots.len() {
            let walker = &mut self.robots[i];
            if walker.out_of_play {
                continue;
            }
            walker.step_walk(&self.config.walk, dt);
            walker.head.step(&self.config.camera, dt);
            let kick_kind = walker.kick.map(|k| k.kick);
            if let Some(kind) = kick_kind {
                let spec = *self.config.kicks.spec(kind);
                if walker.step_kick(spec.contact, spec.duration, dt).is_some() {
                    let rel = walker.pose.to_robot(self.ball.position);
                    let hit = spec.in_zone(rel.x, rel.y);
                    if hit {
                        self.last_touch = Some(walker.team);
                        let dir = walker.pose.theta
                            + self
                                .rng_kick
                                .normal(spec.direction_deg, spec.direction_sd_deg)
                                .to_radians();
                        let speed =
                            spec.speed * (1.0 + self.rng_kick.normal(0.0, spec.speed_sd)).max(0.1);
                        self.ball.velocity = Vector::from_polar(speed, dir);
                    }
                    self.events.push(WorldEvent::Kick {
                        robot: walker.id,
                        kick: kind,
                        hit,
                        time_ms,
                    });
                }
            }
        }
        self.ball
            .step(&self.config.ball, &self.config.field, &self.walls, dt);
        self.collide_robots_with_ball();
        self.collide_robots();
        self.check_goal(time_ms);
        self.check_ball_out(time_ms, dt);
        if self.referee.step(dt) == RefereeAction::KickOff {
            self.place_ball(Point::new(0.0, 0.0));
            self.last_touch = None;
            self.events.push(WorldEvent::KickOff {
                kicking: self.referee.kicking,
                time_ms,
            });
        }
        self.steps += 1;
    }

    fn collide_robots_with_ball(&mut self) {
        let r_sum = self.config.robot_radius + self.config.field.ball_radius;
        let e = self.config.ball.robot_restitution;
        for walker in &mut self.robots {
            let d = self.ball.position - walker.pose.position();
            let dist = d.norm();
            if dist >= r_sum || dist < 1e-9 || walker.out_of_play {
                continue;
            }
            let n = d.scale(1.0 / dist);
            // Velocity of the body surface at the contact point, field frame.
            let v_body = walker
                .pose
                .vector_to_field(Vector::new(walker.vx, walker.vy));
            let contact = n.scale(self.config.robot_radius);
            let v_contact = v_body + Vector::new(-contact.y, contact.x).scale(walker.omega);
            let v_rel = self.ball.velocity - v_contact;
            let vn = v_rel.dot(n);
            if vn < 0.0 {
                self.ball.velocity = self.ball.velocity - n.scale((1.0 + e) * vn);
            }
            self.last_touch = Some(walker.team);
            self.ball.position = walker.pose.position() + n.scale(r_sum);
            self.ball
                .bounce_off_walls(&self.config.ball, &self.config.field, &self.walls);
            // If a wall holds the ball, the body stops against it instead.
            let d2 = self.ball.position - walker.pose.position();
            let dist2 = d2.norm();
            if dist2 < r_sum && dist2 > 1e-9 {
                let push = d2.scale((dist2 - r_sum) / dist2);
                walker.push(push.x, push.y);
            }
        }
    }

    fn collide_robots(&mut self) {
        let r = self.config.robot_radius;
        let n = self.robots.len();
        for i in 0..n {
            for j in (i + 1)..n {
                if self.robots[i].out_of_play || self.robots[j].out_of_play {
                    continue;
                }
                let d = self.robots[j].pose.position() - self.robots[i].pose.position();
                let dist = d.norm();
                if dist < 2.0 * r && dist > 1e-9 {
                    let half = d.scale((2.0 * r - dist) / dist / 2.0);
                    self.robots[i].push(-half.x, -half.y);
                    self.robots[j].push(half.x, half.y);
                }
            }
        }
        let (bx, by) = (
            self.config.field.boundary_x() - r,
            self.config.field.boundary_y() - r,
        );
        for walker in self.robots.iter_mut().filter(|w| !w.out_of_play) {
            let p = walker.pose.position();
            walker.push(p.x.clamp(-bx, bx) - p.x, p.y.clamp(-by, by) - p.y);
            for wall in &self.walls {
                if let Some((n, depth)) = wall.contact(walker.pose.position(), r) {
                    walker.push(n.x * depth, n.y * depth);
                }
            }
        }
    }

    /// A ball out of the field for `ball_out_secs` while PLAYING is put
    /// back (a simplified SPL kick-in): over a side line, 300 mm inside it
    /// and 1 m towards the goal of the side that touched it last; over a
    /// goal line, 700 mm in front of that line. Positions are clamped
    /// inside the field, so nobody is left pushing it along the boundary.
    fn check_ball_out(&mut self, time_ms: u64, dt: f64) {
        let f = &self.config.field;
        let p = self.ball.position;
        let (hx, hy) = (f.half_length(), f.half_width());
        let out = p.x.abs() > hx + f.ball_radius || p.y.abs() > hy + f.ball_radius;
        if !out || self.referee.state != tc_base::game::GameState::Playing {
            self.ball_out_s = 0.0;
            return;
        }
        self.ball_out_s += dt;
        if self.ball_out_s < self.config.referee.ball_out_secs {
            return;
        }
        self.ball_out_s = 0.0;
        // Home defends -x: a home touch moves the ball towards -x.
        let back = match self.last_touch {
            Some(Team::Home) => -1000.0,
            Some(Team::Away) => 1000.0,
            None => 0.0,
        };
        let to = if p.y.abs() > hy + f.ball_radius {
            Point::new(
                (p.x + back).clamp(-(hx - 300.0), hx - 300.0),
                p.y.signum() * (hy - 300.0),
            )
        } else {
            Point::new(
                p.x.signum() * (hx - 700.0),
                p.y.clamp(-(hy - 300.0), hy - 300.0),
            )
        };
        self.place_ball(to);
        self.events.push(WorldEvent::BallOut { at: p, to, time_ms });
    }

    fn check_goal(&mut self, time_ms: u64) {
        let f = &self.config.field;
        let p = self.ball.position;
        let inside_posts = p.y.abs() < f.goal_width / 2.0;
        let beyond = f.half_length() + f.ball_radius;
        let team = if inside_posts && p.x > beyond {
            Some(Team::Home)
        } else if inside_posts && p.x < -beyond {
            Some(Team::Away)
        } else {
            None
        };
        if let Some(team) = team
            && self.referee.goal(team)
        {
            self.events.push(WorldEvent::Goal { team, time_ms });
        }
    }

    /// World positions of every perceivable object (the landmarks are
    /// laid out in the home team's field frame, which is the world's).
    pub fn object_positions(&self) -> [(ObjectId, Point<WorldFrame>); ObjectId::COUNT] {
        ObjectId::ALL.map(|o| {
            let at = self
                .config
                .field
                .landmark_position(o)
                .map_or(self.ball.position, |p| TeamFrame::HOME.point_to_world(p));
            (o, at)
        })
    }
}

/// One robot of a [`World`] as a [`Body`].
pub struct SimBody<'a> {
    world: &'a mut World,
    index: usize,
}

impl World {
    /// A robot's pose in its own team's field frame (the away side's frame
    /// is the world turned by 180°).
    pub fn pose_in_team_frame(&self, index: usize) -> Pose {
        let r = &self.robots[index];
        r.team.frame().pose(r.pose)
    }

    /// The ball in a team's field frame.
    pub fn ball_in_team_frame(&self, team: Team) -> Point<tc_base::geometry::Field> {
        team.frame().point(self.ball.position)
    }
}

impl Body for SimBody<'_> {
    fn sense(&mut self) -> Sensation {
        let objects = self.world.object_positions();
        let w = &mut *self.world;
        let time_ms = w.time_ms();
        let walker = &mut w.robots[self.index];
        let mut detections =
            w.config
                .camera
                .detect(&mut w.rng_camera, walker.pose, walker.head.pan, &objects);
        if walker.team == Team::Away {
            // The away side attacks −x: in its own frame the nets and
            // beacons swap (the field turned by 180°).
            for d in &mut detections {
                d.object = d.object.mirrored();
            }
        }
        let odometry = walker.take_odometry(&mut w.rng_odometry, &w.config.odometry);
        Sensation {
            time_ms,
            detections,
            odometry,
            head_pan: walker.head.pan,
            kicking: walker.kick.map(|k| k.kick),
            referee: Some(w.referee.info()),
            status: None,
        }
    }

    fn actuate(&mut self, actuation: &Actuation) {
        self.world.robots[self.index].actuate(actuation);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tc_base::body::Kick;

    fn world_with_robot(pose: Pose<WorldFrame>) -> World {
        let mut w = World::new(SimConfig::default(), 1);
        w.add_robot(Team::Home, 2, pose);
        w
    }

    #[test]
    fn walking_into_the_ball_pushes_it() {
        let mut w = world_with_robot(Pose::in_world(0.0, 0.0, 0.0));
        w.place_ball(Point::new(300.0, 0.0));
        w.body(0).actuate(&Actuation {
            vlin: 300.0,
            ..Actuation::default()
        });
        w.advance(3.0);
        assert!(
            w.ball.position.x > 500.0,
            "ball dribbled to {:?}",
            w.ball.position
        );
        let gap = w.ball.position.distance(w.robots[0].pose.position());
        assert!(gap >= 110.0 + 42.5 - 1.0, "no overlap: {gap}");
    }

    #[test]
    fn forward_kick_sends_the_ball_far_and_straight() {
        let mut w = world_with_robot(Pose::in_world(0.0, 0.0, 0.0));
        w.place_ball(Point::new(170.0, 0.0));
        w.body(0).actuate(&Actuation {
            kick: Some(Kick::Forward),
            ..Actuation::default()
        });
        w.advance(4.0);
        let events = w.take_events();
        assert!(
            events
                .iter()
                .any(|e| matches!(e, WorldEvent::Kick { hit: true, .. }))
        );
        assert!(w.ball.position.x > 1500.0, "{:?}", w.ball.position);
        assert!(w.ball.position.y.abs() < 400.0);
    }

    #[test]
    fn kicks_have_distinct_directions_and_strengths() {
        // Ball velocity right after contact.
        let launch = |kick: Kick| {
            let mut w = world_with_robot(Pose::in_world(0.0, 0.0, 0.0));
            w.place_ball(Point::new(170.0, 0.0));
            w.body(0).actuate(&Actuation {
                kick: Some(kick),
                ..Actuation::default()
            });
            for _ in 0..200 {
                w.step();
                if w.take_events()
                    .iter()
                    .any(|e| matches!(e, WorldEvent::Kick { hit: true, .. }))
                {
                    return w.ball.velocity;
                }
            }
            panic!("{kick:?} did not hit");
        };
        let fwd = launch(Kick::Forward);
        let head = launch(Kick::Head);
        let arms = launch(Kick::Arms);
        let left = launch(Kick::Left);
        let right = launch(Kick::Right);
        assert!(
            fwd.norm() > head.norm() && head.norm() > arms.norm(),
            "{fwd:?} {head:?} {arms:?}"
        );
        assert!(fwd.x > 0.0 && fwd.y.abs() < 0.3 * fwd.x);
        assert!(
            left.y > 0.8 * left.norm() && right.y < -0.8 * right.norm(),
            "side kicks: {left:?} {right:?}"
        );
    }

    #[test]
    fn a_kick_misses_a_ball_out_of_reach() {
        let mut w = world_with_robot(Pose::in_world(0.0, 0.0, 0.0));
        w.place_ball(Point::new(600.0, 0.0));
        w.body(0).actuate(&Actuation {
            kick: Some(Kick::Forward),
            ..Actuation::default()
        });
        w.advance(2.0);
        assert!(
            w.take_events()
                .iter()
                .any(|e| matches!(e, WorldEvent::Kick { hit: false, .. }))
        );
        assert_eq!(w.ball.position, Point::new(600.0, 0.0));
    }

    #[test]
    fn a_goal_is_counted_once_and_the_ball_returns_to_the_centre() {
        let mut w = world_with_robot(Pose::in_world(0.0, 1000.0, 0.0));
        w.ball = Ball {
            position: Point::new(2500.0, 0.0),
            velocity: Vector::new(1500.0, 0.0),
        };
        w.advance(1.0);
        assert_eq!(w.referee.home_score, 1);
        assert_eq!(w.referee.away_score, 0);
        w.advance(6.0);
        assert_eq!(w.ball.position, Point::new(0.0, 0.0));
        assert_eq!(w.referee.home_score, 1);
    }

    #[test]
    fn a_shot_wide_of_the_posts_is_no_goal() {
        let mut w = world_with_robot(Pose::in_world(0.0, 1000.0, 0.0));
        w.ball = Ball {
            position: Point::new(2500.0, 900.0),
            velocity: Vector::new(1500.0, 0.0),
        };
        w.advance(2.0);
        assert_eq!(w.referee.home_score, 0);
    }

    #[test]
    fn same_seed_same_world() {
        let run = |seed| {
            let mut w = World::new(SimConfig::default(), seed);
            w.add_robot(Team::Home, 2, Pose::in_world(-1000.0, 0.0, 0.0));
            w.add_robot(Team::Away, 2, Pose::in_world(1000.0, 0.0, 3.1));
            w.place_ball(Point::new(0.0, 0.0));
            let mut seen = Vec::new();
            for _ in 0..20 {
                for i in 0..2 {
                    let s = w.body(i).sense();
                    seen.push(s.detections.len());
                    w.body(i).actuate(&Actuation {
                        vlin: 200.0,
                        vrot: 0.3,
                        ..Actuation::default()
                    });
                }
                w.advance(0.1);
            }
            (seen, w.robots[0].pose, w.robots[1].pose)
        };
        assert_eq!(run(9), run(9));
        assert_ne!(run(9).0, run(10).0);
    }

    #[test]
    fn two_robots_do_not_overlap() {
        let mut w = World::new(SimConfig::default(), 1);
        w.add_robot(Team::Home, 2, Pose::in_world(-500.0, 0.0, 0.0));
        w.add_robot(
            Team::Away,
            2,
            Pose::in_world(500.0, 0.0, std::f64::consts::PI),
        );
        w.place_ball(Point::new(0.0, 1500.0));
        for i in 0..2 {
            w.body(i).actuate(&Actuation {
                vlin: 300.0,
                ..Actuation::default()
            });
        }
        w.advance(5.0);
        let d = w.robots[0]
            .pose
            .position()
            .distance(w.robots[1].pose.position());
        assert!(d >= 219.0, "{d}");
    }
}
