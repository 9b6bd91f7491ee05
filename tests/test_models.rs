//! The shared test models of `tests/common/test_models.rs` through every solver
//! path (issue 15 item 7): each case's known answer is checked on each path
//! that supports the case, with the agreement measured when the test was
//! written next to each tolerance.
//!
//! Time-domain paths (`Path`): the exact one-cycle propagator by shooting and
//! by transient iteration (`periodic_steady_state`), RK4 step by step by
//! shooting and by transient iteration (`periodic_steady_state_rk4`), the
//! transient `Simulator` from rest on the propagator (`advance`) and step by
//! step (`advance_rk4`), and the benchmark RK4 peer (`Rk4Peer`, the 6DOF LTV
//! with simplified stiffness only). Besides them: the LTI frequency response
//! (`LtiModel::response`, `static_response`), the modes (`SixDofModes`,
//! `natural_frequencies`) and `analysis::analyze_system`.

mod common;

use std::f64::consts::PI;

use common::test_models::{
    all_paths, operating_point, run, FrequencyResponse, Modes, Path, Reference, Spectrum,
    TestModel, HARMONICS, LTI_SINE, MODES, PATHS, REFERENCE, STATIC_LIMIT,
};
use gearnoise::analysis::analyze_system;
use gearnoise::dynamics::lti::{natural_frequencies, Complex, LtiModel, LtiResponse, SixDofModes};
use gearnoise::dynamics::{Channel, GearSystem, Method, OperatingPoint, State, ALL_CHANNELS};

fn rel(a: Complex<f64>, b: Complex<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// The frequency response's value for `ch`.
fn frf_channel(r: &LtiResponse, ch: Channel) -> Complex<f64> {
    let b = r.bearing_forces.unwrap();
    match ch {
        Channel::Dte => r.dte,
        Channel::MeshForce => r.mesh_force,
        Channel::AccelPx => r.accel_px,
        Channel::AccelGx => r.accel_gx,
        Channel::AccelPy => r.accel_py.unwrap(),
        Channel::AccelGy => r.accel_gy.unwrap(),
        Channel::BearingPx => b.px,
        Channel::BearingPy => b.py,
        Channel::BearingGx => b.gx,
        Channel::BearingGy => b.gy,
        Channel::Dh | Channel::Ste => unreachable!("not a frequency-response output"),
    }
}

/// The dynamic outputs, those the frequency response gives (all but the
/// reported Δh and ε).
fn dynamic() -> impl Iterator<Item = Channel> {
    ALL_CHANNELS
        .into_iter()
        .filter(|c| !matches!(c, Channel::Dh | Channel::Ste))
}

/// Static limit, every path: mean DTE = W/k̄, bearing forces −W (pinion X), +W
/// (gear X), 0 along Y, mean accelerations 0, every harmonic 0 (exact up to
/// rounding). A failure means the path's static load, a sign, the mesh
/// stiffness sum or the hand-over of load between pairs is wrong.
/// Measured: means within 4.8e-13 (transients) and 6e-14 (the others),
/// harmonics 1.4e-13 (DFT paths) and 3.9e-8 (Simpson paths) of their scale.
#[test]
fn static_limit_gives_the_static_deflection_on_every_path() {
    let answer = STATIC_LIMIT.answer;
    let mean = answer.mean;
    let system = STATIC_LIMIT.system();
    let torque = operating_point(&STATIC_LIMIT).torque_nm;
    let w = torque / system.mesh.pair.base_radius_p;
    let dte = w / system.mesh.mean_stiffness;
    let accel = w / system.mass_p;
    let expected = [
        (Channel::Dte, dte, dte),
        (Channel::MeshForce, w, w),
        (Channel::BearingPx, -w, w),
        (Channel::BearingGx, w, w),
        (Channel::BearingPy, 0.0, w),
        (Channel::BearingGy, 0.0, w),
        (Channel::AccelPx, 0.0, accel),
        (Channel::AccelPy, 0.0, accel),
        (Channel::AccelGx, 0.0, accel),
        (Channel::AccelGy, 0.0, accel),
    ];
    let runs = all_paths(&STATIC_LIMIT, 256);
    assert_eq!(runs.len(), PATHS.len(), "every path runs the static limit");
    for s in &runs {
        let sampled = matches!(s.path, Path::Simulator | Path::SimulatorRk4 | Path::Peer);
        let harmonics = if sampled {
            answer.harmonics
        } else {
            answer.simpson
        };
        let (mut worst_mean, mut worst_harmonic) = (0.0_f64, 0.0_f64);
        for &(ch, value, scale) in expected.iter().filter(|e| s.channels.contains(&e.0)) {
            let m = (s.at(0, ch).re - value).abs() / scale;
            worst_mean = worst_mean.max(m);
            assert!(
                m < mean,
                "{:?} {ch:?}: mean {} vs {value}",
                s.path,
                s.at(0, ch)
            );
            for n in 1..=HARMONICS {
                let h = s.at(n, ch).norm() / scale;
                worst_harmonic = worst_harmonic.max(h);
                assert!(h < harmonics, "{:?} {ch:?} harmonic {n}: {h:e}", s.path);
            }
        }
        eprintln!(
            "static limit {:?}: mean {worst_mean:.1e}, harmonics {worst_harmonic:.1e}",
            s.path
        );
    }
    // The frequency-response path: the static solution of the LTI.
    let r = LtiModel::loaded(&system, true, torque).static_response(0.0);
    for &(ch, value, scale) in &expected[..6] {
        let m = (frf_channel(&r, ch).re - value).abs() / scale;
        eprintln!("static limit static_response {ch:?}: {m:.1e}");
        assert!(
            m < mean,
            "static_response {ch:?}: {:?} vs {value}",
            frf_channel(&r, ch)
        );
    }
}

/// How far one path is from the exact LTI answer.
#[derive(Debug, Clone, Copy)]
struct FrfError {
    path: Path,
    /// Largest relative difference of harmonic N from (7.4) over the dynamic
    /// outputs and the excitation Δh itself.
    harmonic: f64,
    /// Largest other harmonic 1–5 relative to harmonic N.
    others: f64,
    /// Largest difference of the period-start state from the exact one
    /// (static part plus Re of (7.4)), relative to the dynamic amplitude;
    /// positions and rates apart. Free of any Fourier quadrature.
    state: f64,
}

/// Each path's distance from the frequency response of `model` to
/// Δh = iH e^{iφ} at N ω_m.
fn frf_errors(model: &TestModel<FrequencyResponse>, runs: &[Spectrum]) -> Vec<FrfError> {
    let answer = model.answer;
    let harmonic = answer.harmonic;
    let system = model.system();
    let op = operating_point(model);
    let omega = harmonic as f64 * 2.0 * PI * system.mesh.pair.mesh_frequency_hz(op.speed_rpm);
    let dh = Complex::new(0.0, answer.amplitude_m) * Complex::from_polar(1.0, answer.phase_rad);
    let frf = LtiModel::new(&system, true).response(omega, dh);
    let statics = LtiModel::loaded(&system, true, op.torque_nm).static_response(0.0);
    let pair = &system.mesh.pair;
    let elastic = |q: &[Complex<f64>]| {
        let xi = q[2] * pair.base_radius_p - q[3] * pair.base_radius_g;
        [q[0], q[1], xi, q[4], q[5]]
    };
    let (z, z0) = (elastic(&frf.q), elastic(&statics.q));
    let iw = Complex::new(0.0, omega);
    let exact = State {
        pos: std::array::from_fn(|i| z0[i].re + z[i].re),
        vel: std::array::from_fn(|i| (iw * z[i]).re),
    };
    let max = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max);
    let (pos_scale, vel_scale) = (
        max(&mut z.iter().map(|c| c.norm())),
        max(&mut z.iter().map(|c| (iw * c).norm())),
    );
    runs.iter()
        .map(|s| {
            // The excitation itself, −H sin(2πNΦ + φ), has the amplitude
            // iH e^{iφ} (exact in the DFT of samples; the periodic solvers'
            // Simpson sums carry their O(h⁴) quadrature error).
            let (mut worst, mut others) = (rel(s.at(harmonic, Channel::Dh), dh), 0.0_f64);
            for ch in dynamic() {
                let f = frf_channel(&frf, ch);
                worst = worst.max(rel(s.at(harmonic, ch), f));
                for n in (1..=HARMONICS).filter(|&n| n != harmonic) {
                    others = others.max(s.at(n, ch).norm() / f.norm());
                }
            }
            let pos = max(&mut (0..5).map(|i| (s.start.pos[i] - exact.pos[i]).abs()));
            let vel = max(&mut (0..5).map(|i| (s.start.vel[i] - exact.vel[i]).abs()));
            FrfError {
                path: s.path,
                harmonic: worst,
                others,
                state: (pos / pos_scale).max(vel / vel_scale),
            }
        })
        .collect()
}

/// Single-harmonic undulation on the 6DOF LTI: on every path that runs the LTI
/// (all but the peer), harmonic N of every dynamic output and the period-start
/// state equal (7.4) at N ω_m, the other harmonics vanish, and the mean DTE is
/// the static response. A failure means the time integration, the
/// excitation's sign or phase, the friction or damping terms, or the
/// frequency response disagree.
#[test]
fn lti_single_harmonic_equals_the_frequency_response_on_every_path() {
    let FrequencyResponse {
        tolerance, others, ..
    } = LTI_SINE.answer;
    let runs = all_paths(&LTI_SINE, 256);
    assert_eq!(runs.len(), PATHS.len() - 1, "all but the peer run the LTI");
    for e in frf_errors(&LTI_SINE, &runs) {
        eprintln!("LTI sine {e:?}");
        let path = e.path;
        assert!(e.harmonic < tolerance, "{path:?}: {e:?}");
        assert!(e.state < tolerance, "{path:?}: {e:?}");
        // The periodic solvers' Simpson sums leak the mean (a constant) into
        // the harmonics by ~(2πnh)⁴/180 on the event grid's unequal steps.
        let sampled = matches!(path, Path::Simulator | Path::SimulatorRk4);
        let others = if sampled { others } else { OTHERS_SIMPSON };
        assert!(e.others < others, "{path:?}: {e:?}");
    }
    let system = LTI_SINE.system();
    let torque = operating_point(&LTI_SINE).torque_nm;
    let statics = LtiModel::loaded(&system, true, torque).static_response(0.0);
    for s in &runs {
        let m = (s.at(0, Channel::Dte) - statics.dte).norm() / statics.dte.norm();
        eprintln!(
            "LTI sine {:?}: mean DTE {m:.1e} from the static response",
            s.path
        );
        // Measured: 1.4e-11 to 2.1e-10 (Simulator).
        assert!(
            m < 1e-9,
            "{:?}: mean DTE {} vs {}",
            s.path,
            s.at(0, Channel::Dte),
            statics.dte
        );
    }
}

/// Other harmonics of the LTI sine on the periodic solvers (see above).
/// Measured: 8.9e-6 (the mean DTE and forces are 10–100× harmonic 3).
const OTHERS_SIMPSON: f64 = 3e-5;

/// Halving the step divides each RK4 path's error from the exact frequency
/// response by 2⁴: the period-start state's error on every path. A failure
/// means a path is not fourth order (a stage at the wrong time, a wrong
/// weight, a step of the wrong length).
#[test]
fn halving_the_step_falls_at_fourth_order_on_every_path() {
    // Below 64 steps RK4 is not yet asymptotic at the 6.8 kHz forcing
    // (order 2.8 from 32 to 64); above 256 the transient's 1e-10 stopping
    // rule sets a floor (3.8e-9 at 1024).
    let steps = [64, 128, 256];
    let errors: Vec<Vec<FrfError>> = steps
        .iter()
        .map(|&n| frf_errors(&LTI_SINE, &all_paths(&LTI_SINE, n)))
        .collect();
    for j in 0..errors[0].len() {
        let path = errors[0][j].path;
        let e: Vec<f64> = errors.iter().map(|r| r[j].state).collect();
        let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        eprintln!("{path:?}: state errors {e:?}, orders {orders:.3?}");
        for order in orders {
            // Measured: 3.93 and 3.96 (propagator and RK4 periodic paths),
            // 3.93 and 3.95 (transient), 3.84 and 3.93 (RK4 simulator).
            assert!(
                (3.7..=4.3).contains(&order),
                "{path:?}: order {order:.2} ({e:?})"
            );
        }
    }
}

/// L_px (dB re 20 µPa) of an a_px amplitude with the constant Γ_x.
fn lpx_db(gamma_x_pa_per_g: f64, accel: f64) -> f64 {
    let p_rms = gamma_x_pa_per_g * accel / 9.80665 / 2f64.sqrt();
    20.0 * (p_rms / 20e-6).log10()
}

/// Per channel both compute, the largest difference of the harmonics 1–5 of
/// `a` from those of `b`, relative to `b`'s largest harmonic of the channel.
fn differences(a: &Spectrum, b: &Spectrum) -> Vec<(Channel, f64)> {
    dynamic()
        .filter(|ch| a.channels.contains(ch) && b.channels.contains(ch))
        .filter_map(|ch| {
            let scale = (1..=HARMONICS)
                .map(|n| b.at(n, ch).norm())
                .fold(0.0, f64::max);
            let d = (1..=HARMONICS)
                .map(|n| (a.at(n, ch) - b.at(n, ch)).norm())
                .fold(0.0, f64::max);
            (scale > 0.0).then_some((ch, d / scale))
        })
        .collect()
}

/// The largest difference of the period-start states, relative to `b`'s
/// largest position and rate.
fn state_difference(a: &Spectrum, b: &Spectrum) -> f64 {
    let d = |x: &[f64; 5], y: &[f64; 5]| {
        let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        x.iter()
            .zip(y)
            .fold(0.0_f64, |m, (u, v)| m.max((u - v).abs()))
            / scale
    };
    d(&a.start.pos, &b.start.pos).max(d(&a.start.vel, &b.start.vel))
}

/// What the DFT of 256 samples per cycle allows against the periodic
/// solvers' exact-per-segment Fourier sums at the reference point: Coulomb
/// friction jumps at the pitch point, so μN and with it the accelerations
/// jump (error O(1/steps), largest on a_py, a_gy, which μN alone drives);
/// the mesh force and the rates kink (O(1/steps²)), the DTE is smoother still.
fn dft_tolerance(ch: Channel) -> f64 {
    match ch {
        Channel::Dte => 3e-7,
        Channel::BearingPx | Channel::BearingPy | Channel::BearingGx | Channel::BearingGy => 5e-5,
        Channel::AccelPy | Channel::AccelGy => 3e-2,
        _ => 1e-3,
    }
}

/// [`dft_tolerance`], or the RK4 grid's own error (1e-6 of the largest
/// harmonic) where that is larger: for the Taylor-series simulator against an
/// RK4 path.
fn taylor_tolerance(ch: Channel) -> f64 {
    dft_tolerance(ch).max(1e-6)
}

/// The difference allowed on a channel.
type Allowed = fn(Channel) -> f64;

/// The reference point: every path against the documented DTE and L_px, and
/// the paths against each other, complex amplitude by complex amplitude
/// (relative to the channel's largest harmonic) and period-start state by
/// state. A failure means a path integrates another model than the
/// documented one, or two paths disagree.
///
/// Measured against the printed values: DTE within 0.00498 µm (harmonic 1 is
/// 2.954977 µm, printed 2.95: inside the rounding by 2.3e-5 µm, far more than
/// the paths differ), L_px within 0.0044 dB (periodic paths) and 0.023 dB
/// (sampled paths, harmonic 5, allowed 0.005 dB + its DFT error).
/// Measured path agreement (largest channel): Rk4Shooting 8.0e-14,
/// transients 8.6e-10 (start state 2.0e-10), simulators against the periodic
/// solvers DTE 6.2e-8, bearing forces 1.2e-5, mesh force and X accelerations
/// 4.3e-4, Y accelerations 1.4e-2 (start states 2.2e-12 propagator, 1.1e-8
/// RK4), Simulator vs SimulatorRk4 4.0e-8, Peer vs SimulatorRk4 1.1e-7
/// (start states 1.1e-8).
#[test]
fn reference_point_agrees_on_every_path_with_the_documented_numbers() {
    let Reference {
        dte_um,
        dte_tolerance_um,
        lpx_db: lpx,
        lpx_tolerance_db,
    } = REFERENCE.answer;
    let params = REFERENCE.params();
    let gamma_x = params.f64("acoustics.gamma_x_pa_per_g");
    let runs = all_paths(&REFERENCE, 256);
    assert_eq!(runs.len(), PATHS.len(), "every path runs the reference");
    let by = |p: Path| runs.iter().find(|s| s.path == p).unwrap();
    // (path, against, allowed difference per channel, of the start state)
    let pairs: [(Path, Path, Allowed, f64); 7] = [
        (Path::Rk4Shooting, Path::TableShooting, |_| 1e-12, 1e-12),
        // The transient stops at a 1e-10 change per period.
        (Path::TableTransient, Path::TableShooting, |_| 3e-9, 3e-9),
        (Path::Rk4Transient, Path::TableShooting, |_| 3e-9, 3e-9),
        // (The RK4 simulator's steps also land on the uniform phase grid,
        // not only on equal cuts of each event segment: 1e-8 apart.)
        // (The simulator's default integrator takes Taylor-series steps,
        // converged far below the RK4 grid's own 4.4e-7 at 256 steps.)
        (Path::Simulator, Path::TableShooting, taylor_tolerance, 1e-6),
        (Path::SimulatorRk4, Path::TableShooting, dft_tolerance, 1e-7),
        // The same samples: no DFT error between these.
        (Path::Simulator, Path::SimulatorRk4, |_| 1e-6, 1e-6),
        (Path::Peer, Path::SimulatorRk4, |_| 5e-7, 1e-7),
    ];
    for (a, b, allowed, state) in pairs {
        let (sa, sb) = (by(a), by(b));
        for (ch, d) in differences(sa, sb) {
            eprintln!("reference {a:?} vs {b:?} {ch:?}: {d:.2e}");
            assert!(d < allowed(ch), "{a:?} vs {b:?} {ch:?}: {d:e}");
        }
        let d = state_difference(sa, sb);
        eprintln!("reference {a:?} vs {b:?} start state: {d:.2e}");
        assert!(d < state, "{a:?} vs {b:?}: start states differ by {d:e}");
    }
    for s in &runs {
        let sampled = matches!(s.path, Path::Simulator | Path::SimulatorRk4);
        let a_max = (1..=HARMONICS)
            .map(|n| s.at(n, Channel::AccelPx).norm())
            .fold(0.0, f64::max);
        for n in 1..=HARMONICS {
            // A sampled a_px carries its DFT error (relative to the largest
            // harmonic) on top of the printed rounding.
            let a_n = s.at(n, Channel::AccelPx).norm();
            let lpx_tolerance = if sampled {
                let dft = dft_tolerance(Channel::AccelPx) * a_max / a_n;
                lpx_tolerance_db + 20.0 * (1.0 + dft).log10()
            } else {
                lpx_tolerance_db
            };
            let d = s.at(n, Channel::Dte).norm() * 1e6;
            eprintln!(
                "reference {:?} n={n}: DTE {:+.6} µm, L_px {:+.4} dB from printed",
                s.path,
                d - dte_um[n - 1],
                lpx_db(gamma_x, s.at(n, Channel::AccelPx).norm()) - lpx[n - 1]
            );
            assert!(
                (d - dte_um[n - 1]).abs() < dte_tolerance_um,
                "{:?} DTE harmonic {n}: {d} µm vs {}",
                s.path,
                dte_um[n - 1]
            );
            if s.channels.contains(&Channel::AccelPx) {
                let l = lpx_db(gamma_x, s.at(n, Channel::AccelPx).norm());
                assert!(
                    (l - lpx[n - 1]).abs() < lpx_tolerance,
                    "{:?} L_px harmonic {n}: {l} dB vs {}",
                    s.path,
                    lpx[n - 1]
                );
            }
        }
    }
    // `analysis::analyze_system` (what `gearnoise analyze` and docs print), both methods.
    let system = REFERENCE.system();
    for method in [Method::Shooting, Method::Transient] {
        let report = analyze_system(&system, &params, method).unwrap();
        for (row, (&d, &l)) in report.harmonics.iter().zip(dte_um.iter().zip(&lpx)) {
            assert!(
                (row.dte_um - d).abs() < dte_tolerance_um,
                "{method:?} {row:?}"
            );
            let x = row.spl_db.as_ref().unwrap().x;
            assert!(
                (x - l).abs() < lpx_tolerance_db,
                "{method:?} L_px {x} vs {l}"
            );
        }
    }
}

/// Natural frequencies: the modes against the documented values, and the
/// peaks of a lightly damped steady response (the propagator's shooting
/// solution under a sinusoidal undulation, the speed swept through each mode)
/// at the X-torsion modes, the pinion's Y mode and the 1DOF mode. A failure
/// means the mass, stiffness or mesh direction of the LTI differ from those
/// the time integration uses, or the modes are wrong.
/// Measured: modes within 0.0037 Hz of the printed values (629.8176,
/// 739.0430, 954.1004, 1215.5063, 5094.2469; 1DOF 3910.8690 Hz); peaks
/// within 2.5e-5 (1DOF, the isolated-mode value) to 1.9e-4 (1215.5 Hz).
#[test]
fn response_peaks_sit_at_the_documented_natural_frequencies() {
    let Modes {
        six_dof_hz,
        one_dof_hz,
        tolerance_hz,
        peak,
    } = MODES.answer;
    let system = MODES.system();
    let omega = SixDofModes::of(&system).omega;
    for (r, (&w, &f)) in omega.iter().zip(&six_dof_hz).enumerate() {
        let hz = w / (2.0 * PI);
        eprintln!("mode {r}: {hz:.4} Hz vs printed {f} Hz");
        assert!((hz - f).abs() < tolerance_hz, "mode {r}: {hz} Hz vs {f} Hz");
    }
    let one = natural_frequencies(&system).one_dof_hz[0];
    eprintln!("1DOF: {one:.4} Hz vs printed {one_dof_hz} Hz");
    assert!(
        (one - one_dof_hz).abs() < tolerance_hz,
        "1DOF {one} Hz vs {one_dof_hz} Hz"
    );
    // The X-torsion modes 1, 4, 5 in a_px. Without friction nothing drives
    // the Y modes 2, 3; with the LTI's constant friction μ0 N drives them, and
    // mode 3 (y_p) peaks in a_py. (Mode 2, y_g, is cancelled in a_gy by an
    // antiresonance of N at k_gx/m_g = k_gy/m_g, see tests/lti.rs.)
    let coulomb = "friction.model=coulomb";
    for (model, f_r, harmonic, friction, ch) in [
        ("6dof-lti", six_dof_hz[1], 1, "", Channel::AccelPx),
        ("6dof-lti", six_dof_hz[3], 1, coulomb, Channel::AccelPy),
        ("6dof-lti", six_dof_hz[4], 1, "", Channel::AccelPx),
        ("6dof-lti", six_dof_hz[5], 2, "", Channel::AccelPx),
        ("1dof-lti", one_dof_hz, 1, "", Channel::AccelPx),
    ] {
        let f = response_peak(&[model, friction], f_r, harmonic, ch);
        let d = (f - f_r).abs() / f_r;
        eprintln!("{model} {ch:?}: peak {f:.3} Hz vs mode {f_r} Hz ({d:.1e})");
        assert!(
            d < peak,
            "{model} {ch:?}: response peak {f} Hz vs mode {f_r} Hz"
        );
    }
}

/// The frequency (Hz) of the largest |a_px| of the steady response to a
/// sinusoidal undulation of `harmonic`, searched within ±3 % of `f_r` by
/// golden section over the speed.
fn response_peak(sets: &[&str; 2], f_r: f64, harmonic: usize, ch: Channel) -> f64 {
    let mut p = MODES.params();
    let [model, friction] = sets;
    for s in [
        format!("analysis.model={model}"),
        "undulation.pinion.kind=sinusoidal".into(),
        format!("undulation.pinion.harmonic={harmonic}"),
    ] {
        p.apply_set(&s).unwrap();
    }
    if !friction.is_empty() {
        p.apply_set(friction).unwrap();
    }
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let torque_nm = p.f64("operating.torque_nm");
    let response = |f: f64| {
        let f_m = f / harmonic as f64;
        let op = OperatingPoint {
            speed_rpm: f_m * 60.0 / 28.0,
            torque_nm,
        };
        run(Path::TableShooting, &system, op, 256)
            .unwrap()
            .at(harmonic, ch)
            .norm()
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (0.97 * f_r, 1.03 * f_r);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (response(c), response(d));
    for _ in 0..40 {
        if fc > fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - g * (b - a);
            fc = response(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + g * (b - a);
            fd = response(d);
        }
    }
    0.5 * (a + b)
}
