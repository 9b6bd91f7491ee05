//! The split of a linear model's forcing that the exact propagators rely on
//! (docs/model.md §2, §4): a mesh-periodic part (torque, tip relief, surfaces that
//! are the same on every tooth) and, for per-tooth sine undulations
//! h_j = H_j sin(κζ + φ_j) = H_j cos φ_j · sin κζ + H_j sin φ_j · cos κζ, a part
//! linear in the per-tooth coefficients (H_j cos φ_j, H_j sin φ_j) of the teeth
//! that the pair slots hold during a cycle (slot i holds engagement k − (n − i)
//! through the whole of cycle k).

use super::coefficients::{coefficients_from_instant, MeshCoefficients};
use super::system::{Excitation, GearSystem};
use crate::excitation::undulation::{Coordinate, GearSide, ToothSurface};
use crate::excitation::MeshInstant;
use crate::gear::{pair_slots, GearPair};

/// One basis coefficient of the per-tooth undulation forcing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasisTerm {
    /// Pair slot i.
    pub slot: usize,
    /// Which gear's surface.
    pub side: GearSide,
    /// false: the coefficient H_j cos φ_j of sin κζ; true: H_j sin φ_j of cos κζ.
    pub cosine: bool,
}

/// The forcing data at one phase of the cycle: the mesh-periodic coefficients
/// and, per basis term, the coefficients of a unit basis excitation.
#[derive(Debug, Clone)]
pub struct TablePoint {
    /// k_i, c_i, μ_i, X_i and the mesh-periodic excitation e_i.
    pub coeffs: MeshCoefficients,
    /// The mesh instant (without the per-tooth undulation) they were made of.
    pub inst: MeshInstant,
    /// Per basis term: the coefficients with only that unit excitation.
    pub basis: Vec<MeshCoefficients>,
    /// Per basis term: the unit Δh it puts on its slot, m per m of coefficient.
    pub basis_dh: Vec<f64>,
    /// Per basis term: its contribution to the reported net Δh.
    pub basis_net_dh: Vec<f64>,
}

/// A linear gear system split into its mesh-periodic part and the basis of
/// its per-tooth sine surfaces.
#[derive(Debug, Clone)]
pub struct ToothBasis {
    /// The system without the per-tooth sine surfaces (the mesh-periodic part).
    pub base: GearSystem,
    /// The basis coefficients of the per-tooth forcing.
    pub terms: Vec<BasisTerm>,
    /// The per-tooth surfaces (pinion, gear) the basis terms come from.
    surfaces: [Option<ToothSurface>; 2],
    /// Per surface and tooth j: (H_j cos φ_j, H_j sin φ_j), m.
    tooth_coefficients: [Vec<(f64, f64)>; 2],
}

/// ζ(u) and dζ/du of a contact at u on `side` for `coordinate` (docs/model.md §4).
fn coordinate_at(pair: &GearPair, coordinate: Coordinate, side: GearSide, u: f64) -> (f64, f64) {
    match (coordinate, side) {
        (Coordinate::Roll, _) => (u - pair.u_start, 1.0),
        (Coordinate::Arc, GearSide::Pinion) => (pair.arc_pinion(u), u / pair.base_radius_p),
        (Coordinate::Arc, GearSide::Gear) => (
            pair.arc_gear(u),
            -(pair.line_of_action - u) / pair.base_radius_g,
        ),
    }
}

fn side_index(side: GearSide) -> usize {
    match side {
        GearSide::Pinion => 0,
        GearSide::Gear => 1,
    }
}

impl ToothBasis {
    /// Whether the split applies: a linear model (no contact loss) with
    /// physical damping whose
    /// per-tooth forcing, if any, is a sine undulation under the Δh excitation.
    pub fn supports(system: &GearSystem) -> bool {
        // The stage grid's rows hold one bearing damper per coordinate
        // (z̈_r ∝ ż_r): the full modal damping matrix of the LTV
        // (`analysis.damping = modal`) goes through the RK4 path instead.
        if system.contact_loss || system.ltv_modal_damping.is_some() {
            return false;
        }
        let surfaces = [&system.mesh.pinion_surface, &system.mesh.gear_surface];
        surfaces.iter().all(|s| {
            s.is_uniform() || (s.heights().is_some() && system.excitation == Excitation::Undulation)
        })
    }

    /// The split of `system` (the caller checked [`Self::supports`]).
    pub fn new(system: &GearSystem) -> Self {
        let mut base = system.clone();
        let mut surfaces = [None, None];
        let slots = base.mesh.pair.max_slot() + 1;
        let mut terms = Vec::new();
        for side in [GearSide::Pinion, GearSide::Gear] {
            let surface = match side {
                GearSide::Pinion => &mut base.mesh.pinion_surface,
                GearSide::Gear => &mut base.mesh.gear_surface,
            };
            if !surface.is_uniform() {
                surfaces[side_index(side)] =
                    Some(std::mem::replace(surface, ToothSurface::smooth(side)));
                for slot in 0..slots {
                    for cosine in [false, true] {
                        terms.push(BasisTerm { slot, side, cosine });
                    }
                }
            }
        }
        let tooth_coefficients = surfaces.clone().map(|s| {
            s.and_then(|s| {
                let (h, p) = (s.heights()?, s.phases()?);
                Some(
                    h.iter()
                        .zip(p)
                        .map(|(h, p)| (h * p.cos(), h * p.sin()))
                        .collect(),
                )
            })
            .unwrap_or_default()
        });
        ToothBasis {
            base,
            terms,
            surfaces,
            tooth_coefficients,
        }
    }

    fn surface(&self, side: GearSide) -> &ToothSurface {
        self.surfaces[side_index(side)]
            .as_ref()
            .expect("a basis term has its surface")
    }

    /// The forcing data at phase Φ (cycles; already nudged into its segment),
    /// pinion speed Ω_p (rad/s) and torque T_p (N·m).
    pub fn point(&self, phase: f64, omega_p: f64, torque_nm: f64) -> TablePoint {
        let sys = &self.base;
        let pair = &sys.mesh.pair;
        let inst = sys.mesh.evaluate(phase, omega_p, torque_nm);
        let coeffs = coefficients_from_instant(sys, &inst, phase, omega_p, torque_nm);
        let n = self.terms.len();
        let (mut basis, mut basis_dh, mut basis_net_dh) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        if n > 0 {
            let mut zero = inst;
            for p in zero.pairs.iter_mut() {
                p.dh = 0.0;
                p.dh_rate = 0.0;
                p.relief = 0.0;
                p.relief_rate = 0.0;
            }
            let (slots, _) = pair_slots(pair, phase);
            let u_rate = pair.base_radius_p * omega_p;
            for t in &self.terms {
                let surface = self.surface(t.side);
                let kappa = surface.wavenumber().unwrap_or(0.0);
                let u = slots[t.slot].u;
                let (zeta, dzeta) = coordinate_at(pair, surface.coordinate(), t.side, u);
                let (s, c) = (kappa * zeta).sin_cos();
                // Δh = h_g − h_p (docs/model.md §4).
                let sign = match t.side {
                    GearSide::Pinion => -1.0,
                    GearSide::Gear => 1.0,
                };
                let (h, dh_du) = if t.cosine {
                    (c, -s * kappa * dzeta)
                } else {
                    (s, c * kappa * dzeta)
                };
                let mut unit = zero;
                unit.pairs[t.slot].dh = sign * h;
                unit.pairs[t.slot].dh_rate = sign * dh_du * u_rate;
                basis.push(coefficients_from_instant(
                    sys, &unit, phase, omega_p, torque_nm,
                ));
                basis_dh.push(sign * h);
                basis_net_dh.push(unit.net_dh());
            }
        }
        TablePoint {
            coeffs,
            inst,
            basis,
            basis_dh,
            basis_net_dh,
        }
    }

    /// Append the basis coefficients c_k of cycle k to `out`.
    pub fn push_coefficients(&self, cycle: i64, out: &mut Vec<f64>) {
        let n = self.base.mesh.pair.max_slot() as i64;
        for t in &self.terms {
            let coefficients = &self.tooth_coefficients[side_index(t.side)];
            let teeth = i64::from(t.side.teeth(&self.base.mesh.pair));
            let tooth = (cycle - (n - t.slot as i64)).rem_euclid(teeth) as usize;
            let (a, b) = coefficients.get(tooth).copied().unwrap_or((0.0, 0.0));
            out.push(if t.cosine { b } else { a });
        }
    }
}
