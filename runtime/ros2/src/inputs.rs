//! From ROS messages to one cycle's [`Sensation`], and from an
//! [`Actuation`] to the command messages: the body's rules, with no DDS
//! in them (the [`crate::body`] moves the messages).
//!
//! Every input message is checked before it is used. A message with a
//! non-finite number, the wrong frame, a stamp older than the previous
//! one on its topic, or (per detection) an unknown class id is dropped
//! and counted; the newest reason is kept for the robot bar. Silence is
//! a condition of its own: no odometry for `odom_timeout_ms` or no
//! detections message for `detections_timeout_ms` and the body reports
//! itself halted, so the commander commands zero walk, until they come
//! back.

use std::collections::BTreeMap;

use tc_base::body::{Actuation, BodyStatus, Detection, Kick, Sensation};
use tc_base::game::{GameState, RefereeInfo};
use tc_base::geometry::Motion;
use tc_base::objects::ObjectId;

use crate::config::Ros2Config;
use crate::msg::{Detection3DArray, Header, JointState, Odometry, StringMsg, Time, Twist, Vector3};

/// A pose on the ground from odometry: metres and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pose2 {
    x: f64,
    y: f64,
    yaw: f64,
}

/// What the body knows between two cycles.
#[derive(Debug)]
pub struct Inputs {
    config: Ros2Config,
    classes: BTreeMap<String, ObjectId>,
    /// The referee until a `GameController` is heard.
    referee: RefereeInfo,
    /// The odometry pose at the previous cycle, and the newest one.
    odom_at_sense: Option<Pose2>,
    odom_latest: Option<Pose2>,
    odom_at_ms: Option<u64>,
    /// Each object's newest sighting since the previous cycle (none: no
    /// detections message came).
    detections: Option<Vec<Detection>>,
    detections_at_ms: Option<u64>,
    head_pan: Option<f64>,
    kicking: Option<Kick>,
    /// The newest stamp per topic, for the order check.
    stamps: BTreeMap<&'static str, Time>,
    dropped: u64,
    last_dropped: Option<String>,
}

/// One topic's key for the counters.
const ODOM: &str = "odom";
const DETECTIONS: &str = "detections";
const JOINT_STATES: &str = "joint_states";
const KICK_STATUS: &str = "kick_status";

impl Inputs {
    /// `wait_for_gamecontroller`: stand in INITIAL until a
    /// `GameController` packet says otherwise; else play.
    pub fn new(
        config: Ros2Config,
        wait_for_gamecontroller: bool,
    ) -> Result<Self, crate::config::Invalid> {
        let classes = config.class_map()?;
        Ok(Self {
            config,
            classes,
            referee: RefereeInfo {
                state: if wait_for_gamecontroller {
                    GameState::Initial
                } else {
                    GameState::Playing
                },
                penalized: false,
                home_score: 0,
                away_score: 0,
                secs_remaining: 600,
            },
            odom_at_sense: None,
            odom_latest: None,
            odom_at_ms: None,
            detections: None,
            detections_at_ms: None,
            head_pan: None,
            kicking: None,
            stamps: BTreeMap::new(),
            dropped: 0,
            last_dropped: None,
        })
    }

    pub fn config(&self) -> &Ros2Config {
        &self.config
    }

    /// A message on `topic` that could not be decoded (its type does not
    /// match the definition the body speaks).
    pub fn undecodable(&mut self, topic: &str, error: &str) {
        let shown: String = error.chars().take(200).collect();
        self.drop_message(topic, &format!("cannot decode: {shown}"));
    }

    fn drop_message(&mut self, topic: &str, why: &str) {
        self.dropped += 1;
        self.last_dropped = Some(format!("{topic}: {why}"));
    }

    /// Whether `header`'s stamp keeps the topic's order (a zero stamp is
    /// not a stamp and passes); the stamp becomes the topic's newest.
    fn in_order(&mut self, topic: &'static str, header: &Header) -> bool {
        if header.stamp.is_zero() {
            return true;
        }
        if header.stamp.nanosec >= 1_000_000_000 {
            self.drop_message(topic, "a stamp with nanosec ≥ 10⁹");
            return false;
        }
        if let Some(prev) = self.stamps.get(topic)
            && header.stamp < *prev
        {
            self.drop_message(
                topic,
                &format!(
                    "stamp {:.3} s is older than the previous message's ({:.3} s)",
                    header.stamp.nanos() as f64 / 1e9,
                    prev.nanos() as f64 / 1e9
                ),
            );
            return false;
        }
        self.stamps.insert(topic, header.stamp);
        true
    }

    fn frame_is(&mut self, topic: &'static str, what: &str, got: &str, want: &str) -> bool {
        if got == want {
            return true;
        }
        self.drop_message(topic, &format!("{what} is \"{got}\", not \"{want}\""));
        false
    }

    /// An odometry message arrived at robot time `now_ms`.
    pub fn odometry(&mut self, m: &Odometry, now_ms: u64) {
        let base = self.config.base_frame.clone();
        let odom = self.config.odom_frame.clone();
        if !self.frame_is(ODOM, "header.frame_id", &m.header.frame_id, &odom)
            || !self.frame_is(ODOM, "child_frame_id", &m.child_frame_id, &base)
        {
            return;
        }
        let p = m.pose.pose;
        if ![p.position.x, p.position.y].iter().all(|v| v.is_finite()) || !p.orientation.is_finite()
        {
            self.drop_message(ODOM, "a pose with NaN or infinity");
            return;
        }
        let norm = (p.orientation.x.powi(2)
            + p.orientation.y.powi(2)
            + p.orientation.z.powi(2)
            + p.orientation.w.powi(2))
        .sqrt();
        if (norm - 1.0).abs() > 0.01 {
            self.drop_message(
                ODOM,
                &format!("an orientation that is not a unit quaternion (norm {norm:.3})"),
            );
            return;
        }
        if !self.in_order(ODOM, &m.header) {
            return;
        }
        let pose = Pose2 {
            x: p.position.x,
            y: p.position.y,
            yaw: p.orientation.yaw(),
        };
        self.odom_latest = Some(pose);
        if self.odom_at_sense.is_none() {
            self.odom_at_sense = Some(pose);
        }
        self.odom_at_ms = Some(now_ms);
    }

    /// A detections message arrived at robot time `now_ms`.
    pub fn detections(&mut self, m: &Detection3DArray, now_ms: u64) {
        let base = self.config.base_frame.clone();
        if !self.frame_is(DETECTIONS, "header.frame_id", &m.header.frame_id, &base)
            || !self.in_order(DETECTIONS, &m.header)
        {
            return;
        }
        let mut seen = Vec::with_capacity(m.detections.len());
        for d in &m.detections {
            if !d.header.frame_id.is_empty() && d.header.frame_id != base {
                self.drop_message(
                    DETECTIONS,
                    &format!(
                        "a detection in frame \"{}\", not \"{base}\"",
                        d.header.frame_id
                    ),
                );
                continue;
            }
            let Some(first) = d.results.first() else {
                self.drop_message(DETECTIONS, "a detection with no hypothesis");
                continue;
            };
            let class = &first.hypothesis.class_id;
            let Some(&object) = self.classes.get(class) else {
                let shown: String = class.chars().take(64).collect();
                self.drop_message(
                    DETECTIONS,
                    &format!("unknown class id \"{shown}\" (map it under [classes])"),
                );
                continue;
            };
            let at = first.pose.pose.position;
            if !(at.x.is_finite() && at.y.is_finite()) {
                self.drop_message(DETECTIONS, &format!("{class} at NaN or infinity"));
                continue;
            }
            seen.push(Detection {
                object,
                rho: at.x.hypot(at.y) * 1000.0,
                theta: at.y.atan2(at.x),
            });
        }
        // A detector faster than the cycle sends several arrays per cycle:
        // the cycle gets each object's newest sighting since the last one
        // (an object seen in an earlier array stays seen).
        let cycle = self.detections.get_or_insert_with(Vec::new);
        for d in seen {
            match cycle.iter_mut().find(|c| c.object == d.object) {
                Some(c) => *c = d,
                None => cycle.push(d),
            }
        }
        self.detections_at_ms = Some(now_ms);
    }

    /// A joint state arrived: the head's pan, if it names the joint.
    pub fn joint_states(&mut self, m: &JointState) {
        let Some(i) = m.name.iter().position(|n| *n == self.config.head_joint) else {
            return;
        };
        match m.position.get(i) {
            Some(p) if p.is_finite() => {
                if self.in_order(JOINT_STATES, &m.header) {
                    self.head_pan = Some(*p);
                }
            }
            Some(_) => self.drop_message(JOINT_STATES, "the head's position is NaN or infinity"),
            None => self.drop_message(JOINT_STATES, "the head's joint has no position"),
        }
    }

    /// The body's kick in progress ("" when none).
    pub fn kick_status(&mut self, m: &StringMsg) {
        if m.data.is_empty() {
            self.kicking = None;
            return;
        }
        match Kick::ALL.into_iter().find(|k| k.name() == m.data) {
            Some(k) => self.kicking = Some(k),
            None => {
                let shown: String = m.data.chars().take(64).collect();
                self.drop_message(KICK_STATUS, &format!("unknown kick \"{shown}\""));
            }
        }
    }

    /// Why the robot must stand now, if it must: its inputs are stale.
    pub fn halted(&self, now_ms: u64) -> Option<String> {
        let t = &self.config.topics;
        let mut why = Vec::new();
        for (what, topic, at, limit) in [
            (
                "odometry",
                &t.odom,
                self.odom_at_ms,
                self.config.odom_timeout_ms,
            ),
            (
                "detections",
                &t.detections,
                self.detections_at_ms,
                self.config.detections_timeout_ms,
            ),
        ] {
            match at {
                None => why.push(format!("no {what} yet on {topic}")),
                // The words stay the same while it lasts (they are said
                // once, when it starts).
                Some(at) if now_ms.saturating_sub(at) > limit => why.push(format!(
                    "no {what} on {topic} for more than {:.1} s",
                    limit as f64 / 1000.0
                )),
                Some(_) => {}
            }
        }
        (!why.is_empty()).then(|| why.join("; "))
    }

    /// One cycle's sensation at robot time `now_ms`; `head_target` stands
    /// in for the head's position while no joint state has come.
    pub fn sense(&mut self, now_ms: u64, head_target: f64) -> Sensation {
        let odometry = match (self.odom_at_sense, self.odom_latest) {
            (Some(a), Some(b)) => {
                // The displacement in the robot's frame at the previous
                // cycle: mm and radians.
                let (s, c) = a.yaw.sin_cos();
                let (dx, dy) = (b.x - a.x, b.y - a.y);
                Motion {
                    dx: (c * dx + s * dy) * 1000.0,
                    dy: (-s * dx + c * dy) * 1000.0,
                    dtheta: tc_base::geometry::normalize_angle(b.yaw - a.yaw),
                }
            }
            _ => Motion::ZERO,
        };
        self.odom_at_sense = self.odom_latest;
        Sensation {
            time_ms: now_ms,
            detections: self.detections.take().unwrap_or_default(),
            odometry,
            head_pan: self.head_pan.unwrap_or(head_target),
            kicking: self.kicking,
            referee: Some(self.referee),
            status: Some(BodyStatus {
                halted: self.halted(now_ms),
                dropped: self.dropped,
                last_dropped: self.last_dropped.clone(),
            }),
        }
    }
}

/// The velocity command for an actuation, in ROS units (m/s, rad/s);
/// zero when the body is halted.
pub fn twist(a: &Actuation, halted: bool) -> Twist {
    if halted {
        return Twist::default();
    }
    Twist {
        linear: Vector3 {
            x: a.vlin / 1000.0,
            y: a.vlat / 1000.0,
            z: 0.0,
        },
        angular: Vector3 {
            x: 0.0,
            y: 0.0,
            z: a.vrot,
        },
    }
}

/// The head command: the pan joint's target.
pub fn head_command(a: &Actuation, joint: &str) -> JointState {
    JointState {
        header: Header::now(""),
        name: vec![joint.to_owned()],
        position: vec![a.head_pan],
        velocity: Vec::new(),
        effort: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::{ObjectHypothesis, ObjectHypothesisWithPose, Point, Pose, Quaternion};

    fn inputs() -> Inputs {
        Inputs::new(Ros2Config::default(), false).unwrap()
    }

    fn odom(x: f64, y: f64, yaw: f64, sec: i32) -> Odometry {
        let mut m = Odometry {
            header: Header {
                stamp: Time { sec, nanosec: 0 },
                frame_id: "odom".into(),
            },
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        m.pose.pose = Pose {
            position: Point { x, y, z: 0.0 },
            orientation: Quaternion::from_yaw(yaw),
        };
        m
    }

    fn seen(class: &str, x: f64, y: f64) -> crate::msg::Detection3D {
        crate::msg::Detection3D {
            results: vec![ObjectHypothesisWithPose {
                hypothesis: ObjectHypothesis {
                    class_id: class.into(),
                    score: 1.0,
                },
                pose: crate::msg::PoseWithCovariance {
                    pose: Pose {
                        position: Point { x, y, z: 0.0 },
                        ..Pose::default()
                    },
                    ..Default::default()
                },
            }],
            ..Default::default()
        }
    }

    fn array(sec: i32, d: Vec<crate::msg::Detection3D>) -> Detection3DArray {
        Detection3DArray {
            header: Header {
                stamp: Time { sec, nanosec: 0 },
                frame_id: "base_link".into(),
            },
            detections: d,
        }
    }

    #[test]
    fn odometry_becomes_the_displacement_in_the_previous_robot_frame() {
        let mut i = inputs();
        // Facing +y in the odometry frame, the robot moves 0.1 m along +y:
        // 100 mm forward in its own frame, and turns 0.2 rad left.
        i.odometry(&odom(1.0, 2.0, std::f64::consts::FRAC_PI_2, 1), 0);
        assert_eq!(i.sense(0, 0.0).odometry, Motion::ZERO);
        i.odometry(&odom(1.0, 2.1, std::f64::consts::FRAC_PI_2 + 0.2, 2), 100);
        let m = i.sense(100, 0.0).odometry;
        assert!((m.dx - 100.0).abs() < 1e-9 && m.dy.abs() < 1e-9, "{m:?}");
        assert!((m.dtheta - 0.2).abs() < 1e-12);
        // Nothing new: no motion.
        assert_eq!(i.sense(200, 0.0).odometry, Motion::ZERO);
    }

    #[test]
    fn detections_become_rho_in_mm_and_theta_in_radians() {
        let mut i = inputs();
        i.detections(
            &array(1, vec![seen("ball", 1.0, 1.0), seen("lm2", 2.0, -0.5)]),
            0,
        );
        let s = i.sense(0, 0.0);
        assert_eq!(s.detections.len(), 2);
        assert_eq!(s.detections[0].object, ObjectId::Ball);
        assert!((s.detections[0].rho - 2f64.sqrt() * 1000.0).abs() < 1e-9);
        assert!((s.detections[0].theta - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        assert_eq!(s.detections[1].object, ObjectId::Lm2);
        assert!(s.detections[1].theta < 0.0, "y right is a negative bearing");
        // The next cycle without a message sees nothing.
        assert!(i.sense(100, 0.0).detections.is_empty());
        // Three arrays in one cycle: the ball seen in the first stays
        // seen, at its newest place; an empty array takes nothing away.
        i.detections(&array(2, vec![seen("ball", 1.0, 0.0)]), 150);
        i.detections(
            &array(3, vec![seen("ball", 2.0, 0.0), seen("net1", 3.0, 0.0)]),
            170,
        );
        i.detections(&array(4, vec![]), 190);
        let s = i.sense(200, 0.0);
        assert_eq!(s.detections.len(), 2, "{:?}", s.detections);
        assert!((s.detections[0].rho - 2000.0).abs() < 1e-9);
    }

    #[test]
    fn bad_messages_are_dropped_counted_and_named() {
        let mut i = inputs();
        i.odometry(&odom(f64::NAN, 0.0, 0.0, 1), 0);
        assert_eq!(i.dropped, 1);
        let mut wrong = odom(0.0, 0.0, 0.0, 1);
        wrong.header.frame_id = "map".into();
        i.odometry(&wrong, 0);
        assert!(i.last_dropped.as_deref().unwrap().contains("\"map\""));
        i.odometry(&odom(0.0, 0.0, 0.0, 5), 0);
        i.odometry(&odom(0.1, 0.0, 0.0, 4), 0);
        assert!(i.last_dropped.as_deref().unwrap().contains("older"));
        assert_eq!(i.dropped, 3);
        // One unknown class: that detection goes, the rest stay.
        i.detections(
            &array(1, vec![seen("goalpost", 1.0, 0.0), seen("ball", 1.0, 0.0)]),
            0,
        );
        assert_eq!(i.dropped, 4);
        assert!(i.last_dropped.as_deref().unwrap().contains("goalpost"));
        let mut cam = array(2, vec![seen("ball", 1.0, 0.0)]);
        cam.header.frame_id = "camera".into();
        i.detections(&cam, 0);
        assert_eq!(i.dropped, 5);
        let s = i.sense(0, 0.0);
        assert_eq!(s.detections.len(), 1, "the ball of the good array");
        let st = s.status.unwrap();
        assert_eq!(st.dropped, 5);
        // The good odometry at t = 5 s was kept.
        assert_eq!(i.odom_latest.map(|p| p.x), Some(0.0));
    }

    #[test]
    fn silence_halts_and_says_which_topic() {
        let mut i = inputs();
        assert!(i.halted(0).unwrap().contains("no odometry yet on odom"));
        i.odometry(&odom(0.0, 0.0, 0.0, 1), 0);
        i.detections(&array(1, vec![]), 0);
        assert_eq!(i.halted(300), None);
        let why = i.halted(301).unwrap();
        assert!(
            why.contains("no odometry on odom for more than 0.3 s"),
            "{why}"
        );
        assert!(!why.contains("detections"), "{why}");
        i.odometry(&odom(0.0, 0.0, 0.0, 2), 301);
        let why = i.halted(1001).unwrap();
        assert!(
            why.starts_with("no odometry") && why.contains("detections"),
            "{why}"
        );
    }

    #[test]
    fn the_twist_is_in_metres_per_second_and_zero_when_halted() {
        let a = Actuation {
            vlin: 200.0,
            vlat: -50.0,
            vrot: 0.5,
            kick: None,
            head_pan: 0.1,
        };
        let t = twist(&a, false);
        assert_eq!((t.linear.x, t.linear.y, t.angular.z), (0.2, -0.05, 0.5));
        assert_eq!(twist(&a, true), Twist::default());
    }

    #[test]
    fn until_the_gamecontroller_speaks_the_robot_plays_or_waits() {
        assert_eq!(
            inputs().sense(0, 0.0).referee.unwrap().state,
            GameState::Playing
        );
        let mut w = Inputs::new(Ros2Config::default(), true).unwrap();
        assert_eq!(w.sense(0, 0.0).referee.unwrap().state, GameState::Initial);
    }
}
