//! What a cycle's record shows to ROS's own viewers (`RViz`, Foxglove) with
//! no plugin: the GM's pose with its covariance, the LPS and the global
//! ball as markers, the active HFSM path and behavior as strings.

use tc_robot::cycle::CycleRecord;

use crate::config::Ros2Config;
use crate::msg::{
    ColorRgba, Covariance, Duration, Header, Marker, MarkerArray, Point, Pose, PoseWithCovariance,
    PoseWithCovarianceStamped, Quaternion, StringMsg, Vector3,
};

/// The GM's pose estimate in the field frame: metres, radians; the
/// covariance's x, y and yaw variances from its standard deviations.
pub fn pose(record: &CycleRecord, config: &Ros2Config) -> PoseWithCovarianceStamped {
    let g = &record.gs;
    let mut cov = Covariance::default();
    cov.0[0] = (g.sx / 1000.0).powi(2);
    cov.0[7] = (g.sy / 1000.0).powi(2);
    cov.0[35] = g.stheta.to_radians().powi(2);
    PoseWithCovarianceStamped {
        header: Header::now(&config.field_frame),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Point {
                    x: g.x / 1000.0,
                    y: g.y / 1000.0,
                    z: 0.0,
                },
                orientation: Quaternion::from_yaw(g.theta.to_radians()),
            },
            covariance: cov,
        },
    }
}

fn color(object: tc_base::objects::ObjectId, alpha: f64) -> ColorRgba {
    use tc_base::objects::ObjectClass;
    let (r, g, b) = match object.class() {
        ObjectClass::Ball => (1.0, 0.5, 0.0),
        ObjectClass::Net => (1.0, 1.0, 0.2),
        ObjectClass::Beacon => (0.3, 0.6, 1.0),
    };
    ColorRgba {
        r,
        g,
        b,
        a: alpha.clamp(0.05, 1.0) as f32,
    }
}

/// The LPS in the robot's frame (one marker per object, its opacity the
/// anchoring; objects not anchored are deleted) and the global ball in the
/// field frame. Markers live 0.5 s, so a robot that stops publishing
/// leaves nothing stale on the screen.
pub fn markers(record: &CycleRecord, config: &Ros2Config) -> MarkerArray {
    let lifetime = Duration {
        sec: 0,
        nanosec: 500_000_000,
    };
    let mut out = Vec::with_capacity(record.lps.len() + 1);
    for (i, e) in record.lps.iter().enumerate() {
        let v = &e.view;
        let anchored = v.anchoring > 0.0 && v.rho.is_finite() && v.theta.is_finite();
        let theta = v.theta.to_radians();
        let ball = e.object == tc_base::objects::ObjectId::Ball;
        let size = if ball { 0.1 } else { 0.2 };
        out.push(Marker {
            header: Header::now(&config.base_frame),
            ns: "lps".into(),
            id: i as i32,
            kind: if ball {
                Marker::SPHERE
            } else {
                Marker::CYLINDER
            },
            action: if anchored {
                Marker::ADD
            } else {
                Marker::DELETE
            },
            pose: Pose {
                position: Point {
                    x: v.rho / 1000.0 * theta.cos(),
                    y: v.rho / 1000.0 * theta.sin(),
                    z: size / 2.0,
                },
                orientation: Quaternion::default(),
            },
            scale: Vector3 {
                x: size,
                y: size,
                z: size,
            },
            color: color(e.object, v.anchoring),
            lifetime,
            text: e.object.name().to_owned(),
            ..Marker::default()
        });
    }
    let b = &record.ball;
    out.push(Marker {
        header: Header::now(&config.field_frame),
        ns: "global_ball".into(),
        id: 0,
        kind: Marker::SPHERE,
        action: if b.quality > 0.0 && b.x.is_finite() && b.y.is_finite() {
            Marker::ADD
        } else {
            Marker::DELETE
        },
        pose: Pose {
            position: Point {
                x: b.x / 1000.0,
                y: b.y / 1000.0,
                z: 0.05,
            },
            orientation: Quaternion::default(),
        },
        scale: Vector3 {
            x: 0.1,
            y: 0.1,
            z: 0.1,
        },
        color: ColorRgba {
            r: 1.0,
            g: 0.2,
            b: 0.8,
            a: b.quality.clamp(0.05, 1.0) as f32,
        },
        lifetime,
        ..Marker::default()
    });
    MarkerArray { markers: out }
}

/// The active HFSM path ("" without an HFSM) and the active behavior.
pub fn path_and_behavior(record: &CycleRecord) -> (StringMsg, StringMsg) {
    (
        StringMsg {
            data: record.hfsm_path.clone().unwrap_or_default(),
        },
        StringMsg {
            data: record.behavior.clone(),
        },
    )
}
