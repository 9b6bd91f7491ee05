//! The varying-speed integration (issue 16): the RK4 benchmark peer integrates
//! the same model as the simulator; the accuracy of the default grid on the
//! run-up fixture against a converged reference, and its order of convergence.

use gearnoise::config::ParamSet;
use gearnoise::dynamics::equations::{XI, X_G, X_P, Y_G, Y_P};
use gearnoise::dynamics::peer::{PeerPiece, PeerState, Rk4Peer};
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::GearSystem;
use gearnoise::ros::{HarmonicSpl, VibrationBlock};
use gearnoise::session::recorded_params::apply_recorded_from;
use gearnoise::session::replay::replay_bag;
use gearnoise::session::Output;

/// The elastic state [y_p, x_p, ξ, x_g, y_g] of a peer state.
fn elastic(system: &GearSystem, x: &PeerState) -> [f64; 5] {
    let pair = &system.mesh.pair;
    let xi = pair.base_radius_p * x[2] - pair.base_radius_g * x[3];
    [x[0], x[1], xi, x[4], x[5]]
}

/// Simulator and peer from rest over the same drive (`seconds` at a linear
/// course), then the largest difference of the elastic coordinates relative
/// to the largest coordinate.
fn peer_vs_simulator(drive: DriveRamp, seconds: f64, peer_steps: usize) -> f64 {
    let system = GearSystem::from_params(&ParamSet::nasa_glenn().typed()).unwrap();
    let sim = Simulator::new(&system, 256);
    let mut state = SimState::default();
    let dt = 1.0 / 51_200.0;
    let samples = (seconds / dt).round() as usize;
    sim.advance(&mut state, &drive, dt, samples, |_| {});
    let peer = Rk4Peer::new(&system, peer_steps).unwrap();
    let (mut x, mut phase) = (PeerState::zeros(), 0.0);
    let piece = PeerPiece {
        seconds: samples as f64 * dt,
        speed_start_rpm: drive.speed_start_rpm,
        speed_end_rpm: drive.speed_end_rpm,
        torque_start_nm: drive.torque_start_nm,
        torque_end_nm: drive.torque_end_nm,
    };
    peer.run(&mut x, &mut phase, &[piece]);
    assert!(
        (phase - state.phase).abs() < 1e-9,
        "{phase} vs {}",
        state.phase
    );
    let ours = state.state.pos;
    let theirs = elastic(&system, &x);
    let scale = ours.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    [Y_P, X_P, XI, X_G, Y_G]
        .iter()
        .map(|&r| (ours[r] - theirs[r]).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn rk4_peer_integrates_the_simulators_model_at_held_speed() {
    let err = peer_vs_simulator(DriveRamp::constant(4875.0, 22.6), 0.03, 256);
    assert!(err < 1e-6, "relative difference {err:e}");
}

#[test]
fn rk4_peer_integrates_the_simulators_model_on_a_ramp() {
    let drive = DriveRamp {
        speed_start_rpm: 1000.0,
        speed_end_rpm: 3000.0,
        torque_start_nm: 22.6,
        torque_end_nm: 45.2,
    };
    let err = peer_vs_simulator(drive, 0.03, 256);
    assert!(err < 1e-5, "relative difference {err:e}");
}

#[test]
fn rk4_peer_refuses_what_it_does_not_model() {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("mesh.stiffness.model=analytical").unwrap();
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let e = Rk4Peer::new(&system, 128).unwrap_err();
    assert!(e.to_string().contains("mesh.stiffness.model"), "{e}");
}

/// The outputs of a replay of `bags/runup` on its recorded parameters with `sets` over them.
fn runup_outputs(sets: &[&str]) -> (Vec<VibrationBlock>, Vec<HarmonicSpl>) {
    let bag = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("bags/runup");
    let mut p = ParamSet::nasa_glenn();
    apply_recorded_from(&mut p, &bag).unwrap();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    let (mut blocks, mut reports) = (Vec::new(), Vec::new());
    replay_bag(
        &bag,
        None,
        &p,
        |e| match &e.output {
            Output::Vibration(v) => blocks.push(v.clone()),
            Output::Harmonics(h) => reports.push(h.clone()),
            // The run-up fixture records no measured stream: no comparisons.
            Output::Comparison(_) => {}
        },
        |_, _| {},
    )
    .unwrap();
    (blocks, reports)
}

/// One channel of a VibrationBlock.
type Pick = fn(&VibrationBlock) -> &Vec<f64>;

/// The VibrationBlock channels of a run, each one series over the run.
fn channels(blocks: &[VibrationBlock]) -> Vec<(&'static str, Vec<f64>)> {
    let pick: [(&str, Pick); 9] = [
        ("accel_px", |b| &b.accel_px),
        ("accel_py", |b| &b.accel_py),
        ("accel_gx", |b| &b.accel_gx),
        ("accel_gy", |b| &b.accel_gy),
        ("bearing_force_px", |b| &b.bearing_force_px),
        ("bearing_force_py", |b| &b.bearing_force_py),
        ("bearing_force_gx", |b| &b.bearing_force_gx),
        ("bearing_force_gy", |b| &b.bearing_force_gy),
        ("dte_um", |b| &b.dte_um),
    ];
    pick.iter()
        .map(|(name, f)| {
            (
                *name,
                blocks.iter().flat_map(|b| f(b).iter().copied()).collect(),
            )
        })
        .collect()
}

/// Per channel, the largest sample difference of `run` from `reference`
/// relative to the reference's rms.
fn sample_errors(run: &[VibrationBlock], reference: &[VibrationBlock]) -> Vec<(&'static str, f64)> {
    assert_eq!(run.len(), reference.len(), "block counts");
    channels(run)
        .into_iter()
        .zip(channels(reference))
        .map(|((name, a), (_, b))| {
            assert_eq!(a.len(), b.len(), "{name} sample counts");
            let rms = (b.iter().map(|v| v * v).sum::<f64>() / b.len() as f64).sqrt();
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            (name, worst / rms)
        })
        .collect()
}

/// The largest difference of any finite harmonic level (x, y, min, max) of
/// any report, dB.
fn level_error(run: &[HarmonicSpl], reference: &[HarmonicSpl]) -> f64 {
    assert_eq!(run.len(), reference.len(), "report counts");
    let mut worst = 0.0_f64;
    for (a, b) in run.iter().zip(reference) {
        assert_eq!(a.harmonics.len(), b.harmonics.len());
        for (x, y) in a.harmonics.iter().zip(&b.harmonics) {
            for (u, v) in [
                (x.spl_px_db, y.spl_px_db),
                (x.spl_py_db, y.spl_py_db),
                (x.spl_min_db, y.spl_min_db),
                (x.spl_max_db, y.spl_max_db),
            ] {
                if u.is_finite() || v.is_finite() {
                    worst = worst.max((u - v).abs());
                }
            }
        }
    }
    worst
}

/// The converged reference of the run-up: 4× the default steps per cycle
/// (RK4 errors 256× smaller) and the same step limit.
const REFERENCE: &str = "analysis.steps_per_cycle=1024";

#[test]
fn default_accuracy_on_the_run_up_is_within_the_stated_bound() {
    let (blocks, reports) = runup_outputs(&[]);
    let (ref_blocks, ref_reports) = runup_outputs(&[REFERENCE]);
    assert!(
        reports.len() >= 5 && blocks.len() == 100,
        "{} reports",
        reports.len()
    );
    let db = level_error(&reports, &ref_reports);
    println!("largest harmonic level difference: {db:.2e} dB");
    assert!(
        db < 0.01,
        "harmonic levels differ by {db} dB from the reference"
    );
    for (name, e) in sample_errors(&blocks, &ref_blocks) {
        println!("{name}: largest sample difference {e:.2e} of the rms");
        assert!(
            e < 1e-4,
            "{name}: samples differ by {e:e} of the rms from the reference"
        );
    }
}

#[test]
fn run_up_error_falls_at_fourth_order_when_the_grid_is_refined() {
    // With a step limit above the longest step (16.7 µs at 128 steps per
    // cycle and 1000 rpm; the stability bound of the reference is 43.8 µs),
    // so that steps_per_cycle alone sets the grid.
    // (The RK4 paths: the Taylor-series integrator's steps do not depend on the grid.)
    let free = "analysis.max_step_us=40";
    let rk4 = "analysis.integrator=rk4";
    let (reference, _) = runup_outputs(&["analysis.steps_per_cycle=2048", free, rk4]);
    let errors: Vec<f64> = [128, 256, 512]
        .iter()
        .map(|n| {
            let (run, _) = runup_outputs(&[&format!("analysis.steps_per_cycle={n}"), free, rk4]);
            let e = sample_errors(&run, &reference);
            e.iter().map(|(_, v)| *v).fold(0.0, f64::max)
        })
        .collect();
    println!("largest sample error at 128, 256, 512 steps per cycle: {errors:?}");
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (3.5..=4.5).contains(&order),
            "observed order {order:.2} (errors {errors:?}), expected 4"
        );
    }
}
