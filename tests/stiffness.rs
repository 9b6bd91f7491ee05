//! The simplified stiffness variation (docs/model.md §3, source 1).

use gearnoise::config::ParamSet;
use gearnoise::excitation::stiffness::SimplifiedStiffness;
use gearnoise::excitation::{mean_mesh_stiffness, MeshModel, StiffnessSource};
use gearnoise::gear::GearPair;
use gearnoise::Error;

fn model_with(sets: &[&str]) -> MeshModel {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    MeshModel::from_params(&p.typed()).unwrap()
}

fn simplified(model: &MeshModel) -> &SimplifiedStiffness {
    match &model.stiffness {
        StiffnessSource::Simplified(s) => s,
        other => panic!("expected the simplified source, got {other:?}"),
    }
}

/// Σ k_i at mesh phase Φ.
fn mesh_k(model: &MeshModel, phase: f64) -> f64 {
    model.evaluate(phase, 0.0, 22.6).total_stiffness()
}

fn brute_force_mean(model: &MeshModel, samples: usize) -> f64 {
    (0..samples)
        .map(|i| mesh_k(model, (i as f64 + 0.5) / samples as f64))
        .sum::<f64>()
        / samples as f64
}

#[test]
fn mean_over_a_cycle_is_exactly_the_mean_stiffness() {
    let cases: [(&[&str], f64); 4] = [
        (&[], 64.2e6),
        (&["mesh.stiffness.double_to_single_ratio=2.0"], 64.2e6),
        (
            &[
                "mesh.stiffness.double_to_single_ratio=3.2",
                "mesh.stiffness.ramp_width=0.1",
                "mesh.stiffness.mean_mn_per_m=120.0",
            ],
            120e6,
        ),
        (&["mesh.stiffness.double_to_single_ratio=1.0"], 64.2e6),
    ];
    for (sets, k_bar) in cases {
        let m = model_with(sets);
        let exact = mean_mesh_stiffness(&m.stiffness, &m.pair, 22.6);
        assert!((exact - k_bar).abs() < 1e-9 * k_bar, "{sets:?}: {exact}");
        assert!((m.mean_stiffness - k_bar).abs() < 1e-9 * k_bar);
        let brute = brute_force_mean(&m, 100_000);
        assert!(
            (brute - k_bar).abs() < 1e-6 * k_bar,
            "{sets:?}: brute force {brute}"
        );
    }
}

#[test]
fn mesh_stiffness_is_the_trapezoidal_wave() {
    let m = model_with(&[]);
    let s = simplified(&m);
    let sigma = m.pair.contact_ratio;
    let w = 0.02;
    let (kl, kh) = (s.k_low, s.k_high);
    assert!((kh / kl - 1.5).abs() < 1e-12, "r = {}", kh / kl);
    // k_L from the mean: k_H(σ−1−w) + k_L(2−σ+w) = k̄.
    let mean = kh * (sigma - 1.0 - w) + kl * (2.0 - sigma + w);
    assert!((mean - 64.2e6).abs() < 1e-6);
    assert!((kl * 1e-6 - 50.333).abs() < 1e-3, "k_L = {kl}");
    let tol = 1e-6 * kh;
    for i in 0..2000 {
        let tau = (f64::from(i) + 0.5) / 2000.0;
        let want = if tau < w {
            kl + (kh - kl) * tau / w
        } else if tau <= sigma - 1.0 - w {
            kh
        } else if tau < sigma - 1.0 {
            kh - (kh - kl) * (tau - (sigma - 1.0 - w)) / w
        } else {
            kl
        };
        let got = mesh_k(&m, tau + 7.0);
        assert!(
            (got - want).abs() < tol,
            "τ̄ = {tau}: Σk = {got}, want {want}"
        );
    }
}

#[test]
fn pair_stiffness_passes_through_the_eight_points() {
    let m = model_with(&[]);
    let s = simplified(&m);
    let sigma = m.pair.contact_ratio;
    let w = 0.02;
    let (kl, half) = (s.k_low, s.k_high / 2.0);
    let points = [
        (0.0, 0.0),
        (w, half),
        (sigma - 1.0 - w, half),
        (sigma - 1.0, kl),
        (1.0, kl),
        (1.0 + w, half),
        (sigma - w, half),
        (sigma, 0.0),
    ];
    for (u, k) in points {
        assert!((s.pair_stiffness(u) - k).abs() < 1e-6, "k_pair({u})");
    }
    // Linear in between, zero outside the path.
    let mid = 0.5 * (1.0 + w + sigma - w);
    assert!((s.pair_stiffness(mid) - half).abs() < 1e-6);
    assert!((s.pair_stiffness(0.5 * w) - 0.5 * half).abs() < 1e-6);
    for u in [-1e-9, -0.5, sigma + 1e-9, 1.9, f64::NAN] {
        assert_eq!(s.pair_stiffness(u), 0.0, "outside at {u}");
    }
    assert_eq!(s.breakpoints().len(), 8);
}

#[test]
fn ratio_two_gives_a_constant_pair_plateau() {
    let m = model_with(&["mesh.stiffness.double_to_single_ratio=2.0"]);
    let s = simplified(&m);
    let sigma = m.pair.contact_ratio;
    let w = 0.02;
    let height = 64.2e6 / (sigma - w);
    for i in 0..=1000 {
        let u = w + (sigma - 2.0 * w) * f64::from(i) / 1000.0;
        let k = s.pair_stiffness(u);
        assert!(
            (k - height).abs() < 1e-6 * height,
            "k_pair({u}) = {k}, want {height}"
        );
    }
    // A plain trapezoid: ramps over [0, w] and [σ−w, σ].
    assert!((s.pair_stiffness(w / 2.0) - height / 2.0).abs() < 1e-6 * height);
    assert!((s.pair_stiffness(sigma - w / 4.0) - height / 4.0).abs() < 1e-6 * height);
}

/// |X_1| / mean of one period of samples, by a direct DFT.
fn first_normalised_harmonic(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let a = 2.0 * std::f64::consts::PI * k as f64 / n;
        re += v * a.cos();
        im -= v * a.sin();
    }
    2.0 * (re * re + im * im).sqrt() / n / mean
}

#[test]
fn first_harmonic_is_about_a_quarter_at_ratio_one_and_a_half() {
    let m = model_with(&[]);
    let x: Vec<f64> = (0..4096)
        .map(|i| mesh_k(&m, f64::from(i) / 4096.0))
        .collect();
    let h1 = first_normalised_harmonic(&x);
    assert!((h1 - 0.246).abs() < 1e-3, "first harmonic {h1}");
    assert!((h1 - 0.25).abs() < 0.01);
    // It grows with r and vanishes at r = 1 (constant mesh stiffness).
    let stiffer = model_with(&["mesh.stiffness.double_to_single_ratio=2.0"]);
    let x2: Vec<f64> = (0..4096)
        .map(|i| mesh_k(&stiffer, f64::from(i) / 4096.0))
        .collect();
    assert!(first_normalised_harmonic(&x2) > h1 + 0.05);
    let flat = model_with(&["mesh.stiffness.double_to_single_ratio=1.0"]);
    for i in 0..100 {
        let k = mesh_k(&flat, f64::from(i) / 100.0);
        assert!((k - 64.2e6).abs() < 1e-6 * 64.2e6);
    }
}

#[test]
fn ramp_width_out_of_range_is_rejected() {
    let g = GearPair::from_params(&ParamSet::nasa_glenn().typed().gear).unwrap();
    let sigma = g.contact_ratio;
    let w_max = (sigma - 1.0) / 2.0;
    for w in [0.0, -0.01, w_max, w_max + 1e-6, 0.3, 0.49] {
        match SimplifiedStiffness::new(64.2e6, 1.5, w, sigma) {
            Err(Error::InvalidParameter { name, accepted, .. }) => {
                assert_eq!(name, "mesh.stiffness.ramp_width");
                assert!(accepted.contains("0.2855"), "{accepted}");
            }
            other => panic!("w = {w} must be rejected, got {other:?}"),
        }
    }
    assert!(SimplifiedStiffness::new(64.2e6, 1.5, w_max - 1e-6, sigma).is_ok());
    // Through the parameters: inside the registry range, beyond (σ−1)/2.
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("mesh.stiffness.ramp_width=0.3").unwrap();
    match MeshModel::from_params(&p.typed()) {
        Err(Error::InvalidParameter { name, value, .. }) => {
            assert_eq!(name, "mesh.stiffness.ramp_width");
            assert_eq!(value, "0.3");
        }
        other => panic!("expected a ramp width error, got {other:?}"),
    }
    // Outside the registry range: rejected when set.
    for text in [
        "mesh.stiffness.ramp_width=0",
        "mesh.stiffness.ramp_width=0.6",
    ] {
        assert!(matches!(
            p.apply_set(text),
            Err(Error::InvalidParameter { .. })
        ));
    }
}

#[test]
fn contact_ratios_outside_one_to_two_are_rejected() {
    for sigma in [0.99, 1.0, 2.0, 2.4] {
        match SimplifiedStiffness::new(64.2e6, 1.5, 0.02, sigma) {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "mesh.stiffness.model"),
            other => panic!("σ = {sigma} must be rejected, got {other:?}"),
        }
    }
}

#[test]
fn mesh_damping_is_stiffness_proportional() {
    let m = model_with(&[]);
    let (jp, jg) = (3.71e-4, 3.71e-4);
    let (rbp, rbg) = (m.pair.base_radius_p, m.pair.base_radius_g);
    let me = jp * jg / (jp * rbg * rbg + jg * rbp * rbp);
    assert!((m.equivalent_mass - me).abs() < 1e-12 * me);
    let per_k = 2.0 * 0.05 * (me / 64.2e6).sqrt();
    assert!((m.damping_per_stiffness() - per_k).abs() < 1e-12 * per_k);
    for i in 0..50 {
        let inst = m.evaluate(f64::from(i) / 50.0, 0.0, 22.6);
        for p in inst.slots() {
            assert!((p.damping - per_k * p.stiffness).abs() <= 1e-12 * per_k * 1e8);
        }
    }
}
