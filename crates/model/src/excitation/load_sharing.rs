//! Quasi-static load sharing and the loaded static transmission error ε (docs/model.md §4).

use super::mesh::{MeshInstant, MeshModel};
use crate::gear::MAX_PAIRS;

/// The quasi-static contact state at one mesh position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticContact {
    /// Loaded static transmission error ε, m (along the line of action).
    pub ste: f64,
    /// Load of each slot, N (0 for slots out of contact or separated).
    pub loads: [f64; MAX_PAIRS],
    /// Σ k_i over the pairs actually carrying load: the tangent mesh stiffness, N/m.
    pub loaded_stiffness: f64,
}

/// Solve Σ_i k_i max(0, ε − e_i) = W for ε with e_i = Δh_i + relief_i.
/// The left side is piecewise linear and increasing in ε, so the pairs are
/// brought into contact in order of increasing separation e_i.
pub fn solve_static_contact(instant: &MeshInstant, load: f64) -> StaticContact {
    let mut order: [(f64, f64, usize); MAX_PAIRS] = [(0.0, 0.0, 0); MAX_PAIRS];
    let mut m = 0;
    for (i, p) in instant.slots().iter().enumerate() {
        if p.in_contact && p.stiffness > 0.0 {
            order[m] = (p.dh + p.relief, p.stiffness, i);
            m += 1;
        }
    }
    let order = &mut order[..m];
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut loads = [0.0; MAX_PAIRS];
    if m == 0 {
        return StaticContact {
            ste: f64::NAN,
            loads,
            loaded_stiffness: 0.0,
        };
    }
    // Try contact sets {0..j}: ε = (W + Σ k e)/Σ k must lie below e_{j+1}.
    let (mut sum_k, mut sum_ke) = (0.0, 0.0);
    let mut ste = order[0].0;
    let mut used = 0;
    for j in 0..m {
        sum_k += order[j].1;
        sum_ke += order[j].1 * order[j].0;
        ste = (load + sum_ke) / sum_k;
        used = j + 1;
        if j + 1 == m || ste <= order[j + 1].0 {
            break;
        }
    }
    for &(e, k, i) in &order[..used] {
        loads[i] = k * (ste - e).max(0.0);
    }
    StaticContact {
        ste,
        loads,
        loaded_stiffness: sum_k,
    }
}

/// ε and the load sharing of `model` at mesh phase Φ under pinion torque T_p (N·m).
pub fn static_contact_at(model: &MeshModel, phase: f64, torque_nm: f64) -> StaticContact {
    let instant = model.evaluate(phase, 0.0, torque_nm);
    solve_static_contact(&instant, torque_nm / model.pair.base_radius_p)
}

/// ε over one excitation period sampled at `samples` points per mesh cycle
/// for `cycles` cycles, m.
pub fn ste_samples(model: &MeshModel, torque_nm: f64, samples: usize, cycles: u64) -> Vec<f64> {
    let total = samples * cycles as usize;
    (0..total)
        .map(|i| static_contact_at(model, i as f64 / samples as f64, torque_nm).ste)
        .collect()
}

/// Mean over one mesh cycle of the tangent stiffness of the loaded pairs, N/m:
/// with tip relief fewer pairs carry load at low torque, so it rises with torque.
pub fn effective_mesh_stiffness(model: &MeshModel, torque_nm: f64, samples: usize) -> f64 {
    (0..samples)
        .map(|i| {
            static_contact_at(model, (i as f64 + 0.5) / samples as f64, torque_nm).loaded_stiffness
        })
        .sum::<f64>()
        / samples as f64
}
