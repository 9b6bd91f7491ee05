//! Everything the dynamics needs of the mesh at one instant: k_i, c_i, μ_i,
//! X_i, Δh_i, Δḣ_i for every pair slot (docs/model.md §2–§5).

use super::friction::FrictionModel;
use super::stiffness::StiffnessSource;
use super::tip_relief::TipRelief;
use super::undulation::{GearSide, ToothSurface};
use crate::config::Params;
use crate::error::Result;
use crate::gear::{GearPair, MAX_PAIRS};

/// One pair slot at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairInstant {
    /// Contact position u_i, m.
    pub u: f64,
    /// ū_i = (u_i − u_A)/p_b.
    pub ubar: f64,
    /// Whether the slot is on the path of contact.
    pub in_contact: bool,
    /// Pair stiffness k_i, N/m (0 out of contact).
    pub stiffness: f64,
    /// Pair damping c_i, N·s/m.
    pub damping: f64,
    /// Friction coefficient μ_i (signed, docs/model.md §5).
    pub friction: f64,
    /// Moment arms X_pi, X_gi, m.
    pub arm_p: f64,
    pub arm_g: f64,
    /// Net undulation excitation Δh_i = h_g − h_p, m.
    pub dh: f64,
    /// Its time derivative Δḣ_i, m/s.
    pub dh_rate: f64,
    /// Tip relief of the pair (both gears), m; positive separates.
    pub relief: f64,
    /// Its time derivative, m/s.
    pub relief_rate: f64,
    /// Engaged pinion and gear teeth.
    pub pinion_tooth: u32,
    pub gear_tooth: u32,
}

/// All pair slots at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshInstant {
    pub pairs: [PairInstant; MAX_PAIRS],
    /// Number of slots (n + 1).
    pub count: usize,
}

impl MeshInstant {
    /// The slots in use.
    pub fn slots(&self) -> &[PairInstant] {
        &self.pairs[..self.count]
    }

    /// Mesh stiffness Σ k_i, N/m.
    pub fn total_stiffness(&self) -> f64 {
        self.slots().iter().map(|p| p.stiffness).sum()
    }

    /// Stiffness-weighted net surface displacement Δh = Σ k_i Δh_i / Σ k_i, m.
    pub fn net_dh(&self) -> f64 {
        let k = self.total_stiffness();
        if k > 0.0 {
            self.slots().iter().map(|p| p.stiffness * p.dh).sum::<f64>() / k
        } else {
            0.0
        }
    }
}

/// The mesh of one gear pair: geometry plus every excitation source.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshModel {
    pub pair: GearPair,
    pub stiffness: StiffnessSource,
    pub friction: FrictionModel,
    pub pinion_surface: ToothSurface,
    pub gear_surface: ToothSurface,
    pub tip_relief: TipRelief,
    /// Mean mesh damping ratio ζ_m.
    pub damping_ratio: f64,
    /// Equivalent torsional mass m_e = J_p J_g/(J_p r_bg² + J_g r_bp²), kg.
    pub equivalent_mass: f64,
    /// Mean mesh stiffness k̄ at the reference torque, N/m.
    pub mean_stiffness: f64,
    /// 2 ζ_m sqrt(m_e / k̄): c_i = this × k_i, s.
    damping_per_stiffness: f64,
}

impl MeshModel {
    /// Assemble from parts. `reference_torque` (N·m) fixes k̄ for the damping law.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pair: GearPair,
        stiffness: StiffnessSource,
        friction: FrictionModel,
        pinion_surface: ToothSurface,
        gear_surface: ToothSurface,
        tip_relief: TipRelief,
        damping_ratio: f64,
        polar_inertia: (f64, f64),
        reference_torque: f64,
    ) -> Self {
        let (jp, jg) = polar_inertia;
        let equivalent_mass =
            jp * jg / (jp * pair.base_radius_g.powi(2) + jg * pair.base_radius_p.powi(2));
        let mean_stiffness = mean_mesh_stiffness(&stiffness, &pair, reference_torque);
        MeshModel {
            pair,
            stiffness,
            friction,
            pinion_surface,
            gear_surface,
            tip_relief,
            damping_ratio,
            equivalent_mass,
            mean_stiffness,
            damping_per_stiffness: 2.0 * damping_ratio * (equivalent_mass / mean_stiffness).sqrt(),
        }
    }

    /// Build every part from the parameters.
    pub fn from_params(p: &Params) -> Result<Self> {
        let pair = GearPair::from_params(&p.gear)?;
        let stiffness = StiffnessSource::from_params(&p.mesh.stiffness, &pair)?;
        Ok(Self::new(
            pair,
            stiffness,
            FrictionModel::from_params(&p.friction),
            ToothSurface::from_params(&p.undulation.pinion, GearSide::Pinion, &pair)?,
            ToothSurface::from_params(&p.undulation.gear, GearSide::Gear, &pair)?,
            TipRelief::from_params(&p.gear.tip_relief),
            p.mesh.damping_ratio,
            (
                p.inertia.pinion.polar_inertia_kg_m2,
                p.inertia.gear.polar_inertia_kg_m2,
            ),
            p.operating.torque_nm,
        ))
    }

    /// c_i / k_i = 2 ζ_m sqrt(m_e/k̄), s.
    pub fn damping_per_stiffness(&self) -> f64 {
        self.damping_per_stiffness
    }

    /// Evaluate every slot at mesh phase Φ (cycles), pinion speed Ω_p (rad/s)
    /// and pinion torque T_p (N·m).
    ///
    /// The hot path of the dynamics: the slots are those of
    /// [`crate::gear::pair_slots`] (docs/model.md §2), computed inline with two
    /// integer remainders per call instead of two per slot.
    #[inline]
    pub fn evaluate(&self, phase: f64, omega_p: f64, torque_nm: f64) -> MeshInstant {
        let mut inst = MeshInstant {
            pairs: [PairInstant::default(); MAX_PAIRS],
            count: 0,
        };
        self.evaluate_into(phase, omega_p, torque_nm, &mut inst);
        inst
    }

    /// [`Self::evaluate`] into `inst` (every slot overwritten), which spares
    /// the hot paths a copy of the result.
    #[inline]
    pub fn evaluate_into(&self, phase: f64, omega_p: f64, torque_nm: f64, inst: &mut MeshInstant) {
        let pair = &self.pair;
        // floor(Φ) and floor(σ) without a libm call (x86-64 baseline has no
        // SSE4.1 rounding); equal to f64::floor for every finite value.
        let cycle = floor_i64(phase);
        let fraction = phase - cycle as f64;
        let n = pair.contact_ratio as usize;
        let count = (n + 1).min(MAX_PAIRS);
        let (zp, zg) = (pair.spec.pinion.teeth, pair.spec.gear.teeth);
        // Slot i holds engagement e = k − (n − i): slot 0 the oldest.
        let e0 = cycle - n as i64;
        let (mut jp, mut jg) = (tooth_of(e0, zp), tooth_of(e0, zg));
        // du/dt = r_bp Ω_p along the line of action.
        let u_rate = pair.base_radius_p * omega_p;
        inst.pairs = [PairInstant::default(); MAX_PAIRS];
        inst.count = count;
        let mut total_k = 0.0;
        for (i, out) in inst.pairs.iter_mut().enumerate().take(count) {
            let ubar = (n - i) as f64 + fraction;
            let u = pair.u_at(ubar);
            let in_contact = ubar <= pair.contact_ratio;
            let k = if in_contact {
                self.stiffness.pair_stiffness(ubar, torque_nm)
            } else {
                0.0
            };
            total_k += k;
            let (arm_p, arm_g) = pair.moment_arms(u);
            let (hp, dhp) = self.pinion_surface.deviation(pair, jp, u);
            let (hg, dhg) = self.gear_surface.deviation(pair, jg, u);
            let (relief, relief_slope) = if in_contact {
                self.tip_relief.separation_and_slope(pair, u)
            } else {
                (0.0, 0.0)
            };
            *out = PairInstant {
                u,
                ubar,
                in_contact,
                stiffness: k,
                damping: self.damping_per_stiffness * k,
                friction: 0.0,
                arm_p,
                arm_g,
                dh: hg - hp,
                dh_rate: (dhg - dhp) * u_rate,
                relief,
                relief_rate: relief_slope * u_rate,
                pinion_tooth: jp,
                gear_tooth: jg,
            };
            jp = if jp + 1 == zp { 0 } else { jp + 1 };
            jg = if jg + 1 == zg { 0 } else { jg + 1 };
        }
        // Friction uses the quasi-static pair load W_i = W k_i / Σk (docs/model.md §5).
        let load = torque_nm / pair.base_radius_p;
        for out in inst.pairs[..count].iter_mut().filter(|p| p.in_contact) {
            let pair_load = if total_k > 0.0 {
                load * out.stiffness / total_k
            } else {
                0.0
            };
            out.friction = self.friction.coefficient(pair, out.u, pair_load, omega_p);
        }
    }
}

/// ⌊x⌋ as an integer, for |x| < 2⁶³.
#[inline]
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t - 1
    } else {
        t
    }
}

/// e mod z for an engagement number e and a tooth count z (32-bit division
/// when e fits, which is every practical case).
#[inline]
fn tooth_of(e: i64, z: u32) -> u32 {
    match u32::try_from(e) {
        Ok(e) => e % z,
        Err(_) => e.rem_euclid(i64::from(z)) as u32,
    }
}

/// Mean mesh stiffness over a mesh cycle = ∫₀^σ k_pair(ū) dū (each slot sweeps
/// one unit of ū per cycle), integrated exactly between the breakpoints, N/m.
pub fn mean_mesh_stiffness(source: &StiffnessSource, pair: &GearPair, torque_nm: f64) -> f64 {
    let mut knots = source.breakpoints();
    knots.push(0.0);
    knots.push(pair.contact_ratio);
    knots.sort_by(f64::total_cmp);
    knots.dedup();
    // Breakpoints mark kinks; between them k_pair is linear for the simplified and
    // table sources, and smooth for others: Simpson per interval is exact for both.
    knots
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let eps = 1e-12 * (b - a);
            let fa = source.pair_stiffness(a + eps, torque_nm);
            let fm = source.pair_stiffness(0.5 * (a + b), torque_nm);
            let fb = source.pair_stiffness(b - eps, torque_nm);
            (b - a) * (fa + 4.0 * fm + fb) / 6.0
        })
        .sum()
}
