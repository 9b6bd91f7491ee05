//! Equations of motion of the 6DOF and 1DOF models in elastic coordinates
//! (docs/model.md §6–§7). The torsional rigid-body mode carries no mesh force, so the
//! state is z = [y_p, x_p, ξ, x_g, y_g] with ξ = r_bp θ_p − r_bg θ_g, and θ̈_p,
//! θ̈_g come from the force balance.

use super::coefficients::MeshCoefficients;
use super::system::GearSystem;

/// Index of y_p in the elastic coordinates.
pub const Y_P: usize = 0;
/// Index of x_p.
pub const X_P: usize = 1;
/// Index of ξ = r_bp θ_p − r_bg θ_g.
pub const XI: usize = 2;
/// Index of x_g.
pub const X_G: usize = 3;
/// Index of y_g.
pub const Y_G: usize = 4;
/// Number of elastic coordinates.
pub const DOF: usize = 5;

/// Elastic coordinates (m) and their rates (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    pub pos: [f64; DOF],
    pub vel: [f64; DOF],
}

impl State {
    /// The state as a flat vector [pos, vel].
    pub fn to_vec(&self) -> [f64; 2 * DOF] {
        let mut v = [0.0; 2 * DOF];
        v[..DOF].copy_from_slice(&self.pos);
        v[DOF..].copy_from_slice(&self.vel);
        v
    }

    /// The state from a flat vector [pos, vel].
    pub fn from_vec(v: &[f64; 2 * DOF]) -> Self {
        let mut s = State::default();
        s.pos.copy_from_slice(&v[..DOF]);
        s.vel.copy_from_slice(&v[DOF..]);
        s
    }
}

/// Indices of the flat state vector that evolve for a model (the 1DOF model
/// keeps the translations at zero).
pub fn active_states(six_dof: bool) -> Vec<usize> {
    if six_dof {
        (0..2 * DOF).collect()
    } else {
        vec![XI, DOF + XI]
    }
}

/// Accelerations and forces at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// z̈, m/s².
    pub acc: [f64; DOF],
    /// θ̈_p, θ̈_g from the force balance, rad/s².
    pub theta_acc_p: f64,
    pub theta_acc_g: f64,
    /// Σ N_i, N.
    pub mesh_force: f64,
    /// Σ μ_i N_i, N.
    pub friction_force: f64,
}

/// Evaluate the equations of motion. With `forcing = false` the torque and the
/// excitation e_i are dropped (the homogeneous system, for the monodromy matrix).
#[inline]
pub fn motion(
    system: &GearSystem,
    coeffs: &MeshCoefficients,
    state: &State,
    torque_nm: f64,
    forcing: bool,
) -> Motion {
    let pair = &system.mesh.pair;
    let (rbp, rbg) = (pair.base_radius_p, pair.base_radius_g);
    let six = system.model.is_six_dof();
    let (z, zd) = (&state.pos, &state.vel);
    let delta0 = z[XI] + z[X_P] - z[X_G];
    let rate0 = zd[XI] + zd[X_P] - zd[X_G];
    let gate = if forcing { 1.0 } else { 0.0 };
    // Modal damping (docs/model.md §7) replaces the dampers' c δ̇ by −C q̇ below;
    // the mesh dampers keep their share −c_i ė_i of the excitation.
    let modal = system.ltv_modal_damping.as_ref();
    let damper_rate = if modal.is_some() { 0.0 } else { rate0 };
    let (mut sn, mut sf, mut sxp, mut sxg) = (0.0, 0.0, 0.0, 0.0);
    for p in coeffs.pairs() {
        let delta = delta0 - gate * p.e;
        let rate = damper_rate - gate * p.e_rate;
        let mut n = p.k * delta + p.c * rate;
        if system.contact_loss && (delta <= 0.0 || n < 0.0) {
            n = 0.0;
        }
        let f = p.mu * n;
        sn += n;
        sf += f;
        sxp += p.arm_p * f;
        sxg += p.arm_g * f;
    }
    let torque_p = gate * torque_nm;
    let torque_g = torque_p * rbg / rbp;
    let b = &system.bearings;
    let mut theta_acc_p = (torque_p - rbp * sn - sxp) / system.inertia_p;
    let mut theta_acc_g = (-torque_g + rbg * sn + sxg) / system.inertia_g;
    let mut acc = [0.0; DOF];
    match modal {
        None => {
            if six {
                acc[Y_P] = (-b.cy_p * zd[Y_P] - b.ky_p * z[Y_P] - sf) / system.mass_p;
                acc[X_P] = (-b.cx_p * zd[X_P] - b.kx_p * z[X_P] - sn) / system.mass_p;
                acc[X_G] = (-b.cx_g * zd[X_G] - b.kx_g * z[X_G] + sn) / system.mass_g;
                acc[Y_G] = (-b.cy_g * zd[Y_G] - b.ky_g * z[Y_G] + sf) / system.mass_g;
            }
        }
        Some(m) => {
            // −M⁻¹ C q̇ for q = [y_p, x_p, θ_p, θ_g, x_g, y_g].
            let d = m
                .gain
                .map(|row| row.iter().zip(zd).map(|(g, v)| g * v).sum::<f64>());
            theta_acc_p += d[2];
            theta_acc_g += d[3];
            if six {
                acc[Y_P] = (-b.ky_p * z[Y_P] - sf) / system.mass_p + d[0];
                acc[X_P] = (-b.kx_p * z[X_P] - sn) / system.mass_p + d[1];
                acc[X_G] = (-b.kx_g * z[X_G] + sn) / system.mass_g + d[4];
                acc[Y_G] = (-b.ky_g * z[Y_G] + sf) / system.mass_g + d[5];
            }
        }
    }
    acc[XI] = rbp * theta_acc_p - rbg * theta_acc_g;
    Motion {
        acc,
        theta_acc_p,
        theta_acc_g,
        mesh_force: sn,
        friction_force: sf,
    }
}

/// The reported output channels (docs/model.md §6 outputs, §8 harmonics).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Net surface displacement Δh, m.
    Dh,
    /// Loaded static transmission error ε, m.
    Ste,
    /// Dynamic transmission error ξ_6 = ξ + x_p − x_g (1DOF: ξ), m.
    Dte,
    /// Mesh-point accelerations, m/s².
    AccelPx,
    AccelPy,
    AccelGx,
    AccelGy,
    /// Bearing forces k x + c ẋ, N.
    BearingPx,
    BearingPy,
    BearingGx,
    BearingGy,
    /// Mesh force Σ N_i, N.
    MeshForce,
}

/// Number of output channels.
pub const CHANNELS: usize = 12;

/// Every channel in storage order.
pub const ALL_CHANNELS: [Channel; CHANNELS] = [
    Channel::Dh,
    Channel::Ste,
    Channel::Dte,
    Channel::AccelPx,
    Channel::AccelPy,
    Channel::AccelGx,
    Channel::AccelGy,
    Channel::BearingPx,
    Channel::BearingPy,
    Channel::BearingGx,
    Channel::BearingGy,
    Channel::MeshForce,
];

/// Output values at one instant, indexed by `Channel as usize`.
pub type Outputs = [f64; CHANNELS];

/// The outputs at one instant from the state and its motion.
#[inline]
pub fn outputs(
    system: &GearSystem,
    coeffs: &MeshCoefficients,
    state: &State,
    m: &Motion,
) -> Outputs {
    let pair = &system.mesh.pair;
    let b = &system.bearings;
    let (z, zd) = (&state.pos, &state.vel);
    let mut out = [0.0; CHANNELS];
    out[Channel::Dh as usize] = coeffs.net_dh;
    out[Channel::Ste as usize] = coeffs.ste;
    out[Channel::Dte as usize] = z[XI] + z[X_P] - z[X_G];
    out[Channel::AccelPx as usize] = m.acc[X_P] + pair.base_radius_p * m.theta_acc_p;
    out[Channel::AccelPy as usize] = m.acc[Y_P];
    out[Channel::AccelGx as usize] = m.acc[X_G] + pair.base_radius_g * m.theta_acc_g;
    out[Channel::AccelGy as usize] = m.acc[Y_G];
    out[Channel::BearingPx as usize] = b.kx_p * z[X_P] + b.cx_p * zd[X_P];
    out[Channel::BearingPy as usize] = b.ky_p * z[Y_P] + b.cy_p * zd[Y_P];
    out[Channel::BearingGx as usize] = b.kx_g * z[X_G] + b.cx_g * zd[X_G];
    out[Channel::BearingGy as usize] = b.ky_g * z[Y_G] + b.cy_g * zd[Y_G];
    out[Channel::MeshForce as usize] = m.mesh_force;
    out
}
