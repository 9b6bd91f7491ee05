//! Malformed DDS input from an independent peer (Cyclone DDS from Python,
//! `tests/python/cyclone_hostile.py`): truncated, oversized and garbage CDR on every input
//! topic, a flood aiming at 10 kHz and 200 garbage messages of 1 MB. The node keeps publishing,
//! reports what it could not decode or rejected on `/diagnostics` (WARN, bounded text),
//! records every input it accepted from DDS, never applies a truncated value, and its
//! memory stays bounded. Count-based: no rate or timing is asserted.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;

use gearnoise::recording::BagReader;
use gearnoise::ros::{from_cdr_payload, DiagnosticArray, VibrationBlock};
use serde_json::Value;

use super::scene::{stderr, stop_running, Scene};

/// Resident set size of process `pid`, kB.
fn rss_kb(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or_else(|| panic!("no VmRSS in /proc/{pid}/status"))
}

/// Allowed RSS growth over the 200 × 1 MB garbage phase, kB: less than half of what
/// keeping them would take. The node's readers keep at most their history depth of samples
/// (RustDDS keeps `depth` per topic cache, then drops the oldest) and undecodable samples
/// are dropped once taken; the margin absorbs allocator slack (measured here: +6 and +8 MB).
const BIG_PHASE_MARGIN_KB: u64 = 96 * 1024;

#[test]
fn malformed_truncated_oversized_and_flooded_input_is_survived_counted_and_bounded() {
    let python = crate::common::python::python();
    let scene = Scene::new("hostile");
    let dir = scene.dir();
    let bag = dir.join("bag");
    let bag_s = bag.to_str().unwrap().to_string();
    let mut node = scene.spawn("node", &["node", "--record", &bag_s]);
    let pid = node.id();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/cyclone_hostile.py");
    let mut peer = scene
        .ns
        .command(&python, &[script.to_str().unwrap(), "1.0", "200"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut rss = std::collections::BTreeMap::new();
    let mut summary: Option<Value> = None;
    for line in BufReader::new(peer.stdout.take().unwrap()).lines() {
        let line = line.unwrap();
        if let Some(phase) = line.strip_prefix("MARK ") {
            // `ip netns exec` execs the program: the child is the node itself.
            let comm = std::fs::read_to_string(format!("/proc/{pid}/comm")).unwrap();
            assert_eq!(comm.trim(), "gearnoise");
            rss.insert(phase.to_string(), rss_kb(pid));
        } else {
            summary = Some(serde_json::from_str(&line).unwrap());
        }
    }
    let status = peer.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(&mut peer.stderr.take().unwrap(), &mut err).unwrap();
    assert!(status.success(), "hostile peer: {err}");
    let got = summary.unwrap_or_else(|| panic!("no summary from the peer: {err}"));
    eprintln!("RSS kB by phase: {rss:?}; peer: {got}");
    stop_running(&mut node, dir);

    // The node kept publishing through every phase.
    for phase in ["malformed", "flood", "big", "after"] {
        assert!(
            got["blocks"][phase].as_u64().unwrap_or(0) > 0,
            "no VibrationBlock in phase {phase}: {got}"
        );
    }
    // Memory: the 1 MB phase grows RSS by at most the documented margin.
    let growth = rss["after"].saturating_sub(rss["flood"]);
    assert!(
        growth <= BIG_PHASE_MARGIN_KB,
        "RSS grew {growth} kB over 200 × 1 MB garbage (margin {BIG_PHASE_MARGIN_KB} kB): {rss:?}"
    );

    // What the node said about it, from its recording.
    let r = BagReader::open(&bag).unwrap();
    let mut diags = Vec::new();
    let mut counts = std::collections::BTreeMap::<String, u64>::new();
    for m in r.messages() {
        let m = m.unwrap();
        *counts.entry(m.topic.topic.clone()).or_default() += 1;
        match m.topic.topic.as_str() {
            "/diagnostics" => {
                assert!(
                    m.data.len() < 16 * 1024,
                    "a /diagnostics of {} bytes",
                    m.data.len()
                );
                diags.push(from_cdr_payload::<DiagnosticArray>(&m.data).unwrap());
            }
            "/gearnoise/vibration" => {
                let v: VibrationBlock = from_cdr_payload(&m.data).unwrap();
                assert_eq!(v.torque_nm, 45.2, "a truncated torque was applied");
                assert_eq!(v.speed_rpm, 3000.0, "a truncated speed was applied");
            }
            _ => {}
        }
    }
    let statuses: Vec<_> = diags.iter().flat_map(|d| d.status.iter()).collect();
    let value = |key: &str| {
        statuses
            .iter()
            .filter_map(|s| {
                s.values
                    .iter()
                    .find(|kv| kv.key == key)?
                    .value
                    .parse::<u64>()
                    .ok()
            })
            .max()
            .unwrap_or(0)
    };
    assert!(
        value("undecodable_messages") > 0,
        "no undecodable input counted"
    );
    assert!(
        statuses
            .iter()
            .any(|s| s.level == 1 && s.message.contains("undecodable")),
        "undecodable input never turned /diagnostics WARN"
    );
    assert!(
        value("rejected.shaft_state.torque_nm") > 0,
        "no truncated torque rejected"
    );
    for s in &statuses {
        assert!(
            s.message.len() < 1024,
            "message of {} bytes",
            s.message.len()
        );
    }
    // Every input the node took from DDS is in the recording.
    let received: u64 = stderr(dir, "node")
        .split(" inputs received")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no summary line: {}", stderr(dir, "node")));
    let recorded: u64 = [
        "/drive/shaft_state",
        "/joint_states",
        "/gear/surface_profile",
    ]
    .iter()
    .map(|t| counts.get(*t).copied().unwrap_or(0))
    .sum();
    assert_eq!(recorded, received, "{counts:?}");
    let sent = got["sent"].as_object().unwrap();
    let sent_total: u64 = sent.values().map(|v| v.as_u64().unwrap()).sum();
    assert!(
        received <= sent_total,
        "{received} received of {sent_total} sent"
    );
}
