//! The gear system of docs/model.md §6: masses, inertias, bearings and the mesh,
//! with the analysis switches (freeze, contact loss, excitation).

use super::equations::DOF;
use super::lti::ltv_modal_damping;
use crate::config::choice::{Damping, FreezeTarget, FrictionModel};
use crate::config::Params;
use crate::error::Result;
use crate::excitation::MeshModel;

/// Bearing stiffness and damping per direction (docs/model.md §3, §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bearings {
    /// Pinion bearing stiffness along X (line of action) and Y, N/m.
    pub kx_p: f64,
    pub ky_p: f64,
    /// Gear bearing stiffness along X and Y, N/m.
    pub kx_g: f64,
    pub ky_g: f64,
    /// Damping c = 2 ζ_b sqrt(k m) per direction, N·s/m.
    pub cx_p: f64,
    pub cy_p: f64,
    pub cx_g: f64,
    pub cy_g: f64,
}

/// Which time-varying mesh parameters are held at their mesh-cycle mean
/// (`analysis.freeze`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Freeze {
    /// k_i scaled so that Σk_i = k̄ at every instant (load shares kept).
    pub stiffness: bool,
    /// μ_i replaced by the LTI value +μ̄ (mean |μ| over a cycle, no reversal).
    pub friction: bool,
    /// X_pi, X_gi replaced by the pitch-point arms u_P, T1T2 − u_P.
    pub moment_arm: bool,
}

pub use crate::config::choice::{Excitation, ModelKind};

/// Damping choice (`analysis.damping`): of the LTI models, and of the LTV
/// models through [`ModalDamping`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LtiDamping {
    /// Bearing and mesh dampers as in the LTV model.
    Physical,
    /// C = M Φ diag(2 ζ_r ω_r) Φᵀ M with mass-normalised modes.
    Modal { ratio: f64 },
}

/// The constant damping of the LTV models under `analysis.damping = modal`
/// (the thesis's eq. 29; docs/model.md §7): C = M Φ diag(2 ζ_r ω_r) Φᵀ M from
/// the mean-stiffness modes of the LTI with the same parameters, replacing the
/// bearing dampers and the mesh dampers' c_i δ̇ in the equations of motion (the
/// mesh dampers' share c_i ė_i of the excitation is kept, as in the modal LTI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalDamping {
    /// ζ_r of every elastic mode (the rigid-body mode gets none).
    pub ratio: f64,
    /// `gain[j][k]`: the damping acceleration of coordinate j of
    /// q = [y_p, x_p, θ_p, θ_g, x_g, y_g] per unit rate k of the elastic
    /// coordinates z = [y_p, x_p, ξ, x_g, y_g], −M⁻¹ C T with T the map ż → q̇
    /// orthogonal to the rigid-body mode (C annihilates it). 1/s for the
    /// translations, rad/(m·s) for the rotations.
    pub gain: [[f64; DOF]; 6],
}

/// Everything the dynamic models need (docs/model.md §6–§7). SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct GearSystem {
    pub mesh: MeshModel,
    /// Masses m_p, m_g, kg.
    pub mass_p: f64,
    pub mass_g: f64,
    /// Polar inertias J_p, J_g, kg·m².
    pub inertia_p: f64,
    pub inertia_g: f64,
    pub bearings: Bearings,
    pub freeze: Freeze,
    pub contact_loss: bool,
    pub excitation: Excitation,
    pub model: ModelKind,
    pub lti_damping: LtiDamping,
    /// The LTV models' modal damping, when `analysis.damping = modal` and the
    /// model is an LTV (None: physical bearing and mesh dampers).
    pub ltv_modal_damping: Option<ModalDamping>,
    /// Mean |μ| over a mesh cycle at the reference operating point: the value
    /// held when friction is frozen in the LTV models.
    pub mean_friction: f64,
    /// The LTI friction coefficient: +μ0 without reversal whatever the LTV
    /// friction model (docs/model.md §7); 0 when `friction.model = none`.
    pub lti_friction: f64,
}

impl GearSystem {
    /// Build from parameters.
    pub fn from_params(p: &Params) -> Result<Self> {
        let mesh = MeshModel::from_params(p)?;
        let (mass_p, mass_g) = (p.inertia.pinion.mass_kg, p.inertia.gear.mass_kg);
        let zeta_b = p.bearings.damping_ratio;
        let c = |k: f64, m: f64| 2.0 * zeta_b * (k * m).sqrt();
        let (kx_p, ky_p) = (
            p.bearings.pinion.kx_mn_per_m * 1e6,
            p.bearings.pinion.ky_mn_per_m * 1e6,
        );
        let (kx_g, ky_g) = (
            p.bearings.gear.kx_mn_per_m * 1e6,
            p.bearings.gear.ky_mn_per_m * 1e6,
        );
        let bearings = Bearings {
            kx_p,
            ky_p,
            kx_g,
            ky_g,
            cx_p: c(kx_p, mass_p),
            cy_p: c(ky_p, mass_p),
            cx_g: c(kx_g, mass_g),
            cy_g: c(ky_g, mass_g),
        };
        let frozen = &p.analysis.freeze;
        let freeze = Freeze {
            stiffness: frozen.contains(&FreezeTarget::Stiffness),
            friction: frozen.contains(&FreezeTarget::Friction),
            moment_arm: frozen.contains(&FreezeTarget::MomentArm),
        };
        let model = p.analysis.model;
        let lti_damping = match p.analysis.damping {
            Damping::Modal => LtiDamping::Modal {
                ratio: p.analysis.modal_damping_ratio,
            },
            Damping::Physical => LtiDamping::Physical,
        };
        let omega = crate::gear::rpm_to_rad_per_s(p.operating.speed_rpm);
        let mean_friction = mean_abs_friction(&mesh, omega, p.operating.torque_nm);
        let mut system = GearSystem {
            mesh,
            mass_p,
            mass_g,
            inertia_p: p.inertia.pinion.polar_inertia_kg_m2,
            inertia_g: p.inertia.gear.polar_inertia_kg_m2,
            bearings,
            freeze,
            contact_loss: p.analysis.contact_loss,
            excitation: p.excitation,
            model,
            lti_damping,
            mean_friction,
            lti_friction: match p.friction.model {
                FrictionModel::None => 0.0,
                _ => p.friction.mu0,
            },
            ltv_modal_damping: None,
        };
        if let (false, LtiDamping::Modal { ratio }) = (model.is_lti(), lti_damping) {
            system.ltv_modal_damping = Some(ltv_modal_damping(&system, ratio));
        }
        Ok(system)
    }
}

impl GearSystem {
    /// The diagonal of the mass matrix M for q = [y_p, x_p, θ_p, θ_g, x_g, y_g]
    /// (docs/model.md §6): m_p, m_p, J_p, J_g, m_g, m_g in kg and kg·m².
    pub fn mass_diagonal(&self) -> [f64; 6] {
        [
            self.mass_p,
            self.mass_p,
            self.inertia_p,
            self.inertia_g,
            self.mass_g,
            self.mass_g,
        ]
    }
}

/// Load-weighted mean |μ| over one mesh cycle: Σ_i ∮|μ_i| k_i / ∮Σk_i.
/// For Coulomb friction it is exactly μ0 (away from a measure-zero pitch instant).
pub fn mean_abs_friction(mesh: &MeshModel, omega_p: f64, torque_nm: f64) -> f64 {
    const SAMPLES: usize = 1024;
    let (mut num, mut den) = (0.0, 0.0);
    for s in 0..SAMPLES {
        let inst = mesh.evaluate((s as f64 + 0.5) / SAMPLES as f64, omega_p, torque_nm);
        for pair in inst.slots() {
            num += pair.friction.abs() * pair.stiffness;
            den += pair.stiffness;
        }
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}
