//! `gearnoise compare` on streams with known answers, on files written by
//! independent writers (Python `mcap` + `mcap-ros2-support`, `rosbags`), and
//! on bad input.

#[path = "compare/bad_input.rs"]
mod bad_input;
#[path = "compare/cli_output.rs"]
mod cli_output;
mod common;
#[path = "compare/epoch.rs"]
mod epoch;
#[path = "compare/extract.rs"]
mod extract;
#[path = "compare/hour.rs"]
mod hour;
#[path = "compare/known.rs"]
mod known;
#[path = "compare/known_answers.rs"]
mod known_answers;

use gearnoise::config::ParamSet;
use gearnoise::synthetic::{self, BagStyle, MeasuredTopic, Plateau};
use serde_json::Value as Json;

use common::cli::run;

pub fn json_of(args: &[&str]) -> Json {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON report")
}

fn plateaus() -> Vec<Plateau> {
    [24, 32, 40]
        .iter()
        .zip([22.6, 45.2, 90.4])
        .map(|(&c, torque_nm)| Plateau {
            speed_rpm: synthetic::rpm_for_samples_per_cycle(c, 51_200.0, 28),
            torque_nm,
            seconds: 0.8,
        })
        .collect()
}

#[test]
fn known_gains_delay_and_noise_are_recovered() {
    let params = ParamSet::nasa_glenn();
    let gains = [(2, 3.0), (4, -6.0)];
    let delay = 37;
    let run_ =
        synthetic::known_answer(&params, &plateaus(), &gains, delay, 0.05, 7).expect("model");
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("known");
    let topic = MeasuredTopic::VibrationBlock("/rig/accel".into());
    synthetic::write_bag(
        &bag,
        &run_.drive,
        &run_.blocks,
        (&run_.measured, &topic, 0.0),
        BagStyle::default(),
    )
    .expect("bag");
    let bag_s = bag.display().to_string();
    let report = json_of(&[
        "compare",
        &bag_s,
        "--measured",
        "/rig/accel:accel_px",
        "--max-delay",
        "0.005",
        "--json",
    ]);
    let delay_found = report["alignment"]["delay_samples"].as_f64().unwrap();
    assert!(
        (delay_found - delay as f64).abs() <= 1.0,
        "delay {delay_found} vs {delay}"
    );
    let segments = report["segments"].as_array().unwrap();
    assert_eq!(segments.len(), 3, "one segment per plateau: {segments:?}");
    for s in segments {
        for h in s["harmonics"].as_array().unwrap() {
            let n = h["order"].as_u64().unwrap() as usize;
            let want = gains.iter().find(|g| g.0 == n).map_or(0.0, |g| g.1);
            let got = h["difference_db"].as_f64().unwrap();
            assert!(
                (got - want).abs() < 0.2,
                "H{n} at {}: {got} vs {want}",
                s["mean_speed_rpm"]
            );
        }
    }
}

/// Gains of the Python-written measured streams over their reference, dB.
const PY_GAINS: [f64; 3] = [1.0, 3.0, -6.0];

/// Every message shape, from both independent writers: (measured args, sample rate);
/// the last with the speed from the tacho instead of the ShaftState.
fn shapes() -> Vec<(Vec<&'static str>, f64)> {
    vec![
        (
            vec!["/rig/accel_pinion:linear_acceleration.x", "--unit", "g"],
            12_800.0,
        ),
        (
            vec!["/rig/accel_stamped:accel.linear.x", "--sensitivity", "0.5"],
            12_800.0,
        ),
        (vec!["/rig/accel_cov:accel.accel.linear.x"], 12_800.0),
        (
            vec!["/rig/accel_block:data", "--sample-rate", "25600"],
            25_600.0,
        ),
        (vec!["/rig/accel_vib:accel_px"], 51_200.0),
        (
            vec![
                "/rig/accel_vib:accel_px",
                "--speed",
                "/rig/tacho:data",
                "--tacho-pulses",
                "1",
                "--tacho-sample-rate",
                "25600",
            ],
            51_200.0,
        ),
    ]
}

/// Writes the Python streams with `writer` into `dir`; returns the bag path.
pub fn python_streams(dir: &std::path::Path, writer: &str) -> String {
    let gains: Vec<String> = PY_GAINS.iter().map(|g| g.to_string()).collect();
    let gains = gains.join(",");
    let out = common::python::run_script(
        "write_accel_streams.py",
        &[
            dir,
            std::path::Path::new(writer),
            std::path::Path::new(&gains),
        ],
    );
    out["files"][0].as_str().expect("written file").to_owned()
}

#[test]
fn every_message_shape_from_independent_writers() {
    let dir = tempfile::tempdir().unwrap();
    for writer in ["mcap", "rosbags"] {
        let bag = python_streams(&dir.path().join(writer), writer);
        for (measured, fs) in shapes() {
            let mut args = vec!["compare", &bag, "--measured"];
            args.extend(&measured);
            // 3000 rpm sits mid-bin (a tacho's speed wanders by a hair).
            args.extend([
                "--harmonics",
                "3",
                "--max-delay",
                "0",
                "--speed-bin",
                "400",
                "--json",
            ]);
            let report = json_of(&args);
            let got_fs = report["measured_sample_rate_hz"].as_f64().unwrap();
            assert!(
                (got_fs - fs).abs() < 1e-3,
                "{writer} {measured:?}: {got_fs} Hz"
            );
            assert_eq!(report["predicted_sample_rate_hz"].as_f64(), Some(51_200.0));
            assert_eq!(report["segments"].as_array().unwrap().len(), 1);
            assert!(
                report["windows"].as_u64().unwrap() >= 3,
                "{writer} {measured:?}: {}",
                report["windows"]
            );
            // The last window may run past the end of one stream; dropped
            // single messages are interpolated, not gaps.
            assert!(
                report["skipped_gaps"].as_u64().unwrap() <= 1,
                "{writer} {measured:?}"
            );
            for (h, want) in report["harmonics"].as_array().unwrap().iter().zip(PY_GAINS) {
                let got = h["difference_db"].as_f64().unwrap();
                assert!(
                    (got - want).abs() < 0.2,
                    "{writer} {measured:?} H{}: {got} vs {want}",
                    h["order"]
                );
                assert_eq!(
                    h["measured_peak_rpm"].as_f64().map(f64::round),
                    Some(3000.0)
                );
            }
        }
    }
}

#[test]
fn a_softer_pinion_bearing_shows_the_shifted_resonance() {
    let stiff = ParamSet::nasa_glenn();
    let mut soft = ParamSet::nasa_glenn();
    soft.apply_set("bearings.pinion.kx_mn_per_m=8").unwrap();
    let rig = synthetic::run_up(6.0, (1200.0, 3400.0), 45.2);
    let drive = rig.samples();
    let settings = gearnoise::pipeline::PipelineSettings::default();
    let predicted =
        synthetic::model_blocks(&stiff, &drive, rig.duration_s, settings.clone()).unwrap();
    let measured = synthetic::model_blocks(&soft, &drive, rig.duration_s, settings).unwrap();
    let measured = synthetic::concat(&measured, 0);
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("soft");
    let topic = MeasuredTopic::VibrationBlock("/rig/accel".into());
    synthetic::write_bag(
        &bag,
        &drive,
        &predicted,
        (&measured, &topic, 0.0),
        BagStyle::default(),
    )
    .unwrap();
    let report = json_of(&[
        "compare",
        bag.to_str().unwrap(),
        "--measured",
        "/rig/accel:accel_px",
        "--json",
        "--speed-bin",
        "200",
        "--revolutions",
        "4",
    ]);
    // The x_p mode (1215 Hz stiff, 771 Hz soft: `gearnoise modes`) is crossed
    // by mesh harmonic 1 at 2604 rpm and 1652 rpm, where a_px climbs steeply
    // from its anti-resonance dip onto the mass line. Where each H1 track
    // climbs fastest between neighbouring windows:
    let tracks = report["tracks"].as_array().unwrap();
    let rise = |key: &str| -> f64 {
        let point = |t: &Json| {
            (
                t["speed_rpm"].as_f64().unwrap(),
                t[key][0].as_f64().unwrap(),
            )
        };
        let points: Vec<(f64, f64)> = tracks.iter().map(point).collect();
        let steepest = points
            .windows(2)
            .max_by(|a, b| {
                let slope = |w: &[(f64, f64)]| (w[1].1 - w[0].1) / (w[1].0 - w[0].0);
                slope(a).total_cmp(&slope(b))
            })
            .unwrap();
        0.5 * (steepest[0].0 + steepest[1].0)
    };
    let (m, p) = (rise("measured_db"), rise("predicted_db"));
    assert!((p - 2604.0).abs() < 250.0, "predicted H1 rises at {p} rpm");
    assert!((m - 1652.0).abs() < 250.0, "measured H1 rises at {m} rpm");
    assert!(m < p - 400.0, "{m} rpm vs {p} rpm");
    // The difference map shows it: between the two resonances the measured
    // stream is far louder; well above both they agree within a few dB.
    for s in report["segments"].as_array().unwrap() {
        let rpm = s["mean_speed_rpm"].as_f64().unwrap();
        let d = s["harmonics"][0]["difference_db"].as_f64().unwrap();
        if (1900.0..2300.0).contains(&rpm) {
            assert!(d > 6.0, "H1 difference at {rpm} rpm: {d}");
        }
        if rpm > 3000.0 {
            assert!(d.abs() < 5.0, "H1 difference at {rpm} rpm: {d}");
        }
    }
}

fn fixture_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("bags/compare_demo")
}

/// Every message of a bag: (topic, log time, publish time, payload).
fn messages_of(path: &std::path::Path) -> Vec<(String, u64, u64, Vec<u8>)> {
    let reader = gearnoise::recording::BagReader::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    reader
        .messages()
        .map(|m| {
            let m = m.expect("message");
            (m.topic.topic.clone(), m.log_time, m.publish_time, m.data)
        })
        .collect()
}

const REGENERATE: &str =
    "cargo test --release --test compare -- --ignored generate_compare_fixture";

#[test]
fn the_compare_fixture_matches_its_generator() {
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("compare_demo");
    synthetic::write_demo_fixture(&fresh).expect("generate");
    let stored = messages_of(&fixture_dir());
    assert!(
        stored == messages_of(&fresh),
        "bags/compare_demo differs from its generator: {REGENERATE}"
    );
    // It records the parameters its prediction was made with.
    let record = |p: &std::path::Path| {
        let reader = gearnoise::recording::BagReader::open(p).unwrap();
        reader
            .metadata_record(gearnoise::session::recorded_params::PARAMETERS_RECORD)
            .cloned()
    };
    let stored_params = record(&fixture_dir()).expect("bags/compare_demo records its parameters");
    assert_eq!(Some(stored_params), record(&fresh), "{REGENERATE}");
    let size: u64 = std::fs::read_dir(fixture_dir())
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum();
    assert!(size <= 2 << 20, "bags/compare_demo is {size} bytes");
}

/// The fixture is a rosbag2 bag as the node would record it: rosbags opens
/// the directory (it needs every field of `offered_qos_profiles`), and every
/// message with a header is published at its stamp.
#[test]
fn the_compare_fixture_reads_in_rosbags_with_publish_time_at_the_stamp() {
    let r = common::python::run_script("read_rosbags.py", &[&fixture_dir()]);
    let mut want = std::collections::BTreeMap::new();
    let messages = messages_of(&fixture_dir());
    for (topic, ..) in &messages {
        *want.entry(topic.clone()).or_insert(0u64) += 1;
    }
    assert_eq!(
        r["reader_counts"],
        serde_json::json!(want),
        "rosbags Reader: {r}"
    );
    assert_eq!(
        r["any_counts"],
        serde_json::json!(want),
        "rosbags AnyReader: {r}"
    );
    let mut blocks = 0;
    for (topic, log, publish, data) in &messages {
        if topic == synthetic::VIBRATION_TOPIC {
            let b: gearnoise::ros::VibrationBlock =
                gearnoise::ros::cdr::from_cdr_payload(data).expect("VibrationBlock");
            let stamp =
                b.header.stamp.sec as u64 * 1_000_000_000 + u64::from(b.header.stamp.nanosec);
            assert_eq!(*publish, stamp, "publish time of the block logged at {log}");
            assert!(log > publish, "a block is logged when due, after its stamp");
            blocks += 1;
        }
    }
    assert_eq!(blocks, 300);
}

/// Writes `bags/compare_demo/` (see bags/README.md).
#[test]
#[ignore = "regenerates bags/compare_demo/"]
fn generate_compare_fixture() {
    let _ = std::fs::remove_dir_all(fixture_dir());
    synthetic::write_demo_fixture(&fixture_dir()).expect("generate");
}

#[test]
fn the_readme_example_finds_the_stiffer_bearing_and_the_delay() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("segments.csv");
    let plots = dir.path().join("plots");
    let report = json_of(&[
        "compare",
        "bags/compare_demo",
        "--measured",
        "/rig/accel_pinion:data",
        "--sample-rate",
        "25600",
        "--unit",
        "g",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--plots",
        plots.to_str().unwrap(),
    ]);
    // 64 samples of the 25.6 kHz stream late.
    let delay = report["alignment"]["delay_samples"].as_f64().unwrap();
    assert!((delay - 64.0).abs() <= 1.0, "delay {delay}");
    assert_eq!(report["measured_sample_rate_hz"].as_f64(), Some(25_600.0));
    // The table of the CSV: one row per segment and harmonic.
    let text = std::fs::read_to_string(&csv).unwrap();
    let segments = report["segments"].as_array().unwrap();
    assert_eq!(text.lines().count(), 1 + 5 * segments.len());
    assert!(text.starts_with("speed_low_rpm,"));
    for stem in ["order_spectrum", "order_tracks", "difference_map"] {
        let svg = std::fs::read_to_string(plots.join(format!("{stem}.svg"))).unwrap();
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{stem}.svg: {e}"));
        let png = image::open(plots.join(format!("{stem}.png"))).expect("PNG");
        assert!(png.width() > 100 && png.height() > 100);
    }
    // The stiffer pinion bearing (30 instead of 23 MN/m) moves the x_p mode
    // crossed by mesh harmonic 1 from 2604 rpm up to about 2900 rpm: the
    // prediction climbs first (measured quieter at 2500–3000 rpm), then the
    // measured stream overshoots it (louder at 3000–3500 rpm); the other
    // harmonics, far from that mode, agree.
    let h1_in = |lo: f64| -> f64 {
        let s = segments
            .iter()
            .find(|s| s["speed_rpm"][0].as_f64() == Some(lo))
            .unwrap_or_else(|| panic!("no segment from {lo} rpm"));
        s["harmonics"][0]["difference_db"].as_f64().unwrap()
    };
    assert!(
        h1_in(2500.0) < -0.5,
        "H1 at 2500–3000 rpm: {}",
        h1_in(2500.0)
    );
    assert!(
        h1_in(3000.0) > 1.5,
        "H1 at 3000–3500 rpm: {}",
        h1_in(3000.0)
    );
    for s in segments {
        for h in &s["harmonics"].as_array().unwrap()[1..] {
            let d = h["difference_db"].as_f64().unwrap();
            assert!(
                d.abs() < 0.6,
                "H{} at {}: {d}",
                h["order"],
                s["mean_speed_rpm"]
            );
        }
    }
}

#[test]
fn replay_predicts_the_recorded_outputs_and_sees_a_changed_model() {
    let base = [
        "compare",
        "bags/runup_replayed",
        "--measured",
        "/gearnoise/vibration:accel_px",
        "--config",
        "bags/runup.yaml",
        "--revolutions",
        "4",
        "--harmonics",
        "3",
        "--json",
    ];
    // The replayed blocks are the recorded ones, on the same stamps: with
    // no delay search the levels agree exactly.
    let mut same = base.to_vec();
    same.extend(["--max-delay", "0", "--replay"]);
    let report = json_of(&same);
    assert_eq!(report["predicted"], "replay:accel_px");
    for h in report["harmonics"].as_array().unwrap() {
        let d = h["difference_db"].as_f64().unwrap();
        assert!(d.abs() < 1e-9, "H{}: {d}", h["order"]);
    }
    let mut stiff = base.to_vec();
    stiff.extend([
        "--replay",
        "accel_px",
        "--set",
        "bearings.pinion.kx_mn_per_m=500",
    ]);
    let report = json_of(&stiff);
    let rms = report["overall"]["rms_db_error"].as_f64().unwrap();
    assert!(
        rms > 1.0,
        "a 20× stiffer pinion bearing changes the levels: {rms} dB"
    );
}

#[test]
fn live_comparison_tracks_the_known_gains() {
    use gearnoise::compare::LiveComparison;
    let params = ParamSet::nasa_glenn();
    let plateau = [plateaus()[1]];
    let gains = [(1, 2.0), (3, -4.0)];
    let delay = 20;
    let known = synthetic::known_answer(&params, &plateau, &gains, delay, 0.02, 3).unwrap();
    let fs = known.blocks[0].sample_rate_hz;
    let mut live = LiveComparison::new(28, 10, 4, 0, delay as f64 / fs).with_frame_id("gearbox");
    assert!(live.comparison().is_none(), "nothing before a full window");
    let mut offset = 0;
    let mut last = None;
    for b in &known.blocks {
        let n = b.accel[0].len();
        live.push_predicted(b);
        live.push_measured(b.start_time, fs, &known.measured[offset..offset + n]);
        offset += n;
        if b.start_time > 0.3 {
            last = live.comparison().or(last);
        }
    }
    let msg = last.expect("a comparison once the window is full");
    assert_eq!(msg.order, [1, 2, 3, 4]);
    assert_eq!(msg.header.frame_id, "gearbox");
    assert_eq!(msg.revolutions, 10);
    for (n, d) in msg.order.iter().zip(&msg.difference_db) {
        let want = gains
            .iter()
            .find(|g| g.0 == *n as usize)
            .map_or(0.0, |g| g.1);
        assert!((d - want).abs() < 0.2, "H{n}: {d} vs {want}");
    }
    let rms = (msg.difference_db.iter().map(|d| d * d).sum::<f64>() / 4.0).sqrt();
    assert!((msg.rms_difference_db - rms).abs() < 1e-12);
    assert!((msg.speed_rpm - plateau[0].speed_rpm).abs() < 1e-6);
}

#[test]
fn short_gaps_of_scalar_streams_are_filled_and_long_ones_kept() {
    use gearnoise::compare::signal::fill_short_gaps;
    let nan = f64::NAN;
    let mut v = [nan, 1.0, nan, 3.0, nan, nan, 6.0, nan, nan, nan, 10.0, nan];
    fill_short_gaps(&mut v, 2);
    let want = [nan, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, nan, nan, nan, 10.0, nan];
    for (i, (a, b)) in v.iter().zip(&want).enumerate() {
        assert!(a == b || (a.is_nan() && b.is_nan()), "{i}: {a} vs {b}");
    }
}

#[test]
fn a_predicted_block_array_takes_its_sample_rate_from_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let bag = python_streams(dir.path(), "mcap");
    // Both streams carry the measured gains: they agree.
    let report = json_of(&[
        "compare",
        &bag,
        "--measured",
        "/rig/accel_vib:accel_px",
        "--predicted",
        "/rig/accel_block:data",
        "--predicted-sample-rate",
        "25600",
        "--harmonics",
        "3",
        "--json",
    ]);
    assert_eq!(report["predicted_sample_rate_hz"].as_f64(), Some(25_600.0));
    for h in report["harmonics"].as_array().unwrap() {
        let d = h["difference_db"].as_f64().unwrap();
        assert!(d.abs() < 0.05, "H{}: {d}", h["order"]);
    }
    // Periodic streams correlate as well a mesh period (18.3 samples) apart;
    // the smallest delay, none, is taken.
    let delay = report["alignment"]["delay_samples"].as_f64().unwrap();
    assert!(delay.abs() < 1.0, "delay {delay} samples");
}

#[test]
fn the_benchmark_compares_its_synthetic_run_correctly() {
    let out = run(&["bench", "--compare-seconds", "3"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // "  delay D samples, H1 difference X dB (expected Y)"
    let line = text
        .lines()
        .find(|l| l.contains("H1 difference"))
        .expect(&text);
    let numbers: Vec<f64> = line
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+'))
        .filter_map(|w| w.parse().ok())
        .collect();
    let (delay, got, want) = (numbers[0], numbers[2], numbers[3]);
    assert!(delay.abs() < 0.5, "{line}");
    assert!((got - want).abs() < 0.05, "{line}");
}

#[test]
fn headerless_blocks_follow_on_by_their_count_of_samples() {
    use gearnoise::compare::signal::BlockCount;
    // 256-sample blocks at 25.6 kHz (10 ms), received with up to 3 ms of jitter.
    let mut count = BlockCount::default();
    let jitter_ns = [0, 3_000_000, 1_000_000, 2_500_000, 0];
    let ms = 1_000_000;
    let starts: Vec<i64> = jitter_ns
        .iter()
        .enumerate()
        .map(|(k, j)| count.start(1000 * ms + 10 * ms * (k as i64 + 1) + j, 256, 25_600.0))
        .collect();
    // The first ends when received; the others follow on exactly.
    for (k, s) in starts.iter().enumerate() {
        assert_eq!(*s, 1000 * ms + 10 * ms * k as i64, "block {k}");
    }
    // After a 1 s gap the count restarts at the receive time.
    assert_eq!(count.start(2500 * ms, 256, 25_600.0), 2490 * ms);
    // At 2026 epoch times, 200 000 blocks of 512 samples at 51.2 kHz later
    // the count is still exact to the ns.
    let epoch = 1_767_225_600_000_000_000i64;
    let mut count = BlockCount::default();
    let mut last = 0;
    for k in 1..=200_000i64 {
        last = count.start(epoch + 10 * ms * k + (k % 7) * ms, 512, 51_200.0);
    }
    assert_eq!(last, epoch + ms + 10 * ms * 199_999);
}
