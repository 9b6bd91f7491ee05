//! `gearnoise validate` (issue 19 item 3): the model against the thesis's
//! published numbers; docs/validation.md is its Markdown output.

use std::path::Path;
use std::process::Command;

#[path = "common/svg.rs"]
mod svg;

const BIN: &str = env!("CARGO_BIN_EXE_gearnoise");

fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(out.stderr.is_empty(), "{out:?}");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
    )
}

const REGENERATE: &str =
    "regenerate with `gearnoise validate --markdown --plots docs/validation > docs/validation.md`";

#[test]
fn every_row_is_inside_its_tolerance_and_the_doc_matches() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("validation");
    let (code, md) = run(&["validate", "--markdown", "--plots", plots.to_str().unwrap()]);
    assert_eq!(code, 0, "{md}");
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    let doc = std::fs::read_to_string(docs.join("validation.md")).unwrap();
    assert_eq!(doc, md, "{REGENERATE}");
    // Every chart linked is drawn, and the committed one is the same drawing.
    let links = chart_links(&md);
    assert!(links.len() >= 14, "{links:?}");
    let mut drawn: Vec<String> = std::fs::read_dir(&plots)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    drawn.sort();
    let mut linked = links.clone();
    linked.sort();
    assert_eq!(drawn, linked, "charts drawn vs linked");
    for name in &links {
        let committed = std::fs::read(docs.join("validation").join(name))
            .unwrap_or_else(|e| panic!("docs/validation/{name}: {e}; {REGENERATE}"));
        let fresh = std::fs::read(plots.join(name)).unwrap();
        assert!(
            committed == fresh,
            "docs/validation/{name} is stale; {REGENERATE}"
        );
    }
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

/// The SVG file names `![..](validation/NAME)` of the Markdown, in order.
fn chart_links(md: &str) -> Vec<String> {
    md.lines()
        .filter(|l| l.starts_with("!["))
        .filter_map(|l| l.split("](validation/").nth(1)?.strip_suffix(')'))
        .map(str::to_string)
        .collect()
}

/// The unit in a quantity's trailing brackets ("ξ, ω̄ = 1 [µm]" → "µm").
fn unit_of(quantity: &str) -> Option<&str> {
    quantity.rsplit_once('[')?.1.strip_suffix(']')
}

/// A linear map from pixels to values through the two outermost tick labels;
/// with a single tick (a one-row table's x axis), its value within 2 px of it
/// and NaN elsewhere.
fn axis_map(ticks: &[(f64, f64)]) -> impl Fn(f64) -> f64 {
    assert!(!ticks.is_empty(), "no tick labels");
    let lo = ticks
        .iter()
        .copied()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    let hi = ticks
        .iter()
        .copied()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    move |px| {
        if hi.0 > lo.0 {
            lo.1 + (px - lo.0) * (hi.1 - lo.1) / (hi.0 - lo.0)
        } else if (px - lo.0).abs() <= 2.0 {
            lo.1
        } else {
            f64::NAN
        }
    }
}

/// Each check's charts, read back: the title is the check's; the thesis's
/// circles sit at each row's number and thesis value, the model's line at
/// each row's model value, both within 1 % of the y axis; a legend names
/// both and the tolerance band; a check with rows in several units gets one
/// chart per unit; every chart is clear of the border.
#[test]
fn each_chart_puts_thesis_and_model_where_the_table_says() {
    use svg::{Faults, Svg};
    let mut f = Faults::default();
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("validation");
    let (code, md) = run(&["validate", "--markdown", "--plots", plots.to_str().unwrap()]);
    assert_eq!(code, 0, "{md}");
    let (_, json) = run(&["validate", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    let links = chart_links(&md);
    let mut next = links.iter();
    let (thesis_rgb, model_rgb) = (palette(1), palette(0));
    for (i, check) in doc["checks"].as_array().unwrap().iter().enumerate() {
        let title = check["title"].as_str().unwrap();
        let rows = check["rows"].as_array().unwrap();
        let mut units: Vec<Option<&str>> = Vec::new();
        for r in rows {
            let u = unit_of(r["quantity"].as_str().unwrap());
            if !units.contains(&u) {
                units.push(u);
            }
        }
        for unit in units {
            let name = next
                .next()
                .unwrap_or_else(|| panic!("no chart for {title}"));
            assert!(
                name.starts_with(&format!("{:02}-", i + 1)),
                "{name} for {title}"
            );
            let path = plots.join(name);
            f.frame(&path);
            let svg = Svg::read(&path);
            f.check(svg.text(title).is_some(), || {
                format!("{name}: no title {title:?}")
            });
            for entry in ["thesis", "model (defaults)", "accepted by the tolerance"] {
                f.check(svg.text(entry).is_some(), || {
                    format!("{name}: no legend {entry:?}")
                });
            }
            let (x0, y0, x1, y1) = svg.plot_area();
            let numbers = svg.numbers();
            let y_ticks: Vec<(f64, f64)> = numbers
                .iter()
                .filter(|(t, _)| t.x1 <= x0 + 2.0 && !t.rotated)
                .map(|(t, v)| (t.centre().1, *v))
                .collect();
            let x_ticks: Vec<(f64, f64)> = numbers
                .iter()
                .filter(|(t, _)| t.y0 >= y1 - 2.0 && t.y1 < y1 + 40.0)
                .map(|(t, v)| (t.centre().0, *v))
                .collect();
            let mine: Vec<(usize, &serde_json::Value)> = rows
                .iter()
                .enumerate()
                .filter(|(_, r)| unit_of(r["quantity"].as_str().unwrap()) == unit)
                .map(|(n, r)| (n + 1, r))
                .collect();
            let row_at = axis_map(&x_ticks);
            let value_at = axis_map(&y_ticks);
            let span = (value_at(y0) - value_at(y1)).abs();
            let near = |a: f64, b: f64| (a - b).abs() <= 0.01 * span;
            let inside = |x: f64, y: f64| (x0..=x1).contains(&x) && (y0..=y1).contains(&y);
            // The thesis: one hollow circle per row, at (row, thesis value).
            let circles: Vec<(f64, f64)> = svg
                .circles
                .iter()
                .filter(|c| c.rgb == thesis_rgb && !c.filled && inside(c.x, c.y))
                .map(|c| (row_at(c.x), value_at(c.y)))
                .collect();
            f.check(circles.len() == mine.len(), || {
                format!(
                    "{name}: {} thesis circles for {} rows",
                    circles.len(),
                    mine.len()
                )
            });
            // The model: a line through (row, model value) of every row.
            let model: Vec<(f64, f64)> = svg
                .strokes
                .iter()
                .filter(|s| s.rgb == model_rgb && s.points.iter().all(|p| inside(p.0, p.1)))
                .flat_map(|s| s.points.iter().map(|p| (row_at(p.0), value_at(p.1))))
                .chain(
                    svg.circles
                        .iter()
                        .filter(|c| c.rgb == model_rgb && c.filled && inside(c.x, c.y))
                        .map(|c| (row_at(c.x), value_at(c.y))),
                )
                .collect();
            // Each row's thesis value on a circle, its model value on the line.
            for (n, r) in &mine {
                let at_row = |points: &[(f64, f64)], key: &str| {
                    let want = r[key].as_f64().unwrap();
                    let hit = points
                        .iter()
                        .any(|&(x, v)| (x - *n as f64).abs() < 0.05 && near(v, want));
                    (hit, want)
                };
                let (hit, want) = at_row(&circles, "thesis");
                f.check(hit, || {
                    format!("{name}: no thesis circle at row {n}, {want}")
                });
                let (hit, want) = at_row(&model, "model");
                f.check(hit, || {
                    format!("{name}: the model line misses row {n}, {want}")
                });
            }
        }
    }
    assert!(next.next().is_none(), "more charts than checks × units");
    f.finish();
}

/// Palette colour `i` of the charts (src/plots/colour.rs).
fn palette(i: usize) -> (u8, u8, u8) {
    gearnoise::plots::palette_rgb(i)
}
