//! `gearnoise analyze` and `gearnoise modes` through the real binary.

use std::process::Command;

fn gearnoise(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearnoise"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn analyze_json_has_the_documented_keys() {
    let out = gearnoise(&[
        "analyze",
        "--json",
        "--set",
        "undulation.pinion.kind=random_phase",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/analyze-json.md"))
        .unwrap();
    for key in [
        "model",
        "mesh_frequency_hz",
        "inputs",
        "harmonics",
        "orders",
        "period_cycles",
        "floquet_multiplier",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
        assert!(doc.contains(&format!("`{key}`")), "{key} undocumented");
    }
    assert_eq!(v["model"], "6dof-ltv");
    assert_eq!(v["harmonics"].as_array().unwrap().len(), 5);
    assert_eq!(v["orders"].as_array().unwrap().len(), 140);
    let h = &v["harmonics"][1];
    for key in [
        "n",
        "frequency_hz",
        "dh_um",
        "ste_um",
        "dte_um",
        "accel_mps2",
        "bearing_force_n",
        "spl_db",
    ] {
        assert!(h.get(key).is_some(), "row misses {key}");
    }
    for key in ["px", "py", "gx", "gy"] {
        assert!(h["accel_mps2"][key].as_f64().unwrap() > 0.0);
        assert!(h["bearing_force_n"][key].as_f64().unwrap() > 0.0);
    }
    for key in ["x", "y", "min", "max"] {
        assert!(h["spl_db"][key].as_f64().is_some());
    }
    assert_eq!(v["inputs"]["operating.speed_rpm"], 4875.0);
    assert!((h["frequency_hz"].as_f64().unwrap() - 4550.0).abs() < 1e-9);
}

/// `analyze --json` of `sets`, which must exit 0.
fn analyze_json(sets: &[&str]) -> serde_json::Value {
    let mut args = vec!["analyze", "--json"];
    for s in sets {
        args.extend(["--set", s]);
    }
    let out = gearnoise(&args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn levels(rows: &serde_json::Value) -> Vec<(f64, f64)> {
    rows.as_array()
        .unwrap()
        .iter()
        .map(|h| {
            let l = &h["spl_db"];
            (l["x"].as_f64().unwrap(), l["y"].as_f64().unwrap())
        })
        .collect()
}

#[test]
fn relative_to_prints_level_differences() {
    let wavy = "undulation.pinion.kind=sinusoidal";
    for (reference, reference_sets) in [
        (
            "smooth",
            vec![
                wavy,
                "undulation.pinion.kind=smooth",
                "undulation.gear.kind=smooth",
            ],
        ),
        ("lti", vec![wavy, "analysis.model=6dof-lti"]),
    ] {
        let out = gearnoise(&["analyze", "--set", wavy, "--relative-to", reference]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let table = text
            .split("ΔL against the reference [dB]:")
            .nth(1)
            .unwrap_or_else(|| panic!("no ΔL table: {text}"));
        // The reference rows in the JSON are the reference configuration's own analysis.
        let json = gearnoise(&[
            "analyze",
            "--json",
            "--set",
            wavy,
            "--relative-to",
            reference,
        ]);
        assert!(
            json.status.success(),
            "{}",
            String::from_utf8_lossy(&json.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
        assert_eq!(v["relative_to"]["reference"], reference);
        let own = levels(&v["harmonics"]);
        let of_reference = levels(&v["relative_to"]["harmonics"]);
        assert_eq!(
            of_reference,
            levels(&analyze_json(&reference_sets)["harmonics"])
        );
        // Each printed ΔL is the difference of the two analyses' levels, and a
        // "no excitation" cell is exactly a null ΔL in the JSON.
        let rows: Vec<Vec<Option<f64>>> = table
            .lines()
            .skip(1)
            .take_while(|l| !l.trim().is_empty() && !l.starts_with('('))
            .map(|l| {
                l.replace("no excitation", "-")
                    .replace(['(', ')', ','], " ")
                    .split_whitespace()
                    .map(|x| (x != "-").then(|| x.parse().unwrap()))
                    .collect()
            })
            .collect();
        let deltas = v["relative_to"]["delta_db"].as_array().unwrap();
        assert_eq!(rows.len(), own.len(), "{table}");
        assert_eq!(deltas.len(), own.len());
        let mut nonzero = false;
        for ((row, d), ((x, y), (xr, yr))) in
            rows.iter().zip(deltas).zip(own.iter().zip(&of_reference))
        {
            for (cell, key, diff) in [(row[1], "l_px_db", x - xr), (row[2], "l_py_db", y - yr)] {
                assert_eq!(cell.is_none(), d[key].is_null(), "{row:?} vs {d}");
                if let Some(printed) = cell {
                    assert!(
                        (printed - diff).abs() <= 0.005 + 1e-9,
                        "{row:?}: {key} {diff}"
                    );
                    assert!((d[key].as_f64().unwrap() - diff).abs() <= 1e-9, "{d}");
                    nonzero |= diff.abs() > 0.01;
                }
            }
            // No difference of a real response to round-off: |ΔL| stays physical.
            for key in ["l_px_db", "l_py_db", "a_gx_db", "a_gy_db"] {
                if let Some(dl) = d[key].as_f64() {
                    assert!(dl.abs() < 100.0, "{key} {dl} against {reference}: {d}");
                }
            }
        }
        assert!(
            nonzero,
            "the undulation changes no level against {reference}: {table}"
        );
    }
}

#[test]
fn bad_analysis_input_exits_2_with_one_line() {
    for args in [
        vec!["analyze", "--set", "operating.speed_rpm=0"],
        vec!["analyze", "--set", "analysis.model=7dof"],
        vec![
            "analyze",
            "--config",
            "launch-configs/nasa_rig_transfer.yaml",
            "--set",
            "operating.speed_rpm=3000",
        ],
        vec![
            "analyze",
            "--set",
            "mesh.damping_ratio=0",
            "--set",
            "bearings.damping_ratio=0",
            "--set",
            "mesh.stiffness.double_to_single_ratio=4",
            "--set",
            "operating.speed_rpm=21800",
        ],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_gearnoise"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    }
}

/// (name or cell, char index of its last character) of a table line: header names are
/// separated by two or more spaces (a name may contain one), cells by any space.
fn columns(line: &str, sep: usize) -> Vec<(String, usize)> {
    let chars: Vec<char> = line.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        if chars[i] == ' ' {
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len() && !chars[i..].starts_with(&vec![' '; sep]) {
            i += 1;
        }
        let text: String = chars[start..i].iter().collect();
        let text = text.trim_end().to_string();
        out.push((text.clone(), start + text.chars().count() - 1));
    }
    out
}

#[test]
fn analyze_table_header_names_every_column_aligned() {
    for config in [None, Some("launch-configs/nasa_rig_transfer.yaml")] {
        let mut args = vec!["analyze"];
        if let Some(c) = config {
            args.extend(["--config", c]);
        }
        let out = Command::new(env!("CARGO_BIN_EXE_gearnoise"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{args:?}");
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let header = columns(lines[1], 2);
        let names: Vec<&str> = header.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names[10..],
            ["F_py [N]", "L_px [dB]", "L_py [dB]", "L_x±y [dB]"],
            "{args:?}: {}",
            lines[1]
        );
        let rows: Vec<&str> = lines[2..]
            .iter()
            .take_while(|l| !l.starts_with('('))
            .copied()
            .collect();
        assert_eq!(rows.len(), 5, "{text}");
        for row in rows {
            let cells = columns(row, 1);
            assert_eq!(cells.len(), header.len(), "{args:?}: {row}\n{}", lines[1]);
            for ((name, name_end), (cell, cell_end)) in header.iter().zip(&cells) {
                assert_eq!(name_end, cell_end, "{args:?}: {name} / {cell} misaligned");
            }
            // The range column is min-max of the total level around L_px, L_py.
            let (lo, hi) = cells[13].0.split_once('-').unwrap();
            let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
            let lx: f64 = cells[11].0.parse().unwrap();
            assert!(lo <= hi && hi >= lx, "{row}");
        }
        assert!(
            text.contains("L_x±y: the thesis's range of the total level"),
            "{text}"
        );
    }
}

/// Zero torque gives zero pressure: every level is −inf dB in the table, the
/// range cell reads as two ends (not `-inf--inf`), and the JSON levels are
/// null as docs/analyze-json.md says.
#[test]
fn zero_torque_levels_are_minus_infinity_and_json_null() {
    let out = gearnoise(&["analyze", "--set", "operating.torque_nm=0"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<u32>().is_ok())
        })
        .collect();
    assert_eq!(rows.len(), 5, "{text}");
    for row in rows {
        assert!(!row.contains("--"), "{row}");
        let cells: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(
            cells[cells.len() - 5..],
            ["-inf", "-inf", "-inf", "to", "-inf"],
            "{row}"
        );
    }
    let json = analyze_json(&["operating.torque_nm=0"]);
    for h in json["harmonics"].as_array().unwrap() {
        for k in ["x", "y", "min", "max"] {
            assert!(h["spl_db"][k].is_null(), "{k}: {h}");
        }
    }
}
