//! Quasi-static load sharing and the loaded static transmission error (docs/model.md §4).

use gearnoise::config::ParamSet;
use gearnoise::excitation::load_sharing::effective_mesh_stiffness;
use gearnoise::excitation::{
    solve_static_contact, static_contact_at, MeshInstant, MeshModel, PairInstant,
};
use gearnoise::gear::MAX_PAIRS;

const TORQUES: [f64; 3] = [22.6, 45.2, 90.4];

fn model_with(sets: &[&str]) -> MeshModel {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    MeshModel::from_params(&p.typed()).unwrap()
}

const RELIEF: [&str; 2] = [
    "gear.tip_relief.amount_um=30.0",
    "gear.tip_relief.start_roll_angle_deg=25.0",
];

fn phases(n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| (i as f64 + 0.25) / n as f64)
}

#[test]
fn loads_sum_to_the_transmitted_force_and_are_never_negative() {
    let setups: [&[&str]; 4] = [
        &[],
        &RELIEF,
        &[
            "undulation.pinion.kind=sinusoidal",
            "undulation.pinion.amplitude_um=20.0",
            "undulation.pinion.harmonic=3",
        ],
        &[
            "undulation.pinion.kind=periodic",
            "undulation.pinion.amplitude_um=4.0",
            "gear.tip_relief.amount_um=30.0",
            "gear.tip_relief.start_roll_angle_deg=20.0",
        ],
    ];
    for sets in setups {
        let m = model_with(sets);
        for torque in TORQUES {
            let w = torque / m.pair.base_radius_p;
            for phase in phases(997) {
                let c = static_contact_at(&m, phase, torque);
                let sum: f64 = c.loads.iter().sum();
                assert!(
                    (sum - w).abs() < 1e-9 * w,
                    "{sets:?} T = {torque} Φ = {phase}: Σ loads {sum} vs W {w}"
                );
                assert!(c.loads.iter().all(|&l| l >= 0.0), "{:?}", c.loads);
                assert!(c.ste.is_finite());
                // Each loaded pair carries k_i (ε − e_i); unloaded ones are separated.
                let inst = m.evaluate(phase, 0.0, torque);
                for (p, &load) in inst.slots().iter().zip(&c.loads) {
                    if load > 0.0 {
                        let want = p.stiffness * (c.ste - p.dh - p.relief);
                        assert!((load - want).abs() < 1e-9 * w);
                    } else if p.in_contact && p.stiffness > 0.0 {
                        assert!(c.ste <= p.dh + p.relief + 1e-15);
                    }
                }
            }
        }
    }
}

#[test]
fn without_relief_ste_is_load_over_mesh_stiffness_plus_net_undulation() {
    for sets in [
        &[][..],
        &[
            "undulation.pinion.kind=sinusoidal",
            "undulation.pinion.amplitude_um=0.5",
        ][..],
        &[
            "undulation.pinion.kind=periodic",
            "undulation.pinion.amplitude_um=1.0",
        ][..],
    ] {
        let m = model_with(sets);
        let mut max_dh: f64 = 0.0;
        for torque in TORQUES {
            let w = torque / m.pair.base_radius_p;
            for phase in phases(500) {
                let inst = m.evaluate(phase, 0.0, torque);
                let c = static_contact_at(&m, phase, torque);
                let k = inst.total_stiffness();
                let want = w / k + inst.net_dh();
                assert!(
                    (c.ste - want).abs() < 1e-12,
                    "{sets:?} Φ = {phase}: ε = {} vs {want}",
                    c.ste
                );
                assert!((c.loaded_stiffness - k).abs() < 1e-6);
                max_dh = max_dh.max(inst.net_dh().abs());
            }
        }
        if !sets.is_empty() {
            assert!(max_dh > 1e-7, "{sets:?}: the undulation must show in Δh");
        }
    }
    // Reference numbers: ε = W/k_L in single contact, W/k_H in double contact.
    let m = model_with(&[]);
    let w = 22.6 / m.pair.base_radius_p;
    let single = static_contact_at(&m, 0.8, 22.6).ste;
    let double = static_contact_at(&m, 0.3, 22.6).ste;
    assert!((single - w / 50.333e6).abs() < 1e-3 * single, "{single}");
    assert!((double - w / 75.499e6).abs() < 1e-3 * double, "{double}");
}

/// First and last τ̄ (in 1/2000 steps) at which the entering and the leaving
/// pair carry load, respectively.
fn contact_window(m: &MeshModel, torque: f64) -> (f64, f64) {
    let n = 2000;
    let taus: Vec<f64> = (0..n).map(|i| f64::from(i) / f64::from(n)).collect();
    let start = taus
        .iter()
        .copied()
        .find(|&t| static_contact_at(m, t, torque).loads[1] > 0.0)
        .unwrap();
    let end = taus
        .iter()
        .copied()
        .rev()
        .find(|&t| static_contact_at(m, t, torque).loads[0] > 0.0)
        .unwrap();
    (start, end)
}

#[test]
fn tip_relief_delays_and_shortens_contact_at_low_torque() {
    let plain = model_with(&[]);
    let sigma_minus_1 = plain.pair.contact_ratio - 1.0;
    let (s0, e0) = contact_window(&plain, 22.6);
    // Without relief the entering pair carries load as soon as its stiffness
    // is non-zero, and the leaving one until its stiffness vanishes.
    assert!(s0 <= 1.0 / 2000.0, "enters at {s0}");
    assert!((e0 - sigma_minus_1).abs() < 1e-3, "leaves at {e0}");

    // 30 µm relief exceeds the single-pair deflection at 22.6 and 45.2 N·m
    // (about 11 and 22 µm) but not at 90.4 N·m (about 43 µm).
    let relieved = model_with(&RELIEF);
    let windows: Vec<(f64, f64)> = TORQUES
        .iter()
        .map(|&t| contact_window(&relieved, t))
        .collect();
    for pair in windows.windows(2) {
        let ((s_lo, e_lo), (s_hi, e_hi)) = (pair[0], pair[1]);
        assert!(s_hi < s_lo && e_hi > e_lo, "{windows:?}");
    }
    let (s, e) = windows[0];
    assert!(
        s > 0.1 && e < sigma_minus_1 - 0.1,
        "window at 22.6 N·m: {s}..{e}"
    );
    let (s, e) = windows[2];
    assert!(
        s <= 1.0 / 2000.0 && (e - sigma_minus_1).abs() < 1e-3,
        "{s}..{e}"
    );
}

#[test]
fn effective_stiffness_rises_with_torque_under_tip_relief() {
    let relieved = model_with(&RELIEF);
    let k: Vec<f64> = TORQUES
        .iter()
        .map(|&t| effective_mesh_stiffness(&relieved, t, 1024))
        .collect();
    assert!(k[0] < k[1] && k[1] < k[2], "{k:?}");
    assert!(k[0] < 0.95 * 64.2e6, "{k:?}");
    assert!(k[2] <= 64.2e6 * (1.0 + 1e-3));
    // Without relief every pair on the path carries load at every torque.
    let plain = model_with(&[]);
    for t in TORQUES {
        let e = effective_mesh_stiffness(&plain, t, 1024);
        assert!((e - 64.2e6).abs() < 1e-3 * 64.2e6, "T = {t}: {e}");
    }
}

#[test]
fn tip_relief_is_linear_in_roll_angle_to_the_tip() {
    let m = model_with(&RELIEF);
    let g = &m.pair;
    let start = 25f64.to_radians();
    let tip_p = g.pinion_roll_angle(g.u_end);
    for i in 0..=40 {
        let u = g.u_start + (g.u_end - g.u_start) * f64::from(i) / 40.0;
        let rp = g.pinion_roll_angle(u);
        let rg = g.gear_roll_angle(u);
        let tip_g = g.gear_roll_angle(g.u_start);
        let ramp = |r: f64, tip: f64| 30e-6 * ((r - start) / (tip - start)).clamp(0.0, 1.0);
        let want = ramp(rp, tip_p) + ramp(rg, tip_g);
        let got = m.tip_relief.separation(g, u);
        assert!((got - want).abs() < 1e-15, "u = {u}: {got} vs {want}");
    }
    assert!((m.tip_relief.separation(g, g.u_end) - 30e-6).abs() < 1e-15);
    assert!((m.tip_relief.separation(g, g.u_start) - 30e-6).abs() < 1e-15);
    assert_eq!(m.tip_relief.separation(g, g.u_pitch), 0.0);
}

fn instant(pairs: &[(f64, f64)]) -> MeshInstant {
    let mut out = [PairInstant::default(); MAX_PAIRS];
    for (slot, &(k, e)) in out.iter_mut().zip(pairs) {
        *slot = PairInstant {
            in_contact: true,
            stiffness: k,
            dh: e,
            ..PairInstant::default()
        };
    }
    MeshInstant {
        pairs: out,
        count: pairs.len(),
    }
}

#[test]
fn static_contact_solution_by_hand() {
    // k = 1e8 and 5e7 N/m, separations 0 and 10 µm.
    let inst = instant(&[(1e8, 0.0), (5e7, 10e-6)]);
    // W = 500 N: ε = 5 µm < 10 µm, one pair.
    let c = solve_static_contact(&inst, 500.0);
    assert!((c.ste - 5e-6).abs() < 1e-15);
    assert_eq!(c.loads[1], 0.0);
    assert!((c.loaded_stiffness - 1e8).abs() < 1e-6);
    // W = 3000 N: ε = (3000 + 500)/1.5e8 = 23.33 µm, both pairs.
    let c = solve_static_contact(&inst, 3000.0);
    let eps = 3500.0 / 1.5e8;
    assert!((c.ste - eps).abs() < 1e-15);
    assert!((c.loads[0] - 1e8 * eps).abs() < 1e-6);
    assert!((c.loads[1] - 5e7 * (eps - 10e-6)).abs() < 1e-6);
    // Order does not matter.
    let swapped = solve_static_contact(&instant(&[(5e7, 10e-6), (1e8, 0.0)]), 3000.0);
    assert!((swapped.ste - eps).abs() < 1e-15);
    assert!((swapped.loads[1] - c.loads[0]).abs() < 1e-6);
    // Pairs out of contact carry nothing.
    let mut off = instant(&[(1e8, 0.0), (5e7, 0.0)]);
    off.pairs[1].in_contact = false;
    let c = solve_static_contact(&off, 500.0);
    assert!((c.ste - 5e-6).abs() < 1e-15);
    assert_eq!(c.loads[1], 0.0);
}
