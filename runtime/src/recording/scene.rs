//! The field as Foxglove's `foxglove.SceneUpdate` (JSON encoding), so a
//! recording opened in Foxglove's (or Lichtblick's) 3D panel shows the
//! field lines and goals, every robot's pose estimate (an arrow and a
//! box, coloured by side, labelled with its behavior), its ball estimate,
//! and — for simulated robots — the true pose and ball as faint ghosts.
//!
//! Everything is in one frame, `field`: the home team's field frame (the
//! simulator's world frame) in metres; an away robot's own frame is turned
//! by 180° into it.

use protocol::telemetry::TelemetryView;
use serde_json::{Value, json};

use crate::field::FieldConfig;

/// The schema name Foxglove knows.
pub const SCENE_SCHEMA_NAME: &str = "foxglove.SceneUpdate";
/// The one scene topic of a recording.
pub const SCENE_TOPIC: &str = "/field/scene";
/// The frame every entity is in.
pub const FRAME: &str = "field";

/// A JSON Schema of the parts of `foxglove.SceneUpdate` written here (the
/// panel recognises the schema by its name; the messages carry every
/// field of the full schema).
pub const SCENE_SCHEMA: &str = r##"{
  "title": "foxglove.SceneUpdate",
  "description": "An update to the entities displayed in a 3D scene",
  "type": "object",
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"]},
    "vector3": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}, "required": ["x", "y", "z"]},
    "quaternion": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}, "required": ["x", "y", "z", "w"]},
    "pose": {"type": "object", "properties": {"position": {"$ref": "#/$defs/vector3"}, "orientation": {"$ref": "#/$defs/quaternion"}}, "required": ["position", "orientation"]},
    "color": {"type": "object", "properties": {"r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"}, "a": {"type": "number"}}, "required": ["r", "g", "b", "a"]}
  },
  "properties": {
    "deletions": {"type": "array"},
    "entities": {
      "type": "array",
      "items": {
        "title": "foxglove.SceneEntity",
        "type": "object",
        "properties": {
          "timestamp": {"$ref": "#/$defs/time"},
          "frame_id": {"type": "string"},
          "id": {"type": "string"},
          "lifetime": {"$ref": "#/$defs/time"},
          "frame_locked": {"type": "boolean"},
          "metadata": {"type": "array", "items": {"type": "object", "properties": {"key": {"type": "string"}, "value": {"type": "string"}}}},
          "arrows": {"type": "array", "items": {"type": "object", "properties": {"pose": {"$ref": "#/$defs/pose"}, "shaft_length": {"type": "number"}, "shaft_diameter": {"type": "number"}, "head_length": {"type": "number"}, "head_diameter": {"type": "number"}, "color": {"$ref": "#/$defs/color"}}}},
          "cubes": {"type": "array", "items": {"type": "object", "properties": {"pose": {"$ref": "#/$defs/pose"}, "size": {"$ref": "#/$defs/vector3"}, "color": {"$ref": "#/$defs/color"}}}},
          "spheres": {"type": "array", "items": {"type": "object", "properties": {"pose": {"$ref": "#/$defs/pose"}, "size": {"$ref": "#/$defs/vector3"}, "color": {"$ref": "#/$defs/color"}}}},
          "cylinders": {"type": "array"},
          "lines": {"type": "array", "items": {"type": "object", "properties": {"type": {"type": "integer"}, "pose": {"$ref": "#/$defs/pose"}, "thickness": {"type": "number"}, "scale_invariant": {"type": "boolean"}, "points": {"type": "array", "items": {"$ref": "#/$defs/vector3"}}, "color": {"$ref": "#/$defs/color"}, "colors": {"type": "array"}, "indices": {"type": "array"}}}},
          "triangles": {"type": "array"},
          "texts": {"type": "array", "items": {"type": "object", "properties": {"pose": {"$ref": "#/$defs/pose"}, "billboard": {"type": "boolean"}, "font_size": {"type": "number"}, "scale_invariant": {"type": "boolean"}, "color": {"$ref": "#/$defs/color"}, "text": {"type": "string"}}}},
          "models": {"type": "array"}
        },
        "required": ["timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"]
      }
    }
  },
  "required": ["deletions", "entities"]
}"##;

fn time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

fn v3(x: f64, y: f64, z: f64) -> Value {
    json!({ "x": x, "y": y, "z": z })
}

/// A pose at (x, y) metres, turned by `theta` rad about z.
fn pose(x: f64, y: f64, z: f64, theta: f64) -> Value {
    let h = theta / 2.0;
    json!({
        "position": v3(x, y, z),
        "orientation": { "x": 0.0, "y": 0.0, "z": h.sin(), "w": h.cos() }
    })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({ "r": r, "g": g, "b": b, "a": a })
}

/// An entity with every primitive list present (empty unless given).
fn entity(id: &str, ns: u64, parts: &[(&str, Vec<Value>)]) -> Value {
    let mut e = json!({
        "timestamp": time(ns),
        "frame_id": FRAME,
        "id": id,
        "lifetime": { "sec": 0, "nsec": 0 },
        "frame_locked": false,
        "metadata": [],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [], "triangles": [], "texts": [], "models": []
    });
    for (kind, items) in parts {
        e[*kind] = Value::Array(items.clone());
    }
    e
}

fn line(points: &[(f64, f64)], closed: bool, rgba: &Value) -> Value {
    json!({
        "type": i32::from(closed),
        "pose": pose(0.0, 0.0, 0.0, 0.0),
        "thickness": 0.03,
        "scale_invariant": false,
        "points": points.iter().map(|&(x, y)| v3(x, y, 0.0)).collect::<Vec<_>>(),
        "color": rgba,
        "colors": [],
        "indices": []
    })
}

/// The field's lines and goals, once at the start (`ns`: log time).
pub fn field_update(field: &FieldConfig, ns: u64) -> Value {
    let (hx, hy) = (field.length / 2000.0, field.width / 2000.0);
    let (gx, gy) = (field.penalty_depth / 1000.0, field.penalty_width / 2000.0);
    let white = || color(1.0, 1.0, 1.0, 1.0);
    let box_at = |sign: f64| {
        line(
            &[
                (sign * hx, -gy),
                (sign * (hx - gx), -gy),
                (sign * (hx - gx), gy),
                (sign * hx, gy),
            ],
            false,
            &white(),
        )
    };
    let lines = vec![
        line(
            &[(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)],
            true,
            &white(),
        ),
        line(&[(0.0, -hy), (0.0, hy)], false, &white()),
        box_at(1.0),
        box_at(-1.0),
    ];
    let goal_w = field.goal_width / 1000.0;
    let goal = |sign: f64, rgba: Value| {
        json!({
            "pose": pose(sign * (hx + 0.15), 0.0, 0.15, 0.0),
            "size": v3(0.3, goal_w, 0.3),
            "color": rgba
        })
    };
    // The home team attacks the net at +x (NET1 is the one it attacks).
    let cubes = vec![
        goal(1.0, color(0.9, 0.8, 0.1, 0.8)),
        goal(-1.0, color(0.2, 0.4, 0.9, 0.8)),
    ];
    let grass = json!({
        "pose": pose(0.0, 0.0, -0.01, 0.0),
        "size": v3(2.0 * hx + 0.6, 2.0 * hy + 0.6, 0.005),
        "color": color(0.1, 0.45, 0.15, 1.0)
    });
    let mut all = cubes;
    all.push(grass);
    json!({
        "deletions": [],
        "entities": [entity("field", ns, &[("lines", lines), ("cubes", all)])]
    })
}

/// (x, y, theta rad) of the robot's own field frame in the home frame.
fn to_home(away: bool, x: f64, y: f64, theta_deg: f64) -> (f64, f64, f64) {
    let t = theta_deg.to_radians();
    if away {
        (-x, -y, t + std::f64::consts::PI)
    } else {
        (x, y, t)
    }
}

/// A robot's moment (`name`: its name in the recording's topics).
pub fn robot_update(name: &str, view: &TelemetryView, ns: u64) -> Value {
    let away = view.side.as_deref() == Some("away");
    let side_color = |a: f64| {
        if away {
            color(0.2, 0.4, 0.95, a)
        } else {
            color(0.95, 0.3, 0.2, a)
        }
    };
    let (x, y, t) = to_home(away, view.pose.x, view.pose.y, view.pose.theta);
    let (x, y) = (x / 1000.0, y / 1000.0);
    let body =
        json!({ "pose": pose(x, y, 0.1, t), "size": v3(0.3, 0.18, 0.2), "color": side_color(0.9) });
    let heading = json!({
        "pose": pose(x, y, 0.22, t),
        "shaft_length": 0.25, "shaft_diameter": 0.03,
        "head_length": 0.1, "head_diameter": 0.07,
        "color": side_color(1.0)
    });
    let label = json!({
        "pose": pose(x, y, 0.45, 0.0),
        "billboard": true, "font_size": 14.0, "scale_invariant": true,
        "color": color(1.0, 1.0, 1.0, 1.0),
        "text": format!("{name} {}", if view.behavior.is_empty() { "-" } else { &view.behavior })
    });
    let mut entities = vec![entity(
        &format!("robot/{name}"),
        ns,
        &[
            ("cubes", vec![body]),
            ("arrows", vec![heading]),
            ("texts", vec![label]),
        ],
    )];
    if view.global_ball_quality > 0.0 {
        let (bx, by, _) = to_home(away, view.global_ball[0], view.global_ball[1], 0.0);
        let ball = json!({
            "pose": pose(bx / 1000.0, by / 1000.0, 0.04, 0.0),
            "size": v3(0.085, 0.085, 0.085),
            "color": color(1.0, 0.55, 0.0, 0.4 + 0.6 * view.global_ball_quality.clamp(0.0, 1.0))
        });
        entities.push(entity(
            &format!("ball/{name}"),
            ns,
            &[("spheres", vec![ball])],
        ));
    } else {
        entities.push(entity(&format!("ball/{name}"), ns, &[]));
    }
    if let Some(truth) = &view.truth {
        let (tx, ty, tt) = to_home(away, truth.x, truth.y, truth.theta);
        let ghost = json!({ "pose": pose(tx / 1000.0, ty / 1000.0, 0.1, tt), "size": v3(0.3, 0.18, 0.2), "color": side_color(0.25) });
        entities.push(entity(
            &format!("truth/{name}"),
            ns,
            &[("cubes", vec![ghost])],
        ));
        let (bx, by, _) = to_home(away, truth.ball_x, truth.ball_y, 0.0);
        let ball = json!({
            "pose": pose(bx / 1000.0, by / 1000.0, 0.04, 0.0),
            "size": v3(0.085, 0.085, 0.085),
            "color": color(1.0, 0.55, 0.0, 1.0)
        });
        entities.push(entity("truth/ball", ns, &[("spheres", vec![ball])]));
    }
    json!({ "deletions": [], "entities": entities })
}

/// The plain numeric set-points channel's schema.
pub const SETPOINTS_SCHEMA_NAME: &str = "thinkingcap.SetPoints";
pub const SETPOINTS_SCHEMA: &str = r#"{"title":"thinkingcap.SetPoints","type":"object","properties":{"t_ms":{"type":"integer"},"vlin":{"type":"number"},"vlat":{"type":"number"},"vrot":{"type":"number"},"applied_vlin":{"type":"number"},"applied_vlat":{"type":"number"},"applied_vrot":{"type":"number"},"kick":{"type":"integer","description":"1 when a kick was asked for this cycle"}},"required":["t_ms","vlin","vlat","vrot","applied_vlin","applied_vlat","applied_vrot","kick"]}"#;

/// A robot's set-points as plain numbers (mm/s, deg/s), for plots.
pub fn setpoints(view: &TelemetryView) -> Value {
    json!({
        "t_ms": view.t_ms,
        "vlin": view.setpoints.vlin,
        "vlat": view.setpoints.vlat,
        "vrot": view.setpoints.vrot,
        "applied_vlin": view.applied.vlin,
        "applied_vlat": view.applied.vlat,
        "applied_vrot": view.applied.vrot,
        "kick": i32::from(view.kick.is_some())
    })
}
