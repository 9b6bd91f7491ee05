//! The live view (`--live`) of `node` and `play` with the real Foxglove client library
//! (tests/foxglove/client.mjs), inside the test's namespace: the node serves every
//! topic it records, payload for payload its bag, with its counters on `/diagnostics`;
//! play serves what it publishes.

use std::path::Path;
use std::time::{Duration, Instant};

use super::scene::*;
use crate::common::foxglove::{
    bag_messages, client_args, client_dir, client_messages, read_clients,
};
use gearnoise::ros::{from_cdr_payload, DiagnosticArray};

/// Waits until `label`'s stderr says where its live view listens.
fn serving(dir: &Path, label: &str) {
    let t = Instant::now();
    while !stderr(dir, label).contains("live view: ws://") {
        assert!(
            t.elapsed() < Duration::from_secs(30),
            "{label} never served: {}",
            stderr(dir, label)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn node_and_play_serve_what_they_record_and_publish_to_foxglove() {
    let scene = Scene::new("live");
    let dir = scene.dir();
    client_dir(); // installed before anything is timed
    let input = input_bag(dir, 1_700_000_000_000_000_000, 1.5);
    let rec = dir.join("rec");
    let (input_s, rec_s) = (input.display().to_string(), rec.display().to_string());
    let live = ["--live", "127.0.0.1:8765"];
    let mut node = scene.spawn("node", &[&["node", "--record", &rec_s][..], &live].concat());
    serving(dir, "node");
    let client = |url: &str, out: &Path| {
        let args = client_args(url, out, &["full"], 60_000);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        scene
            .ns
            .command("node", &args)
            .current_dir(client_dir())
            .spawn()
            .unwrap()
    };
    let (node_out, play_out) = (dir.join("node-client.json"), dir.join("play-client.json"));
    let mut node_client = client("ws://127.0.0.1:8765", &node_out);
    let play_args = ["play", &input_s, "--live", "127.0.0.1:8766", "--wait", "10"];
    let mut player = scene.spawn("play", &play_args);
    serving(dir, "play");
    let mut play_client = client("ws://127.0.0.1:8766", &play_out);
    let s = wait(&mut player, 60, dir, "play");
    assert!(s.success(), "play: {}", stderr(dir, "play"));
    std::thread::sleep(Duration::from_millis(1500));
    stop(&mut node, "INT", dir);
    for c in [&mut node_client, &mut play_client] {
        let t = Instant::now();
        while c.try_wait().unwrap().is_none() {
            assert!(
                t.elapsed() < Duration::from_secs(30),
                "a client never ended"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    let bag = bag_messages(&rec);
    let shaft = &bag["/drive/shaft_state"];
    assert_eq!(shaft.len(), 150, "{:?}", bag.keys());
    let seen = &read_clients(&node_out)[0];
    assert!(
        seen["errors"].as_array().unwrap().is_empty(),
        "{}",
        seen["errors"]
    );
    let got = client_messages(seen);
    let total: usize = got.values().map(Vec::len).sum();
    assert_eq!(seen["decoded"].as_u64().unwrap(), total as u64);
    for (topic, recorded) in &bag {
        let served = got.get(topic).cloned().unwrap_or_default();
        // Subscribed after the node started: a tail of what it recorded on the slow
        // topics, and everything that play drove.
        assert!(
            recorded.ends_with(&served),
            "{topic}: not a tail of the bag"
        );
        if [
            "/drive/shaft_state",
            "/gearnoise/vibration",
            "/gearnoise/harmonics",
        ]
        .contains(&topic.as_str())
        {
            assert_eq!(&served, recorded, "{topic}");
        }
    }
    // The node's /diagnostics count what the live view forwarded and dropped.
    let last = from_cdr_payload::<DiagnosticArray>(&bag["/diagnostics"].last().unwrap().1).unwrap();
    let value = |key: &str| {
        last.status[0]
            .values
            .iter()
            .find(|kv| kv.key == key)
            .map(|kv| kv.value.clone())
            .unwrap_or_else(|| panic!("/diagnostics without {key}: {last:?}"))
    };
    assert_eq!(value("live.dropped_messages"), "0");
    assert!(value("live.forwarded_messages").parse::<u64>().unwrap() > 150);
    // Play serves what it publishes: the payloads the node received and recorded.
    let played = client_messages(&read_clients(&play_out)[0]);
    let payloads = |v: &[(u64, Vec<u8>)]| v.iter().map(|m| m.1.clone()).collect::<Vec<_>>();
    assert_eq!(payloads(&played["/drive/shaft_state"]), payloads(shaft));
}
