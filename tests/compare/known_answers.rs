//! Property tests with known answers (issue 14 item 2): every measured shape,
//! integer and fractional delays, receive-time jitter, dropped blocks, a
//! publisher restart, 2026 epoch stamps, 1 kHz … 1 MHz. Every window,
//! harmonic and segment must show 20·log10(g) within 0.01 dB (0.05 dB with
//! 1 % rms noise) and the delay within 0.05 samples.

use super::common::cli::run;
use super::epoch::assert_levels;
use super::known::{Case, Shape, Speed};
use serde_json::Value as Json;

/// Runs `case` and checks its known answer; returns the report.
fn check(case: &Case, tol_db: f64) -> Json {
    let dir = tempfile::tempdir().unwrap();
    let bag = case.write(dir.path());
    let args = case.args(&bag);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = run(&args);
    assert!(
        out.status.success(),
        "{case:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Json = serde_json::from_slice(&out.stdout).unwrap();
    let found = report["alignment"]["delay_samples"].as_f64().unwrap();
    assert!(
        (found - case.delay).abs() <= 0.05,
        "{case:?}: delay {found} samples, want {}",
        case.delay
    );
    assert!(report["windows"].as_u64().unwrap() >= 1, "{case:?}");
    let want = 20.0 * case.gain.log10();
    let result = std::panic::catch_unwind(|| assert_levels(&report, want, tol_db));
    if let Err(e) = result {
        panic!(
            "{case:?}: {}",
            e.downcast_ref::<String>().cloned().unwrap_or_default()
        );
    }
    report
}

const SHAPES: [Shape; 6] = [
    Shape::F32Blocks,
    Shape::F64Blocks,
    Shape::RatedBlocks,
    Shape::Imu,
    Shape::AccelStamped,
    Shape::AccelCov,
];

#[test]
fn every_shape_with_integer_and_fractional_delays_and_jitter() {
    for shape in SHAPES {
        for delay in [3.0, 2.37] {
            let case = Case {
                delay,
                ..Case::new(shape, 51_200.0)
            };
            check(&case, 0.01);
        }
    }
}

#[test]
fn speed_in_hz_and_from_a_tacho() {
    for speed in [Speed::Hz, Speed::Tacho(1), Speed::Tacho(60)] {
        for shape in [Shape::F64Blocks, Shape::Imu] {
            let case = Case {
                speed,
                delay: 1.5,
                ..Case::new(shape, 51_200.0)
            };
            check(&case, 0.01);
        }
    }
}

#[test]
fn sample_rates_from_1_khz_to_1_mhz() {
    for fs in [1_000.0, 10_000.0, 100_000.0, 1_000_000.0] {
        for shape in [Shape::F32Blocks, Shape::RatedBlocks, Shape::AccelStamped] {
            let case = Case {
                delay: 4.6,
                ..Case::new(shape, fs)
            };
            check(&case, 0.01);
        }
    }
}

#[test]
fn dropped_blocks_and_a_publisher_restart_leave_gaps_not_errors() {
    for shape in [Shape::F32Blocks, Shape::RatedBlocks, Shape::Imu] {
        let case = Case {
            windows: 8,
            dropped: vec![40, 41, 95],
            restart: Some((130, 40)),
            delay: 2.5,
            ..Case::new(shape, 51_200.0)
        };
        let report = check(&case, 0.01);
        assert!(
            report["skipped_gaps"].as_u64().unwrap() >= 2,
            "{shape:?}: the gaps are reported: {}",
            report["skipped_gaps"]
        );
    }
}

#[test]
fn one_percent_noise_stays_within_five_hundredths_of_a_db() {
    for shape in [Shape::F64Blocks, Shape::AccelCov] {
        let case = Case {
            noise: 0.01,
            delay: 1.25,
            windows: 8,
            ..Case::new(shape, 51_200.0)
        };
        check(&case, 0.05);
    }
}

/// The longest stream that runs in reasonable CI time: 60 s at 51.2 kHz
/// (3.1 M samples per stream, 2026 epoch stamps, headerless f32 blocks).
#[test]
fn a_long_headerless_stream_at_2026_epoch_stays_exact() {
    let mut case = Case::new(Shape::F32Blocks, 51_200.0);
    // 10-revolution windows at ≈ 5 300 rpm are 0.113 s: 480 windows ≈ 60 s.
    case.windows = 480;
    case.delay = 2.75;
    check(&case, 0.01);
}
