//! Potential-energy pair stiffness `mesh.stiffness.model = analytical`
//! (docs/model.md §3, source 3) against the sanity figures of docs/model.md.

use gearnoise::acoustics::spectrum::single_sided_spectrum;
use gearnoise::config::ParamSet;
use gearnoise::excitation::stiffness::{analytical_table, AnalyticalOptions, StiffnessTable};
use gearnoise::excitation::{mean_mesh_stiffness, MeshModel, StiffnessSource};
use gearnoise::gear::GearPair;

fn reference() -> GearPair {
    GearPair::from_params(&ParamSet::nasa_glenn().typed().gear).unwrap()
}

fn table(pair: &GearPair, positions: usize) -> StiffnessTable {
    analytical_table(
        pair,
        &AnalyticalOptions {
            positions,
            ..AnalyticalOptions::default()
        },
    )
    .unwrap()
}

/// Largest tabulated pair stiffness and its position ū.
fn peak(t: &StiffnessTable) -> (f64, f64) {
    let c = &t.curves[0];
    c.ubar.iter().zip(&c.stiffness).fold(
        (0.0, 0.0),
        |(u0, k0), (&u, &k)| if k > k0 { (u, k) } else { (u0, k0) },
    )
}

/// Σ_i k_i over one mesh cycle, `samples` points, through the mesh model
/// (slots ū = τ̄ + (n − i), docs/model.md §2) built from the parameters.
fn mesh_cycle(samples: usize) -> Vec<f64> {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("mesh.stiffness.model=analytical").unwrap();
    let mesh = MeshModel::from_params(&p.typed()).unwrap();
    (0..samples)
        .map(|j| {
            mesh.evaluate(j as f64 / samples as f64, 500.0, 22.6)
                .total_stiffness()
        })
        .collect()
}

#[test]
fn reference_gear_is_in_the_iso_6336_band() {
    let pair = reference();
    let t = table(&pair, 201);
    let (u_max, k_max) = peak(&t);
    let source = StiffnessSource::Table(t);
    let k_mean = mean_mesh_stiffness(&source, &pair, 22.6);
    eprintln!(
        "max pair stiffness {:.2} MN/m at ū = {u_max:.3}; mean mesh stiffness {:.2} MN/m",
        k_max / 1e6,
        k_mean / 1e6
    );
    // docs/model.md §3: ISO 6336-1 method B gives c′·b ≈ 72–80 MN/m (one pair, the
    // maximum single-pair stiffness) and c_γ·b ≈ 103–115 MN/m (mean mesh
    // stiffness) for this gear. The potential-energy method is an independent
    // estimate; with the Sainsot body term on the generated root thickness it
    // lands inside both bands (78.2 and 110.3 MN/m when written; the
    // bore radius, not a gear parameter, moves them by about ±6 % for
    // r_int/r_f = 0.4–0.6), so the bands
    // are asserted as they stand.
    assert!((72e6..=80e6).contains(&k_max), "max pair stiffness {k_max}");
    assert!(
        (103e6..=115e6).contains(&k_mean),
        "mean mesh stiffness {k_mean}"
    );
}

#[test]
fn mesh_stiffness_harmonics_look_like_the_ldp_result() {
    let n = 512;
    let k = mesh_cycle(n);
    let spec = single_sided_spectrum(&k);
    let mean = spec[0].re;
    let h: Vec<f64> = (1..=5).map(|i| spec[i].norm() / mean).collect();
    eprintln!(
        "mean {:.2} MN/m, normalised harmonics 1..5: {:.3?}",
        mean / 1e6,
        h
    );
    // Thesis LDP result: 0.25, 0.05, 0.08, 0.05, 0.03 (0.327, 0.060, 0.086,
    // 0.061, 0.029 here when written). The load-independent PE table steps
    // where pairs enter and leave (tip contact keeps about 70 % of the peak
    // pair stiffness; the LDP result includes the NASA gears' tip relief,
    // which the load-sharing solve of docs/model.md §4 adds on top of this table),
    // so the first harmonic sits above 0.25: the band is 0.25 −20 %/+40 %.
    assert!((0.20..=0.35).contains(&h[0]), "first harmonic {}", h[0]);
    // Shape: a step-like wave with a double-contact share σ − 1 = 0.57 of the
    // cycle: the fundamental dominates, 3 is the strongest of the rest, and
    // harmonics 2–5 stay within ±0.03 of the LDP values.
    let ldp = [0.25, 0.05, 0.08, 0.05, 0.03];
    for i in 1..5 {
        assert!(h[i] < 0.5 * h[0], "harmonic {} = {}", i + 1, h[i]);
        assert!(
            (h[i] - ldp[i]).abs() < 0.03,
            "harmonic {} = {}",
            i + 1,
            h[i]
        );
    }
    assert!(h[2] > h[1] && h[2] > h[4], "harmonic 3 {:?}", h);
    // The mean of the sampled wave equals the mean mesh stiffness.
    let pair = reference();
    let exact = mean_mesh_stiffness(&StiffnessSource::Table(table(&pair, 201)), &pair, 0.0);
    assert!((mean / exact - 1.0).abs() < 5e-3, "{mean} vs {exact}");
}

#[test]
fn pair_stiffness_is_zero_outside_positive_inside_peaks_mid_path() {
    let pair = reference();
    let sigma = pair.contact_ratio;
    let t = table(&pair, 201);
    let source = StiffnessSource::Table(t.clone());
    for u in [-0.5, -1e-9, sigma + 1e-9, sigma + 0.3, 3.0] {
        assert_eq!(source.pair_stiffness(u, 22.6), 0.0, "ū = {u}");
    }
    for j in 0..=100 {
        let u = sigma * j as f64 / 100.0;
        let k = source.pair_stiffness(u, 22.6);
        assert!(k.is_finite() && k > 0.0, "ū = {u}: {k}");
    }
    let (u_max, k_max) = peak(&t);
    // Equal gears with equal tips: the curve is symmetric about the pitch
    // point, which is mid-path (ū = 0.786 = σ/2).
    assert!(
        (u_max - 0.5 * sigma).abs() < 0.05 * sigma,
        "peak at ū = {u_max}, σ/2 = {}",
        0.5 * sigma
    );
    let ends = t.curves[0].stiffness[0].max(*t.curves[0].stiffness.last().unwrap());
    assert!(ends < 0.9 * k_max, "ends {ends} vs peak {k_max}");
}

#[test]
fn table_is_smooth_and_converged() {
    let pair = reference();
    let t = table(&pair, 201);
    let c = &t.curves[0];
    assert!(c
        .ubar
        .iter()
        .all(|&u| (0.0..=pair.contact_ratio).contains(&u)));
    assert_eq!(c.ubar[0], 0.0);
    assert!((c.ubar[200] - pair.contact_ratio).abs() < 1e-12);
    let (_, k_max) = peak(&t);
    // Adjacent positions are σ/200 ≈ 0.008 mesh cycles apart: the smooth PE
    // curve changes by well under 1 % of its peak over such a step.
    let max_step = c
        .stiffness
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    assert!(max_step < 0.01 * k_max, "largest step {max_step}");
    // And its second differences are tiny (no kinks).
    let max_curv = c
        .stiffness
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .fold(0.0, f64::max);
    assert!(
        max_curv < 1e-3 * k_max,
        "largest second difference {max_curv}"
    );
    // Convergence: doubling the positions changes the mean by < 0.1 %.
    let mean = |n| mean_mesh_stiffness(&StiffnessSource::Table(table(&pair, n)), &pair, 0.0);
    let (m1, m2) = (mean(201), mean(402));
    assert!((m2 / m1 - 1.0).abs() < 1e-3, "{m1} vs {m2}");
    // Quadrature convergence: the default rule agrees with a much finer one.
    let fine = analytical_table(
        &pair,
        &AnalyticalOptions {
            quadrature_nodes: 64,
            ..AnalyticalOptions::default()
        },
    )
    .unwrap();
    for (a, b) in c.stiffness.iter().zip(&fine.curves[0].stiffness) {
        assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
    }
}

/// 28/60 pair with the reference's module, addendum and dedendum: the gear's
/// root circle (181.33 mm) lies above its base circle (179.01 mm).
fn pinion_and_sixty_tooth_gear() -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    let m = 3.175;
    let (addendum, dedendum) = ((94.95 - 88.9) / 2.0, (88.9 - 79.73) / 2.0);
    let pitch = 60.0 * m;
    for set in [
        "gear.gear.teeth=60".to_string(),
        format!("gear.gear.outside_diameter_mm={}", pitch + 2.0 * addendum),
        format!("gear.gear.root_diameter_mm={}", pitch - 2.0 * dedendum),
        format!("gear.center_distance_mm={}", (28.0 + 60.0) * m / 2.0),
    ] {
        p.apply_set(&set).unwrap();
    }
    p
}

#[test]
fn root_circle_above_base_circle_still_builds() {
    let pair = GearPair::from_params(&pinion_and_sixty_tooth_gear().typed().gear).unwrap();
    assert!(pair.spec.gear.root_radius > pair.base_radius_g);
    assert!(pair.spec.pinion.root_radius < pair.base_radius_p);
    let t = table(&pair, 201);
    let (u_max, k_max) = peak(&t);
    let c = &t.curves[0];
    assert!(c.stiffness.iter().all(|k| k.is_finite() && *k > 0.0));
    let k_mean = mean_mesh_stiffness(&StiffnessSource::Table(t.clone()), &pair, 0.0);
    eprintln!(
        "28/60: σ = {:.3}, max pair {:.2} MN/m at ū = {u_max:.3}, mean mesh {:.2} MN/m",
        pair.contact_ratio,
        k_max / 1e6,
        k_mean / 1e6
    );
    // The bigger gear's teeth are stiffer (wider at the root): the pair is a
    // little stiffer than the 28/28 reference, but of the same order.
    let (_, k_ref) = peak(&table(&reference(), 201));
    assert!(k_max > k_ref && k_max < 1.3 * k_ref, "{k_max} vs {k_ref}");
    // Through the parameters too.
    let mut p = pinion_and_sixty_tooth_gear();
    p.apply_set("mesh.stiffness.model=analytical").unwrap();
    let source = StiffnessSource::from_params(&p.typed().mesh.stiffness, &pair).unwrap();
    assert_eq!(source, StiffnessSource::Table(t));
}

#[test]
fn parameters_select_the_analytical_table() {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("mesh.stiffness.model=analytical").unwrap();
    let pair = GearPair::from_params(&p.typed().gear).unwrap();
    let source = StiffnessSource::from_params(&p.typed().mesh.stiffness, &pair).unwrap();
    let direct = analytical_table(&pair, &AnalyticalOptions::default()).unwrap();
    assert_eq!(source, StiffnessSource::Table(direct));
}

#[test]
fn bad_options_are_rejected() {
    let pair = reference();
    let bad = [
        AnalyticalOptions {
            positions: 1,
            ..AnalyticalOptions::default()
        },
        AnalyticalOptions {
            bore_radius_ratio: 1.2,
            ..AnalyticalOptions::default()
        },
        AnalyticalOptions {
            quadrature_nodes: 2,
            ..AnalyticalOptions::default()
        },
        AnalyticalOptions {
            rack_tip_radius_coefficient: Some(-0.1),
            ..AnalyticalOptions::default()
        },
    ];
    for o in bad {
        assert!(analytical_table(&pair, &o).is_err(), "{o:?}");
    }
}

#[test]
fn radial_root_thickness_is_more_compliant() {
    // S_f from the radially extrapolated flank (θ_f = ψ_b) instead of the
    // generated root: thinner root, larger body compliance.
    let pair = reference();
    let radial = analytical_table(
        &pair,
        &AnalyticalOptions {
            rack_tip_radius_coefficient: None,
            ..AnalyticalOptions::default()
        },
    )
    .unwrap();
    let (_, k_radial) = peak(&radial);
    let (_, k_default) = peak(&table(&pair, 201));
    eprintln!(
        "max pair stiffness with radial S_f: {:.2} MN/m",
        k_radial / 1e6
    );
    assert!(k_radial < k_default && k_radial > 0.7 * k_default);
}
