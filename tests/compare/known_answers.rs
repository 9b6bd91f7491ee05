//! Property tests with known answers (issue 14 item 2): every measured shape,
//! integer and fractional delays, receive-time jitter, dropped blocks, a
//! publisher restart, 2026 epoch stamps, 1 kHz … 1 MHz. Every window,
//! harmonic and segment must show 20·log10(g) within 0.01 dB (0.05 dB with
//! 1 % rms noise) and the delay within 0.05 samples.

use super::common::cli::run;
use super::epoch::assert_levels;
use super::known::{Case, Shape, Speed, HARMONICS};
use serde_json::Value as Json;
use std::process::{Command, Output, Stdio};

/// Runs `case` and checks its known answer; returns the report.
fn check(case: &Case, tol_db: f64) -> Json {
    check_run(case, tol_db, run)
}

/// [`check`], with `compare` run by `run_compare`.
fn check_run(case: &Case, tol_db: f64, run_compare: impl FnOnce(&[&str]) -> Output) -> Json {
    let dir = tempfile::tempdir().unwrap();
    let bag = case.write(dir.path());
    let args = case.args(&bag);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = run_compare(&args);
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
        for (k, shape) in SHAPES.into_iter().enumerate() {
            let case = Case {
                speed,
                delay: if k % 2 == 0 { 1.5 } else { 2.0 },
                ..Case::new(shape, 51_200.0)
            };
            check(&case, 0.01);
        }
    }
}

#[test]
fn sample_rates_from_1_khz_to_1_mhz() {
    for fs in [1_000.0, 10_000.0, 100_000.0, 1_000_000.0] {
        // Integer and fractional delays at every rate.
        for (k, shape) in SHAPES.into_iter().enumerate() {
            let case = Case {
                delay: if k % 2 == 0 { 4.6 } else { 4.0 },
                ..Case::new(shape, fs)
            };
            check(&case, 0.01);
        }
    }
}

#[test]
fn dropped_blocks_and_a_publisher_restart_leave_gaps_not_errors() {
    for shape in SHAPES {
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
    for shape in SHAPES {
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

/// Levels are rms re 1 µm/s² (ISO 1683): the prediction's harmonic n of
/// peak amplitude A_n reads 20·log10(A_n / √2 / 1e-6), in the report's
/// harmonics, every window and the order spectrum; the measured one g·A_n.
#[test]
fn levels_are_rms_re_one_micrometre_per_second_squared() {
    let case = Case::new(Shape::F64Blocks, 51_200.0);
    let report = check(&case, 0.01);
    let rms_db = |a: f64| 20.0 * (a / std::f64::consts::SQRT_2 / 1e-6).log10();
    let close = |got: &Json, want: f64, what: &str| {
        let got = got.as_f64().unwrap();
        assert!((got - want).abs() < 0.01, "{what}: {got} dB, want {want}");
    };
    for (n, &(a, _)) in HARMONICS.iter().enumerate() {
        let h = &report["harmonics"][n];
        close(&h["predicted_db"], rms_db(a), "predicted");
        close(&h["measured_db"], rms_db(case.gain * a), "measured");
        for t in report["tracks"].as_array().unwrap() {
            close(&t["predicted_db"][n], rms_db(a), "window");
        }
        let order = (n + 1) * 28;
        close(
            &report["order_spectrum"]["predicted_db"][order - 1],
            rms_db(a),
            "order spectrum",
        );
    }
    // The table says so.
    let bag_dir = tempfile::tempdir().unwrap();
    let bag = case.write(bag_dir.path());
    let mut args = case.args(&bag);
    args.pop();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let text = String::from_utf8(run(&args).stdout).unwrap();
    assert!(text.contains("rms, dB re 1 µm/s²"), "{text}");
}

/// The live comparison's levels are rms too: a pure sine of peak amplitude
/// 2 m/s² at the mesh frequency reads 20·log10(2 / √2 / 1e-6) = 123.01 dB.
#[test]
fn live_comparison_levels_are_rms() {
    use gearnoise::compare::LiveComparison;
    use gearnoise::pipeline::VibrationData;
    let (fs, n, rpm) = (51_200.0, 512, 3000.0);
    let mesh_hz = 28.0 * rpm / 60.0;
    let mut live = LiveComparison::new(28, 10, 2, 0, 0.0);
    for k in 0..40 {
        let t0 = (k * n) as f64 / fs;
        let sine: Vec<f64> = (0..n)
            .map(|i| 2.0 * (std::f64::consts::TAU * mesh_hz * (t0 + i as f64 / fs)).cos())
            .collect();
        let block = VibrationData {
            start_time: t0,
            sample_rate_hz: fs,
            mesh_phase: mesh_hz * t0,
            speed_rpm: rpm,
            torque_nm: 45.2,
            accel: [sine.clone(), sine.clone(), sine.clone(), sine.clone()],
            bearing_force: Default::default(),
            dte_um: Vec::new(),
        };
        live.push_predicted(&block);
        live.push_measured(t0, fs, &sine);
    }
    let c = live.comparison().expect("a window");
    let want = 20.0 * (2.0 / std::f64::consts::SQRT_2 / 1e-6f64).log10();
    for db in [c.measured_db[0], c.predicted_db[0]] {
        assert!((db - want).abs() < 0.01, "{db} dB, want {want}");
    }
}

/// `gearnoise ARGS` with its peak resident memory (VmHWM, read from /proc every
/// 20 ms while it runs; the last reading before it exits holds the peak), MB.
fn run_measuring_memory(args: &[&str]) -> (Output, f64) {
    let dir = tempfile::tempdir().unwrap();
    let stdout = dir.path().join("stdout");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gearnoise"))
        .args(args)
        .stdout(std::fs::File::create(&stdout).unwrap())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let status = format!("/proc/{}/status", child.id());
    let mut peak_kb = 0u64;
    while child.try_wait().unwrap().is_none() {
        let hwm = std::fs::read_to_string(&status).ok().and_then(|s| {
            let line = s.lines().find(|l| l.starts_with("VmHWM:"))?.to_string();
            line.split_whitespace().nth(1)?.parse::<u64>().ok()
        });
        peak_kb = peak_kb.max(hwm.unwrap_or(0));
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let mut out = child.wait_with_output().unwrap();
    out.stdout = std::fs::read(&stdout).unwrap();
    (out, peak_kb as f64 / 1024.0)
}

/// An hour at 51.2 kHz with 2026 epoch stamps, end to end (issue 14 item 2): 190 M
/// samples per stream in headerless f32 blocks with receive jitter, two lost blocks
/// and a 40-block pause of the publisher; every window within 0.01 dB, the delay
/// within 0.05 samples. Not in CI (a 2.3 GB bag, several GB of memory, minutes on
/// one core; `hour.rs` checks the time base of an hour there): run by
/// `scripts/compare-hour.sh`, which prints compare's time and peak memory.
#[test]
#[ignore = "an hour at 51.2 kHz: run by scripts/compare-hour.sh"]
fn an_hour_at_51_2_khz_with_2026_stamps_end_to_end() {
    let mut case = Case::new(Shape::F32Blocks, 51_200.0);
    // 10-revolution windows at ≈ 5 100 rpm: 28 800 windows ≈ 3 700 s.
    case.windows = 28_800;
    case.delay = 2.75;
    case.dropped = vec![100_000, 250_001];
    case.restart = Some((300_000, 40));
    let mut measured = (0.0, 0.0);
    let started = std::time::Instant::now();
    let report = check_run(&case, 0.01, |args| {
        let t = std::time::Instant::now();
        let (out, peak_mb) = run_measuring_memory(args);
        measured = (t.elapsed().as_secs_f64(), peak_mb);
        out
    });
    println!(
        "hour: {} windows ({} skipped for gaps), compare {:.1} s wall, peak RSS {:.0} MB; whole test {:.1} s",
        report["windows"],
        report["skipped_gaps"],
        measured.0,
        measured.1,
        started.elapsed().as_secs_f64()
    );
}
