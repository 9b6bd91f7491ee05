//! The node's live comparison with a measured accelerometer topic, the same run
//! compared offline from its recording, and replayed to the same comparisons.

use super::scene::*;
use crate::common::bags::assert_replay_reproduces;
use crate::common::cli::succeeded;
use serde_json::Value;

/// The `--ros-args` of a node comparing with the probe's echo on `/rig/accel`.
const COMPARE_ARGS: [&str; 8] = [
    "-p",
    "compare.measured_topic:=/rig/accel",
    "-p",
    "compare.measured_type:=std_msgs/msg/Float64MultiArray",
    "-p",
    "compare.measured_field:=data",
    "-p",
    "compare.sample_rate_hz:=51200.0",
];

#[test]
fn live_comparison_recovers_a_known_gain_counts_bad_measured_messages_and_replays_exactly() {
    let scene = Scene::new("cmp");
    let dir = scene.dir();
    let bag = dir.join("bag");
    let bag_s = bag.display().to_string();
    let mut args = vec!["node", "--record", &bag_s, "--ros-args"];
    args.extend(COMPARE_ARGS);
    // The probe republishes the node's own a_px × 2 (+6.02 dB), with an empty block after
    // every 10th.
    let (mut node, out) = scene.run(
        &args,
        4.0,
        &[
            "probe",
            "--publish",
            "3",
            "--echo",
            "/rig/accel",
            "--echo-gain",
            "2",
            "--echo-bad",
        ],
    );
    stop_running(&mut node, dir);
    let cmp = of(&out, "comparison");
    assert!(cmp.len() >= 10, "{} comparisons: {out:?}", cmp.len());
    let harm = of(&out, "harmonics");
    let want = 20.0 * 2f64.log10();
    // Past the start-up transient every comparison sees the gain at every harmonic.
    for c in &cmp[cmp.len() - 5..] {
        let diffs: Vec<f64> = c["difference_db"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_f64().unwrap())
            .collect();
        assert!(!diffs.is_empty());
        assert!(
            diffs.iter().all(|d| (d - want).abs() < 0.5),
            "differences {diffs:?}, want {want:.2} dB"
        );
        assert_eq!(c["speed_rpm"], 4875.0);
        assert_eq!(c["order"][0], 1);
        // Published with a HarmonicSpl of the same stamp.
        assert!(
            harm.iter().any(|h| h["stamp_ns"] == c["stamp_ns"]),
            "no HarmonicSpl at {}",
            c["stamp_ns"]
        );
    }
    let diag = of(&out, "diagnostics");
    let bad = max_value(&diag, "compare.bad_measured_messages");
    assert!(bad >= 5, "bad measured messages {bad}: {diag:#?}");
    assert!(
        diag.iter().any(|d| d["level"] == 1
            && d["message"]
                .as_str()
                .unwrap()
                .contains("bad measured message")),
        "no WARN: {diag:#?}"
    );
    let c = counts(&bag);
    assert!(
        c["/gearnoise/harmonic_comparison"] as usize >= cmp.len() / 2,
        "{c:?}"
    );
    // The measured stream is recorded as received (the empty blocks too) ...
    let received = max_value(&diag, "compare.measured_messages");
    assert!(
        received > 20 && c["/rig/accel"] >= received,
        "{received} received: {c:?}"
    );
    independent_readers_agree(&bag, &c, "live comparison");
    // ... so the run compares offline, measured against the recorded prediction.
    let out = succeeded(&[
        "compare",
        &bag_s,
        "--measured",
        "/rig/accel:data",
        "--sample-rate",
        "51200",
        "--json",
    ]);
    let offline: Value = serde_json::from_slice(&out.stdout).unwrap();
    for h in offline["harmonics"].as_array().unwrap() {
        let d = h["difference_db"].as_f64().unwrap();
        assert!((d - want).abs() < 0.5, "offline {h}, want {want:.2} dB");
    }
    // Replay (on the parameters the bag records) takes the recorded measured stream as
    // input again and reproduces every comparison the node published, to the bit.
    let replayed = dir.join("replayed");
    let out = succeeded(&["replay", &bag_s, "-o", replayed.to_str().unwrap()]);
    for topic in ["/gearnoise/vibration", "/gearnoise/harmonic_comparison"] {
        assert_replay_reproduces(&bag, &replayed, topic);
    }
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("comparisons of /rig/accel"), "{text}");
}
