//! The link cannot be replayed, starved or overfilled: captured datagrams
//! of a real studio are refused by the same robot, by the robot after a
//! restart with the same key, and after hundreds of other studios; forged
//! first chunks do not block a push; an oversized push gets a clear answer.

// Test code: a failed unwrap is a failed test.
#![allow(clippy::unwrap_used)]

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use e2e::proxy::{Faults, Proxy};
use e2e::robot::RobotThread;
use protocol::chunk::{CHUNK_DATA, Chunk, MAX_MESSAGE, Reassembler};
use protocol::robot_to_studio as r2s;
use protocol::studio_to_robot::{self as s2r, Include, ScriptKind};
use protocol::transfer::{Inbox, Received};
use protocol::{Kind, Opener, Sealer, TeamKey};
use studio::link::{Client, Event, LinkError};

const T: Duration = Duration::from_secs(10);

fn key() -> TeamKey {
    TeamKey::from_text("replay tests: a team key of good length")
}

/// The behavior the robot runs, from a fresh client's telemetry.
fn running(robot: SocketAddr) -> String {
    let mut c = Client::new(robot, Some(key())).unwrap();
    c.hello(T).unwrap();
    c.subscribe(10.0, Include::default()).unwrap();
    let end = Instant::now() + Duration::from_secs(3);
    while Instant::now() < end {
        if let Some(Event::Telemetry { frame, .. }) =
            c.next_event(Duration::from_millis(100)).unwrap()
        {
            return frame.beh.clone();
        }
    }
    panic!("no telemetry from {robot}");
}

/// Send `datagrams` to `robot` and wait until the robot counted each as a
/// drop (the replays are refused, not lost on the way).
fn replay(robot: &RobotThread, datagrams: &[Vec<u8>]) {
    let before = robot.stats().drops.load(Ordering::Relaxed);
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    for d in datagrams {
        s.send_to(d, robot.addr).unwrap();
        std::thread::sleep(Duration::from_millis(2));
    }
    let want = before + datagrams.len() as u64;
    let end = Instant::now() + Duration::from_secs(5);
    loop {
        let now = robot.stats().drops.load(Ordering::Relaxed);
        if now >= want {
            return;
        }
        assert!(
            Instant::now() < end,
            "{} of {} replays refused",
            now - before,
            datagrams.len()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A studio's conversation captured on the way: hello, a run command,
/// and whatever retransmissions it needed.
fn captured_conversation(robot: SocketAddr) -> Vec<Vec<u8>> {
    let tap = Proxy::start(robot, Faults::none()).unwrap();
    let mut c = Client::new(tap.addr(), Some(key())).unwrap();
    c.hello(T).unwrap();
    c.run_behavior("faceball", T).unwrap();
    let captured = tap.captured();
    assert!(captured.len() >= 2, "hello and run captured");
    captured
}

#[test]
fn a_captured_run_is_refused_by_the_same_robot_after_a_restart_and_after_many_studios() {
    let robot = RobotThread::start("replay", "lookball", Some(key()));
    let at = robot.addr;
    let conversation = captured_conversation(at);
    assert_eq!(running(at), "faceball", "the real command worked");
    let mut c = Client::new(at, Some(key())).unwrap();
    c.run_behavior("lookball", T).unwrap();
    assert_eq!(running(at), "lookball");

    // The same robot: the hello and the command fail their windows.
    replay(&robot, &conversation);
    assert_eq!(running(at), "lookball", "replayed into the same boot");

    // A restart with the same key on the same port: no session is known.
    drop(robot);
    let robot = RobotThread::start_at("replay", "lookball", Some(key()), at);
    // The old hello opens a session whose number the replayer cannot use,
    // so the command after it is refused (the hello itself is answered).
    let commands: Vec<Vec<u8>> = conversation
        .iter()
        .filter(|d| Opener::parse(d).unwrap().session != 0)
        .cloned()
        .collect();
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    s.send_to(&conversation[0], at).unwrap();
    std::thread::sleep(Duration::from_millis(200));
    replay(&robot, &commands);
    assert_eq!(running(at), "lookball", "replayed after a restart");

    // Three hundred other studios: the robot forgets the oldest sessions,
    // and the captured ones stay refused.
    for _ in 0..300 {
        let mut other = Client::new(at, Some(key())).unwrap();
        other.hello(T).unwrap();
    }
    replay(&robot, &commands);
    assert_eq!(running(at), "lookball", "replayed after many studios");

    // A studio that was talking before the restart goes on: it is told
    // its session is unknown and says hello again by itself.
    c.run_behavior("faceball", T).unwrap();
    assert_eq!(running(at), "faceball");
}

/// A raw session (for forging what a real studio would not send).
fn raw_session(robot: SocketAddr, key: TeamKey) -> (UdpSocket, Sealer, u64) {
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    s.set_read_timeout(Some(Duration::from_millis(500)))
        .unwrap();
    let mut sealer = Sealer::new(Some(key.clone()));
    let nonce = 0x5eed_0000_0000_0001;
    let hello = s2r::encode(&s2r::Message::Hello {
        version: protocol::VERSION,
        client: "forger".into(),
        nonce,
    })
    .expect("a message encodes");
    // The robot's hello lists its scripts: it may come in chunks.
    let mut inbox = Inbox::new(Opener::new(Some(key)), Reassembler::default());
    let mut buf = [0u8; 2048];
    for _ in 0..10 {
        s.send_to(&sealer.seal(Kind::Message, 0, &hello).unwrap(), robot)
            .unwrap();
        while let Ok(n) = s.recv(&mut buf) {
            let got = inbox.receive(&buf[..n], Instant::now(), |o| {
                assert_eq!(o.session, nonce, "sealed with the studio's nonce");
                Ok(())
            });
            if let Ok(Received::Message { bytes, .. }) = got
                && let Ok(r2s::Message::Hello { session, .. }) = r2s::decode(&bytes)
            {
                return (s, sealer, session);
            }
        }
    }
    panic!("no hello from {robot}");
}

/// The first chunk of a message claiming `total` bytes.
fn first_chunk(msg_id: u64, total: usize) -> Vec<u8> {
    Chunk {
        msg_id,
        index: 0,
        count: total.div_ceil(CHUNK_DATA) as u16,
        total_len: total as u32,
        checksum: [7; 32],
        data: vec![b'x'; CHUNK_DATA],
    }
    .encode()
}

#[test]
fn forged_first_chunks_do_not_block_a_push_and_an_oversized_one_is_answered() {
    let robot = RobotThread::start("starve", "lookball", Some(key()));
    // Five authenticated senders and five with the wrong key each send a
    // first chunk claiming the largest message, and never the rest.
    for i in 0..5u64 {
        let (s, mut sealer, session) = raw_session(robot.addr, key());
        let d = sealer
            .seal(Kind::Chunk, session, &first_chunk(i, MAX_MESSAGE))
            .unwrap();
        s.send_to(&d, robot.addr).unwrap();
        let mut forger = Sealer::new(Some(TeamKey::from_text("not the team key at all")));
        let d = forger
            .seal(Kind::Chunk, 1, &first_chunk(i, MAX_MESSAGE))
            .unwrap();
        s.send_to(&d, robot.addr).unwrap();
    }
    // A real push of 300 kB goes through at once.
    let mut c = Client::new(robot.addr, Some(key())).unwrap();
    c.hello(T).unwrap();
    let big = format!(
        "chaos.setNeeded(BALL, 1)\nchaos.setVrot(5)\n{}",
        "-- padding, a comment line of the push\n".repeat(8000)
    );
    let start = Instant::now();
    let ack = c.push(ScriptKind::Behavior, "lookball", &big, T).unwrap();
    assert!(ack.contains("lookball v2"), "{ack}");
    assert!(
        start.elapsed() < Duration::from_secs(3),
        "took {:?}",
        start.elapsed()
    );

    // Too large for the studio to send: refused before it leaves, in figures.
    let huge = "x".repeat(1_100_000);
    match c.push(ScriptKind::Behavior, "lookball", &huge, T) {
        Err(e @ LinkError::Protocol(_)) => {
            assert_eq!(e.to_string(), "too large: 1.1 MB, limit 1 MiB");
        }
        other => panic!("{other:?}"),
    }
    // A forged chunked message over the limit: the robot says so.
    let (s, mut sealer, session) = raw_session(robot.addr, key());
    let d = sealer
        .seal(Kind::Chunk, session, &first_chunk(77, 1_100_000))
        .unwrap();
    s.send_to(&d, robot.addr).unwrap();
    let opener = Opener::new(Some(key()));
    let mut buf = [0u8; 2048];
    let end = Instant::now() + Duration::from_secs(3);
    loop {
        assert!(Instant::now() < end, "no answer to the oversized chunk");
        let Ok(n) = s.recv(&mut buf) else { continue };
        let o = opener.open(&buf[..n]).unwrap();
        if let Ok(r2s::Message::ChunkRefused { msg_id, reason }) = r2s::decode(&o.payload) {
            assert_eq!(msg_id, 77);
            assert_eq!(reason, "too large: 1.1 MB, limit 1 MiB");
            break;
        }
    }
}
