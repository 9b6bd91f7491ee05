//! What `compare` says besides the report (issue 14 item 5): `--replay`
//! followed by the bag takes it as the input, the first line names the
//! parameters a replayed prediction ran on, the delay carries its rate, and
//! every file written is printed (on stderr with --json).

use super::common::cli::run;
use super::known::{Case, Shape};

fn demo_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "compare",
        "--replay",
        "bags/compare_demo",
        "--measured",
        "/rig/accel_pinion:data",
        "--sample-rate",
        "25600",
        "--unit",
        "g",
    ];
    a.extend(extra);
    a
}

#[test]
fn a_bare_replay_takes_the_bag_and_the_output_names_parameters_rate_and_files() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("segments.csv");
    let plots = dir.path().join("plots");
    let (csv_s, plots_s) = (csv.display().to_string(), plots.display().to_string());
    let out = run(&demo_args(&["--csv", &csv_s, "--plots", &plots_s]));
    let (stdout, stderr) = (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    );
    assert!(out.status.success(), "{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines[0], "parameters: as recorded in the bag, from its MCAP metadata record",
        "{stdout}"
    );
    assert!(
        lines[1].starts_with("measured  /rig/accel_pinion:data"),
        "{stdout}"
    );
    let delay = lines
        .iter()
        .find(|l| l.starts_with("delay "))
        .expect(&stdout);
    assert!(
        delay.contains("samples at the predicted 25600 Hz"),
        "{delay}"
    );
    assert!(
        lines.contains(&format!("wrote {csv_s}").as_str()),
        "{stdout}"
    );
    let svg = plots.join("order_spectrum.svg");
    assert!(
        lines.contains(&format!("wrote {}", svg.display()).as_str()),
        "{stdout}"
    );
    assert!(csv.is_file() && svg.is_file());
    // With --json stdout is the report alone; the notes are on stderr.
    let out = run(&demo_args(&["--json", "--csv", &csv_s]));
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("pure JSON");
    assert_eq!(v["predicted"], "replay:accel_px");
    assert_eq!(v["predicted_sample_rate_hz"], 25600.0);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("parameters: as recorded in the bag"),
        "{stderr}"
    );
    assert!(stderr.contains(&format!("wrote {csv_s}")), "{stderr}");
}

#[test]
fn a_replay_on_the_preset_says_so_first() {
    let dir = tempfile::tempdir().unwrap();
    let bag = Case::new(Shape::F64Blocks, 51_200.0).write(dir.path());
    let out = run(&[
        "compare",
        &bag,
        "--replay",
        "--measured",
        "/rig/accel:data",
        "--sample-rate",
        "51200",
        "--max-delay",
        "0",
    ]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let first = stdout.lines().next().unwrap_or_default();
    assert_eq!(
        first, "parameters: --preset nasa-glenn (the bag holds none)",
        "{stdout}"
    );
}
