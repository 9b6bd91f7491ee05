//! Level differences ΔL of a harmonic table against a reference table
//! (`analyze --relative-to`), with "no excitation" where the reference has
//! none to compare against.

use serde::Serialize;

use super::{AnalysisReport, HarmonicRow};

/// A reference acceleration amplitude below this (m/s², single-sided peak)
/// counts as no excitation: the ratio would measure round-off (an LTI
/// reference of smooth flanks has none; its round-off sits near 1e-12 m/s²,
/// about −168 dB re 20 µPa), so ΔL is reported as absent (JSON null).
pub const NO_EXCITATION_FLOOR_MPS2: f64 = 1e-6;

/// A reference harmonic more than this far below the strongest harmonic of
/// the same channel (dB) also counts as no excitation: it is the steady-state
/// solution's numerical residue, not a response (an LTI excited at harmonic 1
/// only shows ~1e-6 m/s² at harmonic 2, 170 dB down), and no measurement
/// chain resolves a component 120 dB under its strongest one.
pub const NO_EXCITATION_RELATIVE_FLOOR_DB: f64 = -120.0;

/// ΔL of one mesh harmonic, dB; None where the reference has no excitation
/// (below [`NO_EXCITATION_FLOOR_MPS2`], or [`NO_EXCITATION_RELATIVE_FLOOR_DB`]
/// under the channel's strongest harmonic) or no level.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct LevelDifference {
    pub n: Option<usize>,
    /// ΔL_px, ΔL_py of the sound pressure levels, dB.
    pub l_px_db: Option<f64>,
    pub l_py_db: Option<f64>,
    /// 20 log10 of the gear's acceleration ratios, dB.
    pub a_gx_db: Option<f64>,
    pub a_gy_db: Option<f64>,
}

/// The smallest reference amplitude (m/s²) that counts as excitation, for a
/// channel whose strongest reference harmonic is `strongest` (m/s²).
fn excitation_floor(strongest: f64) -> f64 {
    let relative = 10f64.powf(NO_EXCITATION_RELATIVE_FLOOR_DB / 20.0) * strongest;
    NO_EXCITATION_FLOOR_MPS2.max(relative)
}

fn ratio_db(a: f64, reference: f64, floor: f64) -> Option<f64> {
    (reference >= floor).then(|| 20.0 * (a / reference).log10())
}

fn level_db(
    h: &HarmonicRow,
    q: &HarmonicRow,
    level: fn(&crate::acoustics::SplLevels) -> f64,
    accel_ref: f64,
    floor: f64,
) -> Option<f64> {
    match (h.spl_db, q.spl_db) {
        (Some(a), Some(b)) if accel_ref >= floor => Some(level(&a) - level(&b)),
        _ => None,
    }
}

/// ΔL of every mesh harmonic of `report` against `reference`.
pub fn level_differences(
    report: &AnalysisReport,
    reference: &AnalysisReport,
) -> Vec<LevelDifference> {
    let strongest = |channel: fn(&HarmonicRow) -> f64| {
        let max = reference.harmonics.iter().map(channel).fold(0.0, f64::max);
        excitation_floor(max)
    };
    let floor_px = strongest(|q| q.accel_mps2.px);
    let floor_py = strongest(|q| q.accel_mps2.py);
    let floor_gx = strongest(|q| q.accel_mps2.gx);
    let floor_gy = strongest(|q| q.accel_mps2.gy);
    report
        .harmonics
        .iter()
        .zip(&reference.harmonics)
        .map(|(h, q)| LevelDifference {
            n: h.n,
            l_px_db: level_db(h, q, |l| l.x, q.accel_mps2.px, floor_px),
            l_py_db: level_db(h, q, |l| l.y, q.accel_mps2.py, floor_py),
            a_gx_db: ratio_db(h.accel_mps2.gx, q.accel_mps2.gx, floor_gx),
            a_gy_db: ratio_db(h.accel_mps2.gy, q.accel_mps2.gy, floor_gy),
        })
        .collect()
}
