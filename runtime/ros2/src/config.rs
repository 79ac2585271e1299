//! What a ROS 2 robot's body is configured with: the namespace and
//! domain, every topic's name (remappable), the frames, the detector's
//! class ids, how long inputs may be silent, and which network interfaces
//! DDS may use. Read from a TOML file (`robot ros2 --config ros2.toml`);
//! every field has the default the README's "On a real robot" names.

use std::collections::BTreeMap;
use std::net::IpAddr;
use std::path::Path;

use serde::{Deserialize, Serialize};
use tc_base::objects::ObjectId;

/// The topics, each relative to the namespace unless it starts with `/`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Topics {
    /// out, `geometry_msgs/msg/Twist`.
    pub cmd_vel: String,
    /// out, `sensor_msgs/msg/JointState`: the head pan target.
    pub head_command: String,
    /// out, `std_msgs/msg/String`: the kick's Lua name.
    pub kick: String,
    /// in, `std_msgs/msg/String`: the kick in progress ("" when none).
    pub kick_status: String,
    /// in, `nav_msgs/msg/Odometry`.
    pub odom: String,
    /// in, `vision_msgs/msg/Detection3DArray`.
    pub detections: String,
    /// in, `sensor_msgs/msg/JointState`: the head's joint.
    pub joint_states: String,
    /// out, `geometry_msgs/msg/PoseWithCovarianceStamped`: the GM's pose.
    pub pose: String,
    /// out, `visualization_msgs/msg/MarkerArray`: the LPS and the global
    /// ball.
    pub markers: String,
    /// out, `std_msgs/msg/String`: the active HFSM path.
    pub hfsm_path: String,
    /// out, `std_msgs/msg/String`: the active low-level behavior.
    pub behavior: String,
}

impl Default for Topics {
    fn default() -> Self {
        Self {
            cmd_vel: "cmd_vel".into(),
            head_command: "head_command".into(),
            kick: "kick".into(),
            kick_status: "kick_status".into(),
            odom: "odom".into(),
            detections: "detections".into(),
            joint_states: "joint_states".into(),
            pose: "pose".into(),
            markers: "markers".into(),
            hfsm_path: "hfsm_path".into(),
            behavior: "behavior".into(),
        }
    }
}

impl Topics {
    /// Every topic: (its key in the file, its name).
    pub fn all(&self) -> [(&'static str, &str); 11] {
        [
            ("cmd_vel", &self.cmd_vel),
            ("head_command", &self.head_command),
            ("kick", &self.kick),
            ("kick_status", &self.kick_status),
            ("odom", &self.odom),
            ("detections", &self.detections),
            ("joint_states", &self.joint_states),
            ("pose", &self.pose),
            ("markers", &self.markers),
            ("hfsm_path", &self.hfsm_path),
            ("behavior", &self.behavior),
        ]
    }
}

/// The ROS 2 body's configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Ros2Config {
    /// The node's namespace ("/" for none); relative topics live under it.
    pub namespace: String,
    /// The node's name.
    pub node: String,
    /// The DDS domain (`ROS_DOMAIN_ID`).
    pub domain_id: u16,
    /// The addresses of the network interfaces DDS may use (discovery
    /// multicast and the locators it announces); empty: every interface,
    /// as ROS 2 does by default. `["127.0.0.1"]` keeps it on the machine.
    pub interfaces: Vec<IpAddr>,
    pub topics: Topics,
    /// The robot's frame: detections must be in it, odometry's child frame.
    pub base_frame: String,
    /// Odometry's frame.
    pub odom_frame: String,
    /// The field frame the pose estimate and the global ball are given in
    /// (the GM's: origin at the centre spot, x towards the opponent goal).
    pub field_frame: String,
    /// The head's pan joint in `joint_states` and `head_command`.
    pub head_joint: String,
    /// Detector class id → LPS object (`ball`, `net1`, `net2`, `lm1`…`lm4`).
    pub classes: BTreeMap<String, String>,
    /// No odometry for this long: the robot stands (ms).
    pub odom_timeout_ms: u64,
    /// No detections message for this long: the robot stands (ms).
    pub detections_timeout_ms: u64,
    /// A kick is sent again after this long if the body has not started
    /// it (ms).
    pub kick_retry_ms: u64,
}

impl Default for Ros2Config {
    fn default() -> Self {
        Self {
            namespace: "/".into(),
            node: "thinkingcap".into(),
            domain_id: 0,
            interfaces: Vec::new(),
            topics: Topics::default(),
            base_frame: "base_link".into(),
            odom_frame: "odom".into(),
            field_frame: "field".into(),
            head_joint: "head_pan".into(),
            classes: ObjectId::ALL
                .iter()
                .map(|o| {
                    let n = o.name().to_lowercase();
                    (n.clone(), n)
                })
                .collect(),
            odom_timeout_ms: 300,
            detections_timeout_ms: 1000,
            kick_retry_ms: 500,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    #[error("{path}: {problem}")]
    Invalid { path: String, problem: Invalid },
}

/// A value of the configuration that cannot work, with its key.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Invalid {
    #[error("namespace = \"{value}\": {why}")]
    Namespace { value: String, why: NameProblem },
    #[error("node = \"{value}\": not a ROS 2 node name ({detail})")]
    Node { value: String, detail: String },
    #[error("topics.{key} = \"{value}\": {why}")]
    Topic {
        key: &'static str,
        value: String,
        why: NameProblem,
    },
    #[error(
        "classes.{class} = \"{object}\" is not an LPS object (one of ball, net1, net2, lm1, lm2, lm3, lm4)"
    )]
    Class { class: String, object: String },
    #[error("{key} must be more than 0")]
    ZeroTimeout { key: &'static str },
    #[error("head_joint must name the head's pan joint")]
    NoHeadJoint,
}

/// Why ROS 2 would refuse a name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameProblem {
    #[error("a namespace starts with '/' (e.g. /robot1)")]
    NoLeadingSlash,
    #[error("a namespace does not end with '/'")]
    TrailingSlash,
    #[error("not a ROS 2 name ({0})")]
    Refused(String),
}

impl Ros2Config {
    /// Read and check a configuration file.
    pub fn read(path: &Path) -> Result<Self, ConfigError> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: label.clone(),
            source,
        })?;
        Self::parse(&text, &label)
    }

    /// Parse a configuration from TOML text; `label` names it in errors.
    pub fn parse(text: &str, label: &str) -> Result<Self, ConfigError> {
        let config: Self = toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: label.to_owned(),
            message: e.to_string(),
        })?;
        config.validate().map_err(|problem| ConfigError::Invalid {
            path: label.to_owned(),
            problem,
        })?;
        Ok(config)
    }

    /// The class map as LPS objects; an unknown object name is an error.
    pub fn class_map(&self) -> Result<BTreeMap<String, ObjectId>, Invalid> {
        self.classes
            .iter()
            .map(|(class, object)| {
                ObjectId::ALL
                    .into_iter()
                    .find(|o| o.name().eq_ignore_ascii_case(object))
                    .map(|o| (class.clone(), o))
                    .ok_or_else(|| Invalid::Class {
                        class: class.clone(),
                        object: object.clone(),
                    })
            })
            .collect()
    }

    /// Every name ROS would refuse, and every value that cannot work,
    /// named with its key.
    pub fn validate(&self) -> Result<(), Invalid> {
        namespace(&self.namespace).map_err(|why| Invalid::Namespace {
            value: self.namespace.clone(),
            why,
        })?;
        ros2_client::NodeName::new(&self.namespace, &self.node).map_err(|e| Invalid::Node {
            value: self.node.clone(),
            detail: format!("{e:?}"),
        })?;
        for (key, name) in self.topics.all() {
            topic_name(name).map_err(|why| Invalid::Topic {
                key,
                value: name.to_owned(),
                why,
            })?;
        }
        self.class_map()?;
        for (key, ms) in [
            ("odom_timeout_ms", self.odom_timeout_ms),
            ("detections_timeout_ms", self.detections_timeout_ms),
        ] {
            if ms == 0 {
                return Err(Invalid::ZeroTimeout { key });
            }
        }
        if self.head_joint.is_empty() {
            return Err(Invalid::NoHeadJoint);
        }
        Ok(())
    }
}

/// A namespace as ROS 2 writes it: `/` or `/a/b`.
pub fn namespace(ns: &str) -> Result<(), NameProblem> {
    if ns == "/" {
        return Ok(());
    }
    if !ns.starts_with('/') {
        return Err(NameProblem::NoLeadingSlash);
    }
    if ns.ends_with('/') {
        return Err(NameProblem::TrailingSlash);
    }
    ros2_client::Name::new(ns, "x")
        .map(|_| ())
        .map_err(|e| NameProblem::Refused(format!("{e:?}")))
}

/// A topic name: relative (`cmd_vel`, `a/b`) or absolute (`/a/b`).
pub fn topic_name(name: &str) -> Result<ros2_client::Name, NameProblem> {
    ros2_client::Name::parse(name).map_err(|e| NameProblem::Refused(format!("{e:?}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_readme_contract() {
        let c = Ros2Config::default();
        c.validate().unwrap();
        assert_eq!(c.topics.cmd_vel, "cmd_vel");
        assert_eq!(c.class_map().unwrap()["lm3"], ObjectId::Lm3);
        assert_eq!(c.odom_timeout_ms, 300);
        assert_eq!(c.detections_timeout_ms, 1000);
    }

    #[test]
    fn a_file_remaps_and_bad_values_are_named() {
        let c = Ros2Config::parse(
            "namespace = \"/t1\"\n[topics]\ncmd_vel = \"/base/cmd_vel\"\n[classes]\norange_ball = \"ball\"\n",
            "ros2.toml",
        )
        .unwrap();
        assert_eq!(c.topics.cmd_vel, "/base/cmd_vel");
        assert_eq!(c.topics.odom, "odom");
        // The file's table replaces the default class map.
        assert_eq!(c.class_map().unwrap().len(), 1);
        let e = Ros2Config::parse("[topics]\nodom = \"bad name!\"\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("r.toml: topics.odom"), "{e}");
        let e = Ros2Config::parse("[classes]\nx = \"goal\"\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("classes.x"), "{e}");
        let e = Ros2Config::parse("namspace = \"/a\"\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("namspace"), "{e}");
        let e = Ros2Config::parse("namespace = \"robot1\"\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("starts with '/'"), "{e}");
    }
}
