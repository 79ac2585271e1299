#![allow(clippy::unwrap_used)] // a failure is the test failing

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::runner::{SimRunConfig, SimRunner};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// 5 s of the attacker HFSM and a goalkeeper, recorded.
fn recording(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tc-rec-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("sim.mcap");
    let mut sim = SimRunner::new(SimRunConfig {
        seconds: 5.0,
        behaviors_dir: root().join("behaviors"),
        watch: false,
        controller: crate::cycle::ControllerConfig {
            behavior: String::new(),
            ..Default::default()
        },
        hfsm: Some(root().join("projects/attacker.hfsm.json")),
        ..SimRunConfig::default()
    })
    .unwrap();
    sim.record_to(&path).unwrap();
    sim.add_robot(
        crate::cycle::ControllerConfig {
            behavior: "goalkeeper".into(),
            team: crate::game::Team::Away,
            player: 1,
            ..Default::default()
        },
        crate::geometry::Pose::in_world(2450.0, 0.0, std::f64::consts::PI),
        None,
    )
    .unwrap();
    sim.run(|_, _| {}).unwrap();
    path
}

#[test]
fn a_robot_s_channels_name_its_team_and_player() {
    let path = recording("players");
    let bytes = std::fs::read(&path).unwrap();
    let mut seen = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/robot/1/telemetry" {
            let meta = &m.channel.metadata;
            assert_eq!(
                meta.get("side").map(String::as_str),
                Some("away"),
                "{meta:?}"
            );
            assert_eq!(
                meta.get("player").map(String::as_str),
                Some("1"),
                "{meta:?}"
            );
            assert_eq!(
                meta.get("robot_id").map(String::as_str),
                Some("1"),
                "{meta:?}"
            );
            seen += 1;
        }
    }
    assert_eq!(seen, 50);
}

#[test]
fn a_recording_has_the_foxglove_scene_the_setpoints_and_the_tapes_as_the_mcap_reader_sees_them() {
    let path = recording("channels");
    let bytes = std::fs::read(&path).unwrap();
    // (topic) → (schema name, schema encoding, message encoding, count).
    let mut seen: BTreeMap<String, (String, String, String, usize)> = BTreeMap::new();
    let mut first_scene = None;
    let mut a_setpoint = None;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap();
        let e = seen.entry(m.channel.topic.clone()).or_insert((
            schema.name.clone(),
            schema.encoding.clone(),
            m.channel.message_encoding.clone(),
            0,
        ));
        e.3 += 1;
        if m.channel.topic == "/field/scene" && first_scene.is_none() {
            first_scene = Some(serde_json::from_slice::<serde_json::Value>(&m.data).unwrap());
        }
        if m.channel.topic == "/robot/0/setpoints" && a_setpoint.is_none() {
            a_setpoint = Some(serde_json::from_slice::<serde_json::Value>(&m.data).unwrap());
        }
    }
    let expect = |topic: &str, schema: &str| {
        let (name, enc, msg, n) = seen
            .get(topic)
            .unwrap_or_else(|| panic!("no {topic} in {:?}", seen.keys()));
        assert_eq!(name, schema, "{topic}");
        assert_eq!(enc, "jsonschema", "{topic}");
        assert_eq!(msg, "json", "{topic}");
        *n
    };
    assert_eq!(expect("/field/scene", "foxglove.SceneUpdate"), 1 + 2 * 50);
    for robot in ["0", "1"] {
        assert_eq!(
            expect(
                &format!("/robot/{robot}/telemetry"),
                "thinkingcap.Telemetry"
            ),
            50
        );
        assert_eq!(
            expect(&format!("/robot/{robot}/tape"), "thinkingcap.CycleTape"),
            50
        );
        assert_eq!(
            expect(
                &format!("/robot/{robot}/setpoints"),
                "thinkingcap.SetPoints"
            ),
            50
        );
    }
    assert_eq!(expect("/sim/world", "thinkingcap.WorldSnapshot"), 50);
    // The first scene message draws the field; every entity carries all
    // of the primitive lists the schema requires.
    let scene = first_scene.unwrap();
    let field = &scene["entities"][0];
    assert_eq!(field["id"], "field");
    assert_eq!(field["frame_id"], "field");
    assert_eq!(field["lines"].as_array().unwrap().len(), 4);
    for key in [
        "arrows",
        "cubes",
        "spheres",
        "cylinders",
        "lines",
        "triangles",
        "texts",
        "models",
        "metadata",
    ] {
        assert!(field[key].is_array(), "{key}");
    }
    // The field's boundary, in metres.
    let corner = &field["lines"][0]["points"][0];
    let f = crate::field::FieldConfig::default();
    assert!(
        (corner["x"].as_f64().unwrap().abs() - f.length / 2000.0).abs() < 1e-9,
        "{corner}"
    );
    assert!(
        (corner["y"].as_f64().unwrap().abs() - f.width / 2000.0).abs() < 1e-9,
        "{corner}"
    );
    // Set-points are plain numbers.
    let sp = a_setpoint.unwrap();
    for key in [
        "vlin",
        "vlat",
        "vrot",
        "applied_vlin",
        "applied_vlat",
        "applied_vrot",
    ] {
        assert!(sp[key].is_f64() || sp[key].is_i64(), "{key}: {sp}");
    }
    // The scripts and each robot's description are in the file.
    let file = super::read::TapeFile::open(&path, |_| true).unwrap();
    assert!(file.attachments.contains_key("behaviors/goalkeeper.lua"));
    assert!(file.attachments.contains_key("projects/attacker.hfsm.json"));
    let attacker = file.info("0").unwrap();
    assert_eq!(attacker.project.as_deref(), Some("attacker.hfsm.json"));
    assert_eq!(file.info("1").unwrap().side, "away");
    assert!(file.damaged.is_none());
}

#[test]
fn a_robot_entity_sits_where_the_robot_is_in_the_home_frame() {
    let path = recording("scene");
    let bytes = std::fs::read(&path).unwrap();
    let mut last: BTreeMap<String, serde_json::Value> = BTreeMap::new();
    let mut truth = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        if m.channel.topic == "/field/scene" {
            for e in v["entities"].as_array().unwrap() {
                last.insert(e["id"].as_str().unwrap().to_owned(), e.clone());
            }
        }
        if m.channel.topic == "/sim/world" {
            truth = v["robots"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| (r["id"].to_string(), r["pose"].clone()))
                .collect();
        }
    }
    // The away keeper's ghost (its true pose) is where the world has it,
    // though its telemetry is in its own (turned) field frame.
    let ghost = &last["truth/1"]["cubes"][0]["pose"]["position"];
    let world = &truth["1"];
    assert!(
        (ghost["x"].as_f64().unwrap() - world[0].as_f64().unwrap() / 1000.0).abs() < 0.01,
        "{ghost} vs {world}"
    );
    assert!(
        (ghost["y"].as_f64().unwrap() - world[1].as_f64().unwrap() / 1000.0).abs() < 0.01,
        "{ghost} vs {world}"
    );
    assert!(last.contains_key("robot/0") && last.contains_key("ball/0"));
}

/// A recording whose chunk says it holds gigabytes (a few kilobytes of
/// file: zeros compress to nothing) is refused before anything is
/// decompressed; a real recording passes.
#[test]
fn a_chunk_that_claims_gigabytes_is_refused_before_it_is_decompressed() {
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut w = crate::recording::write_options().create(&mut buf).unwrap();
        let channel = w.add_channel(0, "/x", "json", &BTreeMap::new()).unwrap();
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: channel,
                sequence: 0,
                log_time: 0,
                publish_time: 0,
            },
            b"{}",
        )
        .unwrap();
        w.finish().unwrap();
    }
    let mut bytes = buf.into_inner();
    assert!(crate::recording::read::check_decompression(&bytes).is_ok());
    // The first record after the magic and the header is the chunk:
    // opcode, length, start and end time, then the uncompressed size.
    let header_len = u64::from_le_bytes(bytes[9..17].try_into().unwrap()) as usize;
    let chunk = 8 + 1 + 8 + header_len;
    assert_eq!(bytes[chunk], 0x06, "a chunk");
    let size = chunk + 1 + 8 + 8 + 8;
    bytes[size..size + 8].copy_from_slice(&(3u64 << 29).to_le_bytes());
    let why = crate::recording::read::check_decompression(&bytes).unwrap_err();
    assert!(why.contains("1610612736 bytes uncompressed"), "{why}");
    let dir = std::env::temp_dir().join(format!("tc-rec-bomb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bomb.mcap");
    std::fs::write(&path, &bytes).unwrap();
    let e = crate::recording::read::TapeFile::open(&path, |_| true).unwrap_err();
    assert!(e.to_string().contains("is refused"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
    // A recording of the simulator passes.
    let real = std::fs::read(recording("bomb-real")).unwrap();
    assert!(crate::recording::read::check_decompression(&real).is_ok());
}
