//! Energy balance over one steady period (no friction): the power the mesh
//! pumps in — parametric stiffness variation ∮½δ_i² dk_i and excitation work
//! −ΣN_i ė_i — equals the power the mesh and bearing dampers dissipate.
//! (The mean input power W⟨ξ̇⟩ of the torques vanishes over a period.)

use std::collections::HashMap;

use gearnoise::config::ParamSet;
use gearnoise::dynamics::equations::{XI, X_G, X_P, Y_G, Y_P};
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::GearSystem;
use gearnoise::gear::rpm_to_rad_per_s;

/// (pumped, dissipated) mean power over one mesh cycle, W.
fn balance(sets: &[&str], per_cycle: usize) -> (f64, f64) {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("friction.model=none").unwrap();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let (rpm, torque) = (4875.0, 22.6);
    let omega = rpm_to_rad_per_s(rpm);
    let f_m = system.mesh.pair.mesh_frequency_hz(rpm);
    let dt = 1.0 / (f_m * per_cycle as f64);
    let sim = Simulator::new(&system, 512);
    let drive = DriveRamp::constant(rpm, torque);
    let mut s = SimState::default();
    // Settle with coarse output samples (the steps are set by the simulator's grid).
    sim.advance(&mut s, &drive, 1.0 / (f_m * 16.0), 800 * 16, |_| {});
    // Start half a sample past the cycle boundary so the window holds exactly
    // one entry and one exit of a pair.
    sim.advance(&mut s, &drive, 0.5 * dt, 1, |_| {});
    let b = system.bearings;
    // Stieltjes sum ∫½δ² dk per pair (keyed by its teeth): exact for the jumps
    // of a pair entering or leaving with non-zero stiffness too.
    // Per pair: (k, δ, δ̇, ū) at the previous sample.
    let mut previous: HashMap<(u32, u32), (f64, f64, f64, f64)> = HashMap::new();
    let phase_rate = 28.0 * omega / (2.0 * std::f64::consts::PI);
    let sigma = system.mesh.pair.contact_ratio;
    let (mut parametric, mut excitation, mut dissipated) = (0.0, 0.0, 0.0);
    for j in 0..=per_cycle {
        let (z, zd) = (&s.state.pos, &s.state.vel);
        let delta0 = z[XI] + z[X_P] - z[X_G];
        let rate0 = zd[XI] + zd[X_P] - zd[X_G];
        let inst = system.mesh.evaluate(s.phase, omega, torque);
        let mut current = HashMap::new();
        // Trapezoid weights for the sampled integrands over the closed period.
        let w = if j == 0 || j == per_cycle { 0.5 } else { 1.0 };
        for pair in inst.slots().iter().filter(|q| q.in_contact) {
            let (e, e_rate) = (pair.dh + pair.relief, pair.dh_rate + pair.relief_rate);
            let (d, d_rate) = (delta0 - e, rate0 - e_rate);
            let n = pair.stiffness * d + pair.damping * d_rate;
            excitation -= w * n * e_rate * dt;
            dissipated += w * pair.damping * d_rate * d_rate * dt;
            current.insert(
                (pair.pinion_tooth, pair.gear_tooth),
                (pair.stiffness, d, d_rate, pair.ubar),
            );
        }
        if j > 0 {
            for (key, &(k, d, d_rate, ubar)) in &current {
                match previous.get(key) {
                    Some(&(k0, d0, _, _)) => {
                        parametric += 0.5 * (0.5 * (d + d0)).powi(2) * (k - k0)
                    }
                    None => {
                        // Entered at ū = 0, ū/Φ̇ seconds ago: the jump from 0 to k(0).
                        let k_entry = system.mesh.stiffness.pair_stiffness(0.0, torque);
                        let d_entry = d - d_rate * ubar / phase_rate;
                        let slope = system
                            .mesh
                            .stiffness
                            .pair_stiffness_slope(0.5 * ubar, torque);
                        parametric += 0.5 * d_entry * d_entry * k_entry
                            + 0.5 * (0.5 * (d + d_entry)).powi(2) * slope * ubar;
                    }
                }
            }
            for (key, &(k0, d0, d_rate0, ubar0)) in &previous {
                if !current.contains_key(key) {
                    // Left at ū = σ: the ramp up to σ, then the jump from k(σ) to 0.
                    let d_exit = d0 + d_rate0 * (sigma - ubar0) / phase_rate;
                    let k_exit = system.mesh.stiffness.pair_stiffness(sigma, torque);
                    parametric += 0.5 * (0.5 * (d0 + d_exit)).powi(2) * (k_exit - k0)
                        - 0.5 * d_exit * d_exit * k_exit;
                }
            }
        }
        dissipated += w
            * dt
            * (b.cy_p * zd[Y_P].powi(2)
                + b.cx_p * zd[X_P].powi(2)
                + b.cx_g * zd[X_G].powi(2)
                + b.cy_g * zd[Y_G].powi(2));
        previous = current;
        sim.advance(&mut s, &drive, dt, 1, |_| {});
    }
    let period = per_cycle as f64 * dt;
    ((parametric + excitation) / period, dissipated / period)
}

#[test]
fn pumped_power_equals_dissipated_power_over_a_period() {
    for sets in [
        vec![],
        vec![
            "undulation.pinion.kind=sinusoidal",
            "undulation.pinion.harmonic=2",
        ],
        vec!["undulation.pinion.kind=periodic", "analysis.model=1dof-ltv"],
        vec!["mesh.stiffness.model=analytical"],
        vec![
            "gear.tip_relief.amount_um=5",
            "undulation.pinion.kind=periodic",
        ],
    ] {
        let (p_in, p_out) = balance(&sets, 4096);
        assert!(p_out > 0.0, "{sets:?}: no dissipation");
        let rel = (p_in - p_out).abs() / p_out;
        eprintln!("{sets:?}: {p_in} W pumped, {p_out} W dissipated ({rel:e})");
        assert!(
            rel < 1e-4,
            "{sets:?}: pumped {p_in} W vs dissipated {p_out} W ({rel:e})"
        );
    }
}
