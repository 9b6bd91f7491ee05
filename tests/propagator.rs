//! The exact one-cycle propagator paths against the step-by-step RK4 paths:
//! periodic steady state (shooting and transient) and the transient simulator,
//! including speed and torque changes between blocks and per-tooth undulation.

use std::sync::Arc;

use gearnoise::config::ParamSet;
use gearnoise::dynamics::periodic::periodic_steady_state_rk4;
use gearnoise::dynamics::propagator::{CycleTable, ToothBasis};
use gearnoise::dynamics::simulator::{DriveRamp, Integrator, SimState, Simulator};
use gearnoise::dynamics::stage_grid::StageGrid;
use gearnoise::dynamics::{
    periodic_steady_state, GearSystem, Method, OperatingPoint, PeriodicSolution, SolverSettings,
    ALL_CHANNELS, CHANNELS,
};
use gearnoise::gear::rpm_to_rad_per_s;

fn params(sets: &[&str]) -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    p
}

const RANDOM: &[&str] = &[
    "undulation.pinion.kind=random_phase",
    "undulation.pinion.amplitude_um=1.0",
];

/// The configurations every transient path is checked on.
const CASES: &[(&str, &[&str])] = &[
    ("reference", &[]),
    ("random_phase", RANDOM),
    (
        "1dof sinusoidal",
        &[
            "analysis.model=1dof-ltv",
            "undulation.pinion.kind=sinusoidal",
        ],
    ),
    ("tip relief", &["gear.tip_relief.amount_um=10"]),
];

fn steady(p: &ParamSet, method: Method, rk4: bool) -> PeriodicSolution {
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let cycles = if system.mesh.pinion_surface.is_uniform() && system.mesh.gear_surface.is_uniform()
    {
        1
    } else {
        system.mesh.pair.hunting_cycles()
    };
    let op = OperatingPoint {
        speed_rpm: p.f64("operating.speed_rpm"),
        torque_nm: p.f64("operating.torque_nm"),
    };
    let settings = SolverSettings::new(p.int("analysis.steps_per_cycle") as usize, 5, cycles);
    if rk4 {
        periodic_steady_state_rk4(&system, op, cycles, &settings, method).unwrap()
    } else {
        periodic_steady_state(&system, op, cycles, &settings, method).unwrap()
    }
}

/// Largest difference of the spectra per channel, relative to the channel's
/// largest non-mean coefficient.
fn spectrum_difference(a: &PeriodicSolution, b: &PeriodicSolution) -> f64 {
    let mut worst: f64 = 0.0;
    for ch in 0..CHANNELS {
        let scale = a.spectrum.coeffs[1..]
            .iter()
            .map(|c| c[ch].norm())
            .fold(0.0, f64::max);
        if scale < 1e-30 {
            continue;
        }
        for (x, y) in a.spectrum.coeffs.iter().zip(&b.spectrum.coeffs).skip(1) {
            worst = worst.max((x[ch] - y[ch]).norm() / scale);
        }
    }
    worst
}

#[test]
fn table_steady_state_matches_rk4_steady_state() {
    for (name, sets) in [
        ("reference", &[][..]),
        ("random_phase", RANDOM),
        ("1dof", &["analysis.model=1dof-ltv"][..]),
        (
            "lti",
            &[
                "analysis.model=6dof-lti",
                "undulation.pinion.kind=sinusoidal",
            ][..],
        ),
        (
            "ste excitation",
            &["excitation=ste", "undulation.pinion.kind=periodic"][..],
        ),
        // (Freezing all three leaves nothing time-varying: no harmonics to compare.)
        ("frozen", &["analysis.freeze=[friction, moment_arm]"][..]),
        (
            "xu_ehl tip relief",
            &[
                "friction.model=xu_ehl",
                "gear.tip_relief.amount_um=10",
                "undulation.gear.kind=random_height",
            ][..],
        ),
    ] {
        let p = params(sets);
        for method in [Method::Shooting, Method::Transient] {
            let fast = steady(&p, method, false);
            let slow = steady(&p, method, true);
            let d = spectrum_difference(&fast, &slow);
            eprintln!("{name} {method:?}: relative spectrum difference {d:.2e}");
            assert!(d < 1e-8, "{name} {method:?}: {d}");
            assert!(
                (fast.floquet_max - slow.floquet_max).abs() < 1e-6 || method == Method::Transient
            );
        }
    }
}

#[test]
fn contact_loss_keeps_the_rk4_steady_state() {
    let p = params(&["analysis.contact_loss=true"]);
    let fast = steady(&p, Method::Transient, false);
    let slow = steady(&p, Method::Transient, true);
    assert_eq!(fast, slow);
}

/// Run `blocks` with the default (propagator) path and the RK4 reference path;
/// the largest difference per channel relative to the channel's peak.
fn transient_difference(
    p: &ParamSet,
    blocks: &[DriveRamp],
    samples: usize,
    steps_per_cycle: usize,
) -> f64 {
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let sim = Simulator::new(&system, steps_per_cycle).with_integrator(Integrator::Rk4);
    let dt = 1.0 / 51_200.0;
    let run = |reference: bool| {
        let mut s = SimState::default();
        let mut out = Vec::new();
        for b in blocks {
            if reference {
                sim.advance_rk4(&mut s, b, dt, samples, |_, y| out.push(*y));
            } else {
                sim.advance(&mut s, b, dt, samples, |y| out.push(*y));
            }
        }
        (s, out)
    };
    let (fast, slow) = (run(false), run(true));
    assert!((fast.0.phase - slow.0.phase).abs() < 1e-9);
    let mut worst: f64 = 0.0;
    for ch in ALL_CHANNELS {
        let c = ch as usize;
        let peak = slow.1.iter().map(|y| y[c].abs()).fold(0.0, f64::max);
        if peak < 1e-30 {
            continue;
        }
        let diff = fast
            .1
            .iter()
            .zip(&slow.1)
            .map(|(a, b)| (a[c] - b[c]).abs())
            .fold(0.0, f64::max);
        eprintln!("  {ch:?}: {:.2e}", diff / peak);
        worst = worst.max(diff / peak);
    }
    worst
}

#[test]
fn propagator_transient_matches_rk4_with_speed_changes_between_blocks() {
    let blocks: Vec<DriveRamp> = [4875.0, 4875.0, 4900.0, 4900.0, 3000.0]
        .iter()
        .zip([22.6, 22.6, 22.6, 30.0, 30.0])
        .map(|(&rpm, t)| DriveRamp::constant(rpm, t))
        .collect();
    for &(name, sets) in CASES {
        let d = transient_difference(&params(sets), &blocks, 512, 256);
        eprintln!("{name}: {d:.2e}");
        assert!(d < 1e-6, "{name}: {d}");
    }
}

#[test]
fn xu_friction_paths_converge_together() {
    // μ ∝ p_h^b2 with p_h ∝ sqrt(W_i) has an unbounded slope where a pair
    // enters: RK4 converges slower there, so compare on a finer grid.
    let blocks = [
        DriveRamp::constant(4875.0, 22.6),
        DriveRamp::constant(4875.0, 22.6),
    ];
    let p = params(&["friction.model=xu_ehl", "gear.tip_relief.amount_um=10"]);
    let d = transient_difference(&p, &blocks, 512, 1024);
    eprintln!("xu_ehl, 1024 steps per cycle: {d:.2e}");
    assert!(d < 1e-6, "{d}");
}

#[test]
fn run_up_in_constant_blocks_and_in_ramps_matches_rk4() {
    // 1000 → 5000 rpm over 40 blocks of 5 ms, held per block, then as ramps.
    let held: Vec<DriveRamp> = (0..40)
        .map(|i| DriveRamp::constant(1000.0 + 100.0 * i as f64, 22.6))
        .collect();
    let ramps: Vec<DriveRamp> = (0..40)
        .map(|i| DriveRamp {
            speed_start_rpm: 1000.0 + 100.0 * i as f64,
            speed_end_rpm: 1100.0 + 100.0 * i as f64,
            torque_start_nm: 22.6,
            torque_end_nm: 22.6,
        })
        .collect();
    // Held blocks take the propagator: it matches RK4 once both resolve the
    // fast modes (1024 steps per cycle keep every step under 2.1 µs).
    let d = transient_difference(&params(RANDOM), &held, 256, 1024);
    assert!(d < 1e-6, "held run-up: {d}");
    // Ramps take RK4; it converges with the step.
    let system = GearSystem::from_params(&params(RANDOM).typed()).unwrap();
    let run = |steps: usize| {
        let sim = Simulator::new(&system, steps).with_integrator(Integrator::Rk4);
        let mut s = SimState::default();
        let mut out = Vec::new();
        for b in &ramps {
            sim.advance(&mut s, b, 1.0 / 51_200.0, 256, |y| out.push(*y));
        }
        out
    };
    let (coarse, fine) = (run(256), run(1024));
    let c = gearnoise::dynamics::Channel::AccelPx as usize;
    let peak = fine.iter().map(|y| y[c].abs()).fold(0.0, f64::max);
    let diff = coarse
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a[c] - b[c]).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "ramped run-up, 256 vs 1024 steps per cycle: {:.2e}",
        diff / peak
    );
    assert!(diff / peak < 1e-4, "{}", diff / peak);
}

#[test]
fn transient_harmonics_change_less_than_a_millibel_when_the_step_is_halved() {
    use gearnoise::acoustics::spectrum::single_sided_spectrum;
    use gearnoise::dynamics::Channel;
    let p = params(&["friction.model=smoothed_coulomb"]);
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let f_m = system.mesh.pair.mesh_frequency_hz(4875.0);
    let per_cycle = 256;
    let dt = 1.0 / (f_m * per_cycle as f64);
    let drive = DriveRamp::constant(4875.0, 22.6);
    let record = |steps: usize| {
        let sim = Simulator::new(&system, steps).with_integrator(Integrator::Rk4);
        let mut s = SimState::default();
        sim.advance(&mut s, &drive, dt, 600 * per_cycle, |_| {});
        let mut out = Vec::new();
        sim.advance(&mut s, &drive, dt, 8 * per_cycle, |y| out.push(*y));
        out
    };
    let (coarse, fine) = (record(256), record(512));
    for ch in [
        Channel::Dte,
        Channel::AccelPx,
        Channel::AccelPy,
        Channel::AccelGy,
    ] {
        let spectrum = |run: &[[f64; CHANNELS]]| {
            single_sided_spectrum(&run.iter().map(|y| y[ch as usize]).collect::<Vec<_>>())
        };
        let (a, b) = (spectrum(&coarse), spectrum(&fine));
        for n in 1..=5 {
            let db = 20.0 * (a[8 * n].norm() / b[8 * n].norm()).log10();
            assert!(db.abs() < 0.001, "{ch:?} harmonic {n}: {db} dB");
        }
    }
}

#[test]
fn fast_static_te_has_the_bits_of_the_load_sharing_solve() {
    use gearnoise::dynamics::coefficients::static_te;
    use gearnoise::excitation::solve_static_contact;
    let p = params(&[
        "undulation.pinion.kind=random_phase",
        "undulation.pinion.amplitude_um=5",
        "gear.tip_relief.amount_um=15",
    ]);
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let load = 22.6 / system.mesh.pair.base_radius_p;
    for i in 0..20_000 {
        let inst = system.mesh.evaluate(i as f64 * 0.00713, 510.5, 22.6);
        let (a, b) = (
            static_te(&inst, load),
            solve_static_contact(&inst, load).ste,
        );
        assert_eq!(a.to_bits(), b.to_bits(), "sample {i}: {a} vs {b}");
    }
}

#[test]
fn held_blocks_below_the_table_speed_take_rk4() {
    let p = params(RANDOM);
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let sim = Simulator::new(&system, 256).with_integrator(Integrator::Rk4);
    let drive = DriveRamp::constant(30.0, 22.6);
    let (mut a, mut b) = (SimState::default(), SimState::default());
    let (mut ya, mut yb) = (Vec::new(), Vec::new());
    sim.advance(&mut a, &drive, 1.0 / 51_200.0, 256, |y| ya.push(*y));
    sim.advance_rk4(&mut b, &drive, 1.0 / 51_200.0, 256, |_, y| yb.push(*y));
    assert_eq!(a, b);
    assert_eq!(ya, yb);
}

/// Every column of every node map of a table at `omega` (rad/s) from a stage
/// grid evaluated at `omega_eval`.
fn node_maps(system: &GearSystem, omega: f64, omega_eval: f64) -> Vec<[f64; 10]> {
    let basis = Arc::new(ToothBasis::new(system));
    let grid = StageGrid::build(basis, 45.2, omega_eval, 256);
    let table = CycleTable::from_grid(&grid, omega);
    (0..table.nodes())
        .flat_map(|s| (0..table.cols).map(move |j| (s, j)))
        .map(|(s, j)| *table.column(s, j))
        .collect()
}

#[test]
fn one_stage_grid_per_torque_serves_every_speed() {
    // The speed enters the stage points only through the excitation rates,
    // which are proportional to it: a grid evaluated at 1 rad/s, rescaled,
    // gives the table of a grid evaluated at the table's own speed.
    let tip_relief = ["gear.tip_relief.amount_um=10"];
    let lti = [
        "analysis.model=1dof-lti",
        "undulation.pinion.kind=sinusoidal",
    ];
    let ste = ["excitation=ste", "undulation.pinion.kind=periodic"];
    for (name, sets) in [
        ("reference", &[][..]),
        ("random", RANDOM),
        ("tip relief", &tip_relief[..]),
        ("1dof lti", &lti[..]),
        ("ste", &ste[..]),
    ] {
        let system = GearSystem::from_params(&params(sets).typed()).unwrap();
        for rpm in [1000.0, 4875.0] {
            let omega = rpm_to_rad_per_s(rpm);
            let (free, own) = (
                node_maps(&system, omega, 1.0),
                node_maps(&system, omega, omega),
            );
            let scale = own.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
            let worst = free
                .iter()
                .flatten()
                .zip(own.iter().flatten())
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                worst <= 1e-12 * scale,
                "{name} at {rpm} rpm: {worst} of {scale}"
            );
        }
    }
    // Speed-dependent friction is no such case: the grid must be evaluated at
    // the table's speed, and the maps then differ.
    let ehl = GearSystem::from_params(&params(&["friction.model=xu_ehl"]).typed()).unwrap();
    let omega = rpm_to_rad_per_s(4875.0);
    assert_eq!(StageGrid::evaluation_speed(&ehl, omega), omega);
    assert_ne!(node_maps(&ehl, omega, 1.0), node_maps(&ehl, omega, omega));
}

#[test]
fn without_reports_only_eps_and_net_dh_are_left_out() {
    use gearnoise::dynamics::Channel;
    let system = GearSystem::from_params(&params(RANDOM).typed()).unwrap();
    let dt = 1.0 / 51_200.0;
    // A held block (propagator) and a ramp (RK4).
    for drive in [
        DriveRamp::constant(4875.0, 22.6),
        DriveRamp {
            speed_end_rpm: 5000.0,
            ..DriveRamp::constant(4875.0, 22.6)
        },
    ] {
        let run = |sim: Simulator| {
            let (mut state, mut out) = (SimState::default(), Vec::new());
            sim.advance(&mut state, &drive, dt, 512, |y| out.push(*y));
            (state, out)
        };
        let (a, full) = run(Simulator::new(&system, 256).with_integrator(Integrator::Rk4));
        let (b, lean) = run(Simulator::new(&system, 256)
            .with_integrator(Integrator::Rk4)
            .without_reports());
        assert_eq!(a, b);
        for (y, z) in full.iter().zip(&lean) {
            for ch in ALL_CHANNELS {
                let i = ch as usize;
                if matches!(ch, Channel::Dh | Channel::Ste) {
                    assert_eq!(z[i], 0.0);
                } else {
                    assert_eq!(y[i].to_bits(), z[i].to_bits(), "{ch:?}");
                }
            }
        }
        assert!(full.iter().any(|y| y[Channel::Ste as usize] != 0.0));
    }
}

/// Speed ramps at constant torque, within and across blocks, up and down.
fn speed_ramps() -> Vec<DriveRamp> {
    [
        (2000.0, 2100.0),
        (2100.0, 2300.0),
        (2300.0, 2200.0),
        (2200.0, 4875.0),
    ]
    .iter()
    .map(|&(a, b)| DriveRamp {
        speed_start_rpm: a,
        speed_end_rpm: b,
        torque_start_nm: 45.2,
        torque_end_nm: 45.2,
    })
    .collect()
}

#[test]
fn speed_ramps_in_the_mesh_phase_match_rk4_in_time() {
    // `advance` steps a ramp in Φ on the stage grid (no mesh evaluation);
    // `advance_rk4` steps it in time, evaluating the mesh at every stage.
    let coulomb: &[(&str, &[&str])] = &[("coulomb", &["friction.model=coulomb"])];
    for &(name, sets) in CASES.iter().chain(coulomb) {
        let d = transient_difference(&params(sets), &speed_ramps(), 512, 1024);
        eprintln!("{name}: {d:.2e}");
        assert!(d < 1e-6, "{name}: {d}");
    }
}

#[test]
fn the_phase_stepper_error_falls_with_the_fourth_power_of_the_step() {
    let system = GearSystem::from_params(&params(RANDOM).typed()).unwrap();
    let run = |steps: usize, max_step_us: f64, rk4: bool| {
        let sim = Simulator::new(&system, steps)
            .with_integrator(Integrator::Rk4)
            .with_max_step(max_step_us * 1e-6);
        let mut s = SimState::default();
        let mut out = Vec::new();
        for b in &speed_ramps() {
            if rk4 {
                sim.advance_rk4(&mut s, b, 1.0 / 51_200.0, 512, |_, y| out.push(*y));
            } else {
                sim.advance(&mut s, b, 1.0 / 51_200.0, 512, |y| out.push(*y));
            }
        }
        out
    };
    // The reference: the other method, converged.
    let reference = run(2048, 0.5, true);
    let error = |out: &[[f64; CHANNELS]]| {
        let mut worst = 0.0_f64;
        for ch in ALL_CHANNELS {
            let c = ch as usize;
            let rms = (reference.iter().map(|y| y[c] * y[c]).sum::<f64>() / reference.len() as f64)
                .sqrt();
            if rms < 1e-30 {
                continue;
            }
            let diff = out
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a[c] - b[c]).abs())
                .fold(0.0, f64::max);
            worst = worst.max(diff / rms);
        }
        worst
    };
    let (coarse, fine) = (error(&run(64, 16.0, false)), error(&run(128, 8.0, false)));
    let order = (coarse / fine).log2();
    eprintln!("errors {coarse:.3e} (h) and {fine:.3e} (h/2): observed order {order:.2}");
    assert!((3.0..5.5).contains(&order), "observed order {order:.2}");
    // The default grid keeps the accuracy the replay promises (1e-4 of the rms).
    let default = error(&run(256, 5.0, false));
    eprintln!("default grid: {default:.3e} of the rms");
    assert!(default < 1e-4, "default grid off by {default:e} of the rms");
}
