//! Natural frequencies and mass-normalised modes of the LTI models
//! (docs/model.md §7): the undamped symmetric problem (K_b + k̄ v vᵀ) φ = ω² M φ.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, Vector6};

use super::matrices::{OneDofLti, TG, TP, XG, XP, YG, YP};
use crate::dynamics::equations::{DOF, XI, X_G, X_P, Y_G, Y_P};
use crate::dynamics::system::ModalDamping;
use crate::dynamics::{GearSystem, LtiDamping};

/// The modes of the undamped symmetric 6DOF problem (K_b + k̄ v vᵀ) φ = ω² M φ.
///
/// The problem splits exactly into three blocks, solved separately so that
/// zeros stay exact: the torsional rigid-body mode [0, 0, r_bg, r_bp, 0, 0]
/// (ω = 0, known in closed form), the two Y bearing modes (ω² = k_py/m_p and
/// k_gy/m_g: without friction nothing couples Y to the mesh), and the three
/// elastic X-torsion modes, from a 3×3 symmetric eigenproblem in
/// (x_p, η, x_g), where θ = η [r_bp/J_p, −r_bg/J_g] spans the M-orthogonal
/// complement of the rigid-body mode.
#[derive(Debug, Clone, PartialEq)]
pub struct SixDofModes {
    /// Natural circular frequencies ω_r, rad/s, ascending; ω_0 = 0 (rigid body).
    pub omega: [f64; 6],
    /// Φ: column r is the mass-normalised shape of mode r in q order
    /// (Φᵀ M Φ = I, Φᵀ (K_b + k̄ v vᵀ) Φ = diag(ω²)). Translations in kg^-1/2,
    /// rotations in kg^-1/2 m^-1. Sign: the component with the largest
    /// kinetic-energy share is positive.
    pub shapes: Matrix6<f64>,
}

/// Iterations of the 3×3 symmetric eigen-solver before it gives up.
const MAX_SWEEPS: usize = 1000;

impl SixDofModes {
    /// Solve the undamped symmetric problem of `system`.
    pub fn of(system: &GearSystem) -> Self {
        Self::at_stiffness(system, system.mesh.mean_stiffness)
    }

    /// The same problem with the mesh stiffness `k` (N/m) in place of k̄.
    pub fn at_stiffness(system: &GearSystem, k: f64) -> Self {
        let pair = &system.mesh.pair;
        let (rp, rg) = (pair.base_radius_p, pair.base_radius_g);
        let (mp, mg) = (system.mass_p, system.mass_g);
        let (jp, jg) = (system.inertia_p, system.inertia_g);
        let b = &system.bearings;
        let mass = [mp, mp, jp, jg, mg, mg];

        let mut modes: Vec<(f64, Vector6<f64>)> = Vec::with_capacity(6);
        let unit = |i: usize, scale: f64| {
            let mut phi = Vector6::zeros();
            phi[i] = scale;
            phi
        };
        // Rigid-body torsion: vᵀr = r_bp r_bg − r_bg r_bp = 0, rᵀ M r = J_p r_bg² + J_g r_bp².
        let norm = (jp * rg * rg + jg * rp * rp).sqrt();
        let mut rigid = Vector6::zeros();
        rigid[TP] = rg / norm;
        rigid[TG] = rp / norm;
        modes.push((0.0, rigid));
        modes.push(((b.ky_p / mp).sqrt(), unit(YP, 1.0 / mp.sqrt())));
        modes.push(((b.ky_g / mg).sqrt(), unit(YG, 1.0 / mg.sqrt())));

        // X-torsion block in z = (x_p, η, x_g): M₃ = diag(m_p, Γ₀, m_g),
        // K₃ = diag(k_px, 0, k_gx) + k̄ b bᵀ with b = [1, Γ₀, −1] = Tᵀv.
        let gamma0 = rp * rp / jp + rg * rg / jg;
        let scale = Vector3::new(mp, gamma0, mg).map(|m| 1.0 / m.sqrt());
        let bv = Vector3::new(1.0, gamma0, -1.0);
        let k3 =
            Matrix3::from_diagonal(&Vector3::new(b.kx_p, 0.0, b.kx_g)) + bv * bv.transpose() * k;
        let scaled = Matrix3::from_fn(|i, j| scale[i] * k3[(i, j)] * scale[j]);
        // Bounded work: a finite 3×3 converges in a few sweeps; only non-finite
        // entries (which validated parameters cannot give) could keep it going, and
        // then the three frequencies come out NaN instead of a hang.
        let (values, vectors) = match SymmetricEigen::try_new(scaled, f64::EPSILON, MAX_SWEEPS) {
            Some(eig) => (eig.eigenvalues, eig.eigenvectors),
            None => (Vector3::repeat(f64::NAN), Matrix3::identity()),
        };
        for r in 0..3 {
            let z = vectors.column(r).component_mul(&scale);
            let mut phi = Vector6::zeros();
            phi[XP] = z[0];
            phi[TP] = z[1] * rp / jp;
            phi[TG] = -z[1] * rg / jg;
            phi[XG] = z[2];
            let w = if values[r].is_nan() {
                f64::NAN
            } else {
                values[r].max(0.0).sqrt()
            };
            modes.push((w, phi));
        }

        modes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut omega = [0.0; 6];
        let mut shapes = Matrix6::zeros();
        for (r, (w, mut phi)) in modes.into_iter().enumerate() {
            let lead = (0..6)
                .max_by(|&i, &j| {
                    (mass[i] * phi[i] * phi[i]).total_cmp(&(mass[j] * phi[j] * phi[j]))
                })
                .unwrap_or(0);
            if phi[lead] < 0.0 {
                phi = -phi;
            }
            // No negative zeros (they would print as -0.0).
            phi.apply(|x| *x += 0.0);
            omega[r] = w;
            shapes.set_column(r, &phi);
        }
        SixDofModes { omega, shapes }
    }

    /// The modal damping matrix C = M Φ diag(2 ζ_r ω_r) Φᵀ M (N·s/m) with
    /// ζ_r = `ratio(r)`; the rigid-body mode (ω_0 = 0) gets no damping.
    pub fn modal_damping(&self, mass: &Matrix6<f64>, ratio: impl Fn(usize) -> f64) -> Matrix6<f64> {
        let m_phi = mass * self.shapes;
        let diag = Vector6::from_fn(|r, _| 2.0 * ratio(r) * self.omega[r]);
        m_phi * Matrix6::from_diagonal(&diag) * m_phi.transpose()
    }

    /// Kinetic-energy share of coordinate j in mode r, M_jj φ_rj² (each mode
    /// sums to 1), for the mass diagonal `mass` in q order.
    pub fn energy_fractions(&self, mass: &[f64; 6]) -> [[f64; 6]; 6] {
        let mut out = [[0.0; 6]; 6];
        for (r, row) in out.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = mass[j] * self.shapes[(j, r)].powi(2);
            }
        }
        out
    }
}

/// Natural frequencies of both LTI models (docs/model.md §7).
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// The six 6DOF LTI natural frequencies, ascending, Hz; the first is the
    /// torsional rigid-body mode (0 Hz).
    pub six_dof_hz: [f64; 6],
    /// The 1DOF LTI natural frequency, Hz (one value:
    /// sqrt(k̄ (r_bp²/J_p + r_bg²/J_g))/2π).
    pub one_dof_hz: Vec<f64>,
    /// `mode_shapes[r]` is the mass-normalised shape of mode r (same order as
    /// `six_dof_hz`) in q = [y_p, x_p, θ_p, θ_g, x_g, y_g]; Φᵀ M Φ = I.
    /// Translations in kg^-1/2, rotations in kg^-1/2 m^-1.
    pub mode_shapes: [[f64; 6]; 6],
    /// `energy_fractions[r][j]` = M_jj φ_rj²: coordinate j's share of mode r's
    /// kinetic energy (each row sums to 1).
    pub energy_fractions: [[f64; 6]; 6],
}

impl Modes {
    /// The coordinate index (into q) with the largest kinetic-energy share of mode r.
    pub fn dominant_coordinate(&self, r: usize) -> usize {
        let row = &self.energy_fractions[r];
        // The first of equal shares (θ_p before θ_g for identical gears).
        (0..6).fold(0, |best, j| if row[j] > row[best] { j } else { best })
    }
}

/// The natural frequencies and mass-normalised modes of the 6DOF and 1DOF LTI
/// models of `system` (docs/model.md §7: undamped, symmetric, no friction).
pub fn natural_frequencies(system: &GearSystem) -> Modes {
    let modes = SixDofModes::of(system);
    let mass = system.mass_diagonal();
    let mut mode_shapes = [[0.0; 6]; 6];
    for (r, row) in mode_shapes.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = modes.shapes[(j, r)];
        }
    }
    // Natural frequencies do not depend on the torque or the damping model.
    let one_dof = OneDofLti::with_damping(system, 0.0, LtiDamping::Physical);
    Modes {
        six_dof_hz: modes.omega.map(|w| w / (2.0 * PI)),
        one_dof_hz: vec![one_dof.natural_frequency() / (2.0 * PI)],
        mode_shapes,
        energy_fractions: modes.energy_fractions(&mass),
    }
}

/// The LTV models' constant modal damping (thesis eq. 29; docs/model.md §7):
/// C = M Φ diag(2 ζ_r ω_r) Φᵀ M from the mean-stiffness modes with ζ_r =
/// `ratio` on every elastic mode: the six 6DOF modes, or for the 1DOF model its
/// single torsional mode Φ = [0, 0, r_bp/J_p, −r_bg/J_g, 0, 0]ᵀ/√Γ₀ at
/// ω₁ = sqrt(k̄ Γ₀), Γ₀ = r_bp²/J_p + r_bg²/J_g (so ξ̈ gets −2 ζ_r ω₁ ξ̇,
/// the 1DOF LTI's modal damper). Returned as the acceleration gain −M⁻¹ C T
/// on the elastic rates (m, rad per s² per m/s).
pub fn ltv_modal_damping(system: &GearSystem, ratio: f64) -> ModalDamping {
    let pair = &system.mesh.pair;
    let (rp, rg) = (pair.base_radius_p, pair.base_radius_g);
    let (jp, jg) = (system.inertia_p, system.inertia_g);
    let mass = Matrix6::from_diagonal(&Vector6::new(
        system.mass_p,
        system.mass_p,
        jp,
        jg,
        system.mass_g,
        system.mass_g,
    ));
    let gamma0 = rp * rp / jp + rg * rg / jg;
    let damping = if system.model.is_six_dof() {
        SixDofModes::of(system).modal_damping(&mass, |_| ratio)
    } else {
        let mut phi = Vector6::zeros();
        phi[TP] = rp / jp / gamma0.sqrt();
        phi[TG] = -rg / jg / gamma0.sqrt();
        let omega = (system.mesh.mean_stiffness * gamma0).sqrt();
        let m_phi = mass * phi;
        m_phi * m_phi.transpose() * (2.0 * ratio * omega)
    };
    // T: ż → q̇, ξ̇ spread over θ̇_p, θ̇_g M-orthogonally to the rigid-body mode.
    let mut t = nalgebra::Matrix6x5::zeros();
    for (q, z) in [(YP, Y_P), (XP, X_P), (XG, X_G), (YG, Y_G)] {
        t[(q, z)] = 1.0;
    }
    t[(TP, XI)] = rp / (jp * gamma0);
    t[(TG, XI)] = -rg / (jg * gamma0);
    let inverse_mass = Matrix6::from_diagonal(&mass.diagonal().map(|m| 1.0 / m));
    let per_rate = inverse_mass * damping * t;
    let mut gain = [[0.0; DOF]; 6];
    for (j, row) in gain.iter_mut().enumerate() {
        for (k, g) in row.iter_mut().enumerate() {
            *g = -per_rate[(j, k)];
        }
    }
    ModalDamping { ratio, gain }
}
