//! Surface undulation (docs/model.md §4) through the public API: spectra of the net
//! excitation, periodicity, the seeded generator, explicit per-tooth values,
//! analytic derivatives and measured traces.

#[path = "undulation/derivative.rs"]
mod derivative;
#[path = "undulation/explicit.rs"]
mod explicit;
#[path = "undulation/measured.rs"]
mod measured;
#[path = "undulation/rng.rs"]
mod rng;

use gearnoise::acoustics::spectrum::single_sided_spectrum;
use gearnoise::config::ParamSet;
use gearnoise::excitation::MeshModel;
use gearnoise::gear::GearPair;

/// Pinion speed used throughout, rad/s (4875 rpm).
pub const OMEGA_P: f64 = 4875.0 * 2.0 * std::f64::consts::PI / 60.0;
/// Pinion torque, N·m.
pub const TORQUE: f64 = 22.6;

/// A valid 28/35 pair with the reference module: a = m(z_p + z_g)/2,
/// outside diameter m(z + 2), root diameter m(z − 2.5).
pub const PAIR_28_35: &[&str] = &[
    "gear.gear.teeth=35",
    "gear.gear.outside_diameter_mm=117.475",
    "gear.gear.root_diameter_mm=103.1875",
    "gear.center_distance_mm=100.0125",
];

/// The reference parameters with `sets` applied.
pub fn params(sets: &[&str]) -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    p
}

/// The mesh model of the reference parameters with `sets` applied.
pub fn model(sets: &[&str]) -> MeshModel {
    MeshModel::from_params(&params(sets).typed()).unwrap_or_else(|e| panic!("{sets:?}: {e}"))
}

/// Net Δh (m) at Φ (mesh cycles).
pub fn net_dh(m: &MeshModel, phase: f64) -> f64 {
    m.evaluate(phase, OMEGA_P, TORQUE).net_dh()
}

/// Net Δh over `cycles` mesh cycles at `per_cycle` points each (dyadic Φ for
/// power-of-two `per_cycle`, so Φ + integer is exact).
pub fn net_dh_samples(m: &MeshModel, cycles: usize, per_cycle: usize) -> Vec<f64> {
    (0..cycles * per_cycle)
        .map(|i| net_dh(m, i as f64 / per_cycle as f64))
        .collect()
}

fn lcm(a: u64, b: u64) -> u64 {
    let (mut x, mut y) = (a, b);
    while y != 0 {
        (x, y) = (y, x % y);
    }
    a / x * b
}

#[test]
fn sinusoidal_harmonic_n_is_a_pure_mesh_harmonic() {
    let amplitude_um = 1.3;
    for n in 1..=3 {
        let m = model(&[
            "undulation.pinion.kind=sinusoidal",
            &format!("undulation.pinion.harmonic={n}"),
            &format!("undulation.pinion.amplitude_um={amplitude_um}"),
            "undulation.pinion.phase_rad=0.5",
        ]);
        let samples = net_dh_samples(&m, 1, 256);
        for (i, dh) in samples.iter().enumerate() {
            let t = i as f64 / 256.0;
            let expected =
                -amplitude_um * 1e-6 * (2.0 * std::f64::consts::PI * n as f64 * t + 0.5).sin();
            assert!(
                (dh - expected).abs() < 1e-18,
                "N={n} τ̄={t}: {dh} vs {expected}"
            );
        }
        let spec = single_sided_spectrum(&samples);
        for (bin, c) in spec.iter().enumerate() {
            let um = c.norm() * 1e6;
            if bin == n {
                assert!((um - amplitude_um).abs() < 1e-9, "N={n}: |X_N| = {um} µm");
            } else {
                assert!(um < 1e-9, "N={n}: bin {bin} holds {um} µm");
            }
        }
        assert!(m.pinion_surface.is_uniform());
    }
}

/// Spectrum of the net Δh over the hunting period: energy only at mesh harmonics.
fn assert_only_mesh_harmonics(sets: &[&str], cycles: usize) {
    let m = model(sets);
    assert_eq!(m.pair.hunting_cycles(), cycles as u64);
    assert!(m.pinion_surface.is_uniform() && m.gear_surface.is_uniform());
    let spec = single_sided_spectrum(&net_dh_samples(&m, cycles, 64));
    let mut mesh_energy = 0.0;
    for (bin, c) in spec.iter().enumerate().skip(1) {
        let um = c.norm() * 1e6;
        if bin % cycles == 0 {
            mesh_energy += um * um;
        } else {
            assert!(
                um < 1e-9,
                "{sets:?}: bin {bin} (not a mesh harmonic) holds {um} µm"
            );
        }
    }
    assert!(mesh_energy.sqrt() > 0.05, "{sets:?}: no mesh harmonics");
}

#[test]
fn periodic_has_only_mesh_harmonics() {
    assert_only_mesh_harmonics(&["undulation.pinion.kind=periodic"], 28);
    assert_only_mesh_harmonics(
        &[
            "undulation.pinion.kind=periodic",
            "undulation.pinion.coordinate=roll",
        ],
        28,
    );
    let mut sets = PAIR_28_35.to_vec();
    sets.extend([
        "undulation.pinion.kind=periodic",
        "undulation.gear.kind=periodic",
        "undulation.gear.wavenumber_per_m=500",
        "undulation.gear.amplitude_um=0.7",
    ]);
    assert_only_mesh_harmonics(&sets, 140);
}

/// Asserts Δh(Φ + d) = Δh(Φ) bit for bit for d = `period` at several Φ, and that
/// no shorter whole number of mesh cycles d leaves Δh unchanged.
fn assert_minimal_period(m: &MeshModel, period: usize) {
    for phase in [0.0, 0.375, 1.5, 7.0625, 13.8125, 27.96875, 1000.25, 12345.5] {
        for shift in [1, 2, 5] {
            let later = phase + (shift * period) as f64;
            assert_eq!(
                net_dh(m, later).to_bits(),
                net_dh(m, phase).to_bits(),
                "Φ = {phase}, {shift} periods later"
            );
            let a = m.evaluate(phase, OMEGA_P, TORQUE);
            let b = m.evaluate(later, OMEGA_P, TORQUE);
            for (x, y) in a.slots().iter().zip(b.slots()) {
                assert_eq!(x.dh.to_bits(), y.dh.to_bits());
                assert_eq!(x.dh_rate.to_bits(), y.dh_rate.to_bits());
            }
        }
    }
    let per_cycle = 8;
    let samples = net_dh_samples(m, 2 * period, per_cycle);
    for d in 1..period {
        let diff = (0..period * per_cycle)
            .map(|i| (samples[i + d * per_cycle] - samples[i]).abs())
            .fold(0.0, f64::max);
        assert!(diff > 1e-9 * 1e-6, "Δh repeats after {d} < {period} cycles");
    }
}

#[test]
fn random_phase_repeats_once_per_hunting_period() {
    // Reference pair, pinion only: lcm(28, 28) = 28 cycles (one revolution).
    let m = model(&["undulation.pinion.kind=random_phase"]);
    assert!(!m.pinion_surface.is_uniform());
    assert_minimal_period(&m, 28);

    // 28/35, both gears random: lcm = 140 cycles.
    let mut sets = PAIR_28_35.to_vec();
    sets.extend([
        "undulation.pinion.kind=random_phase",
        "undulation.gear.kind=random_phase",
        "undulation.gear.seed=2",
        "undulation.gear.phase_distribution=rayleigh",
    ]);
    let m = model(&sets);
    let hunting = lcm(28, 35);
    assert_eq!(m.pair.hunting_cycles(), hunting);
    assert_minimal_period(&m, hunting as usize);

    // 28/35 with only the pinion random: Δh depends on the pinion tooth alone,
    // so it already repeats after z_p = 28 cycles (a divisor of the hunting period).
    let mut sets = PAIR_28_35.to_vec();
    sets.push("undulation.pinion.kind=random_phase");
    assert_minimal_period(&model(&sets), 28);
    // ... and with only the gear random, after z_g = 35 cycles.
    let mut sets = PAIR_28_35.to_vec();
    sets.push("undulation.gear.kind=random_phase");
    assert_minimal_period(&model(&sets), 35);
}

#[test]
fn random_height_repeats_once_per_hunting_period() {
    let mut sets = PAIR_28_35.to_vec();
    sets.extend([
        "undulation.pinion.kind=random_height",
        "undulation.gear.kind=random_height",
        "undulation.gear.seed=7",
    ]);
    let m = model(&sets);
    assert!(!m.pinion_surface.is_uniform() && !m.gear_surface.is_uniform());
    assert_minimal_period(&m, 140);
}

#[test]
fn random_phase_shaft_orders_grow_6_db_per_doubling_of_h() {
    let cycles = 28;
    let order_lines = |amplitude_um: f64| {
        let m = model(&[
            "undulation.pinion.kind=random_phase",
            &format!("undulation.pinion.amplitude_um={amplitude_um}"),
        ]);
        single_sided_spectrum(&net_dh_samples(&m, cycles, 64))
            .iter()
            .map(|c| c.norm())
            .collect::<Vec<f64>>()
    };
    let base = order_lines(0.5);
    // Shaft orders between the mesh harmonics are excited.
    let strongest = (1..cycles)
        .max_by(|&a, &b| base[a].total_cmp(&base[b]))
        .expect("orders");
    assert!(base[strongest] > 1e-3 * 1e-6, "no shaft order lines");
    for doublings in 1..=3 {
        let amplitude = 0.5 * f64::from(1 << doublings);
        let lines = order_lines(amplitude);
        for order in (1..3 * cycles).filter(|o| o % cycles != 0) {
            if base[order] < 1e-4 * base[strongest] {
                continue;
            }
            let gain_db = 20.0 * (lines[order] / base[order]).log10();
            let expected = 6.0206 * f64::from(doublings);
            assert!(
                (gain_db - expected).abs() < 1e-3,
                "order {order}: {gain_db} dB after {doublings} doublings"
            );
        }
    }
}

#[test]
fn uniformity_flags() {
    let uniform = |sets: &[&str]| model(sets).pinion_surface.is_uniform();
    assert!(uniform(&[]));
    assert!(uniform(&["undulation.pinion.kind=periodic"]));
    assert!(uniform(&["undulation.pinion.kind=sinusoidal"]));
    assert!(!uniform(&["undulation.pinion.kind=random_phase"]));
    assert!(!uniform(&["undulation.pinion.kind=random_height"]));
    // Random kinds whose teeth all coincide are uniform.
    assert!(uniform(&[
        "undulation.pinion.kind=random_phase",
        "undulation.pinion.amplitude_um=0",
    ]));
    let same = format!("undulation.pinion.phases_rad=[{}]", ["0.25"; 28].join(","));
    assert!(uniform(&["undulation.pinion.kind=random_phase", &same]));
    let same = format!("undulation.pinion.heights_um=[{}]", ["1.5"; 28].join(","));
    assert!(uniform(&["undulation.pinion.kind=random_height", &same]));
}

/// The geometry of the reference parameters with `sets` applied.
pub fn pair(sets: &[&str]) -> GearPair {
    GearPair::from_params(&params(sets).typed().gear).expect("valid pair")
}
