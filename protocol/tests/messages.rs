//! The wire format, frozen: a JSON snapshot per message kind, a proptest
//! round trip of every kind (also through the envelope and chunking), and
//! the rejection of anything that is not exactly one message.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use proptest::prelude::*;
use protocol::chunk::{Chunk, Progress, Reassembler, split};
use protocol::envelope::{Kind, Opener, Sealer};
use protocol::robot_to_studio::{self as r2s, LogLevel, LogLine, Rejection, ScriptInfo};
use protocol::studio_to_robot::{self as s2r, Include, ScriptKind};
use protocol::telemetry::{TelemetryFrame, TelemetryView, TreeNode};
use protocol::{MAX_DATAGRAM, TeamKey};

fn frame() -> TelemetryFrame {
    TelemetryFrame {
        seq: 7,
        sent: 1_700_000_000_000,
        robot: 0,
        cycle: 70,
        t: 7000,
        beh: "go2ball".into(),
        path: Some("Attacker/GoToBall".into()),
        tested: vec![(1, "BallClose".into(), false)],
        state: "PLAYING".into(),
        role: "attacker".into(),
        book: (false, None),
        lps: vec![[812.5, -3.2, 1.0, 1.0, 0.0, 0.6]; 7],
        fix: Some("BALL".into()),
        scan: false,
        pan: -3.0,
        pose: [-1200.0, 300.0, 12.5, 0.9, 40.0, 35.0, 2.1],
        ball: [-400.0, 150.0, 0.8],
        bsrc: "own".into(),
        bvel: [0.0, 0.0],
        mates: vec![],
        sp: [250.0, 0.0, -6.4],
        app: [250.0, 0.0, -6.4],
        kick: None,
        tree: Some(TreeNode("go2ball".into(), 1.0, vec![])),
        cyc_us: 130,
        errs: 0,
        lua: 2100,
        stopped: false,
        paused: None,
        rules: Vec::new(),
        watch: Vec::new(),
        globals: vec![("kicks".into(), serde_json::json!(3))],
        globals_n: 1,
        who: Some(("home".into(), 2)),
        drops: 0,
        truth: None,
        body: None,
    }
}

fn s2r_samples() -> Vec<(s2r::Message, &'static str)> {
    vec![
        (
            s2r::Message::Hello {
                version: 2,
                client: "studio".into(),
                nonce: 77,
            },
            r#"{"type":"hello","version":2,"client":"studio","nonce":77}"#,
        ),
        (
            s2r::Message::Subscribe {
                rate_hz: 10.0,
                include: Include::default(),
            },
            r#"{"type":"subscribe","rate_hz":10.0,"include":{"tree":true,"transitions":true,"log":true,"tape":false}}"#,
        ),
        (s2r::Message::Unsubscribe, r#"{"type":"unsubscribe"}"#),
        (
            s2r::Message::PushScript {
                request: 3,
                kind: ScriptKind::Behavior,
                name: "lookball".into(),
                source: "chaos.setVrot(50)".into(),
            },
            r#"{"type":"push_script","request":3,"kind":"behavior","name":"lookball","source":"chaos.setVrot(50)"}"#,
        ),
        (
            s2r::Message::PullScript {
                request: 4,
                name: "go2ball".into(),
            },
            r#"{"type":"pull_script","request":4,"name":"go2ball"}"#,
        ),
        (
            s2r::Message::ListScripts { request: 5 },
            r#"{"type":"list_scripts","request":5}"#,
        ),
        (
            s2r::Message::RunBehavior {
                request: 6,
                name: "dokick".into(),
            },
            r#"{"type":"run_behavior","request":6,"name":"dokick"}"#,
        ),
        (
            s2r::Message::RunHfsm {
                request: 7,
                name: "attacker".into(),
            },
            r#"{"type":"run_hfsm","request":7,"name":"attacker"}"#,
        ),
        (
            s2r::Message::Stop { request: 8 },
            r#"{"type":"stop","request":8}"#,
        ),
        (
            s2r::Message::Ping {
                request: 9,
                sent_ms: 12,
            },
            r#"{"type":"ping","request":9,"sent_ms":12}"#,
        ),
    ]
}

fn r2s_samples() -> Vec<(r2s::Message, String)> {
    let frame_json = serde_json::to_string(&frame()).unwrap();
    vec![
        (
            r2s::Message::Hello {
                version: 1,
                robot_id: 0,
                team: "home".into(),
                player: 2,
                script_cache: "bytecode".into(),
                scripts: vec![ScriptInfo { name: "go2ball".into(), hash: "00ff00ff00ff00ff".into(), bytes: 1200 }],
                hfsm: None,
                session: 5,
            },
            r#"{"type":"hello","version":1,"robot_id":0,"team":"home","player":2,"script_cache":"bytecode","scripts":[{"name":"go2ball","hash":"00ff00ff00ff00ff","bytes":1200}],"session":5}"#.into(),
        ),
        (r2s::Message::UnknownSession, r#"{"type":"unknown_session"}"#.into()),
        (
            r2s::Message::ChunkRefused { msg_id: 4, reason: "too large: 1.1 MB, limit 1 MiB".into() },
            r#"{"type":"chunk_refused","msg_id":4,"reason":"too large: 1.1 MB, limit 1 MiB"}"#.into(),
        ),
        (r2s::Message::Refused { reason: "protocol version 2".into() }, r#"{"type":"refused","reason":"protocol version 2"}"#.into()),
        (r2s::Message::Ack { request: 3, message: "lookball v2 in place".into(), pushed: None }, r#"{"type":"ack","request":3,"message":"lookball v2 in place"}"#.into()),
        (
            r2s::Message::Reject {
                request: 3,
                rejection: Rejection { file: Some("lookball.lua".into()), line: Some(4), column: Some(9), message: "'=' expected".into() },
            },
            r#"{"type":"reject","request":3,"rejection":{"file":"lookball.lua","line":4,"column":9,"message":"'=' expected"}}"#.into(),
        ),
        (r2s::Message::ChunkStatus { msg_id: 2, count: 4, missing: vec![1, 3] }, r#"{"type":"chunk_status","msg_id":2,"count":4,"missing":[1,3]}"#.into()),
        (r2s::Message::Script { request: 4, name: "go2ball".into(), source: "x".into() }, r#"{"type":"script","request":4,"name":"go2ball","source":"x"}"#.into()),
        (r2s::Message::Scripts { request: 5, scripts: vec![] }, r#"{"type":"scripts","request":5,"scripts":[]}"#.into()),
        (r2s::Message::Pong { request: 9, sent_ms: 12, robot_ms: 3400 }, r#"{"type":"pong","request":9,"sent_ms":12,"robot_ms":3400}"#.into()),
        (r2s::Message::Telemetry(Box::new(frame())), format!("{{\"type\":\"telemetry\",{}", &frame_json[1..])),
        (
            r2s::Message::Log { lines: vec![LogLine { t_ms: 100, level: LogLevel::Error, behavior: Some("b".into()), text: "b.lua:2: boom".into() }] },
            r#"{"type":"log","lines":[{"t_ms":100,"level":"error","behavior":"b","text":"b.lua:2: boom"}]}"#.into(),
        ),
    ]
}

#[test]
fn the_lps_order_on_the_wire_is_the_documented_one() {
    // docs/protocol.md and recordings name this order; the robot's
    // ObjectId::ALL defines it.
    assert_eq!(
        protocol::telemetry::OBJECTS,
        ["BALL", "NET1", "NET2", "LM1", "LM2", "LM3", "LM4"]
    );
}

#[test]
fn an_older_studio_s_hfsm_kind_reads_as_a_lua_script() {
    let m: s2r::Message = serde_json::from_str(
        r#"{"type":"push_script","request":1,"kind":"hfsm","name":"attacker","source":"x = 1"}"#,
    )
    .unwrap();
    assert!(matches!(
        m,
        s2r::Message::PushScript {
            kind: ScriptKind::Behavior,
            ..
        }
    ));
}

#[test]
fn json_snapshots_studio_to_robot() {
    for (m, want) in s2r_samples() {
        assert_eq!(
            String::from_utf8(s2r::encode(&m).expect("a message encodes")).unwrap(),
            want
        );
        assert_eq!(s2r::decode(want.as_bytes()).unwrap(), m);
    }
}

#[test]
fn json_snapshots_robot_to_studio() {
    for (m, want) in r2s_samples() {
        assert_eq!(
            String::from_utf8(r2s::encode(&m).expect("a message encodes")).unwrap(),
            want
        );
        assert_eq!(r2s::decode(want.as_bytes()).unwrap(), m);
    }
}

#[test]
fn telemetry_frame_snapshot_and_size() {
    let json = serde_json::to_string(&frame()).unwrap();
    assert_eq!(
        json,
        r#"{"seq":7,"sent":1700000000000,"robot":0,"cycle":70,"t":7000,"beh":"go2ball","path":"Attacker/GoToBall","tested":[[1,"BallClose",false]],"state":"PLAYING","role":"attacker","book":[false,null],"lps":[[812.5,-3.2,1.0,1.0,0.0,0.6],[812.5,-3.2,1.0,1.0,0.0,0.6],[812.5,-3.2,1.0,1.0,0.0,0.6],[812.5,-3.2,1.0,1.0,0.0,0.6],[812.5,-3.2,1.0,1.0,0.0,0.6],[812.5,-3.2,1.0,1.0,0.0,0.6],[812.5,-3.2,1.0,1.0,0.0,0.6]],"fix":"BALL","scan":false,"pan":-3.0,"pose":[-1200.0,300.0,12.5,0.9,40.0,35.0,2.1],"ball":[-400.0,150.0,0.8],"bsrc":"own","bvel":[0.0,0.0],"sp":[250.0,0.0,-6.4],"app":[250.0,0.0,-6.4],"tree":["go2ball",1.0,[]],"globals":[["kicks",3]],"globals_n":1,"who":["home",2],"cyc_us":130,"errs":0,"lua":2100,"stopped":false,"drops":0}"#
    );
    let view = TelemetryView::from(&frame());
    let v = serde_json::to_value(&view).unwrap();
    assert_eq!(v["behavior"], "go2ball");
    assert_eq!(v["game_state"], "PLAYING");
    assert_eq!(v["lps"][0]["object"], "BALL");
    assert_eq!(v["setpoints"]["vlin"], 250.0);
    assert_eq!(v["globals"][0]["expr"], "kicks");
    assert_eq!(v["globals"][0]["value"], 3);
    assert_eq!(v["globals_count"], 1);
    assert_eq!(
        (v["side"].as_str(), v["player"].as_u64()),
        (Some("home"), Some(2))
    );
}

#[test]
fn a_big_tree_is_pruned_to_fit_one_datagram() {
    let mut f = frame();
    let leaf = |n: &str| TreeNode(n.into(), 0.5, vec![]);
    let mid = |n: &str| {
        TreeNode(
            n.into(),
            0.7,
            (0..6)
                .map(|k| leaf(&format!("{n}_leaf_behavior_{k}")))
                .collect(),
        )
    };
    f.tree = Some(TreeNode(
        "goalkeeper".into(),
        1.0,
        (0..6).map(|k| mid(&format!("meta_behavior_{k}"))).collect(),
    ));
    assert!(f.encoded_len() > 1100);
    assert!(f.fit(1100));
    assert!(f.encoded_len() <= 1100);
    assert!(f.tree.is_some(), "kept the upper levels");
}

#[test]
fn rule_truths_go_first_and_the_top_behaviors_rules_last_when_a_frame_shrinks() {
    let mut f = frame();
    f.tree = Some(TreeNode("goalkeeper".into(), 1.0, vec![]));
    f.rules = (0..60)
        .map(|k| {
            (
                if k < 10 { "goalkeeper" } else { "gkcutb" }.to_owned(),
                k + 1,
                "TURN".to_owned(),
                "LEFT".to_owned(),
                0.25,
            )
        })
        .collect();
    f.watch = vec![(
        "chaos.lps_getLpo(BALL).rho".into(),
        serde_json::json!(512.5),
    )];
    assert!(f.encoded_len() > 1100);
    assert!(f.fit(1100));
    assert!(f.encoded_len() <= 1100);
    assert!(!f.rules.is_empty(), "some rules fit");
    assert!(f.rules.len() < 60);
    assert_eq!(f.rules[0].0, "goalkeeper", "the top behavior's rules stay");
    assert!(
        f.tree.is_some() && !f.watch.is_empty(),
        "kept before the rules went"
    );
    let view = TelemetryView::from(&f);
    assert_eq!(view.rules[0].output, "TURN");
    assert_eq!(view.watch[0].value, 512.5);
}

fn arb_s2r() -> impl Strategy<Value = s2r::Message> {
    let name = "[a-z][a-z0-9_]{0,15}";
    let text = "\\PC{0,200}";
    prop_oneof![
        (any::<u8>(), text, any::<u64>()).prop_map(|(version, client, nonce)| {
            s2r::Message::Hello {
                version,
                client,
                nonce,
            }
        }),
        (
            0.0f64..100.0,
            any::<bool>(),
            any::<bool>(),
            any::<bool>(),
            any::<bool>()
        )
            .prop_map(
                |(rate_hz, tree, transitions, log, tape)| s2r::Message::Subscribe {
                    rate_hz,
                    include: Include {
                        tree,
                        transitions,
                        log,
                        tape,
                    }
                }
            ),
        Just(s2r::Message::Unsubscribe),
        (any::<u64>(), any::<bool>(), name, text).prop_map(|(request, h, name, source)| {
            s2r::Message::PushScript {
                request,
                kind: if h {
                    ScriptKind::Project
                } else {
                    ScriptKind::Behavior
                },
                name,
                source,
            }
        }),
        (any::<u64>(), name).prop_map(|(request, name)| s2r::Message::PullScript { request, name }),
        any::<u64>().prop_map(|request| s2r::Message::ListScripts { request }),
        (any::<u64>(), name)
            .prop_map(|(request, name)| s2r::Message::RunBehavior { request, name }),
        (any::<u64>(), name).prop_map(|(request, name)| s2r::Message::RunHfsm { request, name }),
        any::<u64>().prop_map(|request| s2r::Message::Stop { request }),
        (any::<u64>(), any::<u64>())
            .prop_map(|(request, sent_ms)| s2r::Message::Ping { request, sent_ms }),
    ]
}

fn arb_r2s() -> impl Strategy<Value = r2s::Message> {
    let name = "[a-z][a-z0-9_]{0,15}";
    let text = "\\PC{0,200}";
    prop_oneof![
        (any::<u8>(), any::<u32>(), name, any::<u8>()).prop_map(
            |(version, robot_id, team, player)| r2s::Message::Hello {
                version,
                robot_id,
                team,
                player,
                script_cache: "source".into(),
                scripts: vec![ScriptInfo {
                    name: "a".into(),
                    hash: "0".into(),
                    bytes: 1
                }],
                hfsm: Some("attacker".into()),
                session: u64::from(robot_id) << 20,
            }
        ),
        Just(r2s::Message::UnknownSession),
        (any::<u64>(), text)
            .prop_map(|(msg_id, reason)| r2s::Message::ChunkRefused { msg_id, reason }),
        text.prop_map(|reason| r2s::Message::Refused { reason }),
        (any::<u64>(), text).prop_map(|(request, message)| r2s::Message::Ack {
            request,
            message,
            pushed: None
        }),
        (any::<u64>(), proptest::option::of(any::<u32>()), text).prop_map(
            |(request, line, message)| r2s::Message::Reject {
                request,
                rejection: Rejection {
                    file: Some("f.lua".into()),
                    line,
                    column: line.map(|l| l / 2),
                    message
                }
            }
        ),
        (
            any::<u64>(),
            any::<u16>(),
            proptest::collection::vec(any::<u16>(), 0..10)
        )
            .prop_map(|(msg_id, count, missing)| r2s::Message::ChunkStatus {
                msg_id,
                count,
                missing
            }),
        (any::<u64>(), name, text).prop_map(|(request, name, source)| r2s::Message::Script {
            request,
            name,
            source
        }),
        any::<u64>().prop_map(|request| r2s::Message::Scripts {
            request,
            scripts: vec![]
        }),
        (any::<u64>(), any::<u64>(), any::<u64>()).prop_map(|(request, sent_ms, robot_ms)| {
            r2s::Message::Pong {
                request,
                sent_ms,
                robot_ms,
            }
        }),
        (any::<u64>(), -5000.0f64..5000.0).prop_map(|(seq, x)| {
            let mut f = frame();
            f.seq = seq;
            f.pose[0] = protocol::telemetry::round1(x);
            r2s::Message::Telemetry(Box::new(f))
        }),
        (any::<u64>(), text).prop_map(|(t_ms, text)| r2s::Message::Log {
            lines: vec![LogLine {
                t_ms,
                level: LogLevel::Print,
                behavior: None,
                text
            }]
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_studio_message_round_trips(m in arb_s2r()) {
        prop_assert_eq!(s2r::decode(&s2r::encode(&m).expect("a message encodes")).unwrap(), m);
    }

    #[test]
    fn every_robot_message_round_trips(m in arb_r2s()) {
        prop_assert_eq!(r2s::decode(&r2s::encode(&m).expect("a message encodes")).unwrap(), m);
    }

    #[test]
    fn any_message_survives_envelope_and_chunking(m in arb_s2r(), pad in 0usize..5000) {
        let key = TeamKey::from_text("the team key of the test");
        let mut sealer = Sealer::new(Some(key.clone()));
        let opener = Opener::new(Some(key));
        let mut bytes = s2r::encode(&m).expect("a message encodes");
        // Pad through the source so messages of every size go through chunking.
        if let s2r::Message::PushScript { request, kind, name, source } = &m {
            bytes = s2r::encode(&s2r::Message::PushScript { request: *request, kind: *kind, name: name.clone(), source: format!("{source}{}", "-".repeat(pad)) }).expect("a message encodes");
        }
        let chunks = split(1, &bytes).unwrap();
        let mut r = Reassembler::default();
        let mut out = None;
        for c in chunks {
            let d = sealer.seal(Kind::Chunk, 9, &c.encode()).unwrap();
            prop_assert!(d.len() <= MAX_DATAGRAM);
            let opened = opener.open(&d).unwrap();
            if let Progress::Complete(b) = r.add(opened.sender, Chunk::decode(&opened.payload).unwrap(), std::time::Instant::now()).unwrap() {
                out = Some(b);
            }
        }
        prop_assert_eq!(out.unwrap(), bytes);
    }
}

#[test]
fn anything_but_exactly_one_message_is_refused() {
    let good = s2r::encode(&s2r::Message::Stop { request: 1 }).expect("a message encodes");
    let mut trailing = good.clone();
    trailing.extend_from_slice(b"{}");
    assert!(s2r::decode(&trailing).is_err(), "trailing garbage");
    assert!(s2r::decode(&good[..good.len() - 1]).is_err(), "truncated");
    assert!(
        s2r::decode(br#"{"type":"launch_missiles","request":1}"#).is_err(),
        "unknown kind"
    );
    assert!(s2r::decode(br#"{"type":"stop"}"#).is_err(), "missing field");
    assert!(s2r::decode(b"").is_err());
    assert!(s2r::decode(&[0xff, 0xfe]).is_err(), "not UTF-8 JSON");
    assert!(
        r2s::decode(br#"{"type":"ack","request":"x","message":""}"#).is_err(),
        "wrong type"
    );
}
