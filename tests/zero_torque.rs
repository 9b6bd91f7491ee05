//! Zero torque gives zero pressure, −inf dB (issue 13 item 8): replay runs
//! on it, and compare reports no prediction rather than a 0 dB error.

mod common;

use std::path::Path;

use common::bags::edited_bag;
use common::cli::run_within;
use gearnoise::recording::BagMessage;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `m` with its torque zeroed when it is a ShaftState (torque_nm is its last field).
fn zero_torque(m: &BagMessage) -> Option<(u64, Vec<u8>)> {
    let mut d = m.data.clone();
    if m.topic.type_name.ends_with("/ShaftState") {
        let n = d.len();
        d[n - 8..].copy_from_slice(&0f64.to_le_bytes());
    }
    Some((m.log_time, d))
}

#[test]
fn a_bag_at_zero_torque_replays_and_compares_without_a_false_error() {
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("zero_torque");
    edited_bag(Path::new("bags/runup"), &bag, |t| t.to_owned(), zero_torque);
    let out = tmp.path().join("out");
    let o = run_within(&["replay", s(&bag), "-o", s(&out)], 120).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let cmp = tmp.path().join("cmp");
    edited_bag(
        Path::new("bags/compare_demo"),
        &cmp,
        |t| t.to_owned(),
        zero_torque,
    );
    let args = [
        "compare",
        s(&cmp),
        "--measured",
        "/rig/accel_pinion:data",
        "--sample-rate",
        "25600",
        "--unit",
        "g",
        "--replay",
    ];
    let o = run_within(&args, 120).unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("predicted"), "{text}");
    let overall = text.lines().find(|l| l.starts_with("overall:")).unwrap();
    assert!(!overall.contains("0.00 dB"), "{overall}");
    let o = run_within(&[&args[..], &["--json"]].concat(), 120).unwrap();
    assert!(o.status.success());
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let harmonics = json["harmonics"].as_array().unwrap();
    assert_eq!(harmonics.len(), 5);
    for h in harmonics {
        assert!(h["measured_db"].as_f64().unwrap().is_finite(), "{h}");
        assert!(h["predicted_db"].is_null(), "{h}");
    }
    for k in ["rms_db_error", "mean_db_error", "track_correlation"] {
        assert!(json["overall"][k].is_null(), "{k}: {}", json["overall"]);
    }
}
