//! The live view (`--live`, crates/viewer) with the real Foxglove client library
//! (tests/foxglove/client.mjs, npm-installed): every advertised channel decodes, the
//! messages are payload for payload the run's bag, two clients both get everything,
//! and neither viewers (late, leaving, stalled) nor a flood of connections and
//! malformed messages change a byte of the recording. Loopback only.

mod common;

use std::collections::BTreeMap;
use std::io::Write;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::foxglove::{bag_messages, client_messages, spawn_client};

const BIN: &str = env!("CARGO_BIN_EXE_gearnoise");
const SECONDS: &str = "3";

/// A free loopback port (bound and released: nothing else here takes ports).
fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn gearnoise(args: &[&str]) -> Child {
    Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits for `child` (at most `secs`), asserting success; its stderr.
fn finished(child: Child, secs: u64, what: &str) -> String {
    let start = Instant::now();
    let mut child = child;
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(secs) {
            child.kill().unwrap();
            panic!("{what} did not finish within {secs} s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{what}: {stderr}");
    stderr
}

/// The bytes of the bag's files (MCAP and metadata.yaml), by name.
fn bag_bytes(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// 100 connections: half send malformed or oversized data (garbage, a non-WebSocket
/// request, a 1 MiB frame, an endless header), half connect and leave at once.
fn flood(port: u16) -> usize {
    let mut refused_or_dropped = 0;
    for i in 0..100 {
        let Ok(mut s) = TcpStream::connect(("127.0.0.1", port)) else {
            refused_or_dropped += 1;
            continue;
        };
        let _ = s.set_write_timeout(Some(Duration::from_millis(200)));
        let sent = match i % 4 {
            0 => s.write_all(&[0xff; 4096]),
            1 => s.write_all(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n"),
            2 => s.write_all(&vec![0x82; 1 << 20]),
            _ => Ok(()),
        };
        if sent.is_err() {
            refused_or_dropped += 1;
        }
    }
    refused_or_dropped
}

/// A scratch folder with `plain/<leaf>` and `watched/<leaf>` to be made (the same leaf:
/// a bag's file names follow its folder's), installing the client first so that its
/// install is never timed.
fn twin_dirs(leaf: &str) -> (tempfile::TempDir, PathBuf, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let twins = ["plain", "watched"].map(|p| tmp.path().join(p).join(leaf));
    for t in &twins {
        std::fs::create_dir_all(t.parent().unwrap()).unwrap();
    }
    common::foxglove::client_dir();
    let [plain, watched] = twins;
    (tmp, plain, watched)
}

#[test]
fn demo_live_streams_the_bag_to_real_clients_without_changing_it() {
    let (tmp, plain, watched) = twin_dirs("bag");
    let baseline = gearnoise(&[
        "demo",
        "--seconds",
        SECONDS,
        "--out",
        plain.to_str().unwrap(),
    ]);

    let port = free_port();
    let url = format!("ws://127.0.0.1:{port}");
    let live = format!("127.0.0.1:{port}");
    let demo = gearnoise(&[
        "demo",
        "--seconds",
        SECONDS,
        "--out",
        watched.to_str().unwrap(),
        "--live",
        &live,
        "--wait",
        "30",
    ]);
    std::thread::sleep(Duration::from_millis(300));
    let out = tmp.path().join("client.json");
    let specs = ["full", "full", "leave:40", "stall", "late:1000"];
    let client = spawn_client(&url, &out, &specs, 60_000);
    std::thread::sleep(Duration::from_millis(1600));
    let flooded = flood(port);
    let stderr = finished(demo, 90, "demo --live");
    finished(client, 90, "the Foxglove client");
    finished(baseline, 90, "demo");

    assert!(
        stderr.contains(&format!("live view: ws://127.0.0.1:{port}")),
        "{stderr}"
    );
    assert!(!stderr.contains("warning"), "{stderr}");
    let clients = common::foxglove::read_clients(&out);
    let bag = bag_messages(&watched);
    assert!(bag.len() >= 5, "{:?}", bag.keys());
    for (i, c) in clients.iter().enumerate() {
        let errors = c["errors"].as_array().unwrap();
        assert!(errors.is_empty(), "client {i} ({}): {errors:?}", c["spec"]);
        assert_eq!(c["subprotocol"], "foxglove.sdk.v1", "client {i}");
        let topics: Vec<&str> = c["channels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|ch| ch["topic"].as_str().unwrap())
            .collect();
        // One channel per recorded topic (its ros2msg schema), the JSON twins, the log.
        for t in bag.keys() {
            assert!(
                topics.contains(&t.as_str()),
                "client {i}: no channel {t}: {topics:?}"
            );
        }
        for t in ["/gearnoise/harmonics/json", "/gearnoise/log"] {
            assert!(topics.contains(&t), "client {i}: no channel {t}");
        }
    }
    // The two full clients: every message, payload for payload and log time for log
    // time the bag's, and every CDR message decoded by the ROS 2 parser.
    let bag_count: usize = bag.values().map(Vec::len).sum();
    let harmonics = bag["/gearnoise/harmonics"].len() as u64;
    assert!(harmonics >= 2, "{harmonics} harmonic reports");
    for c in &clients[0..2] {
        assert_eq!(
            client_messages(c),
            bag,
            "a full client's CDR messages differ from the bag"
        );
        assert_eq!(c["decoded"].as_u64().unwrap(), bag_count as u64);
        assert_eq!(c["jsonDecoded"].as_u64().unwrap(), harmonics);
        assert!(c["closed"].as_bool().unwrap());
    }
    // The one that left got a first part; the late one a last part of what it subscribed.
    let left = clients[2]["messages"].as_array().unwrap().len();
    assert!((40..bag_count).contains(&left), "{left} of {bag_count}");
    let late = client_messages(&clients[4]);
    let vib = &late["/gearnoise/vibration"];
    assert!(!vib.is_empty() && vib.len() < bag["/gearnoise/vibration"].len());
    assert!(bag["/gearnoise/vibration"].ends_with(vib));
    assert!(flooded <= 100);
    // Watched or not, flooded or not: the same recording, byte for byte.
    assert_eq!(
        bag_bytes(&watched),
        bag_bytes(&plain),
        "the watched run recorded other bytes"
    );
    assert!(stderr.contains("0 dropped"), "{stderr}");
}

#[test]
fn replay_live_is_paced_and_streams_its_new_bag() {
    let (tmp, plain, watched) = twin_dirs("out");
    let baseline = gearnoise(&["replay", "bags/runup", "-o", plain.to_str().unwrap()]);
    finished(baseline, 90, "replay");
    let port = free_port();
    let live = format!("127.0.0.1:{port}");
    let replay = gearnoise(&[
        "replay",
        "bags/runup",
        "-o",
        watched.to_str().unwrap(),
        "--live",
        &live,
        "--wait",
        "30",
        "--rate",
        "0.5",
    ]);
    std::thread::sleep(Duration::from_millis(300));
    let out = tmp.path().join("client.json");
    let client = spawn_client(&format!("ws://{live}"), &out, &["full"], 60_000);
    let start = Instant::now();
    let stderr = finished(replay, 90, "replay --live");
    // 1 s of recording at half speed (after the viewer's subscriptions settled).
    assert!(
        start.elapsed() >= Duration::from_millis(1900),
        "{:?}",
        start.elapsed()
    );
    finished(client, 90, "the Foxglove client");
    let clients = common::foxglove::read_clients(&out);
    assert!(
        clients[0]["errors"].as_array().unwrap().is_empty(),
        "{}",
        clients[0]["errors"]
    );
    let bag = bag_messages(&watched);
    assert!(bag["/gearnoise/vibration"].len() >= 90);
    let served = client_messages(&clients[0]);
    let counts = |m: &common::foxglove::ByTopic| {
        m.iter()
            .map(|(t, v)| (t.clone(), v.len()))
            .collect::<Vec<_>>()
    };
    assert!(
        served == bag,
        "served {:?}, recorded {:?}",
        counts(&served),
        counts(&bag)
    );
    assert_eq!(
        bag_bytes(&watched),
        bag_bytes(&plain),
        "--live changed the replay's bag"
    );
    assert!(stderr.contains("0 dropped"), "{stderr}");
}

#[test]
fn live_is_checked_before_anything_runs() {
    for bad in ["0", "70000", "host:", "x:y"] {
        common::cli::rejected(&["demo", "--seconds", "1", "--live", bad], &["--live"]);
    }
    // A documentation address (TEST-NET-1), not this machine's: binding fails, and
    // nothing is sent anywhere.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("bag");
    let line = common::cli::rejected(
        &[
            "demo",
            "--seconds",
            "1",
            "--out",
            out.to_str().unwrap(),
            "--live",
            "192.0.2.1:9000",
        ],
        &["192.0.2.1:9000"],
    );
    assert!(line.contains("live view"), "{line}");
}

/// Every panel id of a Foxglove layout tree (`layout`: an id or a split node).
fn panel_ids(node: &serde_json::Value, out: &mut Vec<String>) {
    match node {
        serde_json::Value::String(id) => out.push(id.clone()),
        serde_json::Value::Object(m) => {
            for k in ["first", "second"] {
                panel_ids(&m[k], out);
            }
        }
        other => panic!("not a layout node: {other}"),
    }
}

#[test]
fn the_dashboard_layout_shows_topics_the_live_view_serves() {
    use gearnoise::session::topics::TopicNames;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch-configs/foxglove-layout.json");
    let layout: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let configs = layout["configById"].as_object().unwrap();
    let mut ids = Vec::new();
    panel_ids(&layout["layout"], &mut ids);
    ids.sort();
    let mut configured: Vec<String> = configs.keys().cloned().collect();
    configured.sort();
    assert_eq!(ids, configured, "panels in the tree vs configured");
    let n = TopicNames::default();
    // What the dashboard needs: SPL per harmonic and the latest report's
    // levels (JSON twin), the accelerations, measured vs predicted, the diagnostics.
    let served = [
        n.vibration.clone(),
        n.diagnostics.clone(),
        format!("{}/json", n.harmonics),
        format!("{}/json", n.comparison),
        "/gearnoise/log".to_string(),
    ];
    let mut shown = Vec::new();
    for c in configs.values() {
        for p in c["paths"].as_array().into_iter().flatten() {
            let path = p["value"].as_str().unwrap();
            shown.push(path.split('.').next().unwrap().to_string());
        }
        if let Some(t) = c["topicToRender"].as_str() {
            shown.push(t.to_string());
        }
    }
    for t in &shown {
        assert!(
            served.contains(t),
            "the layout shows {t}, which is not served"
        );
    }
    for t in &served {
        assert!(shown.contains(t), "the layout does not show {t}");
    }
}
