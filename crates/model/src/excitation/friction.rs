//! Sliding friction coefficient μ_i of one contact (docs/model.md §5).
//!
//! Sign convention: μ < 0 in approach (u < u_P), μ > 0 in recess, so that the
//! nominal friction power −Σ μ_i N_i v_s,i is never positive.

use crate::config::choice;
use crate::config::typed::FrictionParams;
use crate::gear::GearPair;

/// Regression coefficients b1..b9 of Xu's EHL friction formula (docs/model.md §5 III).
const XU_B: [f64; 9] = [
    -8.916465, 1.03303, 1.036077, -0.354068, 2.812084, -0.100601, 0.752755, -0.390958, 0.620305,
];

/// Floor of the sliding, sum and entraining velocities in models II and III,
/// m/s (docs/model.md §5 floors |v_s| at 0.01 m/s; the same floor keeps v_d and
/// v_e finite at standstill, where the formulas would diverge).
const MIN_SPEED: f64 = 0.01;

/// A friction model (docs/model.md §5, models I–IV, or none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionModel {
    /// No friction: μ = 0.
    None,
    /// I: μ = μ0 sgn(u − u_P).
    Coulomb { mu0: f64 },
    /// II: Benedict & Kelley; η in mPa·s, H_avg in µm.
    BenedictKelley {
        viscosity_mpa_s: f64,
        roughness_um: f64,
    },
    /// III: Xu's EHL regression; η in mPa·s, H_avg in µm.
    XuEhl {
        viscosity_mpa_s: f64,
        roughness_um: f64,
    },
    /// IV: Duan & Singh smoothed Coulomb; ψ in 1/m.
    SmoothedCoulomb { mu_avg: f64, smoothing_per_m: f64 },
}

/// sgn with sgn(0) = 0.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl FrictionModel {
    /// The model chosen by the `friction.*` parameters.
    pub fn from_params(f: &FrictionParams) -> Self {
        let (viscosity_mpa_s, roughness_um) = (f.viscosity_mpa_s, f.roughness_um);
        match f.model {
            choice::FrictionModel::None => FrictionModel::None,
            choice::FrictionModel::BenedictKelley => FrictionModel::BenedictKelley {
                viscosity_mpa_s,
                roughness_um,
            },
            choice::FrictionModel::XuEhl => FrictionModel::XuEhl {
                viscosity_mpa_s,
                roughness_um,
            },
            choice::FrictionModel::SmoothedCoulomb => FrictionModel::SmoothedCoulomb {
                mu_avg: f.mu0,
                smoothing_per_m: f.smoothing_per_m,
            },
            choice::FrictionModel::Coulomb => FrictionModel::Coulomb { mu0: f.mu0 },
        }
    }

    /// Whether μ_i depends on the pinion speed (Ω_p > 0): the EHL and the
    /// Benedict–Kelley models do (sliding and rolling velocities); none,
    /// Coulomb and smoothed Coulomb depend on the contact position only.
    pub fn depends_on_speed(&self) -> bool {
        matches!(
            self,
            FrictionModel::BenedictKelley { .. } | FrictionModel::XuEhl { .. }
        )
    }

    /// μ_i of a contact at u (m) carrying the quasi-static load `pair_load` (N),
    /// at pinion speed Ω_p (rad/s).
    pub fn coefficient(&self, pair: &GearPair, u: f64, pair_load: f64, omega_p: f64) -> f64 {
        let side = sign(u - pair.u_pitch);
        match *self {
            FrictionModel::None => 0.0,
            FrictionModel::Coulomb { mu0 } => mu0 * side,
            FrictionModel::BenedictKelley {
                viscosity_mpa_s,
                roughness_um,
            } => {
                if pair_load <= 0.0 {
                    return 0.0;
                }
                let v = pair.contact_velocities(u, omega_p);
                let load_n_per_mm = pair_load / (pair.spec.face_width * 1e3);
                let vs = v.sliding.abs().max(MIN_SPEED);
                // Floored like v_s so that standstill gives boundary friction, not ∞.
                let vd = (v.rolling_p + v.rolling_g).abs().max(MIN_SPEED);
                let arg = 29700.0 * load_n_per_mm / (viscosity_mpa_s * vs * vd * vd);
                let mu = 0.0144 / (1.13 - roughness_um) * arg.log10();
                mu.max(0.0) * side
            }
            FrictionModel::XuEhl {
                viscosity_mpa_s,
                roughness_um,
            } => {
                if pair_load <= 0.0 {
                    return 0.0;
                }
                let v = pair.contact_velocities(u, omega_p);
                let b = XU_B;
                let (rho_p, rho_g) = pair.moment_arms(u);
                let radius = rho_p * rho_g / (rho_p + rho_g);
                let load_per_m = pair_load / pair.spec.face_width;
                let p_h = (load_per_m * pair.effective_modulus() / (std::f64::consts::PI * radius))
                    .sqrt()
                    * 1e-9;
                let sr = v.slide_to_roll.abs();
                let log_eta = viscosity_mpa_s.log10();
                let f = b[0]
                    + b[3] * sr * p_h * log_eta
                    + b[4] * (-sr * p_h * log_eta).exp()
                    + b[8] * roughness_um.exp();
                let mu = f.exp()
                    * p_h.powf(b[1])
                    * sr.powf(b[2])
                    * v.entraining.abs().max(MIN_SPEED).powf(b[5])
                    * viscosity_mpa_s.powf(b[6])
                    * radius.powf(b[7]);
                mu * side
            }
            FrictionModel::SmoothedCoulomb {
                mu_avg,
                smoothing_per_m,
            } => {
                let a = smoothing_per_m * (u - pair.u_pitch);
                let two_over_pi = 2.0 / std::f64::consts::PI;
                mu_avg * two_over_pi * (a.atan() + a / (1.0 + a * a))
            }
        }
    }
}
