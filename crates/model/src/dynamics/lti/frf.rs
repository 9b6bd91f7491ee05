//! Frequency responses of the LTI models (docs/model.md §7):
//! q(ω) = [K − ω²M + iωC]⁻¹ Q(ω), Q(ω) = (v − μ w̄)(k̄ + iω c̄) Δh(ω).
//!
//! Every amplitude is a complex phasor: X at ω stands for Re(X e^{iωt}).

use nalgebra::{Complex, Matrix6, Vector6};

use super::matrices::{LtiMatrices, OneDofLti, TG, TP, XG, XP, YG, YP};
use crate::dynamics::GearSystem;

/// Bearing forces F_B = (k + iωc) x per direction (docs/model.md §6), N. They are
/// the bearing elements' forces, with the physical bearing dampers also when
/// the LTI uses modal damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingForces {
    /// Pinion bearing along X (line of action) and Y, N.
    pub px: Complex<f64>,
    pub py: Complex<f64>,
    /// Gear bearing along X and Y, N.
    pub gx: Complex<f64>,
    pub gy: Complex<f64>,
}

/// The complex response of an LTI model at one circular frequency ω.
#[derive(Debug, Clone, PartialEq)]
pub struct LtiResponse {
    /// Circular frequency ω, rad/s.
    pub omega: f64,
    /// Generalised coordinates: 6DOF q = [y_p, x_p, θ_p, θ_g, x_g, y_g]
    /// (m, m, rad, rad, m, m); 1DOF the single entry ξ (m).
    pub q: Vec<Complex<f64>>,
    /// Dynamic transmission error, m: 6DOF ξ_6 = r_bp θ_p − r_bg θ_g + x_p − x_g
    /// = vᵀq; 1DOF ξ.
    pub dte: Complex<f64>,
    /// Mesh force k̄ δ + c̄ δ̇, δ = DTE − Δh, N.
    pub mesh_force: Complex<f64>,
    /// Mesh-point acceleration along X, pinion: ẍ_p + r_bp θ̈_p (6DOF) or
    /// r_bp θ̈_p (1DOF), from the force balance, m/s².
    pub accel_px: Complex<f64>,
    /// Mesh-point acceleration along X, gear: ẍ_g + r_bg θ̈_g or r_bg θ̈_g, m/s².
    pub accel_gx: Complex<f64>,
    /// ÿ_p, m/s² (6DOF only; the 1DOF model has no Y outputs).
    pub accel_py: Option<Complex<f64>>,
    /// ÿ_g, m/s² (6DOF only).
    pub accel_gy: Option<Complex<f64>>,
    /// Bearing forces (6DOF only).
    pub bearing_forces: Option<BearingForces>,
}

/// An assembled LTI model, for evaluating many frequencies.
#[derive(Debug, Clone, PartialEq)]
pub enum LtiModel {
    SixDof(Box<LtiMatrices>),
    OneDof(OneDofLti),
}

fn cx(x: f64) -> Complex<f64> {
    Complex::new(x, 0.0)
}

impl LtiModel {
    /// The 6DOF (`six_dof`) or 1DOF LTI of `system`, with its damping choice
    /// and no static load. The frequency response is that to Δh alone (the
    /// mean load is the ω = 0 term: see [`loaded`](Self::loaded) and
    /// [`static_response`](Self::static_response)).
    pub fn new(system: &GearSystem, six_dof: bool) -> Self {
        Self::loaded(system, six_dof, 0.0)
    }

    /// The same with the static load of pinion torque T_p (N·m).
    pub fn loaded(system: &GearSystem, six_dof: bool, torque_nm: f64) -> Self {
        if six_dof {
            LtiModel::SixDof(Box::new(LtiMatrices::new(system, torque_nm)))
        } else {
            LtiModel::OneDof(OneDofLti::new(system, torque_nm))
        }
    }

    /// The response at ω (rad/s, ≥ 0) to a net excitation of complex amplitude
    /// Δh (m), with Δḣ = iω Δh. At ω = 0 the 6DOF model returns the static
    /// solution without rigid-body motion. NaN exactly at an undamped resonance.
    pub fn response(&self, omega: f64, dh: Complex<f64>) -> LtiResponse {
        match self {
            LtiModel::SixDof(m) => six_dof_response(m, omega, dh),
            LtiModel::OneDof(m) => one_dof_response(m, omega, dh),
        }
    }

    /// The static (ω = 0) response to the model's static load plus a constant
    /// Δh (m): the mean deflection, DTE and mesh force at the operating torque.
    pub fn static_response(&self, dh: f64) -> LtiResponse {
        match self {
            LtiModel::SixDof(m) => {
                let force = m.force(dh, 0.0);
                let q = m.solve_static(&force);
                let residual = force - m.stiffness * q;
                let acc = Vector6::from_fn(|i, _| residual[i] / m.mass[(i, i)]);
                six_dof_outputs(m, 0.0, q.map(cx), acc.map(cx), cx(dh))
            }
            LtiModel::OneDof(m) => {
                let xi = m.static_dte(dh);
                let n = m.acting_mesh_force(0.0);
                let (a_p, a_g) = m.torsional_accelerations(n);
                LtiResponse {
                    omega: 0.0,
                    q: vec![cx(xi)],
                    dte: cx(xi),
                    mesh_force: cx(m.mesh_stiffness * (xi - dh)),
                    accel_px: cx(a_p),
                    accel_gx: cx(a_g),
                    accel_py: None,
                    accel_gy: None,
                    bearing_forces: None,
                }
            }
        }
    }
}

/// The complex response of the 6DOF (`six_dof`) or 1DOF LTI of `system` at ω
/// (rad/s) to a net excitation Δh(ω) (m, complex amplitude; Δḣ = iωΔh), with
/// the damping of `system.lti_damping` (docs/model.md §7). Units: m, rad, m/s², N.
/// For sweeps build an [`LtiModel`] once instead.
pub fn lti_response(
    system: &GearSystem,
    six_dof: bool,
    omega: f64,
    dh: Complex<f64>,
) -> LtiResponse {
    LtiModel::new(system, six_dof).response(omega, dh)
}

fn six_dof_response(m: &LtiMatrices, omega: f64, dh: Complex<f64>) -> LtiResponse {
    let iw = Complex::new(0.0, omega);
    let mesh = (cx(m.mesh_stiffness) + iw * m.mesh_damping) * dh;
    let force: Vector6<Complex<f64>> = m.force_direction.map(cx) * mesh;
    let dynamic: Matrix6<Complex<f64>> = m.stiffness.map(cx) + m.damping.map(cx) * iw;
    let q = if omega == 0.0 {
        // K alone is singular along the rigid-body mode; take the static
        // solution without rigid-body motion, real and imaginary parts apart.
        let re = m.solve_static(&force.map(|z| z.re));
        let im = m.solve_static(&force.map(|z| z.im));
        Vector6::from_fn(|i, _| Complex::new(re[i], im[i]))
    } else {
        let h = dynamic - m.mass.map(cx) * cx(omega * omega);
        h.lu()
            .solve(&force)
            .unwrap_or_else(|| Vector6::repeat(Complex::new(f64::NAN, f64::NAN)))
    };
    // Accelerations from the force balance M q̈ = Q − (K + iωC) q (docs/model.md §6),
    // not by differentiation; equal to −ω² q up to rounding.
    let residual = force - dynamic * q;
    let acc = Vector6::from_fn(|i, _| residual[i] / m.mass[(i, i)]);
    six_dof_outputs(m, omega, q, acc, dh)
}

fn six_dof_outputs(
    m: &LtiMatrices,
    omega: f64,
    q: Vector6<Complex<f64>>,
    acc: Vector6<Complex<f64>>,
    dh: Complex<f64>,
) -> LtiResponse {
    let iw = Complex::new(0.0, omega);
    let v = &m.mesh_direction;
    let (rp, rg) = (v[TP], -v[TG]);
    let dte = v.map(cx).dot(&q);
    let bearing =
        |i: usize| (cx(m.bearing_stiffness[(i, i)]) + iw * m.bearing_damping[(i, i)]) * q[i];
    LtiResponse {
        omega,
        q: q.iter().copied().collect(),
        dte,
        mesh_force: (cx(m.mesh_stiffness) + iw * m.mesh_damping) * (dte - dh),
        accel_px: acc[XP] + acc[TP] * rp,
        accel_gx: acc[XG] + acc[TG] * rg,
        accel_py: Some(acc[YP]),
        accel_gy: Some(acc[YG]),
        bearing_forces: Some(BearingForces {
            px: bearing(XP),
            py: bearing(YP),
            gx: bearing(XG),
            gy: bearing(YG),
        }),
    }
}

fn one_dof_response(m: &OneDofLti, omega: f64, dh: Complex<f64>) -> LtiResponse {
    let iw = Complex::new(0.0, omega);
    let force = (cx(m.mesh_stiffness) + iw * m.mesh_damping) * dh * m.force_gain;
    let dynamic = cx(m.stiffness) + iw * m.damping;
    let xi = force / (dynamic - cx(m.mass * omega * omega));
    // ξ̈ from the force balance m_e ξ̈ = Q − (K + iωC) ξ; the acting mesh force
    // N = −m_e ξ̈ / g then gives r_bp θ̈_p and r_bg θ̈_g.
    let xi_acc = (force - dynamic * xi) / m.mass;
    let acting = -xi_acc * m.mass / m.force_gain;
    let (gain_p, gain_g) = m.acceleration_gains();
    LtiResponse {
        omega,
        q: vec![xi],
        dte: xi,
        mesh_force: (cx(m.mesh_stiffness) + iw * m.mesh_damping) * (xi - dh),
        accel_px: acting * gain_p,
        accel_gx: acting * gain_g,
        accel_py: None,
        accel_gy: None,
        bearing_forces: None,
    }
}
