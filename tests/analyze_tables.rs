//! Tables and JSON of `gearnoise analyze` that cannot be misread (issue 19
//! item 2): ΔL against a reference without excitation, and the Floquet
//! multiplier of both steady-state methods.

mod common;

use common::cli::stdout_of as stdout;

fn json(args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.push("--json");
    serde_json::from_str(&stdout(&a)).unwrap()
}

#[test]
fn a_reference_without_excitation_gives_no_level_difference() {
    // Smooth flanks: the LTI reference has no excitation at all.
    let v = json(&["analyze", "--relative-to", "lti"]);
    let deltas = v["relative_to"]["delta_db"].as_array().unwrap();
    assert_eq!(deltas.len(), 5);
    for d in deltas {
        for key in ["l_px_db", "l_py_db", "a_gx_db", "a_gy_db"] {
            assert!(d[key].is_null(), "{key}: {d}");
        }
    }
    assert_eq!(v["relative_to"]["no_excitation_floor_mps2"], 1e-6);
    let table = stdout(&["analyze", "--relative-to", "lti"]);
    let rows: Vec<&str> = table.lines().skip_while(|l| !l.starts_with("ΔL")).collect();
    assert!(rows[1].contains("no excitation"), "{table}");
    assert!(!table.contains("280."), "{table}");
    // With an undulation the LTI reference is excited: finite ΔL.
    let v = json(&[
        "analyze",
        "--relative-to",
        "lti",
        "--set",
        "undulation.pinion.kind=periodic",
    ]);
    for d in v["relative_to"]["delta_db"].as_array().unwrap() {
        let dl = d["l_px_db"].as_f64().unwrap();
        assert!(dl.abs() < 60.0, "{d}");
    }
}

#[test]
fn transient_and_shooting_report_the_same_floquet_multiplier() {
    let shooting = json(&["analyze"]);
    let transient = json(&["analyze", "--method", "transient"]);
    let (a, b) = (
        shooting["floquet_multiplier"].as_f64().unwrap(),
        transient["floquet_multiplier"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-9, "shooting {a} vs transient {b}");
    assert!(shooting.get("transient_contraction").is_none());
    let c = transient["transient_contraction"].as_f64().unwrap();
    assert!((0.0..1.0).contains(&c));
    let table = stdout(&["analyze", "--method", "transient"]);
    assert!(
        table.contains(&format!("max |Floquet multiplier| {a:.4}")),
        "{table}"
    );
    assert!(
        table.contains("transient per-period contraction"),
        "{table}"
    );
    // Contact loss is nonlinear: no monodromy matrix, so no multiplier.
    let v = json(&["analyze", "--set", "analysis.contact_loss=true"]);
    assert!(v["floquet_multiplier"].is_null(), "{v}");
    assert!(v["transient_contraction"].is_number());
}
