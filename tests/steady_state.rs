//! Periodic steady state: the two independent methods agree; step convergence.

use gearnoise::config::ParamSet;
use gearnoise::dynamics::{
    periodic_steady_state, Channel, GearSystem, Method, OperatingPoint, PeriodicSolution,
    SolverSettings,
};

fn solve(p: &ParamSet, method: Method, steps: usize) -> PeriodicSolution {
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let cycles = 1;
    let op = OperatingPoint {
        speed_rpm: p.f64("operating.speed_rpm"),
        torque_nm: p.f64("operating.torque_nm"),
    };
    let settings = SolverSettings::new(steps, 5, cycles);
    periodic_steady_state(&system, op, cycles, &settings, method).unwrap()
}

fn db(a: f64, b: f64) -> f64 {
    20.0 * (a / b).log10()
}

#[test]
fn shooting_and_transient_agree_reference() {
    let p = ParamSet::nasa_glenn();
    let s = solve(&p, Method::Shooting, 256);
    let t = solve(&p, Method::Transient, 256);
    for ch in [
        Channel::AccelPx,
        Channel::AccelPy,
        Channel::Dte,
        Channel::BearingPx,
    ] {
        for n in 1..=5 {
            let a = s.spectrum.coeffs[n][ch as usize].norm();
            let b = t.spectrum.coeffs[n][ch as usize].norm();
            eprintln!(
                "{ch:?} n={n} shoot={a:.6e} trans={b:.6e} periods={}",
                t.periods
            );
            assert!(db(a, b).abs() < 0.01, "{ch:?} harmonic {n}: {a} vs {b}");
        }
    }
}

#[test]
fn step_halving_changes_harmonics_less_than_a_millibel() {
    let p = ParamSet::nasa_glenn();
    let coarse = solve(&p, Method::Shooting, 256);
    let fine = solve(&p, Method::Shooting, 512);
    for ch in [
        Channel::AccelPx,
        Channel::AccelPy,
        Channel::AccelGx,
        Channel::AccelGy,
        Channel::Dte,
    ] {
        for n in 1..=5 {
            let a = coarse.spectrum.coeffs[n][ch as usize].norm();
            let b = fine.spectrum.coeffs[n][ch as usize].norm();
            eprintln!("{ch:?} n={n} {a:.6e} {b:.6e} {:.2e} dB", db(a, b));
            assert!(db(a, b).abs() < 0.001, "{ch:?} harmonic {n}: {a} vs {b}");
        }
    }
}

/// Shooting and transient agree within 0.01 dB at harmonics 1–5 (and at every
/// shaft order of the hunting period) for every undulation kind.
#[test]
fn shooting_and_transient_agree_for_every_undulation_kind() {
    use gearnoise::analysis::{analyze, HarmonicRow};
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.csv");
    let mut csv = String::from("tooth,coordinate_mm,deviation_um\n");
    for tooth in 0..28 {
        for i in 0..=40 {
            let s = 0.5 + 9.5 * f64::from(i) / 40.0;
            let h = (0.3 + 0.02 * f64::from(tooth)) * (2.0 * std::f64::consts::PI * 0.8 * s).sin();
            csv.push_str(&format!("{tooth},{s},{h}\n"));
        }
    }
    std::fs::write(&trace, csv).unwrap();
    let kinds: Vec<Vec<String>> = vec![
        vec!["smooth".into()],
        vec!["sinusoidal".into(), "undulation.pinion.harmonic=2".into()],
        vec!["periodic".into()],
        vec!["random_phase".into()],
        vec![
            "random_phase".into(),
            "undulation.pinion.phase_distribution=rayleigh".into(),
        ],
        vec!["random_height".into()],
        vec![
            "measured".into(),
            format!("undulation.pinion.trace_file={}", trace.display()),
        ],
    ];
    for kind in kinds {
        let mut p = ParamSet::nasa_glenn();
        p.apply_set(&format!("undulation.pinion.kind={}", kind[0]))
            .unwrap();
        for extra in &kind[1..] {
            p.apply_set(extra).unwrap();
        }
        let s = analyze(&p, Method::Shooting).unwrap();
        let t = analyze(&p, Method::Transient).unwrap();
        let pick = |h: &HarmonicRow| {
            [
                h.dte_um,
                h.accel_mps2.px,
                h.accel_mps2.gy,
                h.bearing_force_n.px,
                h.bearing_force_n.gy,
            ]
        };
        let rows = s
            .harmonics
            .iter()
            .zip(&t.harmonics)
            .chain(s.orders.iter().zip(&t.orders));
        let mut compared = 0;
        for (a, b) in rows {
            for (x, y) in pick(a).into_iter().zip(pick(b)) {
                // Orders that carry essentially nothing are compared absolutely.
                if x.max(y) < 1e-9 {
                    continue;
                }
                compared += 1;
                assert!(
                    db(x, y).abs() < 0.01,
                    "{kind:?} {:?}/{:?}: {x} vs {y}",
                    a.n,
                    a.order
                );
            }
        }
        assert!(
            compared >= 25,
            "{kind:?}: only {compared} amplitudes compared"
        );
        if kind[0].starts_with("random") || kind[0] == "measured" {
            assert_eq!(s.period_cycles, 28, "{kind:?}");
            assert_eq!(s.orders.len(), 140);
        }
    }
}
