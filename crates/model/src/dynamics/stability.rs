//! A work bound from the model's own inputs: the integration step must
//! resolve the highest natural frequency, or RK4 (docs/model.md §8) diverges and
//! the steady-state solvers chase non-finite numbers without end.
//!
//! The bound is on the eigenvalues λ of the LTI state matrix (docs/model.md §7,
//! K = K_b + k̄ v vᵀ, C = C_b + c̄ v vᵀ, friction left out): the undamped
//! ω_r² are ≥ 0, so ω_max² ≤ Σ ω_r² = tr(M⁻¹K), and the damping rates sum to
//! at most tr(M⁻¹C), so |λ| ≤ ω̂ = tr(M⁻¹C) + √tr(M⁻¹K): in closed form,
//! finite or infinite, never an iteration. RK4 is stable for every h λ in
//! the left half-plane with |h λ| ≤ 2.5 (|R| ≤ 0.88; it reaches 1 near 2.6
//! on the imaginary axis at 2√2); steps are sized to ω̂ h ≤
//! [`MAX_OMEGA_STEP`] = 2.5. The mesh terms are taken at [`MESH_PEAK`] × k̄
//! and × c̄: with two pairs in contact the instantaneous stiffness and damping
//! exceed their means (a state that still turns non-finite is caught by the
//! solvers).

use super::GearSystem;
use crate::error::{compact, Error, Result};

/// Largest ω̂ h the integrators accept (ω̂ from [`highest_frequency_bound`]).
pub const MAX_OMEGA_STEP: f64 = 2.5;

/// Instantaneous mesh stiffness (and damping) over its cycle mean k̄ that
/// the bound allows for.
pub const MESH_PEAK: f64 = 2.0;

/// Most steps per mesh cycle any model command takes (the maximum of
/// `analysis.steps_per_cycle`).
pub const MAX_STEPS_PER_CYCLE: usize = 65_536;

/// Upper bound ω̂ ≥ |λ|max on the model's eigenvalues, rad/s (∞ when an
/// inertia is too small for f64), and the mass or inertia parameter that
/// contributes most to it.
pub fn highest_frequency_bound(system: &GearSystem) -> (f64, &'static str) {
    let pair = &system.mesh.pair;
    let (rp, rg) = (pair.base_radius_p, pair.base_radius_g);
    let k = MESH_PEAK * system.mesh.mean_stiffness;
    let c = system.mesh.damping_per_stiffness() * k;
    let b = &system.bearings;
    // (tr M⁻¹K, tr M⁻¹C) per inertia: torsion (in every model), translation.
    let mut terms = vec![
        (
            rp * rp / system.inertia_p,
            k,
            c,
            "inertia.pinion.polar_inertia_kg_m2",
        ),
        (
            rg * rg / system.inertia_g,
            k,
            c,
            "inertia.gear.polar_inertia_kg_m2",
        ),
    ];
    if system.model.is_six_dof() {
        let (kp, cp) = (b.kx_p + b.ky_p + k, b.cx_p + b.cy_p + c);
        let (kg, cg) = (b.kx_g + b.ky_g + k, b.cx_g + b.cy_g + c);
        terms.push((1.0 / system.mass_p, kp, cp, "inertia.pinion.mass_kg"));
        terms.push((1.0 / system.mass_g, kg, cg, "inertia.gear.mass_kg"));
    }
    let bound = |inv: f64, k: f64, c: f64| inv * c + (inv * k).sqrt();
    let stiff: f64 = terms.iter().map(|t| t.0 * t.1).sum();
    let damp: f64 = terms.iter().map(|t| t.0 * t.2).sum();
    let omega = damp + stiff.sqrt();
    let worst = terms
        .iter()
        .max_by(|a, b| bound(a.0, a.1, a.2).total_cmp(&bound(b.0, b.1, b.2)))
        .map_or("inertia.pinion.polar_inertia_kg_m2", |t| t.3);
    (if omega.is_nan() { f64::INFINITY } else { omega }, worst)
}

/// Steps per mesh cycle of `cycle_seconds` that resolve the highest natural
/// frequency: at least `requested`, raised (to an even count) until
/// ω̂ h ≤ [`MAX_OMEGA_STEP`]; an error naming the parameters responsible when
/// that needs more than [`MAX_STEPS_PER_CYCLE`].
pub fn steps_per_cycle(system: &GearSystem, cycle_seconds: f64, requested: usize) -> Result<usize> {
    if !(cycle_seconds.is_finite() && cycle_seconds > 0.0) {
        // No mesh cycle (speed 0, NaN): the operating-point check names it.
        return Ok(requested);
    }
    let (omega, worst) = highest_frequency_bound(system);
    let needed = (omega * cycle_seconds / MAX_OMEGA_STEP).ceil();
    if needed <= requested as f64 {
        return Ok(requested);
    }
    if needed > MAX_STEPS_PER_CYCLE as f64 || !needed.is_finite() {
        return Err(unresolvable(
            system,
            omega,
            worst,
            &format!(
                "{} steps per mesh cycle of {} s (at most {MAX_STEPS_PER_CYCLE})",
                compact(needed),
                compact(cycle_seconds)
            ),
        ));
    }
    Ok((needed as usize).div_ceil(2) * 2)
}

/// `Ok` when steps of at most `max_step_s` (named by `step_param`) resolve
/// the highest natural frequency (ω̂ h ≤ [`MAX_OMEGA_STEP`]).
pub fn check_max_step(system: &GearSystem, max_step_s: f64, step_param: &str) -> Result<()> {
    let (omega, worst) = highest_frequency_bound(system);
    if omega * max_step_s <= MAX_OMEGA_STEP {
        return Ok(());
    }
    Err(unresolvable(
        system,
        omega,
        worst,
        &format!(
            "steps ≤ {} µs ({step_param} = {})",
            compact(MAX_OMEGA_STEP / omega * 1e6),
            compact(max_step_s * 1e6)
        ),
    ))
}

fn unresolvable(system: &GearSystem, omega: f64, worst: &str, needs: &str) -> Error {
    let value = match worst {
        "inertia.pinion.mass_kg" => system.mass_p,
        "inertia.gear.mass_kg" => system.mass_g,
        "inertia.pinion.polar_inertia_kg_m2" => system.inertia_p,
        _ => system.inertia_g,
    };
    Error::Unsupported(format!(
        "the model's fastest eigenvalue (|λ| ≤ {} rad/s, set by {worst} = {} against the \
         mesh and bearing stiffness) needs {needs} for a stable integration: check {worst}",
        compact(omega),
        compact(value)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ParamSet;

    #[test]
    fn the_reference_gear_needs_no_extra_steps() {
        let system = GearSystem::from_params(&ParamSet::nasa_glenn().typed()).unwrap();
        let (omega, _) = highest_frequency_bound(&system);
        eprintln!("omega bound {omega} rad/s, h at 5 us: {}", omega * 5e-6);
        assert!(omega * 5e-6 < 0.5);
    }
}
