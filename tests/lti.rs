//! The LTI models of docs/model.md §7: natural frequencies, mode shapes, frequency
//! responses and the `gearnoise modes` command.

use std::f64::consts::PI;
use std::process::Command;

use gearnoise::config::ParamSet;
use gearnoise::dynamics::lti::{
    lti_response, natural_frequencies, Complex, LtiMatrices, LtiModel, LtiResponse, OneDofLti,
    SixDofModes,
};
use gearnoise::dynamics::GearSystem;
use nalgebra::{Matrix6, Vector6};

/// The reference system with `--set`-style overrides.
fn system(sets: &[&str]) -> GearSystem {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    GearSystem::from_params(&p.typed()).unwrap()
}

const HUGE_BEARINGS: [&str; 4] = [
    "bearings.pinion.kx_mn_per_m=1e6",
    "bearings.pinion.ky_mn_per_m=1e6",
    "bearings.gear.kx_mn_per_m=1e6",
    "bearings.gear.ky_mn_per_m=1e6",
];

const LIGHT_DAMPING: [&str; 2] = ["mesh.damping_ratio=0.005", "bearings.damping_ratio=0.005"];

/// 1 µm net excitation.
fn dh() -> Complex<f64> {
    Complex::new(1e-6, 0.0)
}

fn rad(f_hz: f64) -> f64 {
    2.0 * PI * f_hz
}

/// The closed form sqrt(k̄ (r_bp²/J_p + r_bg²/J_g))/2π, Hz.
fn one_dof_closed_form(s: &GearSystem) -> f64 {
    let pair = &s.mesh.pair;
    let gamma = pair.base_radius_p.powi(2) / s.inertia_p + pair.base_radius_g.powi(2) / s.inertia_g;
    (s.mesh.mean_stiffness * gamma).sqrt() / (2.0 * PI)
}

fn shapes(modes: &gearnoise::dynamics::lti::Modes) -> Matrix6<f64> {
    Matrix6::from_fn(|j, r| modes.mode_shapes[r][j])
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn one_dof_frequency_is_the_closed_form() {
    let s = system(&[]);
    let modes = natural_frequencies(&s);
    assert_eq!(modes.one_dof_hz.len(), 1);
    let expected = one_dof_closed_form(&s);
    assert!(
        relative(modes.one_dof_hz[0], expected) < 1e-9,
        "{modes:?} vs {expected}"
    );
    // Friction does not enter the undamped symmetric problem.
    let no_friction = natural_frequencies(&system(&["friction.mu0=0"]));
    assert_eq!(no_friction.one_dof_hz, modes.one_dof_hz);
}

#[test]
fn six_dof_modes_are_ascending_mass_normalised_and_diagonalise_k() {
    let s = system(&[]);
    let modes = natural_frequencies(&s);
    let f = modes.six_dof_hz;
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    assert!(f[0].abs() < 1e-6, "rigid-body mode at {} Hz", f[0]);
    assert!(f[1] > 100.0, "{f:?}");

    // Mode 0 ∝ [0, 0, r_bg, r_bp, 0, 0].
    let pair = &s.mesh.pair;
    let rigid = Vector6::new(0.0, 0.0, pair.base_radius_g, pair.base_radius_p, 0.0, 0.0);
    let phi0 = Vector6::from_row_slice(&modes.mode_shapes[0]);
    let cos = phi0.dot(&rigid).abs() / (phi0.norm() * rigid.norm());
    assert!((cos - 1.0).abs() < 1e-12, "rigid mode {phi0:?}");

    let m = LtiMatrices::new(&s, 22.6);
    let phi = shapes(&modes);
    let modal_mass = phi.transpose() * m.mass * phi;
    assert!(
        (modal_mass - Matrix6::identity()).amax() < 1e-9,
        "{modal_mass}"
    );
    let omega2 = Matrix6::from_diagonal(&Vector6::from_fn(|r, _| rad(f[r]).powi(2)));
    let modal_k = phi.transpose() * m.symmetric_stiffness * phi;
    let scale = omega2.amax();
    assert!(
        (modal_k - omega2).amax() < 1e-9 * scale,
        "{modal_k} vs {omega2}"
    );
    // The symmetric problem is K_b + k̄ v vᵀ; K itself is not symmetric with friction.
    assert!((m.stiffness - m.stiffness.transpose()).amax() > 1e-3 * m.mesh_stiffness);
    assert!((m.symmetric_stiffness - m.symmetric_stiffness.transpose()).amax() == 0.0);

    // The same modes drive the modal damping matrix: no damping on the rigid mode.
    let c = SixDofModes::of(&s).modal_damping(&m.mass, |_| 0.05);
    assert!((c * rigid).amax() < 1e-9 * c.amax() * rigid.amax());
}

#[test]
fn huge_bearing_stiffness_gives_the_one_dof_frequency() {
    let s = system(&HUGE_BEARINGS);
    let modes = natural_frequencies(&s);
    let one = modes.one_dof_hz[0];
    assert!(
        relative(modes.six_dof_hz[1], one) < 0.01,
        "{:?} vs {one}",
        modes.six_dof_hz
    );
    assert!(modes.six_dof_hz[2] > 10.0 * one);
}

/// Re and Im of a complex coordinate vector.
fn parts(q: &[Complex<f64>]) -> (Vector6<f64>, Vector6<f64>) {
    (
        Vector6::from_fn(|i, _| q[i].re),
        Vector6::from_fn(|i, _| q[i].im),
    )
}

#[test]
fn low_frequency_response_approaches_the_static_solution() {
    let s = system(&[]);
    let m = LtiMatrices::new(&s, 0.0);
    let statics = m.solve_static(&m.excitation_force(dh().re, 0.0));
    // K q = Q with rᵀ M q = 0: a constant Δh is taken up without mesh force
    // (nothing holds the rigid-body rotation), so ξ_6 = vᵀq = Δh and q = 0 elsewhere.
    assert!(relative(m.mesh_direction.dot(&statics), dh().re) < 1e-9);
    for omega in [1e-2, 1.0] {
        let r = lti_response(&s, true, omega, dh());
        let (re, im) = parts(&r.q);
        let elastic = m.elastic_part(&re);
        assert!(
            (elastic - statics).amax() < 1e-6 * statics.amax(),
            "{elastic} vs {statics}"
        );
        assert!(m.elastic_part(&im).amax() < 1e-4 * statics.amax());
        assert!(relative(r.dte.re, dh().re) < 1e-6 && r.dte.im.abs() < 1e-4 * dh().re);
        assert!(
            r.mesh_force.norm() < 1e-6 * m.mesh_stiffness * dh().re,
            "{:?}",
            r.mesh_force
        );
        let one = lti_response(&s, false, omega, dh());
        assert!((one.dte - dh()).norm() < 1e-6 * dh().re);
        assert!(one.mesh_force.norm() < 1e-6 * m.mesh_stiffness * dh().re);
    }
    // ω = 0 exactly: the static solution itself.
    let zero = lti_response(&s, true, 0.0, dh());
    assert!((parts(&zero.q).0 - statics).amax() < 1e-12 * statics.amax());
}

#[test]
fn static_load_gives_the_friction_reduced_mesh_force() {
    // J_p θ̈_p = T_p − (r_bp + μ X̄_p) N = 0 at rest.
    let s = system(&[]);
    let pair = &s.mesh.pair;
    let torque = 22.6;
    let expected = torque / (pair.base_radius_p + s.lti_friction * pair.u_pitch);
    let six = LtiModel::loaded(&s, true, torque).static_response(0.0);
    let one = LtiModel::loaded(&s, false, torque).static_response(0.0);
    for r in [&six, &one] {
        assert!(
            relative(r.mesh_force.re, expected) < 1e-9,
            "{r:?} vs {expected}"
        );
        assert!(
            r.accel_px.norm() < 1e-6 && r.accel_gx.norm() < 1e-6,
            "{r:?}"
        );
    }
    // The 1DOF friction gain g = m_e [r_bp (r_bp + μX̄_p)/J_p + r_bg (r_bg + μX̄_g)/J_g]
    // is 1 + μ tan α_w, since X̄_p/r_bp = X̄_g/r_bg = tan α_w.
    let gain = OneDofLti::new(&s, torque).force_gain;
    let expected_gain = 1.0 + s.lti_friction * pair.operating_pressure_angle.tan();
    assert!(relative(gain, expected_gain) < 1e-12, "{gain}");
    // Static DTE = N/k̄ (+ Δh).
    assert!(relative(one.dte.re, expected / s.mesh.mean_stiffness) < 1e-9);
    assert!(relative(six.dte.re, expected / s.mesh.mean_stiffness) < 1e-9);
    // Bearings carry the mesh force along X and μN along Y.
    let b = six.bearing_forces.unwrap();
    assert!(relative(-b.px.re, expected) < 1e-9 && relative(b.gx.re, expected) < 1e-9);
    assert!(relative(-b.py.re, s.lti_friction * expected) < 1e-9);
}

/// The frequency (Hz) of the largest |output| on a fine grid of f_r (1 ± 5 %).
fn peak(model: &LtiModel, f_r: f64, output: impl Fn(&LtiResponse) -> f64) -> f64 {
    let n = 4000;
    let grid = (0..=n).map(|i| f_r * (0.95 + 0.1 * i as f64 / n as f64));
    let (f, _) = grid
        .map(|f| (f, output(&model.response(rad(f), dh()))))
        .fold((0.0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    f
}

#[test]
fn resonance_peaks_sit_at_the_natural_frequencies() {
    // a_px observes the X-torsion modes. The Y bearing modes (pure y_p or y_g)
    // never reach a_px: nothing in K or C feeds Y back into the mesh. They show
    // in a_py / a_gy, driven by the friction force μN. In the reference system
    // k_gy = k_gx, and at ω² = k_gx/m_g the gear's X bearing resonance is an
    // antiresonance of N, which cancels the y_g peak; the second system moves
    // k_gy off it to check the y_g mode too.
    for sets in [vec![], vec!["bearings.gear.ky_mn_per_m=9"]] {
        let s = system(&[&LIGHT_DAMPING[..], &sets[..]].concat());
        let modes = natural_frequencies(&s);
        let model = LtiModel::new(&s, true);
        for r in 1..6 {
            let f_r = modes.six_dof_hz[r];
            let f = match modes.dominant_coordinate(r) {
                0 => peak(&model, f_r, |x| x.accel_py.unwrap().norm()),
                5 if sets.is_empty() => continue,
                5 => peak(&model, f_r, |x| x.accel_gy.unwrap().norm()),
                _ => peak(&model, f_r, |x| x.accel_px.norm()),
            };
            // Friction (μ0 = 0.04) makes K slightly non-symmetric and moves the
            // X-torsion peaks by up to 0.4 %; damping moves them by O(ζ²).
            assert!(
                relative(f, f_r) < 0.01,
                "{sets:?} mode {r}: peak {f} Hz vs {f_r} Hz"
            );
        }
        // The 1DOF peak in |a_px|.
        let one = LtiModel::new(&s, false);
        let f_r = modes.one_dof_hz[0];
        assert!(relative(peak(&one, f_r, |x| x.accel_px.norm()), f_r) < 0.01);
    }
}

/// The half-power bandwidth (Hz) of |output| around the peak near f_r.
fn half_power_bandwidth(model: &LtiModel, f_r: f64, output: impl Fn(&LtiResponse) -> f64) -> f64 {
    let at = |f: f64| output(&model.response(rad(f), dh()));
    let f_peak = peak(model, f_r, &output);
    let level = at(f_peak) / 2f64.sqrt();
    let crossing = |mut inside: f64, mut outside: f64| {
        for _ in 0..80 {
            let mid = 0.5 * (inside + outside);
            if at(mid) > level {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        0.5 * (inside + outside)
    };
    crossing(f_peak, 1.2 * f_peak) - crossing(f_peak, 0.8 * f_peak)
}

#[test]
fn modal_damping_gives_the_half_power_bandwidth() {
    let zeta = 0.01;
    let s = system(&[
        "analysis.damping=modal",
        &format!("analysis.modal_damping_ratio={zeta}"),
    ]);
    let modes = natural_frequencies(&s);
    // The highest mode (5.1 kHz) is four times above its neighbour: isolated.
    let f_r = modes.six_dof_hz[5];
    let band = half_power_bandwidth(&LtiModel::new(&s, true), f_r, |x| x.dte.norm());
    assert!(
        relative(band, 2.0 * zeta * f_r) < 0.03,
        "{band} Hz vs {}",
        2.0 * zeta * f_r
    );
    let f_1 = modes.one_dof_hz[0];
    let band = half_power_bandwidth(&LtiModel::new(&s, false), f_1, |x| x.dte.norm());
    assert!(
        relative(band, 2.0 * zeta * f_1) < 0.03,
        "{band} Hz vs {}",
        2.0 * zeta * f_1
    );
}

#[test]
fn modal_damping_equals_physical_in_the_one_dof_model_without_friction() {
    // C = 2 ζ ω₁ m_e = 2 ζ sqrt(k̄ m_e) = c̄ when ζ_r = ζ_m and μ = 0.
    let physical = system(&["friction.mu0=0"]);
    let modal = system(&[
        "friction.mu0=0",
        "analysis.damping=modal",
        "analysis.modal_damping_ratio=0.05",
    ]);
    for f in [500.0, 2275.0, 3910.0, 9100.0] {
        let a = lti_response(&physical, false, rad(f), dh());
        let b = lti_response(&modal, false, rad(f), dh());
        assert!((a.accel_px - b.accel_px).norm() < 1e-9 * a.accel_px.norm());
        assert!((a.mesh_force - b.mesh_force).norm() < 1e-9 * a.mesh_force.norm());
    }
}

#[test]
fn no_friction_means_no_y_response() {
    for damping in ["physical", "modal"] {
        let s = system(&["friction.mu0=0", &format!("analysis.damping={damping}")]);
        let model = LtiModel::new(&s, true);
        for f in [10.0, 739.0, 954.1, 2275.0, 5094.0, 20000.0] {
            let r = model.response(rad(f), dh());
            assert_eq!(
                r.accel_py.unwrap(),
                Complex::new(0.0, 0.0),
                "{damping} {f} Hz"
            );
            assert_eq!(
                r.accel_gy.unwrap(),
                Complex::new(0.0, 0.0),
                "{damping} {f} Hz"
            );
            let b = r.bearing_forces.unwrap();
            assert_eq!((b.py.norm(), b.gy.norm()), (0.0, 0.0));
            assert!(r.accel_px.norm() > 0.0);
        }
    }
}

#[test]
fn doubling_friction_raises_the_y_response_by_about_6_db() {
    let (s1, s2) = (system(&[]), system(&["friction.mu0=0.08"]));
    let (m1, m2) = (LtiModel::new(&s1, true), LtiModel::new(&s2, true));
    let db = |x: f64| 20.0 * x.log10();
    let six_db = db(2.0);
    // Mesh harmonics at 4875 rpm (f_m = 2275 Hz) and one mass-controlled point.
    for f in [2275.0, 4550.0, 6825.0, 9100.0, 11375.0, 40000.0] {
        let (r1, r2) = (m1.response(rad(f), dh()), m2.response(rad(f), dh()));
        let gain = db(r2.accel_py.unwrap().norm() / r1.accel_py.unwrap().norm());
        // The Y motion is driven by F = μN alone, so a_py is exactly linear in
        // μN: the ratio is 2 |N(2μ)| / |N(μ)|.
        let mesh = db(r2.mesh_force.norm() / r1.mesh_force.norm());
        assert!((gain - six_db - mesh).abs() < 1e-9, "{f} Hz: {gain} dB");
        // But N itself depends on μ: friction torques μX̄N oppose the mesh
        // torques r_b N, scaling the 1DOF-like mesh stiffness by
        // g = 1 + μ tan α_w (≈ 1.0146 → 1.0291). Below the torsional resonance
        // N ≈ m_e ω² Δh / g, so doubling μ0 = 0.04 gives 6.02 − 0.12 dB there,
        // and up to −0.3 dB near modes; above all modes N → −k̄ Δh and the rise
        // is 6.02 dB. Deviation is O(μ tan α_w), i.e. halves with μ0.
        let tolerance = if f > 20000.0 { 0.05 } else { 0.3 };
        assert!((gain - six_db).abs() < tolerance, "{f} Hz: {gain} dB");
    }
}

#[test]
fn six_dof_mesh_force_tends_to_the_one_dof_one_with_huge_bearings() {
    let s = system(&HUGE_BEARINGS);
    let (six, one) = (LtiModel::new(&s, true), LtiModel::new(&s, false));
    for f in [
        100.0, 1000.0, 2275.0, 3000.0, 3910.0, 4550.0, 6825.0, 9100.0, 20000.0,
    ] {
        let (a, b) = (six.response(rad(f), dh()), one.response(rad(f), dh()));
        assert!(
            (a.mesh_force - b.mesh_force).norm() < 0.01 * b.mesh_force.norm(),
            "{f} Hz: {a:?} vs {b:?}"
        );
        assert!((a.dte - b.dte).norm() < 0.01 * b.dte.norm(), "{f} Hz");
        assert!(
            (a.accel_px - b.accel_px).norm() < 0.01 * b.accel_px.norm(),
            "{f} Hz"
        );
        assert!(
            (a.accel_gx - b.accel_gx).norm() < 0.01 * b.accel_gx.norm(),
            "{f} Hz"
        );
    }
}

#[test]
fn accelerations_from_the_force_balance_equal_minus_omega_squared_q() {
    let s = system(&[]);
    let model = LtiModel::new(&s, true);
    let pair = &s.mesh.pair;
    for f in [300.0, 2275.0, 7000.0] {
        let w = rad(f);
        let r = model.response(w, dh());
        let q = &r.q;
        let a_px = -(q[1] + q[2] * pair.base_radius_p) * w * w;
        let a_gx = -(q[4] + q[3] * pair.base_radius_g) * w * w;
        assert!((r.accel_px - a_px).norm() < 1e-6 * a_px.norm());
        assert!((r.accel_gx - a_gx).norm() < 1e-6 * a_gx.norm());
        assert!((r.accel_py.unwrap() + q[0] * w * w).norm() < 1e-6 * r.accel_py.unwrap().norm());
        let dte = q[2] * pair.base_radius_p - q[3] * pair.base_radius_g + q[1] - q[4];
        assert!((r.dte - dte).norm() < 1e-12 * dte.norm());
    }
}

fn gearnoise(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearnoise"))
        .args(args)
        .output()
        .expect("gearnoise runs")
}

#[test]
fn modes_command_prints_the_documented_json() {
    let out = gearnoise(&["modes", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let floats = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let six = floats(&doc["lti_6dof_hz"]);
    assert_eq!(six.len(), 6);
    assert!(six.windows(2).all(|w| w[0] <= w[1]), "{six:?}");
    let expected = natural_frequencies(&system(&[]));
    for (a, b) in six.iter().zip(expected.six_dof_hz) {
        assert!((a - b).abs() <= 1e-9 * b.max(1.0));
    }
    assert_eq!(floats(&doc["lti_1dof_hz"]).len(), 1);
    let shapes = doc["mode_shapes"].as_array().unwrap();
    assert_eq!(shapes.len(), 6);
    assert!(shapes.iter().all(|s| floats(s).len() == 6));
    let coords: Vec<&str> = doc["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(coords, ["y_p", "x_p", "theta_p", "theta_g", "x_g", "y_g"]);
    for key in [
        "coordinate_units",
        "mode_shape_units",
        "energy_fractions",
        "dominant_coordinates",
    ] {
        assert!(doc.get(key).is_some(), "{key}");
    }
    // Every documented key is present, and docs/modes-json.md names every key.
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/modes-json.md"))
        .unwrap();
    for key in doc.as_object().unwrap().keys() {
        assert!(docs.contains(&format!("`{key}`")), "{key} undocumented");
    }

    let table = gearnoise(&["modes", "--set", "friction.mu0=0"]);
    assert!(table.status.success());
    let text = String::from_utf8(table.stdout).unwrap();
    assert!(
        text.contains("rigid-body") && text.contains("1DOF"),
        "{text}"
    );
}

#[test]
fn modes_command_rejects_a_bad_set_with_one_line() {
    for bad in [
        "bearings.pinion.kx_mn_per_m=-1",
        "no.such.parameter=1",
        "friction.mu0",
    ] {
        let out = gearnoise(&["modes", "--set", bad, "--json"]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(out.stdout.is_empty());
    }
}

/// The mode solver's work is bounded: a non-finite mesh stiffness (which no
/// validated parameter set gives) returns NaN frequencies for the three
/// coupled modes at once instead of iterating without end, and the uncoupled
/// ones stay as they were.
#[test]
fn a_non_finite_stiffness_gives_nan_modes_not_a_hang() {
    let mut s = system(&[]);
    let good = SixDofModes::of(&s).omega;
    s.mesh.mean_stiffness = f64::NAN;
    let bad = SixDofModes::of(&s).omega;
    let finite: Vec<f64> = bad.iter().copied().filter(|w| !w.is_nan()).collect();
    assert_eq!(finite.len(), 3, "{bad:?}");
    for w in finite {
        assert!(good.contains(&w), "{w} not in {good:?}");
    }
}
