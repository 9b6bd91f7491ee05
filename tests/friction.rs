//! Sliding friction models I–IV (docs/model.md §5).

use gearnoise::config::ParamSet;
use gearnoise::excitation::{static_contact_at, FrictionModel, MeshModel};
use gearnoise::gear::{rpm_to_rad_per_s, GearPair};

const MODELS: [&str; 5] = [
    "none",
    "coulomb",
    "benedict_kelley",
    "xu_ehl",
    "smoothed_coulomb",
];

fn params(model: &str) -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set(&format!("friction.model={model}")).unwrap();
    p
}

fn mesh(model: &str) -> MeshModel {
    MeshModel::from_params(&params(model).typed()).unwrap()
}

fn omega() -> f64 {
    rpm_to_rad_per_s(4875.0)
}

#[test]
fn models_are_read_from_the_parameters() {
    let m = |name: &str| FrictionModel::from_params(&params(name).typed().friction);
    assert_eq!(m("none"), FrictionModel::None);
    assert_eq!(m("coulomb"), FrictionModel::Coulomb { mu0: 0.04 });
    assert_eq!(
        m("benedict_kelley"),
        FrictionModel::BenedictKelley {
            viscosity_mpa_s: 15.0,
            roughness_um: 0.4
        }
    );
    assert_eq!(
        m("xu_ehl"),
        FrictionModel::XuEhl {
            viscosity_mpa_s: 15.0,
            roughness_um: 0.4
        }
    );
    assert_eq!(
        m("smoothed_coulomb"),
        FrictionModel::SmoothedCoulomb {
            mu_avg: 0.04,
            smoothing_per_m: 2000.0
        }
    );
}

#[test]
fn friction_power_is_never_positive() {
    for torque in [22.6, 90.4] {
        for name in MODELS {
            for speed in [2044.0, 4875.0] {
                let m = mesh(name);
                let w = rpm_to_rad_per_s(speed);
                let mut most_negative: f64 = 0.0;
                for i in 0..4000 {
                    let phase = (f64::from(i) + 0.5) / 4000.0;
                    let inst = m.evaluate(phase, w, torque);
                    let contact = static_contact_at(&m, phase, torque);
                    let power: f64 = inst
                        .slots()
                        .iter()
                        .zip(&contact.loads)
                        .map(|(p, &n)| -p.friction * n * m.pair.contact_velocities(p.u, w).sliding)
                        .sum();
                    assert!(power <= 0.0, "{name} Φ = {phase}: friction power {power} W");
                    most_negative = most_negative.min(power);
                }
                if name == "none" {
                    assert_eq!(most_negative, 0.0);
                } else {
                    assert!(most_negative < -1.0, "{name}: {most_negative} W");
                }
            }
        }
    }
}

/// μ of a single contact carrying the whole load at u.
fn mu_at(model: &FrictionModel, pair: &GearPair, u: f64) -> f64 {
    model.coefficient(pair, u, 22.6 / pair.base_radius_p, omega())
}

#[test]
fn signs_follow_approach_and_recess() {
    for name in &MODELS[1..] {
        let m = mesh(name);
        let g = &m.pair;
        for i in 0..=100 {
            let u = g.u_start + (g.u_end - g.u_start) * f64::from(i) / 100.0;
            let mu = mu_at(&m.friction, g, u);
            if u < g.u_pitch - 1e-6 {
                assert!(mu < 0.0, "{name}: μ({u}) = {mu} in approach");
            } else if u > g.u_pitch + 1e-6 {
                assert!(mu > 0.0, "{name}: μ({u}) = {mu} in recess");
            }
        }
    }
    let none = mesh("none");
    for i in 0..100 {
        let inst = none.evaluate(f64::from(i) / 100.0, omega(), 22.6);
        assert!(inst.slots().iter().all(|p| p.friction == 0.0));
    }
}

#[test]
fn coulomb_and_benedict_kelley_reverse_at_the_pitch_point() {
    for name in ["coulomb", "benedict_kelley"] {
        let m = mesh(name);
        let g = &m.pair;
        let before = mu_at(&m.friction, g, g.u_pitch - 1e-9);
        let after = mu_at(&m.friction, g, g.u_pitch + 1e-9);
        assert!(before < -0.01 && after > 0.01, "{name}: {before} → {after}");
        assert!((before + after).abs() < 1e-6, "{name}: jump is symmetric");
    }
    let m = mesh("coulomb");
    let g = &m.pair;
    assert_eq!(mu_at(&m.friction, g, g.u_start), -0.04);
    assert_eq!(mu_at(&m.friction, g, g.u_end), 0.04);
}

#[test]
fn xu_and_smoothed_coulomb_are_continuous_at_the_pitch_point() {
    for name in ["xu_ehl", "smoothed_coulomb"] {
        let m = mesh(name);
        let g = &m.pair;
        let at = mu_at(&m.friction, g, g.u_pitch);
        assert!(at.abs() < 1e-9, "{name}: μ(u_P) = {at}");
        let mut prev = mu_at(&m.friction, g, g.u_pitch - 1e-4);
        // Fine steps across the pitch point: no jumps.
        for i in -99..=100 {
            let u = g.u_pitch + 1e-6 * f64::from(i);
            let mu = mu_at(&m.friction, g, u);
            assert!(
                (mu - prev).abs() < 2e-3,
                "{name}: jump {prev} → {mu} at {u}"
            );
            prev = mu;
        }
        let near = mu_at(&m.friction, g, g.u_pitch + 1e-7);
        assert!(near.abs() < 1e-3, "{name}: μ(u_P + 0.1 µm) = {near}");
    }
}

/// (|μ|, W_i/W) of every pair on the path at the reference point (4875 rpm,
/// 22.6 N·m), at least `clear` (m) from the pitch point.
fn reference_magnitudes(name: &str, clear: f64) -> Vec<(f64, f64)> {
    let m = mesh(name);
    let mut out = Vec::new();
    for i in 0..2000 {
        let inst = m.evaluate((f64::from(i) + 0.5) / 2000.0, omega(), 22.6);
        let k = inst.total_stiffness();
        for p in inst.slots() {
            if p.in_contact && p.stiffness > 0.0 && (p.u - m.pair.u_pitch).abs() >= clear {
                out.push((p.friction.abs(), p.stiffness / k));
            }
        }
    }
    out
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    })
}

#[test]
fn magnitudes_at_the_reference_point_are_realistic() {
    for name in &MODELS[1..] {
        let mu = reference_magnitudes(name, 1e-3);
        assert!(mu.len() > 1000);
        // Every pair carrying a real share of the load (≥ 10 % of W).
        let (lo, hi) = range(mu.iter().filter(|(_, s)| *s >= 0.1).map(|(m, _)| *m));
        assert!(lo >= 0.01 && hi <= 0.1, "{name}: |μ| in [{lo}, {hi}]");
        // Benedict–Kelley falls with the pair load (log10 of W_n): below 0.01
        // only while a pair carries under 5 % of W, i.e. on the stiffness ramps
        // at the ends of its contact; the other models stay in range throughout.
        let (lo_all, hi_all) = range(mu.iter().map(|(m, _)| *m));
        assert!(hi_all <= 0.1, "{name}: max |μ| {hi_all}");
        if *name == "benedict_kelley" {
            let (_, hi_low) = range(mu.iter().filter(|(m, _)| *m < 0.01).map(|(_, s)| *s));
            assert!(hi_low < 0.05, "{name}: |μ| < 0.01 at load share {hi_low}");
        } else {
            assert!(lo_all >= 0.01, "{name}: min |μ| {lo_all}");
        }
    }
}

#[test]
fn benedict_kelley_matches_the_formula() {
    let m = mesh("benedict_kelley");
    let g = &m.pair;
    let w_omega = omega();
    for (u, load) in [
        (g.u_start + 1e-4, 300.0),
        (g.u_end - 1e-4, 541.0),
        (g.u_pitch + 2e-3, 200.0),
    ] {
        // Written out from docs/model.md §5 II in its own units.
        let b_mm = 6.35;
        let omega_g = w_omega; // unity ratio
        let vp = w_omega * u;
        let vg = omega_g * (g.line_of_action - u);
        let vs = (vp - vg).abs().max(0.01);
        let vd = vp + vg;
        let arg = 29700.0 * (load / b_mm) / (15.0 * vs * vd * vd);
        let want = 0.0144 / (1.13 - 0.4) * arg.log10() * (u - g.u_pitch).signum();
        let got = m.friction.coefficient(g, u, load, w_omega);
        assert!((got - want).abs() < 1e-12, "u = {u}: {got} vs {want}");
    }
    // The sliding speed is floored at 0.01 m/s.
    let at = m.friction.coefficient(g, g.u_pitch + 1e-9, 541.0, w_omega);
    let vd = w_omega * g.line_of_action;
    let want = 0.0144 / 0.73 * (29700.0 * (541.0 / 6.35) / (15.0 * 0.01 * vd * vd)).log10();
    assert!((at - want).abs() < 1e-6, "{at} vs {want}");
    // No load, no friction.
    assert_eq!(m.friction.coefficient(g, g.u_end - 1e-4, 0.0, w_omega), 0.0);
}

#[test]
fn xu_ehl_matches_the_formula() {
    let m = mesh("xu_ehl");
    let g = &m.pair;
    let b = [
        -8.916465, 1.03303, 1.036077, -0.354068, 2.812084, -0.100601, 0.752755, -0.390958, 0.620305,
    ];
    let w_omega = omega();
    let e_star = 1.0 / (2.0 * (1.0 - 0.3f64.powi(2)) / 206.9e9);
    for (u, load) in [
        (g.u_start + 1e-4, 300.0),
        (g.u_end - 1e-4, 541.0),
        (g.u_pitch - 2e-3, 541.0),
    ] {
        let vp = w_omega * u;
        let vg = w_omega * (g.line_of_action - u);
        let ve = 0.5 * (vp + vg);
        let sr = ((vp - vg) / ve).abs();
        let (rho_p, rho_g) = (u, g.line_of_action - u);
        let r = rho_p * rho_g / (rho_p + rho_g);
        let ph = (load / 6.35e-3 * e_star / (std::f64::consts::PI * r)).sqrt() / 1e9;
        let x = sr * ph * 15f64.log10();
        let f = b[0] + b[3] * x + b[4] * (-x).exp() + b[8] * 0.4f64.exp();
        let want = f.exp()
            * ph.powf(b[1])
            * sr.powf(b[2])
            * ve.powf(b[5])
            * 15f64.powf(b[6])
            * r.powf(b[7])
            * (u - g.u_pitch).signum();
        let got = m.friction.coefficient(g, u, load, w_omega);
        assert!((got - want).abs() < 1e-12, "u = {u}: {got} vs {want}");
    }
}

#[test]
fn smoothed_coulomb_matches_the_formula() {
    let m = mesh("smoothed_coulomb");
    let g = &m.pair;
    for d in [-5e-3f64, -1e-3, -1e-4, 0.0, 2e-4, 3e-3, 7e-3] {
        let a = 2000.0 * d;
        let want = 2.0 * 0.04 / std::f64::consts::PI * (a.atan() + a / (1.0 + a * a));
        let got = mu_at(&m.friction, g, g.u_pitch + d);
        assert!((got - want).abs() < 1e-15, "A = {d}: {got} vs {want}");
        assert!(got.abs() <= 0.04);
    }
    // Far from the pitch point it tends to ±μ_avg.
    assert!((mu_at(&m.friction, g, g.u_end) - 0.04).abs() < 1e-3);
}

#[test]
fn pair_load_for_friction_is_the_stiffness_share() {
    // Benedict–Kelley depends on the load: two pairs share W as k_i/Σk.
    let m = mesh("benedict_kelley");
    let g = &m.pair;
    let w = 22.6 / g.base_radius_p;
    let inst = m.evaluate(0.3, omega(), 22.6);
    let k = inst.total_stiffness();
    for p in inst.slots().iter().filter(|p| p.in_contact) {
        let want = m.friction.coefficient(g, p.u, w * p.stiffness / k, omega());
        assert_eq!(p.friction, want);
    }
    let single = m.evaluate(0.8, omega(), 22.6);
    let p = single.pairs[1];
    assert_eq!(p.friction, m.friction.coefficient(g, p.u, w, omega()));
}

#[test]
fn every_model_is_finite_at_standstill() {
    for model in [
        "none",
        "coulomb",
        "benedict_kelley",
        "xu_ehl",
        "smoothed_coulomb",
    ] {
        let mut p = gearnoise::config::ParamSet::nasa_glenn();
        p.apply_set(&format!("friction.model={model}")).unwrap();
        let mesh = gearnoise::excitation::MeshModel::from_params(&p.typed()).unwrap();
        for i in 0..200 {
            let inst = mesh.evaluate(i as f64 / 200.0, 0.0, 22.6);
            for s in inst.slots() {
                assert!(
                    s.friction.is_finite() && s.friction.abs() < 1.0,
                    "{model}: μ = {}",
                    s.friction
                );
            }
        }
    }
}
