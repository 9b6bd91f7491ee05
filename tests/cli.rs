//! The real `gearnoise` binary: bad input exits 2 with one line on stderr and
//! nothing on stdout; `geometry` and `geometry --json` report the reference pair.

use std::path::Path;

use serde_json::Value as Json;

mod common;

use common::cli::{rejected, run};

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn yaml(body: &str) -> String {
    let mut out = String::from("/**:\n  ros__parameters:\n");
    for line in body.lines() {
        out.push_str(&format!("    {line}\n"));
    }
    out
}

#[test]
fn unknown_keys_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    rejected(
        &["geometry", "--set", "operating.sped_rpm=3000"],
        &[
            "operating.sped_rpm` = 3000",
            "did you mean `operating.speed_rpm`",
        ],
    );
    let f = write(
        dir.path(),
        "typo.yaml",
        &yaml("operating:\n  sped_rpm: 3000\n"),
    );
    rejected(
        &["geometry", "--config", &f],
        &[
            "operating.sped_rpm` = 3000",
            "did you mean `operating.speed_rpm`",
        ],
    );
    let f = write(
        dir.path(),
        "group.yaml",
        &yaml("opertaing:\n  speed_rpm: 3000\n"),
    );
    rejected(
        &["geometry", "--config", &f, "--json"],
        &["opertaing.speed_rpm"],
    );
    let f = write(dir.path(), "empty.yaml", &yaml("mesh:\n  stifness: {}\n"));
    rejected(&["geometry", "--config", &f], &["mesh.stifness"]);
}

#[test]
fn bad_values_name_parameter_value_and_range() {
    let cases: &[(&str, &[&str])] = &[
        (
            "operating.speed_rpm=fast",
            &["operating.speed_rpm", "\"fast\"", "a number in [0, 100000]"],
        ),
        (
            "gear.pinion.teeth=twenty",
            &[
                "gear.pinion.teeth",
                "\"twenty\"",
                "an integer in [10, 1000]",
            ],
        ),
        (
            "operating.torque_nm=.nan",
            &["operating.torque_nm", ".nan", "a number in [0, 100000]"],
        ),
        (
            "friction.mu0=1.5",
            &["friction.mu0", "1.5", "a number in [0, 1]"],
        ),
        (
            "gear.pinion.teeth=9",
            &["gear.pinion.teeth", "= 9", "an integer in [10, 1000]"],
        ),
        (
            "gear.gear.teeth=3",
            &["gear.gear.teeth", "= 3", "an integer in [10, 1000]"],
        ),
        (
            "bearings.gear.ky_mn_per_m=-6.9",
            &[
                "bearings.gear.ky_mn_per_m",
                "-6.9",
                "a number in (0, 1000000]",
            ],
        ),
        (
            "inertia.gear.mass_kg=-0.32",
            &["inertia.gear.mass_kg", "-0.32", "a number in (0, 100000]"],
        ),
        (
            "friction.model=coloumb",
            &["friction.model", "\"coloumb\"", "one of none | coulomb"],
        ),
        (
            "undulation.pinion.phases_rad=[0.1, x]",
            &[
                "undulation.pinion.phases_rad",
                "[0.1, \"x\"]",
                "a list of numbers",
            ],
        ),
    ];
    for (set, mentions) in cases {
        rejected(&["geometry", "--set", set], mentions);
        rejected(&["geometry", "--json", "--set", set], mentions);
    }
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "nan.yaml",
        &yaml("operating:\n  speed_rpm: .nan\n"),
    );
    rejected(
        &["geometry", "--config", &f],
        &["operating.speed_rpm", ".nan", "[0, 100000]"],
    );
    let f = write(
        dir.path(),
        "type.yaml",
        &yaml("gear:\n  pinion:\n    teeth: \"28\"\n"),
    );
    rejected(
        &["geometry", "--config", &f],
        &["gear.pinion.teeth", "\"28\"", "integer"],
    );
}

#[test]
fn impossible_gear_pairs_are_rejected() {
    // σ < 1: short pinion addendum.
    rejected(
        &["geometry", "--set", "gear.pinion.outside_diameter_mm=90.0"],
        &[
            "gear.pinion.outside_diameter_mm",
            "90.0000",
            "contact ratio ≥ 1",
            "σ = 0.9",
        ],
    );
    // Interference: the gear tip reaches past T1.
    rejected(
        &["geometry", "--set", "gear.gear.outside_diameter_mm=104"],
        &["gear.gear.outside_diameter_mm", "104.0000", "interference"],
    );
    // Centre distance below the sum of base radii.
    rejected(
        &["geometry", "--set", "gear.center_distance_mm=80"],
        &["gear.center_distance_mm", "80.0000", "83.5387"],
    );
    // Ramp width beyond (σ − 1)/2 for the simplified stiffness.
    rejected(
        &["geometry", "--set", "mesh.stiffness.ramp_width=0.4"],
        &["mesh.stiffness.ramp_width", "0.4", "(0, 0.2855)"],
    );
}

#[test]
fn missing_and_malformed_files_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.yaml").display().to_string();
    rejected(
        &["geometry", "--config", &missing],
        &["--config", "nope.yaml"],
    );
    let f = write(
        dir.path(),
        "broken.yaml",
        "/**:\n  ros__parameters:\n    a: [1,\n",
    );
    rejected(
        &["geometry", "--config", &f],
        &["--config", "broken.yaml", "YAML"],
    );
    let f = write(dir.path(), "flat.yaml", "operating:\n  speed_rpm: 3\n");
    rejected(
        &["geometry", "--config", &f],
        &["--config", "flat.yaml", "ros__parameters"],
    );

    let s = 1.5710251866877494;
    let table = write(
        dir.path(),
        "k.csv",
        &format!("roll_position,stiffness_n_per_m\n0,1e7\n0.5,4e7,3\n{s},1e7\n"),
    );
    let file_set = format!("mesh.stiffness.table_file={table}");
    let stiffness = ["--set", "mesh.stiffness.model=table", "--set", &file_set];
    let args: Vec<&str> = ["geometry"].into_iter().chain(stiffness).collect();
    rejected(
        &args,
        &[
            "mesh.stiffness.table_file",
            "k.csv",
            "line 3",
            "3 fields, expected 2",
        ],
    );
    let table = write(
        dir.path(),
        "neg.csv",
        &format!("roll_position,stiffness_n_per_m\n0,1e7\n0.5,-4e7\n{s},1e7\n"),
    );
    let file_set = format!("mesh.stiffness.table_file={table}");
    rejected(
        &[
            "geometry",
            "--set",
            "mesh.stiffness.model=table",
            "--set",
            &file_set,
        ],
        &[
            "mesh.stiffness.table_file",
            "neg.csv",
            "line 3",
            "-40000000",
            "≥ 0",
        ],
    );
    // A relative table path in a YAML file resolves against the file's folder.
    write(
        dir.path(),
        "good.csv",
        &format!("roll_position,stiffness_n_per_m\n0,1e7\n0.5,4e7\n{s},1e7\n"),
    );
    let f = write(
        dir.path(),
        "table.yaml",
        &yaml("mesh:\n  stiffness:\n    model: table\n    table_file: good.csv\n"),
    );
    let out = run(&["geometry", "--json", "--config", &f]);
    assert!(out.status.success(), "{out:?}");
    let report: Json = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["mesh_stiffness"]["model"], "table");
}

fn reference_json() -> Json {
    let out = run(&["geometry", "--json"]);
    assert!(out.status.success(), "{out:?}");
    assert!(out.stderr.is_empty());
    serde_json::from_slice(&out.stdout).expect("geometry --json prints JSON")
}

fn num(v: &Json, path: &[&str]) -> f64 {
    let mut cur = v;
    for p in path {
        cur = &cur[p];
    }
    cur.as_f64()
        .unwrap_or_else(|| panic!("{path:?} is not a number: {cur}"))
}

#[test]
fn geometry_json_has_the_reference_values() {
    let r = reference_json();
    let checks: &[(&[&str], f64, f64)] = &[
        (&["teeth", "pinion"], 28.0, 0.0),
        (&["teeth", "gear"], 28.0, 0.0),
        (&["module_mm"], 3.175, 1e-12),
        (&["pitch_diameter_mm", "pinion"], 88.9, 1e-9),
        (&["base_diameter_mm", "pinion"], 83.539, 5e-4),
        (&["base_diameter_mm", "gear"], 83.539, 5e-4),
        (&["outside_diameter_mm", "gear"], 94.95, 1e-12),
        (&["root_diameter_mm", "pinion"], 79.73, 1e-12),
        (&["operating_pressure_angle_deg"], 20.0, 1e-9),
        (&["contact_ratio"], 1.57, 5e-3),
        (&["approach_length_mm"], 7.36, 5e-3),
        (&["approach_fraction"], 0.5, 5e-3),
        (&["sap_diameter_mm"], 85.00, 5e-3),
        (&["lpstc_diameter_mm"], 87.60, 0.01),
        (&["hpstc_diameter_mm"], 90.36, 0.01),
        (&["speed_rpm"], 4875.0, 0.0),
        (&["mesh_frequency_hz"], 2275.0, 1e-9),
        (&["mesh_period_ms"], 0.44, 5e-3),
        (&["hunting_period_cycles"], 28.0, 0.0),
        (&["mesh_stiffness", "mean_mn_per_m"], 64.2, 1e-9),
        (&["mesh_stiffness", "min_mn_per_m"], 50.333, 1e-3),
        (&["mesh_stiffness", "max_mn_per_m"], 75.499, 1e-3),
        (&["mesh_stiffness", "effective_mn_per_m"], 64.2, 1e-3),
        (&["static_transmission_error", "torque_nm"], 22.6, 0.0),
        (&["roll_angles_deg", "pinion", "pitch"], 20.854, 1e-3),
    ];
    for (path, want, tol) in checks {
        let got = num(&r, path);
        assert!(
            (got - want).abs() <= *tol,
            "{path:?}: {got} vs {want} ± {tol}"
        );
    }
    let h = r["mesh_stiffness"]["normalised_harmonics"]
        .as_array()
        .unwrap();
    assert_eq!(h.len(), 5);
    assert!((h[0].as_f64().unwrap() - 0.246).abs() < 1e-3);
    assert_eq!(r["mesh_stiffness"]["model"], "simplified");
    let ste = &r["static_transmission_error"];
    assert_eq!(ste["harmonics_um"].as_array().unwrap().len(), 5);
    // Mean ε lies between W/k_H and W/k_L.
    let w = 22.6 / (83.539e-3 / 2.0);
    let mean = num(ste, &["mean_um"]);
    assert!(
        mean > w / 75.499e6 * 1e6 && mean < w / 50.333e6 * 1e6,
        "{mean}"
    );
    // Sums that must hold.
    let total = num(&r, &["approach_length_mm"]) + num(&r, &["recess_length_mm"]);
    let path = num(&r, &["contact_end_mm"]) - num(&r, &["contact_start_mm"]);
    assert!((total - path).abs() < 1e-9);
    assert!((path / num(&r, &["base_pitch_mm"]) - num(&r, &["contact_ratio"])).abs() < 1e-9);
}

#[test]
fn geometry_json_follows_the_parameters() {
    let out = run(&[
        "geometry",
        "--json",
        "--config",
        "launch-configs/nasa_glenn.yaml",
        "--set",
        "operating.speed_rpm=2044",
        "--set",
        "operating.torque_nm=45.2",
    ]);
    assert!(out.status.success(), "{out:?}");
    let r: Json = serde_json::from_slice(&out.stdout).unwrap();
    assert!((num(&r, &["mesh_frequency_hz"]) - 28.0 * 2044.0 / 60.0).abs() < 1e-9);
    assert_eq!(num(&r, &["static_transmission_error", "torque_nm"]), 45.2);
    // Twice the torque, twice the mean static deflection (linear, no relief).
    let base = num(&reference_json(), &["static_transmission_error", "mean_um"]);
    let mean = num(&r, &["static_transmission_error", "mean_um"]);
    assert!((mean / base - 2.0).abs() < 1e-9, "{mean} vs {base}");
}

#[test]
fn geometry_table_succeeds() {
    let out = run(&["geometry"]);
    assert!(out.status.success(), "{out:?}");
    assert!(out.stderr.is_empty());
    let text = String::from_utf8(out.stdout).unwrap();
    let sap = format!("{:<47} 85.00", "SAP diameter (pinion) [mm]");
    for line in [
        "base diameter [mm]",
        "83.539 / 83.539",
        "contact ratio",
        "1.5710",
        "7.363 (50 %)",
        sap.as_str(),
        "2275.0 (period 0.4396 ms)",
    ] {
        assert!(text.contains(line), "missing {line:?} in\n{text}");
    }
}

/// Every key of every object in the report, with its parent.
fn keys(v: &Json, parent: &str, out: &mut Vec<(String, String)>) {
    if let Json::Object(map) = v {
        for (k, child) in map {
            out.push((parent.to_string(), k.clone()));
            keys(child, k, out);
        }
    }
}

#[test]
fn geometry_json_keys_are_documented() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/geometry-json.md"),
    )
    .unwrap();
    let r = reference_json();
    let top: Vec<&String> = r.as_object().unwrap().keys().collect();
    assert!(top.len() >= 26, "{top:?}");
    for k in &top {
        assert!(
            doc.contains(&format!("| `{k}` |")),
            "top-level key `{k}` is not in docs/geometry-json.md"
        );
    }
    let mut all = Vec::new();
    keys(&r, "", &mut all);
    for (parent, k) in all {
        assert!(
            doc.contains(&format!("`{k}`")),
            "key `{k}` (in `{parent}`) is not in docs/geometry-json.md"
        );
    }
    // Each documented table row names a key the report has.
    let mut documented = Vec::new();
    for line in doc.lines().filter(|l| l.starts_with("| `")) {
        documented.push(line[3..].split('`').next().unwrap().to_string());
    }
    let mut present = Vec::new();
    keys(&r, "", &mut present);
    for d in documented {
        assert!(
            present.iter().any(|(_, k)| *k == d),
            "documented `{d}` is not in the JSON"
        );
    }
}

#[test]
fn a_closed_output_pipe_ends_the_command_quietly() {
    use std::process::{Command, Stdio};
    // As in `gearnoise params | head -1`, with the reader gone before the first
    // line: closed before the command starts (dropping it after the spawn
    // raced the command, whose whole output fits in the pipe's buffer).
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_gearnoise"))
        .arg("params")
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(141), "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
}

#[test]
fn compare_options_out_of_range_name_the_range() {
    let base = [
        "compare",
        "bags/compare_demo",
        "--measured",
        "/rig/accel_pinion:data",
        "--unit",
        "g",
        "--sample-rate",
        "25600",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().copied().chain(extra.iter().copied()).collect()
    };
    let cases: &[(&[&str], &[&str])] = &[
        (&["--max-delay", "-1"], &["--max-delay -1", "[0, 10] s"]),
        (&["--max-delay=nan"], &["--max-delay NaN", "[0, 10] s"]),
        (&["--harmonics", "0"], &["--harmonics 0", "[1, 200]"]),
        (&["--harmonics", "-3"], &["--harmonics -3", "[1, 200]"]),
        (&["--revolutions", "0"], &["--revolutions 0", "[1, 1000]"]),
        (
            &["--revolutions", "1001"],
            &["--revolutions 1001", "[1, 1000]"],
        ),
        (&["--speed-bin", "-5"], &["--speed-bin -5", "[1, 1e5] rpm"]),
    ];
    for (extra, mentions) in cases {
        rejected(&with(extra), mentions);
    }
    // The bounds themselves are accepted: no alignment, one harmonic, one revolution.
    let out = common::cli::succeeded(&with(&[
        "--max-delay",
        "0",
        "--harmonics",
        "1",
        "--revolutions",
        "1",
        "--json",
    ]));
    let v: Json = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["harmonic_count"], 1);
    assert_eq!(v["alignment"]["delay_s"], 0.0);
}

#[test]
fn bench_options_out_of_range_name_the_range() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--seconds=0"],
            &["`--seconds` = 0", "[0.02, 3600]", "two blocks"],
        ),
        (&["--seconds", "-1"], &["`--seconds` = -1", "[0.02, 3600]"]),
        (&["--seconds", "nan"], &["`--seconds` = NaN"]),
        (
            &["--seconds", "0.01"],
            &["`--seconds` = 0.01", "[0.02, 3600]"],
        ),
        (
            &["--seconds", "0.003", "--block", "100"],
            &[
                "`--seconds` = 0.003",
                "[0.003907, 3600]",
                "blocks of 100 samples",
            ],
        ),
        (
            &["--session", "--seconds", "0"],
            &["[0.02, 3600]", "two 10 ms inputs"],
        ),
        (&["--repeats", "0"], &["`--repeats` = 0", "[1, 1000000]"]),
        (&["--repeats", "-2"], &["`--repeats` = -2", "[1, 1000000]"]),
        (&["--block", "0"], &["`--block` = 0", "[1, 1048576]"]),
        (&["--sample-rate-hz", "0"], &["`--sample-rate-hz` = 0"]),
        (
            &["--compare-seconds", "-1"],
            &["`--compare-seconds` = -1", "(0, 3600]"],
        ),
    ];
    for (extra, mentions) in cases {
        let args: Vec<&str> = ["bench"].into_iter().chain(extra.iter().copied()).collect();
        rejected(&args, mentions);
    }
    // The run's length is the --seconds asked for; the first block is timed apart.
    let out = common::cli::succeeded(&["bench", "--seconds", "0.1", "--repeats", "1"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains(": 0.100 simulated s; after the first block: 0.090 s in "),
        "{text}"
    );
    assert!(text.contains("(1 runs)"), "{text}");
    assert!(!text.contains("NaN"), "{text}");
}

#[test]
fn demo_seconds_negative_after_a_space_names_the_range() {
    rejected(
        &["demo", "--seconds", "-5"],
        &["`--seconds` = -5", "(0, 3600]"],
    );
}

/// `--wait` is checked before anything runs (with --dds it would be the
/// time to wait for a subscriber): NaN and negative waits are refused.
#[test]
fn demo_wait_out_of_range_names_the_range() {
    for wait in ["nan", "-1", "601"] {
        rejected(
            &["demo", "--wait", wait, "--seconds", "0.1"],
            &["`--wait`", "[0, 600]"],
        );
    }
}
