//! The transient simulator against the periodic steady state, and its determinism.

mod common;

use common::test_models::worst_relative_to_peak;
use gearnoise::acoustics::spectrum::single_sided_spectrum;
use gearnoise::config::ParamSet;
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::{
    periodic_steady_state, Channel, GearSystem, Method, OperatingPoint, SolverSettings,
};

fn params() -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    // Smooth friction keeps the outputs continuous, so the FFT of samples is exact enough.
    p.apply_set("friction.model=smoothed_coulomb").unwrap();
    p
}

#[test]
fn transient_simulation_settles_on_the_periodic_steady_state() {
    let p = params();
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let (rpm, torque) = (4875.0, 22.6);
    let f_m = system.mesh.pair.mesh_frequency_hz(rpm);
    let per_cycle = 256;
    let dt = 1.0 / (f_m * per_cycle as f64);
    let sim = Simulator::new(&system, 256);
    let mut state = SimState::default();
    let drive = DriveRamp::constant(rpm, torque);
    // Settle for 600 mesh cycles, then record 8.
    sim.advance(&mut state, &drive, dt, 600 * per_cycle, |_| {});
    let mut samples: Vec<[f64; 12]> = Vec::new();
    sim.advance(&mut state, &drive, dt, 8 * per_cycle, |y| samples.push(*y));
    let op = OperatingPoint {
        speed_rpm: rpm,
        torque_nm: torque,
    };
    let settings = SolverSettings::new(256, 5, 1);
    let steady = periodic_steady_state(&system, op, 1, &settings, Method::Shooting).unwrap();
    for ch in [
        Channel::Dte,
        Channel::AccelPx,
        Channel::AccelGy,
        Channel::BearingPx,
        Channel::BearingPy,
    ] {
        let series: Vec<f64> = samples.iter().map(|y| y[ch as usize]).collect();
        let spec = single_sided_spectrum(&series);
        for n in 1..=5 {
            let a = spec[8 * n].norm();
            let b = steady.spectrum.coeffs[n][ch as usize].norm();
            let db = 20.0 * (a / b).log10();
            assert!(
                db.abs() < 0.01,
                "{ch:?} harmonic {n}: transient {a} vs steady {b} ({db} dB)"
            );
        }
    }
}

#[test]
fn same_inputs_give_the_same_outputs_whatever_the_block_split() {
    // Bit-identical for the same split (the model is deterministic); across different
    // splits each channel agrees to TOLERANCE of its largest magnitude, not to the bit: a
    // block long enough for the propagator takes that path, a short one RK4, and the two
    // differ by their truncation errors.
    // Measured worst: 7.2e-6 (ten 100-sample blocks, all RK4, against the propagator's
    // 512-sample blocks), i.e. below 1e-4 dB in any level.
    const TOLERANCE: f64 = 2e-5;
    let p = ParamSet::nasa_glenn();
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let dt = 1.0 / 51_200.0;
    let held = |rpm: f64| DriveRamp {
        speed_start_rpm: rpm,
        speed_end_rpm: rpm,
        torque_start_nm: 22.6,
        torque_end_nm: 22.6,
    };
    // 1024 samples at a held speed, then 1024 more at another, advanced in blocks of
    // different sizes (each block a fresh `advance` call on the carried state).
    let run = |split: &[usize]| {
        let sim = Simulator::new(&system, 256);
        let mut s = SimState::default();
        let mut out = Vec::new();
        for rpm in [1000.0, 1100.0] {
            assert_eq!(split.iter().sum::<usize>(), 1024);
            for &n in split {
                sim.advance(&mut s, &held(rpm), dt, n, |y| out.push(*y));
            }
        }
        (s, out)
    };
    let reference = run(&[512, 512]);
    let again = run(&[512, 512]);
    assert_eq!(again.0, reference.0);
    assert_eq!(again.1, reference.1);
    assert_eq!(reference.1.len(), 2048);
    assert!(reference.1.iter().all(|y| y.iter().all(|v| v.is_finite())));
    let tens: Vec<usize> = [100; 10].into_iter().chain([24]).collect();
    for split in [&[1024][..], &[256, 256, 512], &[1, 511, 300, 212], &tens] {
        let other = run(split);
        // Time and mesh phase are sums over the blocks: equal to rounding.
        let (t, phase) = (other.0.time, other.0.phase);
        assert!(
            (t - reference.0.time).abs() <= 1e-12,
            "split {split:?}: t {t}"
        );
        assert!(
            (phase - reference.0.phase).abs() <= 1e-9,
            "split {split:?}: {phase}"
        );
        assert_eq!(other.1.len(), reference.1.len());
        let w = worst_relative_to_peak(&other.1, &reference.1);
        eprintln!("split {split:?}: worst relative difference {w:e}");
        assert!(
            w <= TOLERANCE,
            "split {split:?}: outputs differ by {w:e} of their scale"
        );
    }
}

#[test]
fn mesh_phase_follows_the_speed_ramp() {
    let p = ParamSet::nasa_glenn();
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let sim = Simulator::new(&system, 64);
    let mut s = SimState::default();
    let drive = DriveRamp {
        speed_start_rpm: 1000.0,
        speed_end_rpm: 5000.0,
        torque_start_nm: 22.6,
        torque_end_nm: 45.2,
    };
    let (dt, n) = (1e-4, 1000);
    sim.advance(&mut s, &drive, dt, n, |_| {});
    // Φ = z_p/60 ∫ rpm dt = 28/60 · mean rpm · T.
    let expected = 28.0 / 60.0 * 3000.0 * 0.1;
    assert!(
        (s.phase - expected).abs() < 1e-9,
        "{} vs {expected}",
        s.phase
    );
    assert!((s.time - 0.1).abs() < 1e-15);
}

/// Far into a run (10⁵ mesh cycles is ~40 s at 3000 rpm) the phase k + τ̄ of
/// an event no longer holds τ̄ to 1e-12 cycles; stepping onto each event must
/// still move on past it (it once found the same event again, with a zero
/// step, forever).
#[test]
fn ramps_step_past_events_far_into_a_run() {
    let p = ParamSet::nasa_glenn();
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let sim = Simulator::new(&system, 256);
    let events = gearnoise::dynamics::grid::cycle_events(&system.mesh);
    let dt = 1.0 / 25_600.0;
    let drive = DriveRamp {
        speed_start_rpm: 3000.0,
        speed_end_rpm: 3001.0,
        torque_start_nm: 45.2,
        torque_end_nm: 45.2,
    };
    let mut steps = 0;
    for k in [16_384.0, 65_537.0, 100_000.0, 123_457.0, 1_000_003.0] {
        for &e in &events {
            let mut s = SimState {
                phase: k + e - 1e-6,
                ..SimState::default()
            };
            let mut n = 0;
            sim.advance(&mut s, &drive, dt, 4, |_| n += 1);
            assert_eq!(n, 4);
            assert!(s.phase > k + e, "{k} + {e}");
            steps += 1;
        }
    }
    assert_eq!(steps, 5 * events.len());
}

/// `advance_phased` hands each sample the mesh phase of the closed form
/// Φ(t) = Φ0 + z_p/60 · (n0 t + ½ ṅ t²) (rpm, s) with exactly the outputs
/// `advance` gives, on a ramp (speed-ramp path) and at held speed (propagator path).
#[test]
fn phased_advance_hands_each_sample_its_mesh_phase() {
    let p = ParamSet::nasa_glenn();
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let sim = Simulator::new(&system, 64);
    let ramp = DriveRamp {
        speed_start_rpm: 1000.0,
        speed_end_rpm: 5000.0,
        torque_start_nm: 22.6,
        torque_end_nm: 45.2,
    };
    let held = DriveRamp::constant(4875.0, 45.2);
    let (dt, n) = (1e-4, 1000);
    for drive in [ramp, held] {
        let (mut plain, mut phased) = (SimState::default(), SimState::default());
        // Start off zero phase, so Φ0 counts.
        sim.advance(&mut plain, &held, dt, 37, |_| {});
        sim.advance(&mut phased, &held, dt, 37, |_| {});
        let phase0 = phased.phase;
        let mut expected_outputs = Vec::new();
        sim.advance(&mut plain, &drive, dt, n, |y| expected_outputs.push(*y));
        let (mut outputs, mut phases) = (Vec::new(), Vec::new());
        sim.advance_phased(&mut phased, &drive, dt, n, |phase, y| {
            phases.push(phase);
            outputs.push(*y);
        });
        assert_eq!(outputs, expected_outputs);
        assert_eq!(phases.len(), n);
        let rate = (drive.speed_end_rpm - drive.speed_start_rpm) / (n as f64 * dt);
        for (k, &phase) in phases.iter().enumerate() {
            let t = k as f64 * dt;
            let want = phase0 + 28.0 / 60.0 * (drive.speed_start_rpm * t + 0.5 * rate * t * t);
            assert!((phase - want).abs() < 1e-9, "sample {k}: {phase} vs {want}");
        }
        assert_eq!(plain.phase, phased.phase);
    }
}
