//! The LTI model matrices of docs/model.md §7 (6DOF and 1DOF), SI units.

use nalgebra::{Matrix6, Vector6};

use super::modes::SixDofModes;
use crate::dynamics::{GearSystem, LtiDamping};

/// Names of the 6DOF coordinates, in the order of q (docs/model.md §6).
pub const COORDINATES: [&str; 6] = ["y_p", "x_p", "theta_p", "theta_g", "x_g", "y_g"];

/// Units of the 6DOF coordinates, in the order of q.
pub const COORDINATE_UNITS: [&str; 6] = ["m", "m", "rad", "rad", "m", "m"];

/// Indices into q = [y_p, x_p, θ_p, θ_g, x_g, y_g].
pub(crate) const YP: usize = 0;
pub(crate) const XP: usize = 1;
pub(crate) const TP: usize = 2;
pub(crate) const TG: usize = 3;
pub(crate) const XG: usize = 4;
pub(crate) const YG: usize = 5;

/// The 6DOF LTI model (docs/model.md §7 applied to §6):
/// M q̈ + C q̇ + K q = Q with q = [y_p, x_p, θ_p, θ_g, x_g, y_g] (m, rad).
///
/// K and C are not symmetric when μ ≠ 0 (the friction force μN acts along Y and
/// through the moment arms, while N depends on the X-torsion motion only).
#[derive(Debug, Clone, PartialEq)]
pub struct LtiMatrices {
    /// M = diag(m_p, m_p, J_p, J_g, m_g, m_g), kg and kg·m².
    pub mass: Matrix6<f64>,
    /// K_b = diag(k_py, k_px, 0, 0, k_gx, k_gy), N/m.
    pub bearing_stiffness: Matrix6<f64>,
    /// C_b = diag(c_py, c_px, 0, 0, c_gx, c_gy), N·s/m.
    pub bearing_damping: Matrix6<f64>,
    /// K = K_b + k̄ (v − μ w̄) vᵀ (N/m, N, N·m/m, N·m per column unit).
    pub stiffness: Matrix6<f64>,
    /// The damping matrix of the chosen [`LtiDamping`]: physical
    /// C = C_b + c̄ (v − μ w̄) vᵀ, or modal C = M Φ diag(2 ζ_r ω_r) Φᵀ M.
    pub damping: Matrix6<f64>,
    /// The undamped symmetric problem's stiffness K_b + k̄ v vᵀ (no friction).
    pub symmetric_stiffness: Matrix6<f64>,
    /// v = [0, 1, r_bp, −r_bg, −1, 0]ᵀ: δ = vᵀq − Δh (m per coordinate unit).
    pub mesh_direction: Vector6<f64>,
    /// w̄ = [−1, 0, −X̄_p, X̄_g, 0, 1]ᵀ with the pitch-point arms.
    pub friction_direction: Vector6<f64>,
    /// v − μ w̄: the generalised force of a unit mesh normal force N.
    pub force_direction: Vector6<f64>,
    /// Mean mesh stiffness k̄, N/m.
    pub mesh_stiffness: f64,
    /// Mean mesh damping c̄ = 2 ζ_m sqrt(k̄ m_e), N·s/m.
    pub mesh_damping: f64,
    /// LTI friction coefficient μ (= μ0, no reversal).
    pub friction: f64,
    /// The static load [0, 0, T_p, −T_g, 0, 0]ᵀ, T_g = T_p r_bg/r_bp, N·m.
    pub static_force: Vector6<f64>,
    /// The damping model used for [`damping`](Self::damping).
    pub damping_model: LtiDamping,
}

impl LtiMatrices {
    /// The 6DOF LTI of `system` with its own damping choice
    /// ([`GearSystem::lti_damping`]). `torque_nm` is the pinion torque T_p (N·m).
    pub fn new(system: &GearSystem, torque_nm: f64) -> Self {
        Self::with_damping(system, torque_nm, system.lti_damping)
    }

    /// The 6DOF LTI with an explicit damping model.
    pub fn with_damping(system: &GearSystem, torque_nm: f64, damping: LtiDamping) -> Self {
        let pair = &system.mesh.pair;
        let (rp, rg) = (pair.base_radius_p, pair.base_radius_g);
        let (arm_p, arm_g) = (pair.u_pitch, pair.line_of_action - pair.u_pitch);
        let b = &system.bearings;
        let mass = Matrix6::from_diagonal(&Vector6::from(system.mass_diagonal()));
        let bearing_stiffness =
            Matrix6::from_diagonal(&Vector6::new(b.ky_p, b.kx_p, 0.0, 0.0, b.kx_g, b.ky_g));
        let bearing_damping =
            Matrix6::from_diagonal(&Vector6::new(b.cy_p, b.cx_p, 0.0, 0.0, b.cx_g, b.cy_g));
        let v = Vector6::new(0.0, 1.0, rp, -rg, -1.0, 0.0);
        let w = Vector6::new(-1.0, 0.0, -arm_p, arm_g, 0.0, 1.0);
        let mu = system.lti_friction;
        let e = v - w * mu;
        let k = system.mesh.mean_stiffness;
        let c = system.mesh.damping_per_stiffness() * k;
        let stiffness = bearing_stiffness + e * v.transpose() * k;
        let symmetric_stiffness = bearing_stiffness + v * v.transpose() * k;
        let damping_matrix = match damping {
            LtiDamping::Physical => bearing_damping + e * v.transpose() * c,
            LtiDamping::Modal { ratio } => SixDofModes::of(system).modal_damping(&mass, |_| ratio),
        };
        let torque_g = torque_nm * rg / rp;
        LtiMatrices {
            mass,
            bearing_stiffness,
            bearing_damping,
            stiffness,
            damping: damping_matrix,
            symmetric_stiffness,
            mesh_direction: v,
            friction_direction: w,
            force_direction: e,
            mesh_stiffness: k,
            mesh_damping: c,
            friction: mu,
            static_force: Vector6::new(0.0, 0.0, torque_nm, -torque_g, 0.0, 0.0),
            damping_model: damping,
        }
    }

    /// The excitation part of Q: (v − μ w̄)(k̄ Δh + c̄ Δḣ), for Δh in m and
    /// Δḣ in m/s (N, N·m). Modal damping replaces the damping matrix only: the
    /// mesh damper's share c̄ Δḣ of the excitation is kept.
    pub fn excitation_force(&self, dh: f64, dh_rate: f64) -> Vector6<f64> {
        self.force_direction * (self.mesh_stiffness * dh + self.mesh_damping * dh_rate)
    }

    /// The whole right-hand side Q(t) = static load + excitation (N, N·m).
    pub fn force(&self, dh: f64, dh_rate: f64) -> Vector6<f64> {
        self.static_force + self.excitation_force(dh, dh_rate)
    }

    /// The torsional rigid-body mode [0, 0, r_bg, r_bp, 0, 0]ᵀ (not normalised):
    /// it carries no mesh force (vᵀr = 0), so K r = C r = 0.
    pub fn rigid_mode(&self) -> Vector6<f64> {
        let v = &self.mesh_direction;
        Vector6::new(0.0, 0.0, -v[TG], v[TP], 0.0, 0.0)
    }

    /// The elastic part of q: q minus its M-orthogonal projection on the
    /// rigid-body mode.
    pub fn elastic_part(&self, q: &Vector6<f64>) -> Vector6<f64> {
        let r = self.rigid_mode();
        let mr = self.mass * r;
        q - r * (mr.dot(q) / mr.dot(&r))
    }

    /// The static solution of K q = F with no rigid-body part (rᵀ M q = 0).
    /// K is singular along the rigid-body mode, so F must not load it
    /// (rᵀF = 0, true for [`force`](Self::force): the torques balance and the
    /// friction torques cancel because X̄_p/r_bp = X̄_g/r_bg = tan α_w). Solved as
    /// (K + s M r rᵀ M) q = F, whose solution is exactly that one.
    pub fn solve_static(&self, force: &Vector6<f64>) -> Vector6<f64> {
        let r = self.rigid_mode();
        let mr = self.mass * r;
        let scale = self.stiffness.amax() / mr.norm_squared();
        let regularised = self.stiffness + mr * mr.transpose() * scale;
        let q = regularised
            .lu()
            .solve(force)
            .expect("K + s M r rᵀ M is regular for positive bearing and mesh stiffness");
        self.elastic_part(&q)
    }
}

/// The 1DOF LTI model (docs/model.md §7) in the DTE ξ = r_bp θ_p − r_bg θ_g, as
/// 1×1 "matrices": dividing §7's
/// ξ̈ = T_p (r_bp/J_p + r_bg²/(r_bp J_g)) − N [r_bp (r_bp + μX̄_p)/J_p + r_bg (r_bg + μX̄_g)/J_g],
/// N = k̄ (ξ − Δh) + c̄ (ξ̇ − Δḣ), by Γ₀ = r_bp²/J_p + r_bg²/J_g = 1/m_e gives
///
/// ```text
/// m_e ξ̈ + g c̄ ξ̇ + g k̄ ξ = g (k̄ Δh + c̄ Δḣ) + m_e T_p (r_bp/J_p + r_bg²/(r_bp J_g)),
/// g = m_e [r_bp (r_bp + μX̄_p)/J_p + r_bg (r_bg + μX̄_g)/J_g]
/// ```
///
/// (g = 1 without friction). Its undamped symmetric problem (μ = 0) is
/// m_e ξ̈ + k̄ ξ = 0: ω² = k̄/m_e = k̄ (r_bp²/J_p + r_bg²/J_g).
#[derive(Debug, Clone, PartialEq)]
pub struct OneDofLti {
    /// m_e = J_p J_g/(J_p r_bg² + J_g r_bp²), kg.
    pub mass: f64,
    /// g k̄, N/m.
    pub stiffness: f64,
    /// Physical g c̄, or modal 2 ζ_r ω₁ m_e, N·s/m.
    pub damping: f64,
    /// The undamped symmetric stiffness k̄, N/m.
    pub symmetric_stiffness: f64,
    /// The friction gain g (dimensionless).
    pub force_gain: f64,
    /// Mean mesh stiffness k̄, N/m.
    pub mesh_stiffness: f64,
    /// Mean mesh damping c̄, N·s/m.
    pub mesh_damping: f64,
    /// LTI friction coefficient μ.
    pub friction: f64,
    /// Lever of N on the pinion, r_bp + μ X̄_p (m): J_p θ̈_p = T_p − lever_p N.
    pub lever_p: f64,
    /// Lever of N on the gear, r_bg + μ X̄_g (m): J_g θ̈_g = −T_g + lever_g N.
    pub lever_g: f64,
    /// Base radii r_bp, r_bg, m.
    pub radius_p: f64,
    pub radius_g: f64,
    /// Polar inertias J_p, J_g, kg·m².
    pub inertia_p: f64,
    pub inertia_g: f64,
    /// The static load m_e T_p (r_bp/J_p + r_bg²/(r_bp J_g)), N.
    pub static_force: f64,
    /// Pinion torque T_p, N·m.
    pub torque: f64,
    /// The damping model used for [`damping`](Self::damping).
    pub damping_model: LtiDamping,
}

impl OneDofLti {
    /// The 1DOF LTI of `system` with its own damping choice; T_p in N·m.
    pub fn new(system: &GearSystem, torque_nm: f64) -> Self {
        Self::with_damping(system, torque_nm, system.lti_damping)
    }

    /// The 1DOF LTI with an explicit damping model. Modal damping of the single
    /// elastic mode (Φ = 1/√m_e): C = m_e Φ 2ζ_r ω₁ Φ m_e = 2 ζ_r ω₁ m_e.
    pub fn with_damping(system: &GearSystem, torque_nm: f64, damping: LtiDamping) -> Self {
        let pair = &system.mesh.pair;
        let (rp, rg) = (pair.base_radius_p, pair.base_radius_g);
        let (jp, jg) = (system.inertia_p, system.inertia_g);
        let (arm_p, arm_g) = (pair.u_pitch, pair.line_of_action - pair.u_pitch);
        let mu = system.lti_friction;
        let (lever_p, lever_g) = (rp + mu * arm_p, rg + mu * arm_g);
        let gamma0 = rp * rp / jp + rg * rg / jg;
        let mass = 1.0 / gamma0;
        let force_gain = mass * (rp * lever_p / jp + rg * lever_g / jg);
        let k = system.mesh.mean_stiffness;
        let c = system.mesh.damping_per_stiffness() * k;
        let damping_coefficient = match damping {
            LtiDamping::Physical => force_gain * c,
            LtiDamping::Modal { ratio } => 2.0 * ratio * (k / mass).sqrt() * mass,
        };
        OneDofLti {
            mass,
            stiffness: force_gain * k,
            damping: damping_coefficient,
            symmetric_stiffness: k,
            force_gain,
            mesh_stiffness: k,
            mesh_damping: c,
            friction: mu,
            lever_p,
            lever_g,
            radius_p: rp,
            radius_g: rg,
            inertia_p: jp,
            inertia_g: jg,
            static_force: mass * torque_nm * (rp / jp + rg * rg / (rp * jg)),
            torque: torque_nm,
            damping_model: damping,
        }
    }

    /// The natural circular frequency of the undamped symmetric problem,
    /// ω₁ = sqrt(k̄/m_e), rad/s.
    pub fn natural_frequency(&self) -> f64 {
        (self.symmetric_stiffness / self.mass).sqrt()
    }

    /// The excitation part of the right-hand side, g (k̄ Δh + c̄ Δḣ), N.
    pub fn excitation_force(&self, dh: f64, dh_rate: f64) -> f64 {
        self.force_gain * (self.mesh_stiffness * dh + self.mesh_damping * dh_rate)
    }

    /// The whole right-hand side (static load + excitation), N.
    pub fn force(&self, dh: f64, dh_rate: f64) -> f64 {
        self.static_force + self.excitation_force(dh, dh_rate)
    }

    /// The mesh force acting on the gear bodies given the DTE acceleration:
    /// ξ̈ = T_p (…) − (g/m_e) N, so N = (F_static − m_e ξ̈)/g, N. For physical
    /// damping it equals k̄ (ξ − Δh) + c̄ (ξ̇ − Δḣ).
    pub fn acting_mesh_force(&self, dte_acceleration: f64) -> f64 {
        (self.static_force - self.mass * dte_acceleration) / self.force_gain
    }

    /// The torsional mesh-point accelerations (r_bp θ̈_p, r_bg θ̈_g) from the
    /// force balance J_p θ̈_p = T_p − (r_bp + μX̄_p) N, J_g θ̈_g = −T_g +
    /// (r_bg + μX̄_g) N, for the acting mesh force N (N), in m/s².
    pub fn torsional_accelerations(&self, mesh_force: f64) -> (f64, f64) {
        let torque_g = self.torque * self.radius_g / self.radius_p;
        let (gain_p, gain_g) = self.acceleration_gains();
        (
            self.radius_p * self.torque / self.inertia_p + gain_p * mesh_force,
            -self.radius_g * torque_g / self.inertia_g + gain_g * mesh_force,
        )
    }

    /// The mesh-force part of [`torsional_accelerations`](Self::torsional_accelerations):
    /// (−r_bp (r_bp + μX̄_p)/J_p, r_bg (r_bg + μX̄_g)/J_g), m/s² per N.
    pub fn acceleration_gains(&self) -> (f64, f64) {
        (
            -self.radius_p * self.lever_p / self.inertia_p,
            self.radius_g * self.lever_g / self.inertia_g,
        )
    }

    /// The static DTE ξ under the static load and a constant Δh (m), m.
    pub fn static_dte(&self, dh: f64) -> f64 {
        self.force(dh, 0.0) / self.stiffness
    }
}
