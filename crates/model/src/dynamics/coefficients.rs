//! The mesh coefficients the equations of motion see at one instant, after the
//! model choice (LTV/LTI), the freeze options and the excitation choice are applied.

use super::system::{Excitation, GearSystem};
use crate::excitation::{solve_static_contact, MeshInstant, PairInstant};
use crate::gear::MAX_PAIRS;

/// One effective mesh pair: N = k δ + c δ̇, δ = vᵀq − e (docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EffectivePair {
    /// Stiffness k_i, N/m.
    pub k: f64,
    /// Damping c_i, N·s/m.
    pub c: f64,
    /// Friction coefficient μ_i (signed).
    pub mu: f64,
    /// Moment arms X_pi, X_gi, m.
    pub arm_p: f64,
    pub arm_g: f64,
    /// Separation excitation e_i (Δh_i + tip relief, or the STE-based value), m.
    pub e: f64,
    /// Its rate ė_i, m/s.
    pub e_rate: f64,
}

/// All effective pairs at one instant, plus reporting quantities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshCoefficients {
    pub pairs: [EffectivePair; MAX_PAIRS],
    pub count: usize,
    /// Stiffness-weighted net Δh of the real mesh, m (reported as "dh").
    pub net_dh: f64,
    /// Loaded static transmission error ε, m (reported as "ste").
    pub ste: f64,
}

impl MeshCoefficients {
    /// The pairs in use.
    pub fn pairs(&self) -> &[EffectivePair] {
        &self.pairs[..self.count]
    }
}

/// Phase step of the central difference used for ε̇ under STE excitation, cycles.
const STE_RATE_STEP: f64 = 1e-6;

/// The separation e that makes the STE excitation reproduce ε as the static
/// deflection: ε − W/Σk_i(Φ) in the LTV models, ε − W/k̄ in the LTI models,
/// whose stiffness is the constant k̄ (see `docs/model-notes.md`).
fn ste_separation(system: &GearSystem, phase: f64, torque_nm: f64) -> f64 {
    let inst = system.mesh.evaluate(phase, 0.0, torque_nm);
    let load = torque_nm / system.mesh.pair.base_radius_p;
    let contact = solve_static_contact(&inst, load);
    let stiffness = if system.model.is_lti() {
        system.mesh.mean_stiffness
    } else {
        inst.total_stiffness()
    };
    contact.ste - load / stiffness
}

/// d/dt of the net excitation Δh = Σk_iΔh_i/Σk_i (the LTI's excitation), m/s:
/// [Σ(k̇_i Δh_i + k_i Δḣ_i) − Δh Σk̇_i] / Σk_i with k̇_i = dk/dū · dΦ/dt.
fn net_dh_rate(system: &GearSystem, inst: &MeshInstant, phase_rate: f64, torque_nm: f64) -> f64 {
    let (mut k, mut k_rate, mut ke_rate) = (0.0, 0.0, 0.0);
    for p in inst.slots().iter().filter(|p| p.in_contact) {
        let dk = system
            .mesh
            .stiffness
            .pair_stiffness_slope(p.ubar, torque_nm)
            * phase_rate;
        k += p.stiffness;
        k_rate += dk;
        ke_rate += dk * p.dh + p.stiffness * p.dh_rate;
    }
    if k > 0.0 {
        (ke_rate - inst.net_dh() * k_rate) / k
    } else {
        0.0
    }
}

/// The coefficients at mesh phase Φ (cycles), pinion speed Ω_p (rad/s) and
/// pinion torque T_p (N·m) for the system's model kind, freeze and excitation,
/// with the reporting quantities (net Δh, ε; docs/model.md §4) filled in.
#[inline(always)]
pub fn mesh_coefficients(
    system: &GearSystem,
    phase: f64,
    omega_p: f64,
    torque_nm: f64,
) -> MeshCoefficients {
    let mut inst = MeshInstant {
        pairs: [PairInstant::default(); MAX_PAIRS],
        count: 0,
    };
    system
        .mesh
        .evaluate_into(phase, omega_p, torque_nm, &mut inst);
    let mut out = coefficients_from_instant(system, &inst, phase, omega_p, torque_nm);
    report(system, &inst, torque_nm, &mut out);
    out
}

/// The coefficients the equations of motion need at mesh phase Φ (cycles),
/// pinion speed Ω_p (rad/s) and torque T_p (N·m), without the reporting
/// quantities (`net_dh` and `ste` are left at 0): the RK stage evaluation.
#[inline]
pub fn dynamic_coefficients(
    system: &GearSystem,
    phase: f64,
    omega_p: f64,
    torque_nm: f64,
) -> MeshCoefficients {
    let inst = system.mesh.evaluate(phase, omega_p, torque_nm);
    coefficients_from_instant(system, &inst, phase, omega_p, torque_nm)
}

/// Fill in the reporting quantities of `out` from the mesh instant they were
/// made of: the stiffness-weighted net Δh and the loaded static transmission
/// error ε of docs/model.md §4 (both m).
#[inline]
pub fn report(system: &GearSystem, inst: &MeshInstant, torque_nm: f64, out: &mut MeshCoefficients) {
    let load = torque_nm / system.mesh.pair.base_radius_p;
    out.net_dh = inst.net_dh();
    out.ste = static_te(inst, load);
}

/// ε of [`solve_static_contact`] alone, with the same arithmetic in the same
/// order (so the same bits), without building the load table: Σ_i k_i
/// max(0, ε − e_i) = W with the pairs brought in by increasing e_i (docs/model.md §4).
#[inline]
pub fn static_te(inst: &MeshInstant, load: f64) -> f64 {
    let mut order = [(0.0_f64, 0.0_f64); MAX_PAIRS];
    let mut m = 0;
    for p in inst.slots() {
        if p.in_contact && p.stiffness > 0.0 {
            // Stable insertion by e (total order, as the reference's stable sort).
            let e = p.dh + p.relief;
            let mut j = m;
            while j > 0 && order[j - 1].0.total_cmp(&e).is_gt() {
                order[j] = order[j - 1];
                j -= 1;
            }
            order[j] = (e, p.stiffness);
            m += 1;
        }
    }
    if m == 0 {
        return f64::NAN;
    }
    let (mut sum_k, mut sum_ke) = (0.0, 0.0);
    let mut ste = order[0].0;
    for j in 0..m {
        sum_k += order[j].1;
        sum_ke += order[j].1 * order[j].0;
        ste = (load + sum_ke) / sum_k;
        if j + 1 == m || ste <= order[j + 1].0 {
            break;
        }
    }
    ste
}

/// The coefficients made of an evaluated mesh instant `inst` at phase Φ
/// (cycles; only used by the ε excitation, whose rate is a central difference
/// in phase). Affine in the instant's Δh_i, Δḣ_i and relief for the Δh
/// excitation, which the exact propagators of [`super::propagator`] rely on.
/// `net_dh` and `ste` are left at 0.
#[inline(always)]
pub fn coefficients_from_instant(
    system: &GearSystem,
    inst: &MeshInstant,
    phase: f64,
    omega_p: f64,
    torque_nm: f64,
) -> MeshCoefficients {
    let mesh = &system.mesh;
    let pair = &mesh.pair;
    let total_k = inst.total_stiffness();
    let load = torque_nm / pair.base_radius_p;
    let phase_rate = pair.mesh_rate(omega_p);
    let (ste_e, ste_rate) = match system.excitation {
        Excitation::Undulation => (0.0, 0.0),
        Excitation::Ste => {
            let static_contact = solve_static_contact(inst, load);
            let stiffness = if system.model.is_lti() {
                mesh.mean_stiffness
            } else {
                total_k
            };
            let e = static_contact.ste - load / stiffness;
            let ahead = ste_separation(system, phase + STE_RATE_STEP, torque_nm);
            let behind = ste_separation(system, phase - STE_RATE_STEP, torque_nm);
            (e, (ahead - behind) / (2.0 * STE_RATE_STEP) * phase_rate)
        }
    };
    let mut out = MeshCoefficients {
        pairs: [EffectivePair::default(); MAX_PAIRS],
        count: 0,
        net_dh: 0.0,
        ste: 0.0,
    };
    if system.model.is_lti() {
        // One pair with the mesh-cycle means (docs/model.md §7); excitation: net Δh(t).
        let (e, e_rate) = match system.excitation {
            Excitation::Undulation => (
                inst.net_dh(),
                net_dh_rate(system, inst, phase_rate, torque_nm),
            ),
            Excitation::Ste => (ste_e, ste_rate),
        };
        out.pairs[0] = EffectivePair {
            k: mesh.mean_stiffness,
            c: mesh.damping_per_stiffness() * mesh.mean_stiffness,
            mu: system.lti_friction,
            arm_p: pair.u_pitch,
            arm_g: pair.line_of_action - pair.u_pitch,
            e,
            e_rate,
        };
        out.count = 1;
        return out;
    }
    let k_scale = if system.freeze.stiffness && total_k > 0.0 {
        mesh.mean_stiffness / total_k
    } else {
        1.0
    };
    for (dst, src) in out.pairs.iter_mut().zip(inst.slots()) {
        let (arm_p, arm_g) = if system.freeze.moment_arm {
            (pair.u_pitch, pair.line_of_action - pair.u_pitch)
        } else {
            (src.arm_p, src.arm_g)
        };
        let mu = if system.freeze.friction {
            if src.in_contact {
                system.mean_friction
            } else {
                0.0
            }
        } else {
            src.friction
        };
        let (e, e_rate) = match system.excitation {
            Excitation::Undulation => (src.dh + src.relief, src.dh_rate + src.relief_rate),
            Excitation::Ste => (ste_e, ste_rate),
        };
        *dst = EffectivePair {
            k: src.stiffness * k_scale,
            c: src.damping * k_scale,
            mu,
            arm_p,
            arm_g,
            e,
            e_rate,
        };
    }
    out.count = inst.count;
    out
}
