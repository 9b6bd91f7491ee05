//! The front door's bounds, on loopback: at most `max_clients` connections at once (the
//! next is closed at once and counted), a client that sends more than its byte budget
//! is disconnected (counted), and a non-loopback address is told apart.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use gearnoise_viewer::{is_loopback, Limits, LiveOptions, LiveView};

fn view(limits: Limits) -> LiveView {
    LiveView::start(&LiveOptions {
        address: "127.0.0.1".into(),
        port: 0,
        limits,
    })
    .unwrap()
}

/// Whether the server closes `s` within `within` (reads end or fail).
fn closed_within(s: &mut TcpStream, within: Duration) -> bool {
    s.set_read_timeout(Some(Duration::from_millis(50))).unwrap();
    let start = Instant::now();
    let mut buf = [0u8; 4096];
    while start.elapsed() < within {
        match s.read(&mut buf) {
            Ok(0) => return true,
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {}
            Err(_) => return true,
        }
    }
    false
}

/// Waits until `f()` holds (at most 5 s).
fn eventually(f: impl Fn() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(5) {
        if f() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

#[test]
fn clients_beyond_the_limit_are_closed_and_counted() {
    let limits = Limits {
        max_clients: 3,
        ..Limits::default()
    };
    let v = view(limits);
    let addr = v.address();
    let mut held: Vec<TcpStream> = (0..3).map(|_| TcpStream::connect(addr).unwrap()).collect();
    assert!(eventually(|| v.stats().clients == 3), "{:?}", v.stats());
    let mut extra = TcpStream::connect(addr).unwrap();
    assert!(
        closed_within(&mut extra, Duration::from_secs(3)),
        "the 4th stayed open"
    );
    assert_eq!(v.stats().refused, 1);
    // The held ones are still served (not closed by the server).
    assert!(!closed_within(&mut held[0], Duration::from_millis(300)));
    drop(held);
    assert!(eventually(|| v.stats().clients == 0), "{:?}", v.stats());
    let s = v.finish();
    assert_eq!((s.clients, s.refused), (0, 1));
}

#[test]
fn a_client_sending_past_its_budget_is_disconnected() {
    let v = view(Limits::default());
    let mut s = TcpStream::connect(v.address()).unwrap();
    s.set_write_timeout(Some(Duration::from_secs(2))).unwrap();
    // A real WebSocket handshake first, so that only the byte budget can end it.
    s.write_all(
        b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
          Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\
          Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n",
    )
    .unwrap();
    s.set_read_timeout(Some(Duration::from_secs(3))).unwrap();
    let mut reply = [0u8; 12];
    s.read_exact(&mut reply).unwrap();
    assert_eq!(
        &reply,
        b"HTTP/1.1 101",
        "{}",
        String::from_utf8_lossy(&reply)
    );
    // Then one masked binary frame announcing 1 MiB, sent in full: past 256 KiB.
    let mut frame = vec![0x82u8, 0x80 | 127];
    frame.extend((1u64 << 20).to_be_bytes());
    frame.extend([1, 2, 3, 4]);
    frame.extend(vec![0u8; 1 << 20]);
    let _ = s.write_all(&frame);
    assert!(closed_within(&mut s, Duration::from_secs(3)), "still open");
    assert!(eventually(|| v.stats().refused == 1), "{:?}", v.stats());
    v.finish();
}

#[test]
fn only_loopback_addresses_count_as_loopback() {
    for a in ["127.0.0.1", "127.1.2.3", "::1", "localhost"] {
        assert!(is_loopback(a), "{a}");
    }
    for a in ["0.0.0.0", "::", "192.0.2.1", "10.0.0.1"] {
        assert!(!is_loopback(a), "{a}");
    }
}
