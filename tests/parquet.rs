//! `analyze --parquet` and `sweep --parquet`, read back by pyarrow and DuckDB
//! (tests/python/read_parquet.py) and held against the commands' own JSON.

mod common;

use std::path::Path;

use common::cli::{rejected, stdout_of};
use common::python::run_script;
use serde_json::Value;

/// What read_parquet.py made of one file.
fn read(path: &Path) -> Value {
    let all = run_script("read_parquet.py", &[path]);
    all[path.to_str().unwrap()].clone()
}

/// The Arrow type and unit of column `name`.
fn column<'a>(file: &'a Value, name: &str) -> (&'a str, &'a str) {
    let c = file["columns"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c[0] == name)
        .unwrap_or_else(|| panic!("no column {name}: {}", file["columns"]));
    (c[1].as_str().unwrap(), c[2].as_str().unwrap())
}

/// Every harmonic row of `file` for `point` equals the `harmonics` of an
/// `analyze --json` document, value for value (Parquet keeps f64 exactly;
/// JSON prints the shortest text that reads back to the same f64).
fn assert_rows_match(file: &Value, point: u64, analysis: &Value) {
    let rows: Vec<&Value> = file["rows"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["point"] == point)
        .collect();
    let harmonics = analysis["harmonics"].as_array().unwrap();
    assert_eq!(rows.len(), harmonics.len());
    for (r, h) in rows.iter().zip(harmonics) {
        assert_eq!(r["n"], h["n"]);
        for (col, v) in [
            ("frequency_hz", &h["frequency_hz"]),
            ("dh_um", &h["dh_um"]),
            ("ste_um", &h["ste_um"]),
            ("dte_um", &h["dte_um"]),
            ("a_px_mps2", &h["accel_mps2"]["px"]),
            ("a_gy_mps2", &h["accel_mps2"]["gy"]),
            ("f_px_n", &h["bearing_force_n"]["px"]),
            ("f_gy_n", &h["bearing_force_n"]["gy"]),
            ("l_px_db", &h["spl_db"]["x"]),
            ("l_py_db", &h["spl_db"]["y"]),
            ("l_min_db", &h["spl_db"]["min"]),
            ("l_max_db", &h["spl_db"]["max"]),
        ] {
            assert_eq!(r[col].as_f64(), v.as_f64(), "{col} of n = {}", h["n"]);
        }
        assert!(r["error"].is_null());
    }
}

#[test]
fn analyze_writes_a_table_pyarrow_and_duckdb_read_as_the_json_says() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("analyze.parquet");
    let json = stdout_of(&[
        "analyze",
        "--json",
        "--set",
        "operating.speed_rpm=4000",
        "--parquet",
        path.to_str().unwrap(),
    ]);
    let analysis: Value = serde_json::from_str(&json).expect("stdout stays pure JSON");
    let file = read(&path);
    assert_rows_match(&file, 0, &analysis);

    // Types and units, as docs/parquet.md lists them.
    assert_eq!(column(&file, "point"), ("uint32", "-"));
    assert_eq!(column(&file, "n"), ("uint32", "-"));
    assert_eq!(column(&file, "frequency_hz"), ("double", "Hz"));
    assert_eq!(column(&file, "dte_um"), ("double", "µm"));
    assert_eq!(column(&file, "a_px_mps2"), ("double", "m/s²"));
    assert_eq!(column(&file, "l_px_db"), ("double", "dB re 20 µPa"));
    assert_eq!(column(&file, "speed_rpm"), ("double", "rpm"));
    assert_eq!(
        column(&file, "bag_start_time"),
        ("timestamp[ns, tz=UTC]", "ns")
    );
    assert_eq!(column(&file, "params_text"), ("string", ""));

    // Provenance on every row: the parameter text is analyze's `inputs`, and
    // its hash is FNV-1a 64 of that text, computed again in Python.
    let rows = file["rows"].as_array().unwrap();
    for (r, hash) in rows.iter().zip(file["hashes"].as_array().unwrap()) {
        assert_eq!(r["command"], "analyze");
        assert_eq!(r["speed_rpm"], 4000.0);
        assert!(r["bag_path"].is_null() && r["bag_start_time"].is_null());
        assert_eq!(r["gearnoise_version"], env!("CARGO_PKG_VERSION"));
        let text: Value = serde_json::from_str(r["params_text"].as_str().unwrap()).unwrap();
        assert_eq!(text, analysis["inputs"]);
        assert_eq!(&r["params_hash"], hash);
    }

    // DuckDB's SQL sees the same rows.
    let levels: Vec<f64> = rows
        .iter()
        .map(|r| r["l_px_db"].as_f64().unwrap())
        .collect();
    let mean = levels.iter().sum::<f64>() / levels.len() as f64;
    assert_eq!(file["duckdb"]["count"], rows.len());
    assert!((file["duckdb"]["mean_l_px_db"].as_f64().unwrap() - mean).abs() < 1e-9);
}

#[test]
fn sweep_writes_a_row_per_point_and_harmonic_and_one_per_failed_point() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sweep.parquet");
    // At 16 steps per cycle 9 harmonics are too many: point 1 fails.
    stdout_of(&[
        "sweep",
        "--over",
        "analysis.harmonics=5:9:4",
        "--set",
        "analysis.steps_per_cycle=16",
        "--jobs",
        "1",
        "--parquet",
        path.to_str().unwrap(),
    ]);
    let file = read(&path);
    assert_eq!(column(&file, "analysis.harmonics"), ("int64", "-"));
    assert_eq!(
        file["duckdb"]["per_point"],
        serde_json::json!([[0, 5], [1, 1]])
    );
    let analysis: Value = serde_json::from_str(&stdout_of(&[
        "analyze",
        "--json",
        "--set",
        "analysis.steps_per_cycle=16",
    ]))
    .unwrap();
    assert_rows_match(&file, 0, &analysis);

    let rows = file["rows"].as_array().unwrap();
    let failed = rows.last().unwrap();
    assert_eq!(failed["point"], 1);
    assert_eq!(failed["analysis.harmonics"], 9);
    assert!(failed["n"].is_null() && failed["l_px_db"].is_null());
    let error = failed["error"].as_str().unwrap();
    assert!(error.contains("analysis.harmonics"), "{error}");
    // Each point's own parameters: the hashes differ between the points.
    assert_eq!(rows[0]["command"], "sweep");
    assert_ne!(rows[0]["params_hash"], failed["params_hash"]);
    assert_eq!(rows[0]["params_hash"], file["hashes"][0]);
}

#[test]
fn an_unwritable_parquet_path_is_one_line_naming_the_flag() {
    let path = "/nonexistent-dir/x.parquet";
    rejected(&["analyze", "--parquet", path], &["--parquet", path]);
}

/// The long commands check the destination before they run: one line, no
/// progress, no table, and replay leaves no output bag behind.
#[test]
fn a_parquet_path_in_a_missing_folder_stops_sweep_and_replay_before_they_run() {
    let path = "/nonexistent-dir/x.parquet";
    let sweep = [
        "sweep",
        "--over",
        "operating.speed_rpm=1000:5000:10",
        "--parquet",
        path,
    ];
    rejected(&sweep, &["--parquet", path, "folder does not exist"]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let replay = [
        "replay",
        "bags/runup",
        "-o",
        out.to_str().unwrap(),
        "--parquet",
        path,
    ];
    rejected(&replay, &["--parquet", path]);
    assert!(
        !out.exists(),
        "replay made {} before failing",
        out.display()
    );
    let folder = dir.path().to_str().unwrap();
    rejected(
        &[
            "sweep",
            "--over",
            "operating.speed_rpm=1000:2000:1000",
            "--parquet",
            folder,
        ],
        &["is a folder"],
    );
}

#[test]
fn compare_writes_run_segment_and_window_rows_as_the_json_says() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("compare.parquet");
    let json = stdout_of(&[
        "compare",
        "bags/compare_demo",
        "--measured",
        "/rig/accel_pinion:data",
        "--sample-rate",
        "25600",
        "--unit",
        "g",
        "--json",
        "--parquet",
        path.to_str().unwrap(),
    ]);
    let report: Value = serde_json::from_str(&json).expect("stdout stays pure JSON");
    let file = read(&path);
    let rows = file["rows"].as_array().unwrap();
    let of = |scope: &str| -> Vec<&Value> { rows.iter().filter(|r| r["scope"] == scope).collect() };
    let h = report["harmonic_count"].as_u64().unwrap() as usize;
    let (segments, tracks) = (
        report["segments"].as_array().unwrap(),
        report["tracks"].as_array().unwrap(),
    );
    assert_eq!(
        file["duckdb"]["per_scope"],
        serde_json::json!([
            ["run", h],
            ["segment", segments.len() * h],
            ["window", tracks.len() * h]
        ])
    );
    for (r, j) in of("run")
        .iter()
        .zip(report["harmonics"].as_array().unwrap())
    {
        assert_eq!(r["n"], j["order"]);
        for key in [
            "measured_db",
            "predicted_db",
            "track_correlation",
            "measured_peak_rpm",
        ] {
            assert_eq!(r[key].as_f64(), j[key].as_f64(), "run {key}");
        }
    }
    for (r, (k, l)) in of("segment")
        .iter()
        .zip(segments.iter().enumerate().flat_map(|(k, s)| {
            s["harmonics"]
                .as_array()
                .unwrap()
                .iter()
                .map(move |l| (k, l))
        }))
    {
        assert_eq!(r["segment"], k);
        assert_eq!(r["n"], l["order"]);
        assert_eq!(r["measured_db"].as_f64(), l["measured_db"].as_f64());
        assert_eq!(r["predicted_db"].as_f64(), l["predicted_db"].as_f64());
        assert_eq!(
            r["speed_lo_rpm"].as_f64(),
            segments[k]["speed_rpm"][0].as_f64()
        );
    }
    for (r, (w, i)) in of("window")
        .iter()
        .zip((0..tracks.len()).flat_map(|w| (0..h).map(move |i| (w, i))))
    {
        let t = &tracks[w];
        assert_eq!(
            (r["window"].as_u64(), r["n"].as_u64()),
            (Some(w as u64), Some(i as u64 + 1))
        );
        assert_eq!(r["time_s"].as_f64(), t["time_s"].as_f64());
        assert_eq!(r["speed_rpm"].as_f64(), t["speed_rpm"].as_f64());
        assert_eq!(r["measured_db"].as_f64(), t["measured_db"][i].as_f64());
        assert_eq!(r["predicted_db"].as_f64(), t["predicted_db"][i].as_f64());
    }
    assert_eq!(column(&file, "measured_db"), ("double", "dB re 1 µm/s²"));
    assert_eq!(column(&file, "time_s"), ("double", "s"));
    for r in rows {
        assert_eq!(r["command"], "compare");
        assert_eq!(r["bag_path"], "bags/compare_demo");
        assert_eq!(r["measured"], report["measured"]);
        assert_eq!(
            r["delay_s"].as_f64(),
            report["alignment"]["delay_s"].as_f64()
        );
        assert_eq!(r["bag_start_time"], start_ns("compare_demo"));
    }
}

/// `starting_time.nanoseconds_since_epoch` of `bags/NAME/metadata.yaml`.
fn start_ns(bag: &str) -> i64 {
    let path = format!("{}/bags/{bag}/metadata.yaml", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .find_map(|l| l.trim().strip_prefix("nanoseconds_since_epoch:"))
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

/// A bag of 2026 (the runup fixture): `bag_start_time` is its first log time
/// to the ns, and a stream compared with itself (no alignment) differs by
/// 0 dB everywhere.
#[test]
fn compare_rows_carry_the_bag_start_time_to_the_nanosecond() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("self.parquet");
    stdout_of(&[
        "compare",
        "bags/runup_replayed",
        "--measured",
        "/gearnoise/vibration:accel_px",
        "--revolutions",
        "2",
        "--max-delay",
        "0",
        "--parquet",
        path.to_str().unwrap(),
    ]);
    let file = read(&path);
    let start = start_ns("runup_replayed");
    assert!(start > 1_700_000_000_000_000_000, "{start}");
    for r in file["rows"].as_array().unwrap() {
        assert_eq!(r["bag_start_time"], start);
        assert_eq!(r["bag_path"], "bags/runup_replayed");
        if let Some(d) = r["difference_db"].as_f64() {
            assert!(d.abs() < 1e-12, "{r}");
        }
    }
}

/// `replay --parquet`: a row per harmonic of every HarmonicSpl the replay
/// recorded, as the independent MCAP reader (mcap-ros2-support) decodes them
/// from the output bag.
#[test]
fn replay_writes_the_harmonic_reports_of_its_output_bag() {
    let dir = tempfile::tempdir().unwrap();
    let (out, path) = (dir.path().join("out"), dir.path().join("replay.parquet"));
    stdout_of(&[
        "replay",
        "bags/runup",
        "-o",
        out.to_str().unwrap(),
        "--parquet",
        path.to_str().unwrap(),
    ]);
    let file = read(&path);
    let mcap = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "mcap"))
        .unwrap();
    let bag = run_script("read_mcap.py", &[&mcap]);
    let topic = "/gearnoise/harmonics";
    let reports = bag["counts"][topic].as_u64().unwrap();
    let rows = file["rows"].as_array().unwrap();
    let per_report = bag["first"][topic]["harmonics"].as_array().unwrap().len();
    assert!(reports >= 2, "{reports} reports");
    assert_eq!(rows.len() as u64, reports * per_report as u64);
    for (which, report) in [("first", 0), ("last", reports - 1)] {
        let msg = &bag[which][topic];
        let stamp = &msg["header"]["stamp"];
        let ns =
            stamp["sec"].as_i64().unwrap() * 1_000_000_000 + stamp["nanosec"].as_i64().unwrap();
        let mine: Vec<&Value> = rows.iter().filter(|r| r["report"] == report).collect();
        for (r, h) in mine.iter().zip(msg["harmonics"].as_array().unwrap()) {
            assert_eq!(r["time"], ns);
            assert_eq!(r["speed_rpm"].as_f64(), msg["speed_rpm"].as_f64());
            assert_eq!(r["n"], h["order"]);
            for (col, key) in [
                ("frequency_hz", "frequency_hz"),
                ("l_px_db", "spl_px_db"),
                ("l_max_db", "spl_max_db"),
                ("a_px_mps2", "accel_px"),
                ("f_gy_n", "bearing_force_gy"),
            ] {
                assert_eq!(r[col].as_f64(), h[key].as_f64(), "{which} report {col}");
            }
        }
    }
    assert_eq!(column(&file, "time"), ("timestamp[ns, tz=UTC]", "ns"));
    for r in rows {
        assert_eq!(r["command"], "replay");
        assert_eq!(r["bag_path"], "bags/runup");
        assert_eq!(r["bag_start_time"], start_ns("runup"));
    }
}
