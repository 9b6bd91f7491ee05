//! `gearnoise sweep`: grids over numeric parameters, per-point errors,
//! deterministic parallel output, JSON/CSV formats (docs/sweep.md) and plots.

use std::path::Path;
use std::process::{Command, Output};

use gearnoise::analysis::{analyze, Grid};
use gearnoise::config::ParamSet;
use gearnoise::dynamics::Method;
use serde_json::{json, Value as Json};

const BIN: &str = env!("CARGO_BIN_EXE_gearnoise");
const RIG: &str = "launch-configs/nasa_rig_transfer.yaml";

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .arg("sweep")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// Run a sweep that must succeed with nothing on stderr; returns stdout.
fn ok(args: &[&str]) -> String {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
    assert!(stderr.is_empty(), "{args:?} wrote to stderr: {stderr}");
    String::from_utf8(out.stdout).unwrap()
}

fn json(args: &[&str]) -> Json {
    let mut all = args.to_vec();
    all.push("--json");
    serde_json::from_str(&ok(&all)).unwrap()
}

/// Assert the bad-input contract (exit 2, one stderr line, empty stdout).
fn rejected(args: &[&str], mentions: &[&str]) {
    let out = run(args);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr:?}");
    for m in mentions {
        assert!(stderr.contains(m), "{args:?}: {stderr:?} lacks {m:?}");
    }
}

fn l_px(point: &Json, n: usize) -> f64 {
    point["harmonics"][n]["spl_db"]["x"].as_f64().unwrap()
}

#[test]
fn torque_sweep_rises_6_db_per_doubling_and_equals_analyze() {
    let args = ["--over", "operating.torque_nm=22.6:90.4:22.6", "--json"];
    let text = ok(&args);
    let torques = [22.6, 45.2, 67.8, 90.4];
    // The whole document, built from `analyze` at each torque: the same bytes
    // means the same f64 values bit for bit (shortest round-trip printing).
    let points: Vec<Json> = torques
        .iter()
        .map(|t| {
            let report = analyze(
                &params_with(&format!("operating.torque_nm={t}")),
                Method::Shooting,
            )
            .unwrap();
            json!({
                "values": { "operating.torque_nm": t },
                "mesh_frequency_hz": report.mesh_frequency_hz,
                "floquet_multiplier": report.floquet_multiplier,
                "harmonics": report.harmonics,
            })
        })
        .collect();
    let expected = json!({
        "over": [{ "name": "operating.torque_nm", "values": torques }],
        "points": points,
    });
    assert_eq!(
        text,
        serde_json::to_string_pretty(&expected).unwrap() + "\n"
    );

    let doc: Json = serde_json::from_str(&text).unwrap();
    let points = doc["points"].as_array().unwrap();
    let harmonics = points[0]["harmonics"].as_array().unwrap().len();
    assert_eq!(harmonics, 5);
    for n in 0..harmonics {
        for (lo, hi) in [(0, 1), (1, 3)] {
            let rise = l_px(&points[hi], n) - l_px(&points[lo], n);
            assert!((rise - 6.02).abs() < 0.01, "harmonic {}: {rise} dB", n + 1);
        }
    }
}

/// The `nasa-glenn` preset with one `--set` applied.
fn params_with(assignment: &str) -> ParamSet {
    let mut params = ParamSet::nasa_glenn();
    params.apply_set(assignment).unwrap();
    params
}

#[test]
fn two_d_grid_is_in_grid_order_and_independent_of_jobs() {
    let args = |jobs: &'static str| {
        [
            "--over",
            "operating.speed_rpm=2000:4000:1000",
            "--over",
            "operating.torque_nm=22.6:45.2:22.6",
            "--json",
            "--jobs",
            jobs,
        ]
    };
    let one = ok(&args("1"));
    let two = ok(&args("2"));
    assert_eq!(one, two, "--jobs 1 and --jobs 2 differ");
    let doc: Json = serde_json::from_str(&one).unwrap();
    let order: Vec<(f64, f64)> = doc["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let v = &p["values"];
            (
                v["operating.speed_rpm"].as_f64().unwrap(),
                v["operating.torque_nm"].as_f64().unwrap(),
            )
        })
        .collect();
    let expected: Vec<(f64, f64)> = [2000.0, 3000.0, 4000.0]
        .iter()
        .flat_map(|&s| [(s, 22.6), (s, 45.2)])
        .collect();
    assert_eq!(order, expected);
    let zp = 28.0;
    for (p, (rpm, _)) in doc["points"].as_array().unwrap().iter().zip(&expected) {
        let f = p["mesh_frequency_hz"].as_f64().unwrap();
        assert!((f - zp * rpm / 60.0).abs() < 1e-9, "{f}");
    }
}

#[test]
fn csv_has_the_documented_header_and_a_row_per_point_and_harmonic() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sweep.csv");
    let csv_s = csv.to_str().unwrap();
    let table = ok(&[
        "--over",
        "operating.speed_rpm=4000:4875:875",
        "--config",
        RIG,
        "--csv",
        csv_s,
    ]);
    assert!(table.contains(&format!("wrote {csv_s}")), "{table}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "operating.speed_rpm,n,frequency_hz,dh_um,ste_um,dte_um,a_px,a_py,a_gx,a_gy,\
         f_px,f_py,f_gx,f_gy,l_px,l_py,l_min,l_max,error"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.splitn(19, ',').collect()).collect();
    // The 4000 rpm point fails (one row), 4875 rpm gives five harmonic rows.
    assert_eq!(rows.len(), 6);
    assert_eq!(rows[0][0], "4000");
    assert!(rows[0][1..18].iter().all(|c| c.is_empty()), "{:?}", rows[0]);
    assert!(rows[0][18].contains("covers"), "{}", rows[0][18]);
    let mut params = params_with("operating.speed_rpm=4875");
    params
        .apply_file(Path::new(env!("CARGO_MANIFEST_DIR")).join(RIG).as_path())
        .unwrap();
    let report = analyze(&params, Method::Shooting).unwrap();
    for (row, h) in rows[1..].iter().zip(&report.harmonics) {
        assert_eq!(row.len(), 19);
        assert_eq!(row[0], "4875");
        assert_eq!(row[1], h.n.unwrap().to_string());
        assert_eq!(row[18], "");
        let (a, f, l) = (&h.accel_mps2, &h.bearing_force_n, h.spl_db.unwrap());
        let expected = [
            h.frequency_hz,
            h.dh_um,
            h.ste_um,
            h.dte_um,
            a.px,
            a.py,
            a.gx,
            a.gy,
            f.px,
            f.py,
            f.gx,
            f.gy,
            l.x,
            l.y,
            l.min,
            l.max,
        ];
        let cells: Vec<f64> = row[2..18].iter().map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells, expected, "harmonic {:?}", h.n);
    }
}

#[test]
fn bad_over_specs_exit_2_with_one_line() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--over", "operating.sped_rpm=1:2:1"],
            &["--over", "did you mean `operating.speed_rpm`"],
        ),
        (
            &["--over", "operating.speed_rpm=1000:5000"],
            &["--over", "START:STOP:STEP"],
        ),
        (&["--over", "operating.speed_rpm"], &["--over", "="]),
        (
            &["--over", "operating.speed_rpm=1000:5000:0"],
            &["--over", "STEP 0 is not > 0"],
        ),
        (
            &["--over", "operating.speed_rpm=1000:5000:-5"],
            &["--over", "STEP"],
        ),
        (
            &["--over", "operating.speed_rpm=5000:1000:100"],
            &["--over", "below START"],
        ),
        (
            &["--over", "operating.speed_rpm=a:2:1"],
            &["--over", "not a finite number"],
        ),
        (
            &["--over", "analysis.model=1:2:1"],
            &["--over", "not numeric", "6dof-ltv"],
        ),
        (
            &["--over", "acoustics.transfer_function_file=1:2:1"],
            &["not numeric"],
        ),
        (
            &["--over", "analysis.harmonics=1:4.5:1"],
            &["analysis.harmonics", "not an integer", "[1, 200]"],
        ),
        (
            &["--over", "operating.speed_rpm=-100:100:50"],
            &["outside", "[0, 100000]"],
        ),
        (
            &["--over", "operating.speed_rpm=0:100000:0.5"],
            &["more than 100000"],
        ),
        (
            &[
                "--over",
                "gear.pinion.teeth=20:30:1",
                "--over",
                "operating.speed_rpm=0:100000:10",
            ],
            &["at most 100000 points", "110011"],
        ),
        (
            &[
                "--over",
                "operating.speed_rpm=1:2:1",
                "--over",
                "operating.speed_rpm=1:3:1",
            ],
            &["swept twice"],
        ),
        (
            &[
                "--over",
                "operating.speed_rpm=1:2:1",
                "--over",
                "operating.torque_nm=1:2:1",
                "--over",
                "friction.mu0=0:0.1:0.1",
            ],
            &["one or two"],
        ),
        (
            &[
                "--over",
                "operating.speed_rpm=1000:2000:1000",
                "--jobs",
                "0",
            ],
            &["--jobs"],
        ),
    ];
    for (args, mentions) in cases {
        rejected(args, mentions);
    }
}

#[test]
fn failing_points_keep_their_error_and_the_others_go_on() {
    // The rig's Γ file covers the harmonics at 4875 rpm only.
    let doc = json(&[
        "--over",
        "operating.speed_rpm=4000:5000:875",
        "--config",
        RIG,
    ]);
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    let e = points[0]["error"].as_str().unwrap();
    assert!(
        e.contains("transfer_function_file") && e.contains("covers"),
        "{e}"
    );
    assert!(points[0].get("harmonics").is_none());
    assert!(points[1].get("error").is_none());
    assert_eq!(points[1]["harmonics"].as_array().unwrap().len(), 5);

    // An undamped point has no periodic steady state.
    let doc = json(&[
        "--set",
        "bearings.damping_ratio=0",
        "--over",
        "mesh.damping_ratio=0:0.05:0.05",
    ]);
    let points = doc["points"].as_array().unwrap();
    assert!(points[0]["error"].as_str().unwrap().contains("unstable"));
    assert!(l_px(&points[1], 0).is_finite());

    // The table shows the error in place of the levels.
    let table = ok(&[
        "--over",
        "operating.speed_rpm=4000:4875:875",
        "--config",
        RIG,
    ]);
    let rows: Vec<&str> = table.lines().collect();
    assert!(rows[2].trim_start().starts_with("4000  error: "), "{table}");
    assert_eq!(rows[3].split_whitespace().count(), 11, "{table}");

    // When every point fails: the results still print, then one error line, exit 2.
    let out = run(&[
        "--set",
        "bearings.damping_ratio=0",
        "--over",
        "mesh.damping_ratio=0:0.01:0.01",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("all 2 grid points failed"), "{stderr}");
    let doc: Json = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["points"].as_array().unwrap().len(), 2);
}

fn check_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert!(
        bytes.len() > 10_000,
        "{}: {} bytes",
        path.display(),
        bytes.len()
    );
}

fn check_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        text.contains("<svg") && text.len() > 5_000,
        "{}",
        path.display()
    );
}

fn check_plots(dir: &Path, stems: &[&str], stdout: &str) {
    for stem in stems {
        for ext in ["svg", "png"] {
            let path = dir.join(format!("{stem}.{ext}"));
            assert!(
                stdout.contains(&format!("wrote {}", path.display())),
                "{stdout}"
            );
        }
        check_svg(&dir.join(format!("{stem}.svg")));
        check_png(&dir.join(format!("{stem}.png")));
        // Units as `[unit]`, human names, nothing on the border.
        svg::check_frame(&dir.join(format!("{stem}.svg")));
    }
}

#[test]
fn plots_are_written_as_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().join("torque");
    let out = ok(&[
        "--over",
        "operating.torque_nm=22.6:90.4:22.6",
        "--plots",
        d.to_str().unwrap(),
    ]);
    check_plots(&d, &["l_px", "l_py"], &out);
    assert!(
        !d.join("campbell.svg").exists(),
        "Campbell only for speed sweeps"
    );

    let d = dir.path().join("speed");
    let out = ok(&[
        "--over",
        "operating.speed_rpm=1000:5000:250",
        "--plots",
        d.to_str().unwrap(),
    ]);
    check_plots(
        &d,
        &[
            "l_px",
            "l_py",
            "waterfall_l_px",
            "waterfall_l_py",
            "campbell",
        ],
        &out,
    );

    let d = dir.path().join("grid");
    let out = run(&[
        "--over",
        "operating.speed_rpm=2000:5000:1000",
        "--over",
        "operating.torque_nm=22.6:45.2:22.6",
        "--plots",
        d.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    // With --json the paths go to stderr, stdout stays JSON.
    let stderr = String::from_utf8(out.stderr).unwrap();
    serde_json::from_slice::<Json>(&out.stdout).unwrap();
    let stems: Vec<String> = (1..=5)
        .flat_map(|n| [format!("l_px_n{n}"), format!("l_py_n{n}")])
        .chain(["waterfall_l_px", "waterfall_l_py", "campbell"].map(String::from))
        .collect();
    let stems: Vec<&str> = stems.iter().map(String::as_str).collect();
    check_plots(&d, &stems, &stderr);
}

#[test]
fn out_json_matches_json_and_the_grid_includes_stop() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.json");
    let printed = ok(&["--over", "operating.speed_rpm=1000:5000:1000", "--json"]);
    ok(&[
        "--over",
        "operating.speed_rpm=1000:5000:1000",
        "--out-json",
        file.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), printed);

    let grid = Grid::parse(&["operating.speed_rpm=1000:5000:1000".into()]).unwrap();
    assert_eq!(
        grid.axes[0].values,
        [1000.0, 2000.0, 3000.0, 4000.0, 5000.0]
    );
    let grid = Grid::parse(&["friction.mu0=0:0.3:0.1".into()]).unwrap();
    assert_eq!(grid.axes[0].values, [0.0, 0.1, 0.2, 0.3]);
    let grid = Grid::parse(&[
        "gear.pinion.teeth=20:25:2".into(),
        "friction.mu0=0:1:0.5".into(),
    ])
    .unwrap();
    assert!(grid.axes[0].integer);
    assert_eq!(grid.axes[0].values, [20.0, 22.0, 24.0]);
    assert_eq!(grid.len(), 9);
    assert_eq!(grid.indices(5), [1, 2]);
    let p = grid.params(&ParamSet::nasa_glenn(), 5).unwrap();
    assert_eq!(
        (p.int("gear.pinion.teeth"), p.f64("friction.mu0")),
        (22, 1.0)
    );
}

/// A zero-torque point (zero pressure): `-inf` in the table, empty level
/// cells in the CSV, `null` in the JSON (docs/sweep.md), and plots whose
/// SVG has no NaN or infinite coordinate.
#[test]
fn zero_torque_points_read_as_documented_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("zero.csv");
    let plots = dir.path().join("plots");
    let over = ["--over", "operating.torque_nm=0:10:10"];
    let table = ok(&[&over[..], &["--csv", csv.to_str().unwrap()]].concat());
    let row = table
        .lines()
        .find(|l| l.trim_start().starts_with("0 "))
        .unwrap();
    assert_eq!(
        row.split_whitespace().filter(|c| *c == "-inf").count(),
        10,
        "{row}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let zero: Vec<Vec<&str>> = text
        .lines()
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| r[0] == "0")
        .collect();
    assert_eq!(zero.len(), 5, "{text}");
    for r in &zero {
        assert!(r[14..18].iter().all(|c| c.is_empty()), "{r:?}");
    }
    let doc = json(&over);
    for h in doc["points"][0]["harmonics"].as_array().unwrap() {
        assert!(
            h["spl_db"]["x"].is_null() && h["spl_db"]["y"].is_null(),
            "{h}"
        );
    }
    assert!(l_px(&doc["points"][1], 0).is_finite());
    ok(&[&over[..], &["--plots", plots.to_str().unwrap()]].concat());
    for stem in ["l_px", "l_py"] {
        let svg = std::fs::read_to_string(plots.join(format!("{stem}.svg"))).unwrap();
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{stem}");
        check_svg(&plots.join(format!("{stem}.svg")));
    }
}

#[path = "common/svg.rs"]
mod svg;
