//! The linear time-invariant models of docs/model.md §7: the 6DOF and 1DOF gear
//! models with every mesh coefficient replaced by its mesh-cycle average.
//!
//! One pair with k̄ (N/m), c̄ = 2 ζ_m sqrt(k̄ m_e) (N·s/m), the pitch-point moment
//! arms X̄_p = u_P, X̄_g = T1T2 − u_P (m), and μ = +μ0 without reversal
//! ([`GearSystem::lti_friction`](crate::dynamics::GearSystem)). With
//! q = [y_p, x_p, θ_p, θ_g, x_g, y_g] (m, m, rad, rad, m, m), docs/model.md §6 in
//! matrix form becomes
//!
//! ```text
//! M q̈ + C q̇ + K q = Q,   K = K_b + k̄ (v − μ w̄) vᵀ,   C = C_b + c̄ (v − μ w̄) vᵀ,
//! Q = [0, 0, T_p, −T_g, 0, 0]ᵀ + (v − μ w̄)(k̄ Δh + c̄ Δḣ),
//! ```
//!
//! and the frequency response is q(ω) = [K − ω²M + iωC]⁻¹ Q(ω).
//!
//! - [`matrices`]: [`LtiMatrices`] (6DOF) and [`OneDofLti`] (1DOF), the model
//!   matrices and force vectors, shared with time integration.
//! - [`modes`]: natural frequencies and mass-normalised modes of the undamped
//!   symmetric problem K_b + k̄ v vᵀ with M ([`natural_frequencies`]).
//! - [`frf`]: complex frequency responses of every output ([`lti_response`]).
//!
//! Phasor convention everywhere: a complex amplitude X at circular frequency ω
//! (rad/s) stands for the signal Re(X e^{iωt}).

pub mod frf;
pub mod matrices;
pub mod modes;

pub use frf::{lti_response, BearingForces, LtiModel, LtiResponse};
pub use matrices::{LtiMatrices, OneDofLti, COORDINATES, COORDINATE_UNITS};
pub use modes::{ltv_modal_damping, natural_frequencies, Modes, SixDofModes};

/// Complex numbers used for the frequency responses (nalgebra's re-export of
/// `num_complex::Complex`).
pub use nalgebra::Complex;
