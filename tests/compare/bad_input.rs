//! Bad input: one line on stderr naming the stream and why, exit code 2,
//! nothing on stdout, no panic.

use std::sync::OnceLock;

use gearnoise::config::ParamSet;
use gearnoise::pipeline::PipelineSettings;
use gearnoise::synthetic::{self, BagStyle, MeasuredTopic, Plateau};

use super::common::cli::rejected;
use super::python_streams;

/// The mcap-written streams, shared by the tests of this file.
fn streams() -> &'static str {
    static BAG: OnceLock<(tempfile::TempDir, String)> = OnceLock::new();
    let (_, bag) = BAG.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let bag = python_streams(dir.path(), "mcap");
        (dir, bag)
    });
    bag
}

#[test]
fn missing_topic_and_bad_field_paths_are_named() {
    let bag = streams();
    let c = |measured: &str, extra: &[&str], mentions: &[&str]| {
        let mut args = vec!["compare", bag, "--measured", measured, "--harmonics", "3"];
        args.extend(extra);
        rejected(&args, mentions);
    };
    c(
        "/rig/nope:x",
        &[],
        &["/rig/nope:x", "no topic /rig/nope", "/rig/accel_pinion"],
    );
    c(
        "/rig/accel_pinion:linear_acceleration.w",
        &[],
        &["no field `w`", "geometry_msgs/Vector3", "x, y, z"],
    );
    c(
        "/rig/accel_pinion:header.frame_id",
        &[],
        &["`frame_id` is a string, not numeric"],
    );
    c(
        "/rig/accel_pinion:linear_acceleration",
        &[],
        &[
            "is a message geometry_msgs/Vector3, not a number",
            "x, y, z",
        ],
    );
    c(
        "/rig/accel_pinion:linear_acceleration.x.y",
        &[],
        &["`x` is a float64, it has no field `y`"],
    );
    c(
        "/rig/accel_pinion:orientation_covariance[9]",
        &[],
        &["the array has 9 elements"],
    );
    c(
        "/rig/accel_pinion:linear-acceleration",
        &[],
        &["is not a field name"],
    );
    c("rig_accel", &[], &["accepted TOPIC:FIELD"]);
    c(
        "/rig/accel_block:data",
        &[],
        &["is an array", "--sample-rate"],
    );
    c(
        "/rig/accel_pinion:linear_acceleration.x",
        &["--unit", "furlong"],
        &["unit `furlong`"],
    );
    c(
        "/rig/accel_pinion:linear_acceleration.x",
        &["--max-delay", "inf"],
        &["--max-delay inf"],
    );
    c(
        "/rig/accel_pinion:linear_acceleration.x",
        &["--sensitivity", "0"],
        &["--sensitivity 0"],
    );
    c(
        "/rig/accel_pinion:linear_acceleration.x",
        &["--replay", "speed_rpm"],
        &["replay:speed_rpm", "one number per block"],
    );
    c(
        "/rig/accel_pinion:linear_acceleration.x",
        &["--predicted", "/gearnoise/vibration:dte"],
        &["/gearnoise/vibration:dte", "no field `dte`"],
    );
    rejected(
        &["compare", "/no/such/bag", "--measured", "/a:b"],
        &["/no/such/bag"],
    );
}

#[test]
fn a_sample_rate_too_low_for_the_harmonics_is_named() {
    // 12.8 kHz resolves mesh harmonic 3 at 3000 rpm (4200 Hz) but not 5 (7000 Hz).
    let e = rejected(
        &[
            "compare",
            streams(),
            "--measured",
            "/rig/accel_pinion:linear_acceleration.x",
        ],
        &[
            "/rig/accel_pinion:linear_acceleration.x",
            "12800 Hz",
            "harmonic 5",
            "7000 Hz",
        ],
    );
    assert!(e.contains("needs more than 14000 Hz"), "{e}");
}

#[test]
fn a_speed_that_is_not_positive_and_a_tacho_without_pulses_are_named() {
    let with_speed = |speed: &[&str], mentions: &[&str]| {
        let mut args = vec![
            "compare",
            streams(),
            "--measured",
            "/rig/accel_vib:accel_px",
        ];
        args.extend(["--harmonics", "3", "--speed"]);
        args.extend(speed);
        rejected(&args, mentions);
    };
    with_speed(
        &["/rig/accel_stamped:accel.linear.y"],
        &[
            "speed",
            "/rig/accel_stamped:accel.linear.y",
            "0 rpm",
            "positive",
        ],
    );
    with_speed(
        &[
            "/rig/accel_pinion:linear_acceleration.y",
            "--tacho-pulses",
            "1",
        ],
        &[
            "speed",
            "/rig/accel_pinion:linear_acceleration.y",
            "0 pulse(s) found",
            "3 rising edges",
        ],
    );
}

#[test]
fn unsteady_speed_and_non_overlapping_streams_are_named() {
    let params = ParamSet::nasa_glenn();
    let dir = tempfile::tempdir().unwrap();
    let topic = MeasuredTopic::VibrationBlock("/rig/accel".into());
    // The speed jumps between 2000 and 3000 rpm every 50 ms.
    let plateaus: Vec<Plateau> = (0..24)
        .map(|k| Plateau {
            speed_rpm: if k % 2 == 0 { 2000.0 } else { 3000.0 },
            torque_nm: 45.2,
            seconds: 0.05,
        })
        .collect();
    let drive = synthetic::plateau_drive(&plateaus, 100.0);
    let blocks =
        synthetic::model_blocks(&params, &drive, 1.2, PipelineSettings::default()).unwrap();
    let samples = synthetic::concat(&blocks, 0);
    // The measured stream as recorded, and stamped `offset` s late.
    let bag = |name: &str, offset: f64| {
        let path = dir.path().join(name);
        let measured = (&samples[..], &topic, offset);
        synthetic::write_bag(&path, &drive, &blocks, measured, BagStyle::default()).unwrap();
        path.display().to_string()
    };
    let (unsteady, late) = (bag("unsteady", 0.0), bag("late", 30.0));
    rejected(
        &["compare", &unsteady, "--measured", "/rig/accel:accel_px"],
        &["speed", "too unsteady", "10 %", "--max-speed-variation"],
    );
    rejected(
        &["compare", &late, "--measured", "/rig/accel:accel_px"],
        &[
            "do not overlap",
            "/rig/accel:accel_px covers 30.000",
            "/gearnoise/vibration:accel_px covers 0.000",
        ],
    );
    rejected(
        &[
            "compare",
            &late,
            "--measured",
            "/rig/accel:accel_px",
            "--max-delay",
            "0",
        ],
        &["do not overlap", "/rig/accel:accel_px covers 30.000"],
    );
}

/// Every numeric option has a range: values outside it (issue 13: 1e308 and
/// 1e20 Hz, a 1e15 s delay search, a 1e-300 sensitivity) are one-line
/// errors naming the option and the range, never a panic or a report of nulls.
#[test]
fn numeric_options_outside_their_range_are_named() {
    let c = |extra: &[&str], mentions: &[&str]| {
        let mut args = vec![
            "compare",
            "bags/compare_demo",
            "--measured",
            "/rig/accel_pinion:data",
            "--unit",
            "g",
        ];
        args.extend(extra);
        rejected(&args, mentions);
    };
    for rate in ["1e308", "1e20", "0.5", "-1", "nan"] {
        c(
            &["--sample-rate", rate],
            &["--sample-rate", "accepted a number in [1, 1e7] Hz"],
        );
    }
    c(&["--sample-rate", "1e308"], &["--sample-rate 1e308:"]);
    let rated = |extra: &[&str], mentions: &[&str]| {
        let mut args = vec!["--sample-rate", "25600"];
        args.extend(extra);
        c(&args, mentions);
    };
    for delay in ["1e308", "1e15", "11", "-0.1"] {
        rated(&["--max-delay", delay], &["--max-delay", "[0, 10] s"]);
    }
    for s in ["1e-300", "1e300", "0"] {
        rated(&["--sensitivity", s], &["--sensitivity", "[1e-6, 1e6]"]);
    }
    rated(
        &["--max-speed-variation", "1e300"],
        &["--max-speed-variation", "[0.001, 2]"],
    );
    rated(&["--speed-bin", "1e-300"], &["--speed-bin", "[1, 1e5] rpm"]);
    rated(
        &["--torque-bin", "1e300"],
        &["--torque-bin", "[0.01, 1e6] N·m"],
    );
    rated(
        &["--predicted-sample-rate", "1e20"],
        &["--predicted-sample-rate"],
    );
    rated(&["--tacho-sample-rate", "1e20"], &["--tacho-sample-rate"]);
    rated(
        &["--tacho-pulses", "1e300"],
        &["--tacho-pulses", "[0.01, 1e5]"],
    );
}

/// Bad samples in the measured stream (issue 14, "Bad input"): one warning
/// line each on stderr with the count and the time span, the samples
/// concerned become gaps so the levels stay exact; nothing usable left is an
/// exit-2 error.
#[test]
fn nan_overlapping_backwards_and_off_rate_samples_are_warned_about() {
    use super::epoch::assert_levels;
    use super::known::{Case, Shape};
    let run_case = |case: &Case, rate: Option<&str>| {
        let dir = tempfile::tempdir().unwrap();
        let bag = case.write(dir.path());
        let mut args = case.args(&bag);
        if let (Some(rate), Some(i)) = (rate, args.iter().position(|a| a == "--sample-rate")) {
            args[i + 1] = rate.into();
        } else if let Some(rate) = rate {
            args.extend(["--sample-rate".into(), rate.into()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = super::common::cli::run(&args);
        (
            out,
            args.iter().map(|a| a.to_string()).collect::<Vec<_>>(),
            dir,
        )
    };
    let case = Case {
        windows: 8,
        nan_blocks: vec![20],
        repeated: vec![30],
        swapped: Some(40),
        ..Case::new(Shape::RatedBlocks, 51_200.0)
    };
    let (out, _, _dir) = run_case(&case, None);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success(), "{stderr}");
    for want in [
        "gearnoise: warning: /rig/accel:accel_px: 512 non-finite samples in 1767225600.",
        "512 samples covered twice by overlapping messages",
        "1 messages stamped before an earlier-recorded one (time going backwards)",
    ] {
        assert!(stderr.contains(want), "{stderr:?} should say {want:?}");
    }
    assert_eq!(stderr.lines().count(), 3, "{stderr}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_levels(&report, 20.0 * case.gain.log10(), 0.01);
    assert!(report["skipped_gaps"].as_u64().unwrap() >= 2);
    // Scalar stamps spaced for 51.2 kHz read at a given 50 kHz.
    let (out, ..) = run_case(&Case::new(Shape::Imu, 51_200.0), Some("50000"));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("the stamps are spaced for 51200.0 Hz, --sample-rate says 50000 Hz"),
        "{stderr}"
    );
    // Headerless blocks arriving at 51.2 kHz read as 50 kHz.
    let (out, ..) = run_case(&Case::new(Shape::F64Blocks, 51_200.0), Some("50000"));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("samples arriving at 51") && stderr.contains("for a given 50000 Hz"),
        "{stderr}"
    );
    // Nothing usable: every measured sample NaN.
    let all_nan = Case {
        nan_blocks: (0..1000).collect(),
        ..Case::new(Shape::RatedBlocks, 51_200.0)
    };
    let dir = tempfile::tempdir().unwrap();
    let bag = all_nan.write(dir.path());
    let args = all_nan.args(&bag);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    rejected(
        &args,
        &["/rig/accel:accel_px", "no usable sample", "non-finite"],
    );
}

/// `case`'s compare arguments with `edit` applied, run: (exit code, stdout, stderr).
fn run_edited(
    case: &super::known::Case,
    edit: impl Fn(&mut Vec<String>),
) -> (Option<i32>, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let bag = case.write(dir.path());
    let mut args = case.args(&bag);
    edit(&mut args);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = super::common::cli::run(&args);
    (
        out.status.code(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// The line of `stderr` that contains `needle`.
fn warning_with<'a>(stderr: &'a str, needle: &str) -> &'a str {
    stderr
        .lines()
        .find(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no warning with {needle:?}: {stderr}"))
}

/// The count a `gearnoise: warning: /rig/accel:accel_px: COUNT …` line gives.
fn measured_warning_count(line: &str) -> u64 {
    line.strip_prefix("gearnoise: warning: /rig/accel:accel_px: ")
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count: {line}"))
}

/// Sets option `name` to `value` in `args` (appending it when missing).
fn set_option(args: &mut Vec<String>, name: &str, value: &str) {
    match args.iter().position(|a| a == name) {
        Some(i) => args[i + 1] = value.into(),
        None => args.extend([name.into(), value.into()]),
    }
}

/// A `--sample-rate` that disagrees with the blocks' own `sample_rate_hz`
/// replaces it (the option is explicit) with a one-line warning that counts
/// the blocks and gives their time span; an agreeing one says nothing.
#[test]
fn a_sample_rate_replacing_the_blocks_own_is_warned_about() {
    use super::known::{Case, Shape};
    let case = Case::new(Shape::RatedBlocks, 51_200.0);
    let (code, _, stderr) = run_edited(&case, |a| set_option(a, "--sample-rate", "50000"));
    let line = warning_with(&stderr, "the given sample rate 50000 Hz replaces");
    assert!(
        line.contains("blocks whose own sample_rate_hz (51200 Hz)")
            && line.contains(" in 1767225600."),
        "{line}"
    );
    assert!(measured_warning_count(line) > 40, "{line}");
    assert!(code.is_some(), "{stderr}");
    let (code, _, stderr) = run_edited(&case, |a| set_option(a, "--sample-rate", "51200"));
    assert_eq!(code, Some(0), "{stderr}");
    assert!(!stderr.contains("replaces"), "{stderr}");
}

/// Warnings about the streams are printed also when the comparison then
/// fails: a NaN block, then every window too unsteady (exit 2).
#[test]
fn warnings_are_kept_when_the_comparison_fails_afterwards() {
    use super::known::{Case, Shape};
    let case = Case {
        nan_blocks: vec![20],
        ..Case::new(Shape::RatedBlocks, 51_200.0)
    };
    let (code, stdout, stderr) =
        run_edited(&case, |a| set_option(a, "--max-speed-variation", "0.001"));
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 2, "{stderr}");
    assert!(
        lines[0].starts_with("gearnoise: warning: /rig/accel:accel_px: 512 non-finite samples"),
        "{stderr}"
    );
    assert!(
        lines[1].starts_with("gearnoise: error: speed: too unsteady"),
        "{stderr}"
    );
}

/// Undefined numbers of the text report read `n/a`, never NaN: the
/// correlation without alignment (--max-delay 0) and the track correlation
/// of a single window (the run holds two, one with a gap at its end).
#[test]
fn the_text_report_prints_no_nan() {
    use super::known::{Case, Shape};
    let case = Case {
        windows: 2,
        delay: 0.0,
        ..Case::new(Shape::RatedBlocks, 51_200.0)
    };
    let (code, stdout, stderr) = run_edited(&case, |a| {
        a.retain(|x| x != "--json");
        set_option(a, "--max-delay", "0");
    });
    assert_eq!(code, Some(0), "{stderr}");
    assert!(!stdout.to_lowercase().contains("nan"), "{stdout}");
    assert!(stdout.contains("not estimated: --max-delay 0"), "{stdout}");
    let h1 = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("1 "))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(h1.contains("n/a"), "track correlation of one window: {h1}");
}

/// Stamped blocks whose `header.stamp`s are spaced for another rate than
/// their own `sample_rate_hz` (51.2 kHz stamps, blocks claiming 50 kHz): a
/// one-line warning with the count of blocks and their time span, also when
/// the comparison then fails.
#[test]
fn blocks_stamped_for_another_rate_than_they_claim_are_warned_about() {
    use super::known::{Case, Shape};
    let case = Case {
        claimed_rate_hz: Some(50_000.0),
        ..Case::new(Shape::RatedBlocks, 51_200.0)
    };
    let (_, _, stderr) = run_edited(&case, |_| {});
    let line = warning_with(&stderr, "the stamps are spaced for");
    assert!(
        line.contains(" messages in 1767225600.")
            && line.contains(
                "the stamps are spaced for 51200.0 Hz, the blocks' sample_rate_hz says 50000 Hz"
            ),
        "{line}"
    );
    assert!(measured_warning_count(line) > 40, "{line}");
}
