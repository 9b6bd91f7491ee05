//! Physics against physics (issue: dynamics validation): analytic limits,
//! linearity, agreement of the LTV with the LTI and of time integration with
//! the frequency response, and the trends docs/model.md lists.

use gearnoise::analysis::{analyze, AnalysisReport};
use gearnoise::config::ParamSet;
use gearnoise::dynamics::lti::{lti_response, Complex};
use gearnoise::dynamics::{
    periodic_steady_state, Channel, GearSystem, Method, OperatingPoint, SolverSettings,
};

fn params(sets: &[&str]) -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    p
}

fn report(sets: &[&str]) -> AnalysisReport {
    analyze(&params(sets), Method::Shooting).unwrap()
}

fn db(a: f64, b: f64) -> f64 {
    20.0 * (a / b).log10()
}

#[test]
fn torque_doubling_with_smooth_surfaces_adds_6_02_db() {
    let base = report(&[]);
    let double = report(&["operating.torque_nm=45.2"]);
    for (a, b) in base.harmonics.iter().zip(&double.harmonics) {
        for (x, y) in [
            (a.accel_mps2.px, b.accel_mps2.px),
            (a.accel_mps2.py, b.accel_mps2.py),
            (a.accel_mps2.gx, b.accel_mps2.gx),
            (a.dte_um, b.dte_um),
        ] {
            assert!((db(y, x) - 20.0 * 2f64.log10()).abs() < 1e-6, "{x} -> {y}");
        }
        let (la, lb) = (a.spl_db.unwrap(), b.spl_db.unwrap());
        assert!((lb.x - la.x - 6.0206).abs() < 1e-3 && (lb.y - la.y - 6.0206).abs() < 1e-3);
    }
}

#[test]
fn no_friction_means_no_off_line_of_action_response() {
    for model in ["6dof-ltv", "6dof-lti"] {
        let m = format!("analysis.model={model}");
        let r = report(&["friction.mu0=0", &m, "undulation.pinion.kind=sinusoidal"]);
        for h in &r.harmonics {
            assert_eq!(h.accel_mps2.py, 0.0, "{model}");
            assert_eq!(h.accel_mps2.gy, 0.0, "{model}");
            assert_eq!(h.bearing_force_n.py, 0.0, "{model}");
            assert!(h.accel_mps2.px > 0.0);
        }
    }
}

#[test]
fn frozen_ltv_with_non_reversing_friction_equals_the_lti() {
    let common = [
        "undulation.pinion.kind=sinusoidal",
        "undulation.pinion.amplitude_um=0.5",
    ];
    let mut ltv = common.to_vec();
    ltv.push("analysis.freeze=[stiffness, friction, moment_arm]");
    let mut lti = common.to_vec();
    lti.push("analysis.model=6dof-lti");
    let (a, b) = (report(&ltv), report(&lti));
    type Pick = fn(&gearnoise::analysis::HarmonicRow) -> f64;
    let picks: [Pick; 4] = [
        |h| h.accel_mps2.px,
        |h| h.accel_mps2.py,
        |h| h.bearing_force_n.gx,
        |h| h.dte_um,
    ];
    for pick in picks {
        let scale = b.harmonics.iter().map(pick).fold(0.0, f64::max);
        assert!(scale > 0.0);
        for (x, y) in a.harmonics.iter().zip(&b.harmonics) {
            let (u, v) = (pick(x), pick(y));
            assert!(
                (u - v).abs() < 1e-6 * scale,
                "harmonic {:?}: {u} vs {v}",
                x.n
            );
        }
    }
}

/// Time integration of the LTI (shooting on the event grid) against its
/// frequency response, complex amplitude by complex amplitude.
#[test]
fn lti_time_integration_agrees_with_its_frequency_response() {
    for (six, model) in [(true, "6dof-lti"), (false, "1dof-lti")] {
        let m = format!("analysis.model={model}");
        let p = params(&[
            &m,
            "undulation.pinion.kind=periodic",
            "undulation.pinion.amplitude_um=0.8",
        ]);
        let system = GearSystem::from_params(&p.typed()).unwrap();
        let op = OperatingPoint {
            speed_rpm: 4875.0,
            torque_nm: 22.6,
        };
        let settings = SolverSettings::new(256, 5, 1);
        let sol = periodic_steady_state(&system, op, 1, &settings, Method::Shooting).unwrap();
        let omega_m = 2.0 * std::f64::consts::PI * sol.mesh_frequency_hz;
        for n in 1..=5 {
            let c = &sol.spectrum.coeffs[n];
            let dh = c[Channel::Dh as usize];
            let frf = lti_response(&system, six, n as f64 * omega_m, dh);
            let pairs: Vec<(Complex<f64>, Complex<f64>)> = {
                let mut v = vec![
                    (c[Channel::AccelPx as usize], frf.accel_px),
                    (c[Channel::AccelGx as usize], frf.accel_gx),
                    (c[Channel::Dte as usize], frf.dte),
                ];
                if six {
                    v.push((c[Channel::AccelPy as usize], frf.accel_py.unwrap()));
                }
                v
            };
            for (time, freq) in pairs {
                let rel = (time - freq).norm() / freq.norm();
                assert!(
                    rel < 1e-4,
                    "{model} harmonic {n}: time {time} vs FRF {freq} ({rel:e})"
                );
            }
        }
    }
}

#[test]
fn mu0_doubling_in_the_lti_raises_l_py_by_about_6_db() {
    let base = ["analysis.model=6dof-lti", "undulation.pinion.kind=periodic"];
    let a = report(&base);
    let mut doubled = base.to_vec();
    doubled.push("friction.mu0=0.08");
    let b = report(&doubled);
    for (x, y) in a.harmonics.iter().zip(&b.harmonics) {
        let dl = y.spl_db.unwrap().y - x.spl_db.unwrap().y;
        // a_py ∝ μN exactly; N itself depends on μ through the (1 + μ tan α_w)
        // factor of the friction torque, which shifts the level by < 0.3 dB here.
        assert!(
            (dl - 6.0206).abs() < 0.3,
            "harmonic {:?}: ΔL_py = {dl}",
            x.n
        );
    }
}

/// Section 5.2 in the default 6DOF LTV: doubling μ0 raises L_py by about
/// 6 dB and leaves L_px nearly unchanged (the friction torque's μ tan α_w share).
#[test]
fn mu0_doubling_in_the_ltv_raises_l_py_6_db_and_leaves_l_px() {
    let a = report(&[]);
    let b = report(&["friction.mu0=0.08"]);
    for (x, y) in a.harmonics.iter().zip(&b.harmonics) {
        let (lx, ly) = (x.spl_db.unwrap(), y.spl_db.unwrap());
        let (dx, dy) = (ly.x - lx.x, ly.y - lx.y);
        assert!(
            (dy - 6.0206).abs() < 0.3,
            "harmonic {:?}: ΔL_py = {dy}",
            x.n
        );
        assert!(dx.abs() < 1.0, "harmonic {:?}: ΔL_px = {dx}", x.n);
    }
}

#[test]
fn sinusoidal_harmonic_n_raises_mainly_harmonic_n() {
    let smooth = report(&[]);
    for n in 1..=5 {
        let h = format!("undulation.pinion.harmonic={n}");
        let r = report(&["undulation.pinion.kind=sinusoidal", &h]);
        let rise: Vec<f64> = r
            .harmonics
            .iter()
            .zip(&smooth.harmonics)
            .map(|(a, b)| (a.spl_db.unwrap().x - b.spl_db.unwrap().x).abs())
            .collect();
        let top = (0..5).max_by(|&i, &j| rise[i].total_cmp(&rise[j])).unwrap();
        assert_eq!(top + 1, n, "ΔL_px per harmonic {rise:?}");
    }
}

#[test]
fn random_phase_adds_shaft_orders_that_grow_6_db_per_doubling_of_h() {
    let a = report(&[
        "undulation.pinion.kind=random_phase",
        "undulation.pinion.amplitude_um=0.5",
    ]);
    let b = report(&[
        "undulation.pinion.kind=random_phase",
        "undulation.pinion.amplitude_um=1.0",
    ]);
    let smooth = report(&[]);
    assert!(smooth.orders.is_empty());
    assert_eq!(a.orders.len(), 5 * 28);
    let mut between = 0;
    for (x, y) in a.orders.iter().zip(&b.orders) {
        let order = x.order.unwrap();
        if (order / 28.0).fract().abs() < 1e-9 {
            continue; // mesh harmonics carry the smooth-surface response too
        }
        between += 1;
        assert!(x.accel_mps2.px > 0.0, "order {order} missing");
        assert!(
            (db(y.accel_mps2.px, x.accel_mps2.px) - 6.0206).abs() < 1e-4,
            "order {order}"
        );
        assert!(
            (db(y.dh_um, x.dh_um) - 6.0206).abs() < 1e-6,
            "order {order}"
        );
    }
    assert_eq!(between, 5 * 27);
}

/// Largest |ΔL| (dB) of DTE and a_px between the 6DOF and the 1DOF LTV with
/// all bearings at `k_mn_per_m`.
fn six_vs_one_dof_gap(k_mn_per_m: f64) -> f64 {
    let mut sets: Vec<String> = ["pinion.kx", "pinion.ky", "gear.kx", "gear.ky"]
        .iter()
        .map(|b| format!("bearings.{b}_mn_per_m={k_mn_per_m}"))
        .collect();
    sets.push("analysis.steps_per_cycle=2048".into());
    let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
    let six = report(&refs);
    sets.push("analysis.model=1dof-ltv".into());
    let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
    let one = report(&refs);
    let mut gap: f64 = 0.0;
    for (a, b) in six.harmonics.iter().zip(&one.harmonics) {
        assert_eq!(b.accel_mps2.py, 0.0);
        gap = gap
            .max(db(a.dte_um, b.dte_um).abs())
            .max(db(a.accel_mps2.px, b.accel_mps2.px).abs());
    }
    gap
}

#[test]
fn one_dof_ltv_is_the_limit_of_the_6dof_ltv_with_rigid_bearings() {
    let soft = six_vs_one_dof_gap(5_000.0);
    let stiff = six_vs_one_dof_gap(100_000.0);
    assert!(stiff < 0.2, "gap {stiff} dB at 1e5 MN/m");
    assert!(
        stiff < soft / 5.0,
        "gap does not shrink: {soft} → {stiff} dB"
    );
}

#[test]
fn bad_operating_points_are_rejected_clearly() {
    let zero = analyze(&params(&["operating.speed_rpm=0"]), Method::Shooting).unwrap_err();
    assert!(zero.to_string().contains("operating.speed_rpm"), "{zero}");
    let unstable = analyze(
        &params(&[
            "mesh.damping_ratio=0",
            "bearings.damping_ratio=0",
            "mesh.stiffness.double_to_single_ratio=4",
            "operating.speed_rpm=21800",
        ]),
        Method::Shooting,
    )
    .unwrap_err();
    assert!(
        unstable.to_string().contains("Floquet multiplier"),
        "{unstable}"
    );
    let aliased = analyze(
        &params(&["analysis.harmonics=40", "analysis.steps_per_cycle=64"]),
        Method::Shooting,
    )
    .unwrap_err();
    assert!(
        aliased.to_string().contains("analysis.harmonics"),
        "{aliased}"
    );
}
