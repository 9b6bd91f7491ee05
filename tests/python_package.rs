//! The gearnoise Python package (`python/`): the wheel built by maturin and
//! installed into the test virtualenv (tests/common/python.rs), then the
//! scripts of tests/python/ against the CLI binary: results equal to the last
//! bit (package_equals_cli.py) and the fleet run on a Dask LocalCluster of two
//! worker processes on loopback, a worker SIGKILLed mid-run (fleet_cluster.py).

mod common;

use std::path::Path;
use std::process::Command;

use common::python::with_gearnoise;

/// Runs `tests/python/<script> GEARNOISE WORKDIR` and parses the JSON of its
/// last stdout line (dask's progress bar may come before it).
fn run(script: &str) -> serde_json::Value {
    let python = with_gearnoise();
    let work = tempfile::tempdir().unwrap();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("python");
    let out = Command::new(python)
        .current_dir(&dir)
        .arg(dir.join(script))
        .arg(env!("CARGO_BIN_EXE_gearnoise"))
        .arg(work.path())
        .output()
        .unwrap_or_else(|e| panic!("{script}: cannot start: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{script} failed ({}):\n--- stdout\n{stdout}\n--- stderr\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    // The bar redraws with \r and erases with an escape sequence: the last `{` line.
    let last = stdout
        .split(['\n', '\r'])
        .rev()
        .find_map(|l| l.find('{').map(|i| &l[i..]))
        .unwrap_or_default();
    serde_json::from_str(last).unwrap_or_else(|e| panic!("{script}: not JSON ({e}): {stdout}"))
}

#[test]
fn the_python_package_equals_the_cli_to_the_last_bit() {
    let summary = run("package_equals_cli.py");
    assert_eq!(summary["bags"], 20, "{summary}");
    assert_eq!(summary["checked"]["compare"], 20, "{summary}");
    assert_eq!(summary["checked"]["compare_replay"], 4, "{summary}");
    assert_eq!(summary["checked"]["analyze"], 20, "{summary}");
    assert_eq!(summary["errors"].as_array().map(Vec::len), Some(5));
}

#[test]
fn a_dask_fleet_run_survives_a_killed_worker_and_reports_corrupt_bags() {
    let summary = run("fleet_cluster.py");
    assert_eq!(summary["bags"], 22, "{summary}");
    assert!(summary["rows"].as_u64().unwrap() > 20 * 5, "{summary}");
}

#[test]
fn the_fleet_example_draws_the_drift_of_harmonic_2() {
    let python = with_gearnoise();
    let work = tempfile::tempdir().unwrap();
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/fleet.py");
    let out = Command::new(python)
        .arg(&example)
        .arg("--out")
        .arg(work.path())
        .args(["--days", "3"])
        .output()
        .expect("python runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(work.path().join("harmonic2.png")).expect("the chart");
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 10_000);
    // rig-2's measured harmonic 2 grows 0.75 dB a day: +1.50 dB on day 3.
    let line = stdout
        .lines()
        .find(|l| l.starts_with("rig-2: "))
        .unwrap_or_else(|| panic!("{stdout}"));
    let last: f64 = line.rsplit(' ').nth(1).unwrap().parse().unwrap();
    assert!((last - 1.5).abs() < 0.2, "{line}");
}
