//! Δḣ_i from the analytic derivative against a central finite difference of
//! Δh_i in mesh phase: Δḣ = dΔh/dΦ · z_p Ω_p/(2π) (docs/model.md §2, §4).

use gearnoise::excitation::MeshModel;

use super::measured::write_traces;
use super::{model, pair, OMEGA_P, PAIR_28_35, TORQUE};

/// Step of the finite difference, mesh cycles.
const STEP: f64 = 1e-6;

/// Compares every slot's Δḣ with finite differences at 300 phases spread over
/// the hunting period, away from cycle boundaries. With `piecewise_linear`
/// the one-sided differences are accepted too (a central difference that
/// straddles a knot of a trace is not the derivative on either side).
fn check(m: &MeshModel, label: &str, piecewise_linear: bool) {
    let rate = f64::from(m.pair.spec.pinion.teeth) * OMEGA_P / (2.0 * std::f64::consts::PI);
    let phases: Vec<f64> = (0..300)
        .map(|i| {
            let phase = 0.02 + 0.4671 * i as f64;
            let frac = phase.fract();
            if (0.01..0.99).contains(&frac) {
                phase
            } else {
                phase + 0.05
            }
        })
        .collect();
    let mut scale: f64 = 0.0;
    let mut checked = 0;
    let mut results = Vec::new();
    for &phase in &phases {
        let at = m.evaluate(phase, OMEGA_P, TORQUE);
        let ahead = m.evaluate(phase + STEP, OMEGA_P, TORQUE);
        let behind = m.evaluate(phase - STEP, OMEGA_P, TORQUE);
        for ((s, a), b) in at.slots().iter().zip(ahead.slots()).zip(behind.slots()) {
            assert_eq!(s.pinion_tooth, a.pinion_tooth);
            assert_eq!(s.pinion_tooth, b.pinion_tooth);
            let central = (a.dh - b.dh) / (2.0 * STEP) * rate;
            let forward = (a.dh - s.dh) / STEP * rate;
            let backward = (s.dh - b.dh) / STEP * rate;
            scale = scale.max(central.abs());
            results.push((phase, s.dh_rate, central, forward, backward));
        }
    }
    assert!(scale > 0.0, "{label}: no undulation");
    for (phase, analytic, central, forward, backward) in results {
        let err = |fd: f64| (analytic - fd).abs();
        let e = if piecewise_linear {
            err(central).min(err(forward)).min(err(backward))
        } else {
            err(central)
        };
        assert!(
            e <= 1e-6 * scale,
            "{label} Φ={phase}: analytic {analytic}, finite difference {central} (scale {scale})"
        );
        checked += 1;
    }
    assert!(checked >= 600, "{label}");
}

#[test]
fn analytic_derivative_matches_finite_differences_for_every_kind() {
    let dir = tempfile::tempdir().expect("temp dir");
    let g = pair(PAIR_28_35);
    let kappa = 2.0 * std::f64::consts::PI * 800.0;
    for side in ["pinion", "gear"] {
        let base = |extra: &[String]| {
            let mut s: Vec<String> = PAIR_28_35.iter().map(|s| s.to_string()).collect();
            s.extend(extra.iter().cloned());
            s
        };
        let run = |extra: Vec<String>, piecewise: bool| {
            let sets = base(&extra);
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            check(&model(&sets), &format!("{sets:?}"), piecewise);
        };
        let key = |k: &str, v: &str| format!("undulation.{side}.{k}={v}");
        run(vec![key("kind", "sinusoidal"), key("harmonic", "3")], false);
        for coordinate in ["arc", "roll"] {
            let c = key("coordinate", coordinate);
            run(vec![key("kind", "periodic"), c.clone()], false);
            for dist in [
                "uniform",
                "exponential",
                "chi_square",
                "poisson",
                "rayleigh",
            ] {
                run(
                    vec![
                        key("kind", "random_phase"),
                        key("phase_distribution", dist),
                        c.clone(),
                    ],
                    false,
                );
            }
            run(vec![key("kind", "random_height"), c.clone()], false);
            let path = write_traces(dir.path(), &g, side, coordinate, 41, |j, z| {
                1e-6 * (kappa * z + 0.3 * j as f64).sin()
            });
            let file = format!("undulation.{side}.trace_file='{}'", path.display());
            run(vec![key("kind", "measured"), c.clone(), file], true);
        }
    }
    // Both gears at once.
    let mut sets = PAIR_28_35.to_vec();
    sets.extend([
        "undulation.pinion.kind=random_phase",
        "undulation.gear.kind=random_height",
        "undulation.gear.coordinate=roll",
        "undulation.gear.wavenumber_per_m=450",
    ]);
    check(&model(&sets), "both gears", false);
}
