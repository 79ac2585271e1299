//! A studio client and a simulated robot over real UDP on loopback.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use e2e::proxy::{Faults, Proxy};
use e2e::robot::RobotThread;
use protocol::TeamKey;
use protocol::robot_to_studio::LogLevel;
use protocol::studio_to_robot::{Include, ScriptKind};
use studio::link::{Client, Event, LinkError};

const T: Duration = Duration::from_secs(10);

/// Frames until `pred` holds (or panic after `within`).
fn until_frame(
    c: &mut Client,
    within: Duration,
    mut pred: impl FnMut(&protocol::telemetry::TelemetryFrame) -> bool,
) -> protocol::telemetry::TelemetryFrame {
    let end = Instant::now() + within;
    let mut renew: Option<Instant> = None;
    while Instant::now() < end {
        if renew.is_none_or(|r| r.elapsed() > Duration::from_secs(2)) {
            c.subscribe(10.0, Include::default()).unwrap();
            renew = Some(Instant::now());
        }
        if let Some(Event::Telemetry { frame, .. }) =
            c.next_event(Duration::from_millis(100)).unwrap()
            && pred(&frame)
        {
            return *frame;
        }
    }
    panic!("no matching frame within {within:?}");
}

#[test]
fn push_run_stop_pull_and_list() {
    let robot = RobotThread::start("basic", "lookball", None);
    let mut c = Client::new(robot.addr, None).unwrap();
    let hello = c.hello(T).unwrap();
    assert_eq!(hello.script_cache, "bytecode");
    assert!(hello.scripts.iter().any(|s| s.name == "lookball"));
    // A changed lookball: its effect shows in the telemetry within a second.
    let source = "chaos.setNeeded(BALL, 1)\nchaos.setVlin(0)\nchaos.setVrot(33)\n";
    let pushed = Instant::now();
    let ack = c.push(ScriptKind::Behavior, "lookball", source, T).unwrap();
    assert!(ack.contains("lookball v2"), "{ack}");
    let f = until_frame(&mut c, Duration::from_secs(2), |f| f.sp[2] == 33.0);
    assert!(
        pushed.elapsed() < Duration::from_secs(1),
        "effect after {:?}",
        pushed.elapsed()
    );
    assert_eq!(f.beh, "lookball");
    assert_eq!(
        std::fs::read_to_string(robot.dir.join("lookball.lua")).unwrap(),
        source,
        "saved on the robot"
    );
    assert_eq!(c.pull("lookball", T).unwrap(), source);
    let list = c.list(T).unwrap();
    let entry = list.iter().find(|s| s.name == "lookball").unwrap();
    assert_eq!(entry.bytes, source.len());
    // Run another behavior alone, then stop, then run again.
    c.run_behavior("faceball", T).unwrap();
    until_frame(&mut c, Duration::from_secs(2), |f| f.beh == "faceball");
    c.stop(T).unwrap();
    let f = until_frame(&mut c, Duration::from_secs(2), |f| f.stopped);
    assert_eq!(f.app, [0.0, 0.0, 0.0]);
    c.run_behavior("lookball", T).unwrap();
    until_frame(&mut c, Duration::from_secs(2), |f| {
        !f.stopped && f.app[2] > 0.0
    });
    // Unknown behavior: a clear rejection.
    match c.run_behavior("nosuch", T) {
        Err(LinkError::Rejected(r)) => assert!(r.message.contains("no behavior nosuch")),
        other => panic!("{other:?}"),
    }
    assert!(c.ping(T).unwrap() < Duration::from_secs(1));
}

#[test]
fn a_syntax_error_is_rejected_with_its_line_and_column_and_the_old_code_keeps_running() {
    let robot = RobotThread::start("syntax", "lookball", None);
    let mut c = Client::new(robot.addr, None).unwrap();
    c.hello(T).unwrap();
    c.push(
        ScriptKind::Behavior,
        "lookball",
        "chaos.setNeeded(BALL, 1)\nchaos.setVrot(21)\n",
        T,
    )
    .unwrap();
    until_frame(&mut c, Duration::from_secs(2), |f| f.sp[2] == 21.0);
    match c.push(
        ScriptKind::Behavior,
        "lookball",
        "chaos.setVrot(40)\nlocal x = = 1\n",
        T,
    ) {
        Err(LinkError::Rejected(r)) => {
            assert_eq!(r.file.as_deref(), Some("lookball.lua"));
            assert_eq!((r.line, r.column), (Some(2), Some(11)), "{r:?}");
        }
        other => panic!("{other:?}"),
    }
    // The old version still runs, and its file is unchanged.
    let f = until_frame(&mut c, Duration::from_secs(1), |_| true);
    assert_eq!(f.sp[2], 21.0);
    assert!(
        std::fs::read_to_string(robot.dir.join("lookball.lua"))
            .unwrap()
            .contains("setVrot(21)")
    );
}

#[test]
fn a_runtime_error_of_a_pushed_script_is_reported_in_the_log_stream() {
    let robot = RobotThread::start("runtime", "lookball", None);
    let mut c = Client::new(robot.addr, None).unwrap();
    c.hello(T).unwrap();
    c.subscribe(10.0, Include::default()).unwrap();
    c.push(
        ScriptKind::Behavior,
        "oops",
        "chaos.setVlin(10)\nlocal t = nil\nlocal v = t.x\n",
        T,
    )
    .unwrap();
    c.run_behavior("oops", T).unwrap();
    let end = Instant::now() + Duration::from_secs(3);
    let mut found = None;
    while Instant::now() < end && found.is_none() {
        if let Some(Event::Log(lines)) = c.next_event(Duration::from_millis(100)).unwrap() {
            found = lines.into_iter().find(|l| l.level == LogLevel::Error);
        }
    }
    let line = found.expect("an error line");
    assert!(
        line.text.contains("oops.lua:3:") && line.text.contains("attempt to index"),
        "{}",
        line.text
    );
}

#[test]
fn a_64_kib_push_over_a_bad_link_completes_once_and_telemetry_keeps_flowing() {
    let robot = RobotThread::start("lossy", "lookball", None);
    for seed in 1..=3 {
        let proxy = Proxy::start(robot.addr, Faults::bad_wifi(seed)).unwrap();
        let mut c = Client::new(proxy.addr(), None).unwrap();
        c.hello(T).unwrap();
        // 64 KiB of source: a comment block and one set-point that identifies it.
        let padding: String = (0..1560).fold(String::new(), |mut s, i| {
            let _ = writeln!(s, "-- padding line {i:05} of the big behavior");
            s
        });
        let marker = 40 + seed;
        let source = format!("{padding}chaos.setNeeded(BALL, 1)\nchaos.setVrot({marker})\n");
        assert!(source.len() >= 64 * 1024 - 4096, "{}", source.len());
        let before = c.list(T).unwrap().into_iter().find(|s| s.name == "big");
        let ack = c
            .push_outcome(
                ScriptKind::Behavior,
                "big",
                &source,
                Duration::from_secs(30),
            )
            .unwrap();
        // Applied exactly once: the version went up by one.
        let version = ack.version;
        assert_eq!(ack.saved_as, "big.lua");
        assert_eq!(
            version,
            if before.is_some() { seed as u32 } else { 1 },
            "{}",
            ack.message()
        );
        assert_eq!(
            std::fs::read_to_string(robot.dir.join("big.lua")).unwrap(),
            source,
            "whole, never partial"
        );
        c.run_behavior("big", T).unwrap();
        let f = until_frame(&mut c, Duration::from_secs(5), |f| {
            f.sp[2] == f64::from(marker as u32)
        });
        assert_eq!(f.beh, "big");
        // Telemetry keeps flowing through the bad link.
        let mut frames = 0;
        let end = Instant::now() + Duration::from_secs(2);
        c.subscribe(10.0, Include::default()).unwrap();
        while Instant::now() < end {
            if let Some(Event::Telemetry { .. }) = c.next_event(Duration::from_millis(100)).unwrap()
            {
                frames += 1;
            }
        }
        assert!(frames >= 8, "{frames} frames in 2 s through 20 % loss");
        assert!(
            proxy
                .stats
                .dropped
                .load(std::sync::atomic::Ordering::Relaxed)
                > 0
        );
    }
}

#[test]
fn keys_are_required_checked_and_never_replayable() {
    let key = TeamKey::from_text("correct horse battery staple, team chaos");
    let robot = RobotThread::start("auth", "lookball", Some(key.clone()));
    // No key, wrong key: the robot drops everything, so nothing answers.
    for k in [None, Some(TeamKey::from_text("a wrong key of good length"))] {
        let mut c = Client::new(robot.addr, k).unwrap();
        assert!(matches!(
            c.hello(Duration::from_millis(500)),
            Err(LinkError::Timeout { .. })
        ));
    }
    assert!(
        robot
            .stats()
            .drops
            .load(std::sync::atomic::Ordering::Relaxed)
            > 0
            || {
                std::thread::sleep(Duration::from_millis(300));
                robot
                    .stats()
                    .drops
                    .load(std::sync::atomic::Ordering::Relaxed)
                    > 0
            }
    );
    // The right key works, and robot → studio datagrams are verified too.
    let mut c = Client::new(robot.addr, Some(key.clone())).unwrap();
    c.hello(T).unwrap();
    c.push(
        ScriptKind::Behavior,
        "lookball",
        "chaos.setNeeded(BALL, 1)\nchaos.setVrot(12)\n",
        T,
    )
    .unwrap();
    // A datagram sealed with the key but outside any session: refused
    // (replays across sessions and restarts: tests/link_replay.rs).
    let mut sealer = protocol::Sealer::new(Some(key));
    let stop = protocol::studio_to_robot::encode(&protocol::studio_to_robot::Message::Stop {
        request: 99,
    })
    .expect("a message encodes");
    let before = robot
        .stats()
        .drops
        .load(std::sync::atomic::Ordering::Relaxed);
    let s = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    for session in [0, 12345] {
        let d = sealer
            .seal(protocol::Kind::Message, session, &stop)
            .unwrap();
        s.send_to(&d, robot.addr).unwrap();
    }
    let end = Instant::now() + Duration::from_secs(3);
    while robot
        .stats()
        .drops
        .load(std::sync::atomic::Ordering::Relaxed)
        < before + 2
    {
        assert!(Instant::now() < end, "both refused and counted");
        std::thread::sleep(Duration::from_millis(50));
    }
    let f = until_frame(&mut c, Duration::from_secs(2), |_| true);
    assert!(!f.stopped, "the stop was not applied");
}

#[test]
fn a_flood_of_random_datagrams_changes_nothing_but_the_counters() {
    let robot = RobotThread::start("flood", "lookball", None);
    let s = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut rng = runtime::rng::Rng::new(3);
    let cycles_before = robot
        .stats()
        .cycles
        .load(std::sync::atomic::Ordering::Relaxed);
    let start = Instant::now();
    let mut header = Vec::new();
    header.extend_from_slice(b"TCSP");
    header.push(protocol::ENVELOPE_VERSION);
    for k in 0..100_000u32 {
        let n = rng.index(1400);
        let mut d: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
        if k % 3 == 0 && d.len() > header.len() {
            // A plausible header with garbage behind it.
            d[..header.len()].copy_from_slice(&header);
        }
        let _ = s.send_to(&d, robot.addr);
    }
    let elapsed = start.elapsed();
    std::thread::sleep(Duration::from_millis(500));
    let ran = robot
        .stats()
        .cycles
        .load(std::sync::atomic::Ordering::Relaxed)
        - cycles_before;
    let expected = (elapsed + Duration::from_millis(500)).as_secs_f64() * 10.0;
    assert!(
        ran as f64 >= 0.8 * expected - 2.0,
        "{ran} cycles in {elapsed:?} (expected ~{expected:.0})"
    );
    assert!(
        robot
            .stats()
            .worst_gap_us
            .load(std::sync::atomic::Ordering::Relaxed)
            < 1_000_000
    );
    let drops = robot
        .stats()
        .drops
        .load(std::sync::atomic::Ordering::Relaxed);
    assert!(drops > 1000, "drops counted: {drops}");
    // Still answers.
    let mut c = Client::new(robot.addr, None).unwrap();
    c.hello(T).unwrap();
    until_frame(&mut c, Duration::from_secs(2), |f| f.drops > 1000);
}

#[test]
fn an_incompatible_studio_is_refused_with_a_clear_message() {
    let robot = RobotThread::start("version", "lookball", None);
    // The studio of the version before the debugger, and one from the future.
    for version in [protocol::VERSION - 1, 9] {
        let s = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        s.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
        let mut sealer = protocol::Sealer::new(None);
        let hello = protocol::studio_to_robot::encode(&protocol::studio_to_robot::Message::Hello {
            version,
            client: "old".into(),
            nonce: 42,
        })
        .expect("a message encodes");
        s.send_to(
            &sealer.seal(protocol::Kind::Message, 0, &hello).unwrap(),
            robot.addr,
        )
        .unwrap();
        let mut buf = [0u8; 2048];
        let n = s.recv(&mut buf).unwrap();
        // The datagram layout is the one every version reads.
        assert_eq!(buf[4], protocol::ENVELOPE_VERSION);
        let opener = protocol::Opener::new(None);
        let opened = opener.open(&buf[..n]).unwrap();
        assert_eq!(opened.session, 42, "sealed with the studio's nonce");
        match protocol::robot_to_studio::decode(&opened.payload).unwrap() {
            protocol::robot_to_studio::Message::Refused { reason } => {
                assert!(reason.contains(&format!("version {version}")), "{reason}");
                assert!(reason.contains("update one of them"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn a_dual_stack_listener_without_a_key_takes_ipv4_loopback_studios() {
    // `[::]` sees an IPv4 peer as ::ffff:127.0.0.1, which is loopback too.
    let Ok(probe) = std::net::UdpSocket::bind("[::]:0") else {
        eprintln!("no IPv6 on this machine: nothing to test");
        return;
    };
    let port = probe.local_addr().unwrap().port();
    drop(probe);
    let robot = RobotThread::start_at(
        "dual-stack",
        "lookball",
        None,
        std::net::SocketAddr::from((std::net::Ipv6Addr::UNSPECIFIED, port)),
    );
    let v4 = std::net::SocketAddr::from(([127, 0, 0, 1], robot.addr.port()));
    let mut c = Client::new(v4, None).unwrap();
    let hello = c.hello(T).unwrap();
    assert!(hello.scripts.iter().any(|s| s.name == "lookball"));
    c.run_behavior("faceball", T).unwrap();
}

/// Hostile scripts pushed over the link: each is taken (it compiles),
/// runs, is stopped by its budget and disabled with the fallback standing
/// in, the robot cycles on at its period, and a fixed version pushed after
/// runs normally — the push compiled on the scripts' thread, answered
/// once it was in place.
#[test]
fn hostile_pushes_cost_only_the_script_and_a_fix_runs() {
    let robot = RobotThread::start("hostile", "lookball", None);
    let mut c = Client::new(robot.addr, None).unwrap();
    c.hello(T).unwrap();
    for (what, attack) in [
        (
            "sort",
            r#"local z = ("\0"):rep(1024):rep(1024) local t = {} for i = 1, 64 do t[i] = z end table.sort(t)"#,
        ),
        (
            "compare",
            r#"local a = ("\0"):rep(1 << 22) for i = 1, 1e6 do local c = a < a .. "" end"#,
        ),
        (
            "poison",
            "local _, m = pairs(math) m.floor = nil chaos.setVrot(1)",
        ),
        ("error", r#"error(("E"):rep(1024):rep(1024), 0)"#),
    ] {
        let ack = c.push(ScriptKind::Behavior, "lookball", attack, T).unwrap();
        assert!(ack.contains("in place"), "{what}: {ack}");
        // Its errors come as log lines, cut to a line's length.
        let end = Instant::now() + Duration::from_secs(30);
        let mut errors = 0;
        let mut renew: Option<Instant> = None;
        while errors < 3 {
            assert!(Instant::now() < end, "{what}: no errors reported");
            if renew.is_none_or(|r| r.elapsed() > Duration::from_secs(2)) {
                c.subscribe(10.0, Include::default()).unwrap();
                renew = Some(Instant::now());
            }
            if let Some(Event::Log(lines)) = c.next_event(Duration::from_millis(100)).unwrap() {
                for l in lines.iter().filter(|l| l.level == LogLevel::Error) {
                    assert!(l.text.len() < 4096, "{what}: {} bytes", l.text.len());
                    errors += 1;
                }
            }
        }
        // The robot cycles on, standing (the fallback or a stopped cycle).
        let f = until_frame(&mut c, Duration::from_secs(30), |f| f.sp[0] == 0.0);
        assert_eq!(f.sp[0], 0.0, "{what}");
    }
    // The API is intact and a fix runs.
    let fix = "chaos.setVrot(math.floor(21.7))";
    let ack = c.push(ScriptKind::Behavior, "lookball", fix, T).unwrap();
    assert!(ack.contains("in place"), "{ack}");
    until_frame(&mut c, Duration::from_secs(30), |f| f.sp[2] == 21.0);
    let worst = robot
        .stats()
        .worst_gap_us
        .load(std::sync::atomic::Ordering::Relaxed);
    assert!(worst < 1_000_000, "a gap of {worst} µs between cycles");
}
