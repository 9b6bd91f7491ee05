//! Explicit per-tooth phases and heights.

use gearnoise::config::ParamSet;
use gearnoise::excitation::MeshModel;

use super::{model, pair, params, OMEGA_P, PAIR_28_35, TORQUE};

fn list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
    format!("[{}]", items.join(","))
}

fn error(sets: &[&str]) -> String {
    let p: ParamSet = params(sets);
    MeshModel::from_params(&p.typed())
        .expect_err("should be rejected")
        .to_string()
}

#[test]
fn explicit_phases_are_used_as_given() {
    let phases: Vec<f64> = (0..28).map(|j| 0.1 * j as f64 - 0.7).collect();
    let set = format!("undulation.pinion.phases_rad={}", list(&phases));
    for seed in ["undulation.pinion.seed=1", "undulation.pinion.seed=5"] {
        let m = model(&["undulation.pinion.kind=random_phase", &set, seed]);
        assert_eq!(m.pinion_surface.phases().expect("sine"), phases.as_slice());
        let g = &m.pair;
        let kappa = 2.0 * std::f64::consts::PI * 800.0;
        for i in 0..200 {
            let phase = 0.173 * i as f64;
            for s in m.evaluate(phase, OMEGA_P, TORQUE).slots() {
                let j = s.pinion_tooth as usize;
                let expected = -1e-6 * (kappa * g.arc_pinion(s.u) + phases[j]).sin();
                assert!((s.dh - expected).abs() < 1e-18, "Φ={phase} tooth {j}");
            }
        }
    }
}

#[test]
fn explicit_gear_phases_of_a_28_35_pair() {
    let phases: Vec<f64> = (0..35).map(|l| (l * l) as f64 * 0.01).collect();
    let set = format!("undulation.gear.phases_rad={}", list(&phases));
    let mut sets = PAIR_28_35.to_vec();
    sets.extend([
        "undulation.gear.kind=random_phase",
        "undulation.gear.coordinate=roll",
        &set,
    ]);
    let m = model(&sets);
    let g = pair(&sets);
    let kappa = 2.0 * std::f64::consts::PI * 800.0;
    for i in 0..500 {
        let phase = 0.291 * i as f64;
        for s in m.evaluate(phase, OMEGA_P, TORQUE).slots() {
            let l = s.gear_tooth as usize;
            let expected = 1e-6 * (kappa * (s.u - g.u_start) + phases[l]).sin();
            assert!((s.dh - expected).abs() < 1e-18, "Φ={phase} gear tooth {l}");
        }
    }
}

#[test]
fn explicit_heights_are_used_as_given() {
    let heights_um: Vec<f64> = (0..28).map(|j| 0.05 * (j + 1) as f64).collect();
    let set = format!("undulation.pinion.heights_um={}", list(&heights_um));
    let m = model(&[
        "undulation.pinion.kind=random_height",
        "undulation.pinion.phase_rad=0.25",
        &set,
    ]);
    let heights = m.pinion_surface.heights().expect("sine");
    for (h, um) in heights.iter().zip(&heights_um) {
        assert_eq!(*h, um * 1e-6);
    }
    let g = &m.pair;
    let kappa = 2.0 * std::f64::consts::PI * 800.0;
    for i in 0..200 {
        let phase = 0.137 * i as f64;
        for s in m.evaluate(phase, OMEGA_P, TORQUE).slots() {
            let j = s.pinion_tooth as usize;
            let expected = -heights[j] * (kappa * g.arc_pinion(s.u) + 0.25).sin();
            assert!((s.dh - expected).abs() < 1e-18);
        }
    }
}

#[test]
fn wrong_lengths_are_rejected_naming_the_parameter() {
    let e = error(&[
        "undulation.pinion.kind=random_phase",
        "undulation.pinion.phases_rad=[0.1, 0.2, 0.3]",
    ]);
    assert!(e.contains("undulation.pinion.phases_rad"), "{e}");
    assert!(e.contains("3 values"), "{e}");
    assert!(e.contains("exactly 28 values (one per tooth)"), "{e}");

    let mut sets = PAIR_28_35.to_vec();
    let gear_28 = format!("undulation.gear.phases_rad={}", list(&[0.5; 28]));
    sets.extend(["undulation.gear.kind=random_phase", &gear_28]);
    let e = error(&sets);
    assert!(e.contains("undulation.gear.phases_rad"), "{e}");
    assert!(e.contains("exactly 35 values (one per tooth)"), "{e}");

    let e = error(&[
        "undulation.pinion.kind=random_height",
        &format!("undulation.pinion.heights_um={}", list(&[1.0; 29])),
    ]);
    assert!(e.contains("undulation.pinion.heights_um"), "{e}");
    assert!(
        e.contains("29 values") && e.contains("exactly 28 values"),
        "{e}"
    );

    let mut negative = vec![1.0; 28];
    negative[4] = -0.5;
    let e = error(&[
        "undulation.pinion.kind=random_height",
        &format!("undulation.pinion.heights_um={}", list(&negative)),
    ]);
    assert!(
        e.contains("undulation.pinion.heights_um") && e.contains("≥ 0"),
        "{e}"
    );
}

#[test]
fn explicit_lists_of_other_kinds_are_not_consulted() {
    // A list meant for random_phase does not disturb periodic.
    let a = model(&["undulation.pinion.kind=periodic"]);
    let b = model(&[
        "undulation.pinion.kind=periodic",
        "undulation.pinion.phases_rad=[1, 2]",
        "undulation.pinion.heights_um=[1]",
    ]);
    assert_eq!(a.pinion_surface, b.pinion_surface);
}
