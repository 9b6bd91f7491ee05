//! Accuracy of the varying-speed paths on the run-up fixture (issue 16 item 3):
//! replays of `bags/runup` at the defaults, with the Taylor-series integrator
//! (`analysis.integrator = taylor`, the default) and with the RK4 paths
//! (`rk4`), against a converged RK4 reference run (`analysis.steps_per_cycle =
//! 1024`, `analysis.max_step_us = 1`) of the same bag. Every VibrationBlock
//! sample must lie within 1e-4 of its channel's rms of the reference, and
//! every harmonic level of every HarmonicSpl report within 0.01 dB; the RK4
//! error must fall as RK4's order predicts when the grid is refined, and the
//! two independent methods must agree to far better than the promise.

use std::path::Path;

use gearnoise::config::ParamSet;
use gearnoise::session::replay::{open_for_replay, replay_timed};
use gearnoise::session::{Emitted, Output};

/// The outputs of one replay: VibrationBlock channels concatenated (accel
/// px, py, gx, gy, bearing px, py, gx, gy, dte) and every harmonic level
/// (SPL px/py in dB) in report order.
struct Run {
    channels: Vec<Vec<f64>>,
    levels_db: Vec<f64>,
}

fn replay(sets: &[&str]) -> Run {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bag = root.join("bags/runup");
    let mut params = ParamSet::nasa_glenn();
    params
        .apply_file(&root.join("bags/runup.yaml"))
        .expect("fixture parameters");
    for s in sets {
        params.apply_set(s).expect("valid parameter");
    }
    let reader = open_for_replay(&bag).expect("fixture bag");
    let mut run = Run {
        channels: vec![Vec::new(); 9],
        levels_db: Vec::new(),
    };
    replay_timed(
        &reader,
        &bag,
        None,
        &params,
        None,
        |e: &Emitted| match &e.output {
            Output::Vibration(v) => {
                let chans = [
                    &v.accel_px,
                    &v.accel_py,
                    &v.accel_gx,
                    &v.accel_gy,
                    &v.bearing_force_px,
                    &v.bearing_force_py,
                    &v.bearing_force_gx,
                    &v.bearing_force_gy,
                    &v.dte_um,
                ];
                for (dst, src) in run.channels.iter_mut().zip(chans) {
                    dst.extend_from_slice(src);
                }
            }
            Output::Harmonics(h) => {
                for l in &h.harmonics {
                    run.levels_db.extend([l.spl_px_db, l.spl_py_db]);
                }
            }
            Output::Comparison(_) => {}
        },
        |_, _| {},
    )
    .expect("replay of the fixture");
    run
}

/// Largest |a − b| of each channel over the reference's rms, and the largest
/// level difference in dB.
fn errors(run: &Run, reference: &Run) -> (f64, f64) {
    let mut worst = 0.0_f64;
    for (a, b) in run.channels.iter().zip(&reference.channels) {
        assert_eq!(a.len(), b.len(), "same samples");
        let rms = (b.iter().map(|v| v * v).sum::<f64>() / b.len() as f64).sqrt();
        let max = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        worst = worst.max(max / rms);
    }
    assert_eq!(run.levels_db.len(), reference.levels_db.len());
    assert!(!reference.levels_db.is_empty(), "the fixture gives reports");
    let db = run
        .levels_db
        .iter()
        .zip(&reference.levels_db)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    (worst, db)
}

const RK4: &str = "analysis.integrator=rk4";

#[test]
fn both_integrators_are_within_the_stated_accuracy_of_a_converged_run() {
    let reference = replay(&[
        RK4,
        "analysis.steps_per_cycle=1024",
        "analysis.max_step_us=1",
    ]);
    for (name, sets) in [("taylor (default)", &[][..]), ("rk4", &[RK4][..])] {
        let run = replay(sets);
        let (samples, levels) = errors(&run, &reference);
        println!("{name} vs converged rk4: samples {samples:.3e} of rms, levels {levels:.3e} dB");
        assert!(samples < 1e-4, "{name}: samples off by {samples:e} of rms");
        assert!(levels < 0.01, "{name}: levels off by {levels} dB");
    }
}

#[test]
fn the_taylor_series_and_a_fine_rk4_agree_to_far_better_than_the_promise() {
    // RK4 at 0.5 µs is within ~5e-9 of rms of the exact solution (h⁴ from
    // 4.5e-5 at 5 µs); the Taylor steps' local error is ~1e-10.
    let reference = replay(&[
        RK4,
        "analysis.steps_per_cycle=2048",
        "analysis.max_step_us=0.5",
    ]);
    let (samples, levels) = errors(&replay(&[]), &reference);
    println!("taylor vs rk4 at 0.5 µs: samples {samples:.3e} of rms, levels {levels:.3e} dB");
    assert!(samples < 1e-6, "samples off by {samples:e} of rms");
    assert!(levels < 1e-4, "levels off by {levels} dB");
}

#[test]
fn the_rk4_error_falls_with_the_fourth_power_of_the_step() {
    let reference = replay(&[
        RK4,
        "analysis.steps_per_cycle=2048",
        "analysis.max_step_us=0.5",
    ]);
    let coarse = replay(&[
        RK4,
        "analysis.steps_per_cycle=128",
        "analysis.max_step_us=8",
    ]);
    let fine = replay(&[
        RK4,
        "analysis.steps_per_cycle=256",
        "analysis.max_step_us=4",
    ]);
    let (e_coarse, _) = errors(&coarse, &reference);
    let (e_fine, _) = errors(&fine, &reference);
    let order = (e_coarse / e_fine).log2();
    println!("errors {e_coarse:.3e} (h) and {e_fine:.3e} (h/2): observed order {order:.2}");
    assert!(
        (3.0..5.5).contains(&order),
        "observed order {order:.2}, RK4 predicts 4"
    );
}
