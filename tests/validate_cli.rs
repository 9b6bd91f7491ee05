//! `gearnoise validate` (issue 19 item 3): the model against the thesis's
//! published numbers; docs/validation.md is its Markdown output.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gearnoise");

fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(out.stderr.is_empty(), "{out:?}");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
    )
}

#[test]
fn every_row_is_inside_its_tolerance_and_the_doc_matches() {
    let (code, md) = run(&["validate", "--markdown"]);
    assert_eq!(code, 0, "{md}");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/validation.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    assert_eq!(doc, md, "regenerate with `gearnoise validate --markdown`");
    let (code, text) = run(&["validate"]);
    assert_eq!(code, 0);
    assert!(text.contains("within their tolerance: pass"), "{text}");
}

#[test]
fn json_rows_carry_source_values_difference_and_tolerance() {
    let (code, out) = run(&["validate", "--json"]);
    assert_eq!(code, 0);
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(doc["pass"], true);
    let checks = doc["checks"].as_array().unwrap();
    let sources: Vec<&str> = checks
        .iter()
        .map(|c| c["source"].as_str().unwrap())
        .collect();
    for wanted in [
        "Section 2.3",
        "Section 4.6",
        "Table 4",
        "Table A.8",
        "Table A.9",
        "Table A.10",
        "Table A.11",
        "Table A.2",
        "Section 5.2",
        "Table A.5",
    ] {
        assert!(
            sources.iter().any(|s| s.contains(wanted)),
            "{wanted}: {sources:?}"
        );
    }
    let mut rows = 0;
    for c in checks {
        assert_eq!(c["scores"].as_array().unwrap().len(), 4, "{c}");
        assert!(c["closest"]["stiffness"].is_string());
        for r in c["rows"].as_array().unwrap() {
            rows += 1;
            let (d, t) = (
                r["difference"].as_f64().unwrap(),
                r["tolerance"].as_f64().unwrap(),
            );
            assert_eq!(r["pass"], d.abs() <= t + 1e-9, "{r}");
            assert!(r["thesis"].is_number() && r["model"].is_number());
        }
    }
    assert_eq!(doc["total_rows"], rows);
    // The measured gap of the issue: L_px at 4875 rpm, 22.6 N·m, assumed Γ.
    let a8 = checks
        .iter()
        .find(|c| {
            c["title"]
                .as_str()
                .unwrap()
                .contains("along the line of action, assumed")
        })
        .unwrap();
    let diffs: Vec<f64> = a8["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["difference"].as_f64().unwrap().round())
        .collect();
    assert_eq!(diffs, [4.0, 8.0, -9.0, -5.0, -1.0]);
    // Tables A.9–A.11: L_px and L_py at ω̄ = 1..5 each, at the table's speed.
    for (table, rpm) in [("A.9", "2604"), ("A.10", "2044"), ("A.11", "3857")] {
        let c = checks
            .iter()
            .find(|c| c["source"] == format!("Table {table}"))
            .unwrap();
        assert!(c["conditions"].as_str().unwrap().contains(rpm), "{c}");
        let q: Vec<&str> = c["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["quantity"].as_str().unwrap())
            .collect();
        assert_eq!(q.len(), 10, "{q:?}");
        assert!(
            q[0].starts_with("L_px") && q[5].starts_with("L_py"),
            "{q:?}"
        );
    }
}
