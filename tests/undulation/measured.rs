//! Measured per-tooth traces (kind `measured`).

use std::path::{Path, PathBuf};

use gearnoise::excitation::MeshModel;
use gearnoise::gear::GearPair;

use super::{model, pair, params, OMEGA_P, PAIR_28_35, TORQUE};

/// ζ range (m) swept by the active profile of `side` in `coordinate`.
pub fn active_range(g: &GearPair, side: &str, coordinate: &str) -> (f64, f64) {
    match (side, coordinate) {
        (_, "roll") => (0.0, g.u_end - g.u_start),
        ("pinion", _) => (g.arc_pinion(g.u_start), g.arc_pinion(g.u_end)),
        _ => (g.arc_gear(g.u_end), g.arc_gear(g.u_start)),
    }
}

/// Writes a trace file: for each tooth, `points` samples of `h(tooth, ζ)` (m)
/// over the active range ± 0.3 mm. Returns the path.
pub fn write_traces(
    dir: &Path,
    g: &GearPair,
    side: &str,
    coordinate: &str,
    points: usize,
    h: impl Fn(usize, f64) -> f64,
) -> PathBuf {
    let teeth = if side == "pinion" {
        g.spec.pinion.teeth
    } else {
        g.spec.gear.teeth
    };
    let (lo, hi) = active_range(g, side, coordinate);
    let (lo, hi) = (lo - 0.3e-3, hi + 0.3e-3);
    let mut text = String::from("# measured profile traces\ntooth,coordinate_mm,deviation_um\n");
    for tooth in 0..teeth as usize {
        for k in 0..points {
            let zeta = lo + (hi - lo) * k as f64 / (points - 1) as f64;
            text.push_str(&format!(
                "{tooth},{:?},{:?}\n",
                zeta * 1e3,
                h(tooth, zeta) * 1e6
            ));
        }
    }
    let path = dir.join(format!("{side}_{coordinate}.csv"));
    std::fs::write(&path, text).expect("write traces");
    path
}

fn file_set(side: &str, path: &Path) -> String {
    format!("undulation.{side}.trace_file='{}'", path.display())
}

#[test]
fn sine_traces_reproduce_periodic() {
    let dir = tempfile::tempdir().expect("temp dir");
    let kappa = 2.0 * std::f64::consts::PI * 800.0;
    for (side, base) in [("pinion", &[][..]), ("gear", PAIR_28_35)] {
        for coordinate in ["arc", "roll"] {
            let g = pair(base);
            let path = write_traces(dir.path(), &g, side, coordinate, 1001, |_, z| {
                1e-6 * (kappa * z + 0.5).sin()
            });
            let common = |kind: &str| {
                let mut s: Vec<String> = base.iter().map(|s| s.to_string()).collect();
                s.push(format!("undulation.{side}.kind={kind}"));
                s.push(format!("undulation.{side}.coordinate={coordinate}"));
                s
            };
            let mut sets = common("measured");
            sets.push(file_set(side, &path));
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            let measured = model(&sets);
            let surface = if side == "pinion" {
                &measured.pinion_surface
            } else {
                &measured.gear_surface
            };
            assert!(surface.is_uniform(), "identical traces are uniform");
            let sine = common("periodic");
            let sine: Vec<&str> = sine.iter().map(String::as_str).collect();
            let periodic = model(&sine);
            let mut rate_scale: f64 = 0.0;
            let mut worst_rate: f64 = 0.0;
            for i in 0..3 * 256 {
                let phase = i as f64 / 256.0 + 0.001;
                let a = measured.evaluate(phase, OMEGA_P, TORQUE);
                let b = periodic.evaluate(phase, OMEGA_P, TORQUE);
                let tag = format!("{side}/{coordinate} Φ={phase}");
                assert!((a.net_dh() - b.net_dh()).abs() < 1.5e-3 * 1e-6, "{tag}");
                for (x, y) in a
                    .slots()
                    .iter()
                    .zip(b.slots())
                    .filter(|(x, _)| x.in_contact)
                {
                    assert!((x.dh - y.dh).abs() < 1.5e-3 * 1e-6, "{tag}");
                    rate_scale = rate_scale.max(y.dh_rate.abs());
                    worst_rate = worst_rate.max((x.dh_rate - y.dh_rate).abs());
                }
            }
            assert!(worst_rate < 0.05 * rate_scale, "{side}/{coordinate}: Δḣ");
        }
    }
}

#[test]
fn traces_belong_to_their_tooth_and_hold_their_end_values() {
    let dir = tempfile::tempdir().expect("temp dir");
    let g = pair(&[]);
    // Tooth j: a constant j/10 µm.
    let path = write_traces(dir.path(), &g, "pinion", "arc", 2, |j, _| j as f64 * 1e-7);
    let m = model(&[
        "undulation.pinion.kind=measured",
        &file_set("pinion", &path),
    ]);
    assert!(!m.pinion_surface.is_uniform());
    for i in 0..60 * 16 {
        let phase = i as f64 / 16.0;
        for s in m.evaluate(phase, OMEGA_P, TORQUE).slots() {
            let expected = -(s.pinion_tooth as f64) * 1e-7;
            assert!((s.dh - expected).abs() < 1e-20, "Φ={phase}");
            assert_eq!(s.dh_rate, 0.0);
        }
    }
    // Every tooth ramps from 0 to 1 µm between the pitch point and 1 mm above
    // it (arc): held at 0 below, at 1 µm above, slope 0 outside.
    let (s0, s1) = (g.arc_pinion(g.u_pitch), g.arc_pinion(g.u_pitch) + 1e-3);
    let mut text = String::from("tooth,coordinate_mm,deviation_um\n");
    for j in 0..28 {
        text.push_str(&format!("{j},{},0\n{j},{},1\n", s0 * 1e3, s1 * 1e3));
    }
    let ramp = dir.path().join("ramp.csv");
    std::fs::write(&ramp, text).expect("write");
    let m = model(&[
        "undulation.pinion.kind=measured",
        &file_set("pinion", &ramp),
    ]);
    assert!(m.pinion_surface.is_uniform());
    for i in 0..256 {
        let phase = i as f64 / 256.0;
        for s in m.evaluate(phase, OMEGA_P, TORQUE).slots() {
            let zeta = g.arc_pinion(s.u);
            let (h, slope) = if zeta <= s0 {
                (0.0, 0.0)
            } else if zeta >= s1 {
                (1e-6, 0.0)
            } else {
                ((zeta - s0) / (s1 - s0) * 1e-6, 1e-6 / (s1 - s0))
            };
            assert!((s.dh + h).abs() < 1e-15, "Φ={phase}");
            let rate = slope * (s.u / g.base_radius_p) * g.base_radius_p * OMEGA_P;
            assert!(
                (s.dh_rate + rate).abs() <= 1e-9 * rate.abs().max(1e-9),
                "Φ={phase}"
            );
        }
    }
}

/// The Display of the error building a model with a pinion trace file `text`.
fn trace_error(dir: &Path, name: &str, text: &str) -> (String, PathBuf) {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    let p = params(&[
        "undulation.pinion.kind=measured",
        &file_set("pinion", &path),
    ]);
    let e = MeshModel::from_params(&p.typed()).expect_err("bad trace file");
    (e.to_string(), path)
}

/// Two rows per tooth for teeth 0..28, except those `skip` returns true for.
fn rows(skip: impl Fn(usize) -> bool) -> String {
    (0..28)
        .filter(|&j| !skip(j))
        .map(|j| format!("{j},1.0,0.1\n{j},2.0,0.2\n"))
        .collect()
}

#[test]
fn bad_trace_files_are_rejected_with_file_and_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let header = "tooth,coordinate_mm,deviation_um\n";
    let param = "undulation.pinion.trace_file";

    let (e, path) = trace_error(
        d,
        "malformed.csv",
        &format!("{header}0,1.0,0.1\n0,2.0,abc\n"),
    );
    assert!(
        e.contains(param) && e.contains(&path.display().to_string()),
        "{e}"
    );
    assert!(e.contains("line 3") && e.contains("deviation_um"), "{e}");

    let (e, _) = trace_error(d, "short.csv", &format!("{header}0,1.0\n"));
    assert!(e.contains("line 2"), "{e}");

    let text = format!("{header}{}28,1.0,0.0\n", rows(|_| false));
    let (e, _) = trace_error(d, "range.csv", &text);
    assert!(
        e.contains(param) && e.contains("line 58") && e.contains("0..=27"),
        "{e}"
    );

    let (e, _) = trace_error(
        d,
        "fraction.csv",
        &format!("{header}{}1.5,1,0\n", rows(|_| false)),
    );
    assert!(e.contains("1.5") && e.contains("0..=27"), "{e}");

    let (e, _) = trace_error(d, "missing.csv", &format!("{header}{}", rows(|j| j == 5)));
    assert!(e.contains(param) && e.contains("tooth 5 is missing"), "{e}");

    let text = format!("{header}{}5,3.0,0.0\n", rows(|j| j == 5));
    let (e, _) = trace_error(d, "single.csv", &text);
    assert!(e.contains("tooth 5") && e.contains("at least 2"), "{e}");

    let text = format!("{header}{}0,2.0,0.3\n", rows(|_| false));
    let (e, _) = trace_error(d, "order.csv", &text);
    assert!(
        e.contains("line 58") && e.contains("strictly increasing"),
        "{e}"
    );

    let (e, _) = trace_error(d, "columns.csv", "tooth,position_mm,deviation_um\n0,1,1\n");
    assert!(e.contains("coordinate_mm"), "{e}");

    let (e, _) = trace_error(d, "empty.csv", "");
    assert!(e.contains(param) && e.contains("empty"), "{e}");

    let absent = d.join("absent.csv");
    let p = params(&[
        "undulation.pinion.kind=measured",
        &file_set("pinion", &absent),
    ]);
    let e = MeshModel::from_params(&p.typed())
        .expect_err("missing file")
        .to_string();
    assert!(e.contains(param) && e.contains("absent.csv"), "{e}");

    let p = params(&["undulation.gear.kind=measured"]);
    let e = MeshModel::from_params(&p.typed())
        .expect_err("no file")
        .to_string();
    assert!(
        e.contains("undulation.gear.trace_file") && e.contains("coordinate_mm"),
        "{e}"
    );

    // A valid file for the pinion is fine.
    let ok = d.join("ok.csv");
    std::fs::write(&ok, format!("{header}{}", rows(|_| false))).expect("write");
    model(&["undulation.pinion.kind=measured", &file_set("pinion", &ok)]);
}
