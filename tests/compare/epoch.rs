//! Headerless blocks at Unix-epoch log times (issue 14): the `gearnoise demo`
//! bag (stamps from 2026-01-01) plus its own predicted a_px × g, delayed by d
//! samples, as `std_msgs/msg/Float64MultiArray` blocks of the predicted block
//! length, each logged with its predicted block. `compare --replay` must
//! find 20·log10(g) in every window and harmonic and the delay d.

use gearnoise::recording::{BagReader, BagWriter, TopicSpec, WriterOptions};
use gearnoise::ros::{from_cdr_payload, VibrationBlock, CDR_LE_HEADER};
use gearnoise::synthetic;
use serde_json::Value as Json;

use super::common::cli::succeeded;
use super::json_of;

/// `ros2msg` schema text of `std_msgs/msg/Float64MultiArray`.
pub fn float64_multi_array_schema() -> String {
    synthetic::float32_multi_array_schema().replace("float32[] data", "float64[] data")
}

/// CDR payload of a Float64MultiArray with no dimensions and `data`.
pub fn float64_multi_array_payload(data: &[f64]) -> Vec<u8> {
    let mut out = CDR_LE_HEADER.to_vec();
    out.extend(0u32.to_le_bytes()); // dim: empty
    out.extend(0u32.to_le_bytes()); // data_offset
    out.extend((data.len() as u32).to_le_bytes());
    out.extend(0u32.to_le_bytes()); // pad to 8 (body offset 12 → 16)
    for v in data {
        out.extend(v.to_le_bytes());
    }
    out
}

/// The demo bag of `seconds` s in `dir`, copied with the measured topic
/// `/rig/accel_pinion_x` added: g × a_px delayed by `delay` samples (the
/// first samples repeat the first predicted one).
pub fn demo_with_measured(dir: &std::path::Path, seconds: &str, gain: f64, delay: usize) -> String {
    let demo = dir.join("demo");
    let demo_s = demo.display().to_string();
    succeeded(&["demo", "--seconds", seconds, "--out", &demo_s]);
    let reader = BagReader::open(&demo).unwrap();
    let out = dir.join("measured");
    let options = WriterOptions {
        metadata_records: reader
            .metadata_records()
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v.clone()))
            .collect(),
        ..WriterOptions::default()
    };
    let mut w = BagWriter::create(&out, options).unwrap();
    let mut ids = std::collections::HashMap::new();
    for t in reader.topics() {
        let spec = TopicSpec {
            topic: t.topic.clone(),
            type_name: t.type_name.clone(),
            schema_text: t.schema_text.clone(),
            qos_profiles: t.qos_profiles.clone(),
        };
        ids.insert(t.topic.clone(), w.add_topic(&spec).unwrap());
    }
    let meas = w
        .add_topic(&TopicSpec {
            topic: "/rig/accel_pinion_x".into(),
            type_name: "std_msgs/msg/Float64MultiArray".into(),
            schema_text: float64_multi_array_schema(),
            qos_profiles: String::new(),
        })
        .unwrap();
    let mut history: Vec<f64> = Vec::new();
    for m in reader.messages() {
        let m = m.unwrap();
        w.write(ids[&m.topic.topic], m.log_time, m.publish_time, &m.data)
            .unwrap();
        if m.topic.topic != "/gearnoise/vibration" {
            continue;
        }
        let block: VibrationBlock = from_cdr_payload(&m.data).unwrap();
        let first = history.len();
        history.extend(&block.accel_px);
        let data: Vec<f64> = (first..history.len())
            .map(|i| gain * history[i.saturating_sub(delay)])
            .collect();
        w.write(
            meas,
            m.log_time,
            m.log_time,
            &float64_multi_array_payload(&data),
        )
        .unwrap();
    }
    w.finish().unwrap();
    out.display().to_string()
}

/// Every level difference in a compare report: per window and harmonic,
/// per harmonic, per segment and harmonic.
pub fn differences(report: &Json) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    let num = |v: &Json| v.as_f64().unwrap_or(f64::NAN);
    for (k, t) in report["tracks"].as_array().unwrap().iter().enumerate() {
        let m = t["measured_db"].as_array().unwrap();
        let p = t["predicted_db"].as_array().unwrap();
        for (n, (a, b)) in m.iter().zip(p).enumerate() {
            let time = num(&t["time_s"]);
            out.push((
                format!("window {k} ({time:.3} s) H{}", n + 1),
                num(a) - num(b),
            ));
        }
    }
    for h in report["harmonics"].as_array().unwrap() {
        out.push((format!("harmonic {}", h["order"]), num(&h["difference_db"])));
    }
    for (k, s) in report["segments"].as_array().unwrap().iter().enumerate() {
        for h in s["harmonics"].as_array().unwrap() {
            out.push((
                format!("segment {k} H{}", h["order"]),
                num(&h["difference_db"]),
            ));
        }
    }
    out
}

/// Asserts every difference within `tol` dB of `want`.
pub fn assert_levels(report: &Json, want: f64, tol: f64) {
    let d = differences(report);
    assert!(!d.is_empty());
    let worst = d
        .iter()
        .max_by(|a, b| (a.1 - want).abs().total_cmp(&(b.1 - want).abs()))
        .unwrap();
    assert!(
        (worst.1 - want).abs() <= tol,
        "{}: {:+.4} dB, want {want:+.4} ± {tol} ({} values)",
        worst.0,
        worst.1,
        d.len()
    );
}

#[test]
fn headerless_blocks_at_epoch_log_times_compare_exactly() {
    let gain = std::f64::consts::SQRT_2;
    let want = 20.0 * gain.log10();
    for delay in [0, 5] {
        let dir = tempfile::tempdir().unwrap();
        let bag = demo_with_measured(dir.path(), "12", gain, delay);
        let report = json_of(&[
            "compare",
            &bag,
            "--measured",
            "/rig/accel_pinion_x:data",
            "--sample-rate",
            "51200",
            "--replay",
            "--json",
        ]);
        assert_levels(&report, want, 0.01);
        let found = report["alignment"]["delay_samples"].as_f64().unwrap();
        assert!(
            (found - delay as f64).abs() <= 0.05,
            "delay {found} samples, want {delay}"
        );
    }
}
