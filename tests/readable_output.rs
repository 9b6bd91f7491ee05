//! Output that cannot be misread (issue 19 item 2, minor items): integer
//! tooth counts, µm units, aligned rows, the SPL range named for what it is,
//! load steps without a report said so, and the help listing `--bag`.

mod common;

use common::cli::stdout_of as stdout;

/// Character column where `value` starts in the line starting with `label`.
fn value_column(table: &str, label: &str, value: &str) -> usize {
    let line = table.lines().find(|l| l.starts_with(label)).unwrap();
    let byte = line.find(value).unwrap();
    line[..byte].chars().count()
}

#[test]
fn geometry_prints_integer_teeth_micrometres_and_aligned_rows() {
    let json = stdout(&["geometry", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(
        v["teeth"]["pinion"].is_u64() && v["teeth"]["gear"].is_u64(),
        "{}",
        v["teeth"]
    );
    assert!(!json.contains("28.0"), "{json}");
    let table = stdout(&["geometry"]);
    assert!(!table.contains("[um]") && table.contains("[µm]"), "{table}");
    let module = value_column(&table, "module [mm]", "3.1750");
    assert_eq!(
        value_column(&table, "roll angles pinion", "10.75"),
        module,
        "{table}"
    );
    assert_eq!(
        value_column(&table, "roll angles gear", "10.75"),
        module,
        "{table}"
    );
    assert_eq!(
        value_column(&table, "teeth (pinion / gear)", "28 / 28"),
        module,
        "{table}"
    );
}

#[test]
fn analyze_names_its_units_and_the_spl_range_exactly() {
    let table = stdout(&["analyze"]);
    assert!(
        !table.contains("[um]") && table.contains("dte [µm]"),
        "{table}"
    );
    assert!(
        table.contains("mean squares") && table.contains("not the coherent"),
        "{table}"
    );
    // The range is the energy rule: 10 log10(|e_x ∓ e_y|), e = 10^(L/10).
    let v: serde_json::Value = serde_json::from_str(&stdout(&["analyze", "--json"])).unwrap();
    for h in v["harmonics"].as_array().unwrap() {
        let l = &h["spl_db"];
        let e = |k: &str| 10f64.powf(l[k].as_f64().unwrap() / 10.0);
        let (lo, hi) = (
            10.0 * (e("x") - e("y")).abs().log10(),
            10.0 * (e("x") + e("y")).log10(),
        );
        assert!((l["min"].as_f64().unwrap() - lo).abs() < 1e-9, "{l}");
        assert!((l["max"].as_f64().unwrap() - hi).abs() < 1e-9, "{l}");
    }
}

#[test]
fn a_short_demo_says_which_load_step_has_no_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bag");
    let text = stdout(&["demo", "--seconds", "1", "--out", out.to_str().unwrap()]);
    assert!(
        text.contains("load step 1: 22.6 N·m: no harmonic report"),
        "{text}"
    );
    assert!(
        text.contains("load step 2: 45.2 N·m, last report"),
        "{text}"
    );
}

#[test]
fn the_help_lists_params_bag() {
    let help = stdout(&["--help"]);
    let line = help
        .lines()
        .find(|l| l.trim_start().starts_with("params"))
        .unwrap();
    assert!(line.contains("--bag"), "{line}");
}
