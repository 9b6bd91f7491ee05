//! Sound pressure levels at the casing from the mesh-point accelerations
//! through the transfer functions (docs/model.md §9).
//!
//! p_x = Γ_x(f) a_px / g and p_y = Γ_y(f) a_py / g (Pa, single-sided peak),
//! g = 9.80665 m/s², a in m/s² (single-sided peak amplitude of the harmonic,
//! docs/model.md §8). L = 20 log10(p_rms / 20 µPa) with p_rms = |p|/√2. The phase
//! between the two paths is unknown, so the total level lies between
//! L_min = 10 log10(|p_x,rms² − p_y,rms²| / p_ref²) and
//! L_max = 10 log10((p_x,rms² + p_y,rms²) / p_ref²).
//!
//! # Zero pressure
//! A zero pressure (zero acceleration or Γ = 0, or L_min when p_x,rms = p_y,rms)
//! has level `f64::NEG_INFINITY`: never NaN. In JSON (serde) such a level is
//! written as `null`, and `null` reads back as `f64::NEG_INFINITY`.

use rustfft::num_complex::Complex;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::transfer::{TransferFunction, P_REF_PA};
use crate::error::{Error, Result};

/// Standard gravity, m/s² per g.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Sound pressure levels at one frequency, dB re 20 µPa (docs/model.md §9).
///
/// Each field is a level in dB, or `f64::NEG_INFINITY` for zero pressure
/// (serialised as JSON `null`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SplLevels {
    /// L_px: level of the line-of-action path.
    #[serde(serialize_with = "level_out", deserialize_with = "level_in")]
    pub x: f64,
    /// L_py: level of the off-line-of-action path.
    #[serde(serialize_with = "level_out", deserialize_with = "level_in")]
    pub y: f64,
    /// Low end of the thesis's range of the total level (docs/model.md §9),
    /// 10 log10(|p_x,rms² − p_y,rms²| / p_ref²): the difference of the two
    /// paths' mean squares, not the coherent 20 log10(|p_x − p_y| / p_ref).
    #[serde(serialize_with = "level_out", deserialize_with = "level_in")]
    pub min: f64,
    /// High end of that range, 10 log10((p_x,rms² + p_y,rms²) / p_ref²): the
    /// sum of the mean squares (the incoherent sum), not 20 log10(|p_x + p_y| / p_ref).
    #[serde(serialize_with = "level_out", deserialize_with = "level_in")]
    pub max: f64,
}

fn level_out<S: Serializer>(v: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_some(v)
    } else {
        s.serialize_none()
    }
}

fn level_in<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NEG_INFINITY))
}

/// The level of an rms pressure, dB re 20 µPa: 20 log10(p_rms / 20 µPa)
/// (`f64::NEG_INFINITY` at zero).
pub fn level_of_rms_db(p_rms_pa: f64) -> f64 {
    20.0 * (p_rms_pa / P_REF_PA).log10()
}

/// The level of a single-sided peak pressure amplitude |p| (Pa),
/// dB re 20 µPa, with p_rms = |p|/√2.
pub fn level_of_peak_db(p_peak_pa: f64) -> f64 {
    level_of_rms_db(p_peak_pa / std::f64::consts::SQRT_2)
}

/// Sound pressure (Pa, single-sided peak, complex) of an acceleration
/// amplitude `accel_m_s2` (m/s², peak) through Γ (Pa/g): p = Γ a / g.
pub fn pressure_pa(gamma_pa_per_g: Complex<f64>, accel_m_s2: Complex<f64>) -> Complex<f64> {
    gamma_pa_per_g * accel_m_s2 / STANDARD_GRAVITY
}

impl SplLevels {
    /// Levels from the two single-sided peak pressures |p_x|, |p_y| (Pa).
    pub fn from_peak_pressures(p_x_pa: f64, p_y_pa: f64) -> Self {
        // Mean squares relative to p_ref², p_rms² = |p|²/2.
        let ex = 0.5 * (p_x_pa / P_REF_PA).powi(2);
        let ey = 0.5 * (p_y_pa / P_REF_PA).powi(2);
        Self::from_energies(ex, ey)
    }

    /// Combine two path levels L_px, L_py (dB re 20 µPa; `NEG_INFINITY` for
    /// silence) into the thesis's energy range (difference to sum of the mean
    /// squares), e.g. 85 and 80 dB give 83.35–86.19 dB.
    pub fn from_levels(l_x_db: f64, l_y_db: f64) -> Self {
        let energy = |l: f64| 10f64.powf(l / 10.0);
        let mut s = Self::from_energies(energy(l_x_db), energy(l_y_db));
        // Keep the inputs exactly.
        s.x = l_x_db;
        s.y = l_y_db;
        s
    }

    /// From p_rms²/p_ref² per path (≥ 0).
    fn from_energies(ex: f64, ey: f64) -> Self {
        let db = |e: f64| 10.0 * e.log10();
        SplLevels {
            x: db(ex),
            y: db(ey),
            min: db((ex - ey).abs()),
            max: db(ex + ey),
        }
    }

    /// The levels as JSON (`null` for zero pressure).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

fn check_accel(name: &str, a: Complex<f64>) -> Result<()> {
    if a.re.is_finite() && a.im.is_finite() {
        Ok(())
    } else {
        // A computed amplitude, not a parameter: say so.
        Err(Error::Unsupported(format!(
            "the model gave a non-finite acceleration amplitude {name} (m/s²): no sound pressure level"
        )))
    }
}

/// SPL at `frequency_hz` of the mesh-point acceleration amplitudes a_px, a_py
/// (m/s², single-sided peak; complex or magnitude, e.g. `0.5` or
/// `Complex::new(0.3, 0.4)`). A model without Y output passes `0.0` for a_py
/// (then y is `NEG_INFINITY` and min = max = x). Fails if Γ does not cover
/// `frequency_hz` or an amplitude is not finite.
pub fn spl_at(
    gamma: &TransferFunction,
    frequency_hz: f64,
    a_px_m_s2: impl Into<Complex<f64>>,
    a_py_m_s2: impl Into<Complex<f64>>,
) -> Result<SplLevels> {
    let (a_x, a_y) = (a_px_m_s2.into(), a_py_m_s2.into());
    check_accel("a_px", a_x)?;
    check_accel("a_py", a_y)?;
    let (g_x, g_y) = gamma.gammas(frequency_hz)?;
    Ok(SplLevels::from_peak_pressures(
        pressure_pa(g_x, a_x).norm(),
        pressure_pa(g_y, a_y).norm(),
    ))
}

/// SPL at the mesh harmonics: entry n−1 is harmonic n at n·f_m, from the
/// harmonic amplitudes a_px[n−1], a_py[n−1] (m/s², single-sided peak). A
/// shorter (e.g. empty) `a_py` means zero Y acceleration for the missing
/// harmonics. `mesh_frequency_hz` is f_m = z_p·rpm/60 (docs/model.md §1).
pub fn harmonic_spl(
    gamma: &TransferFunction,
    mesh_frequency_hz: f64,
    a_px_m_s2: &[Complex<f64>],
    a_py_m_s2: &[Complex<f64>],
) -> Result<Vec<SplLevels>> {
    let count = a_px_m_s2.len().max(a_py_m_s2.len());
    let zero = Complex::new(0.0, 0.0);
    (0..count)
        .map(|i| {
            spl_at(
                gamma,
                (i + 1) as f64 * mesh_frequency_hz,
                *a_px_m_s2.get(i).unwrap_or(&zero),
                *a_py_m_s2.get(i).unwrap_or(&zero),
            )
        })
        .collect()
}
