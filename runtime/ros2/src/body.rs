//! The ROS 2 body: a DDS participant with one node, its subscriptions
//! (odometry, detections, joint states, the kick's status) and
//! publishers (the velocity command, the head, the kick, and what the
//! standard viewers show). [`Body::sense`] drains what arrived since the
//! previous cycle; [`Body::actuate`] publishes the cycle's commands.
//!
//! `QoS`, as ROS 2 drivers expect: the inputs are read best effort, keep
//! last 5 (ROS's sensor-data profile, which also matches reliable
//! publishers); the commands and the state are published reliable, keep
//! last 10 (ROS's default profile), which best-effort and reliable
//! subscribers both match.

use std::time::Instant;

use ros2_client::rustdds::policy::{Durability, History, Reliability};
use ros2_client::rustdds::{
    DomainParticipantBuilder, Duration as DdsDuration, QosPolicies, QosPolicyBuilder,
};
use ros2_client::{Context, Node, NodeName, NodeOptions, Publisher, Subscription};
use tc_base::body::{Actuation, Body, BodyStatus, Kick, Sensation};

use crate::config::{Ros2Config, topic_name};
use crate::inputs::{Inputs, head_command, twist};
use crate::msg::{
    Detection3DArray, JointState, MarkerArray, Odometry, PoseWithCovarianceStamped, RosMessage,
    StringMsg, Twist,
};

#[derive(Debug, thiserror::Error)]
pub enum Ros2Error {
    #[error(transparent)]
    Config(#[from] crate::config::Invalid),
    #[error("the node's name: {0}")]
    NodeName(String),
    #[error("cannot start DDS (domain {domain}): {message}")]
    Dds { domain: u16, message: String },
    #[error("cannot create the {what} on topic {topic}: {message}")]
    Topic {
        what: &'static str,
        topic: String,
        message: String,
    },
}

/// ROS 2's sensor-data profile: best effort, keep last 5.
fn sensor_qos() -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(Reliability::BestEffort)
        .history(History::KeepLast { depth: 5 })
        .durability(Durability::Volatile)
        .build()
}

/// ROS 2's default profile: reliable, keep last 10.
fn command_qos() -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(Reliability::Reliable {
            max_blocking_time: DdsDuration::from_millis(100),
        })
        .history(History::KeepLast { depth: 10 })
        .durability(Durability::Volatile)
        .build()
}

/// The publishers of what the standard viewers show.
pub struct StatePublishers {
    pub pose: Publisher<PoseWithCovarianceStamped>,
    pub markers: Publisher<MarkerArray>,
    pub hfsm_path: Publisher<StringMsg>,
    pub behavior: Publisher<StringMsg>,
}

pub struct Ros2Body {
    // Declared first so that they go before the node and the context.
    cmd_vel: Publisher<Twist>,
    head: Publisher<JointState>,
    kick: Publisher<StringMsg>,
    odom: Subscription<Odometry>,
    detections: Subscription<Detection3DArray>,
    joints: Subscription<JointState>,
    kick_status: Subscription<StringMsg>,
    state: StatePublishers,
    node: Node,
    _context: Context,
    inputs: Inputs,
    started: Instant,
    /// The last cycle's condition (a halted body commands zero walk).
    status: BodyStatus,
    head_target: f64,
    /// The last kick sent: when (robot ms) and which.
    kick_sent: Option<(u64, Kick)>,
    kicking: Option<Kick>,
    /// Messages that could not be published (DDS refused them).
    pub publish_errors: u64,
}

impl Ros2Body {
    /// Join the DDS domain and create the node, its topics and endpoints.
    pub fn start(config: Ros2Config, wait_for_gamecontroller: bool) -> Result<Self, Ros2Error> {
        config.validate()?;
        let domain = config.domain_id;
        let dds = |e: &dyn std::fmt::Debug| Ros2Error::Dds {
            domain,
            message: format!("{e:?}"),
        };
        let mut builder = DomainParticipantBuilder::new(domain);
        if !config.interfaces.is_empty() {
            builder = builder.with_only_networks(config.interfaces.iter().copied());
        }
        let participant = builder.build().map_err(|e| dds(&e))?;
        let context = Context::from_domain_participant(participant).map_err(|e| dds(&e))?;
        let name = NodeName::new(&config.namespace, &config.node)
            .map_err(|e| Ros2Error::NodeName(format!("{e:?}")))?;
        let mut node = context
            .new_node(name, NodeOptions::new().enable_rosout(false))
            .map_err(|e| dds(&e))?;
        let t = config.topics.clone();
        let sensor = sensor_qos();
        let command = command_qos();
        let state = StatePublishers {
            pose: publisher(&mut node, &t.pose, &command)?,
            markers: publisher(&mut node, &t.markers, &command)?,
            hfsm_path: publisher(&mut node, &t.hfsm_path, &command)?,
            behavior: publisher(&mut node, &t.behavior, &command)?,
        };
        Ok(Self {
            cmd_vel: publisher(&mut node, &t.cmd_vel, &command)?,
            head: publisher(&mut node, &t.head_command, &command)?,
            kick: publisher(&mut node, &t.kick, &command)?,
            odom: subscription(&mut node, &t.odom, &sensor)?,
            detections: subscription(&mut node, &t.detections, &sensor)?,
            joints: subscription(&mut node, &t.joint_states, &sensor)?,
            kick_status: subscription(&mut node, &t.kick_status, &command)?,
            state,
            node,
            _context: context,
            inputs: Inputs::new(config, wait_for_gamecontroller)?,
            started: Instant::now(),
            status: BodyStatus::default(),
            head_target: 0.0,
            kick_sent: None,
            kicking: None,
            publish_errors: 0,
        })
    }

    pub fn config(&self) -> &Ros2Config {
        self.inputs.config()
    }

    /// The node's fully qualified name (`/ns/thinkingcap`).
    pub fn node_name(&self) -> String {
        self.node.fully_qualified_name()
    }

    /// Robot time: ms since the body started.
    pub fn now_ms(&self) -> u64 {
        self.started.elapsed().as_millis() as u64
    }

    /// The condition of the last cycle's inputs.
    pub fn status(&self) -> &BodyStatus {
        &self.status
    }

    pub fn state_publishers(&self) -> &StatePublishers {
        &self.state
    }

    /// Command zero walk now (the harness ends, or holds the robot).
    pub fn stand(&mut self) {
        let a = Actuation {
            head_pan: self.head_target,
            ..Actuation::default()
        };
        self.actuate(&a);
    }

    fn count_publish(&mut self, published: bool) {
        if !published {
            self.publish_errors += 1;
        }
    }

    /// Take every message that arrived since the last call.
    fn drain(&mut self) {
        let now = self.now_ms();
        while let Some(m) = take(&self.odom, &mut self.inputs, "odom") {
            self.inputs.odometry(&m, now);
        }
        while let Some(m) = take(&self.detections, &mut self.inputs, "detections") {
            self.inputs.detections(&m, now);
        }
        while let Some(m) = take(&self.joints, &mut self.inputs, "joint_states") {
            self.inputs.joint_states(&m);
        }
        while let Some(m) = take(&self.kick_status, &mut self.inputs, "kick_status") {
            self.inputs.kick_status(&m);
        }
    }
}

/// The next message of `sub`, if any; one that cannot be decoded is
/// dropped and counted.
fn take<M: RosMessage>(sub: &Subscription<M>, inputs: &mut Inputs, topic: &str) -> Option<M> {
    loop {
        match sub.take() {
            Ok(Some((m, _info))) => return Some(m),
            Ok(None) => return None,
            Err(e) => inputs.undecodable(topic, &format!("{e:?}")),
        }
    }
}

/// The topic `name` of `M` on `node`, for a `what` (publisher or
/// subscription), which `make` then creates.
fn endpoint<M: RosMessage, E, T: std::fmt::Debug>(
    node: &mut Node,
    what: &'static str,
    name: &str,
    qos: &QosPolicies,
    make: impl FnOnce(&mut Node, &ros2_client::rustdds::Topic) -> Result<E, T>,
) -> Result<E, Ros2Error> {
    let err = |message: String| Ros2Error::Topic {
        what,
        topic: name.to_owned(),
        message,
    };
    let topic_name = topic_name(name).map_err(|e| err(e.to_string()))?;
    let topic = node
        .create_topic(&topic_name, M::type_name(), qos)
        .map_err(|e| err(format!("{e:?}")))?;
    make(node, &topic).map_err(|e| err(format!("{e:?}")))
}

fn publisher<M: RosMessage>(
    node: &mut Node,
    name: &str,
    qos: &QosPolicies,
) -> Result<Publisher<M>, Ros2Error> {
    endpoint::<M, _, _>(node, "publisher", name, qos, |n, t| {
        n.create_publisher(t, None)
    })
}

fn subscription<M: RosMessage>(
    node: &mut Node,
    name: &str,
    qos: &QosPolicies,
) -> Result<Subscription<M>, Ros2Error> {
    endpoint::<M, _, _>(node, "subscription", name, qos, |n, t| {
        n.create_subscription(t, None)
    })
}

impl Body for Ros2Body {
    fn sense(&mut self) -> Sensation {
        self.drain();
        let s = self.inputs.sense(self.now_ms(), self.head_target);
        self.kicking = s.kicking;
        self.status = s.status.clone().unwrap_or_default();
        s
    }

    fn actuate(&mut self, a: &Actuation) {
        let halted = self.status.halted.is_some();
        let r = self.cmd_vel.publish(twist(a, halted));
        self.count_publish(r.is_ok());
        self.head_target = a.head_pan;
        let joint = self.config().head_joint.clone();
        let r = self.head.publish(head_command(a, &joint));
        self.count_publish(r.is_ok());
        let now = self.now_ms();
        if let Some(k) = a.kick
            && !halted
            && self.kicking.is_none()
        {
            let retry = self.config().kick_retry_ms;
            let due = match self.kick_sent {
                Some((at, sent)) => sent != k || now.saturating_sub(at) >= retry,
                None => true,
            };
            if due {
                let r = self.kick.publish(StringMsg {
                    data: k.name().to_owned(),
                });
                self.count_publish(r.is_ok());
                self.kick_sent = Some((now, k));
            }
        }
    }
}

impl Drop for Ros2Body {
    fn drop(&mut self) {
        // The last word is "stand still".
        let _ = self.cmd_vel.publish(Twist::default());
    }
}
