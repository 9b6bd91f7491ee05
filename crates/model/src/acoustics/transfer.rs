//! Structure-borne transfer functions Γ_x(f), Γ_y(f) from the mesh-point
//! accelerations to the sound pressure at the casing microphone (docs/model.md §9).
//!
//! Γ is in Pa per g (g = 9.80665 m/s²). It is either a pair of constants
//! (`acoustics.gamma_x_pa_per_g`, `acoustics.gamma_y_pa_per_g`; defaults 0.4 and
//! 0.2 Pa/g, i.e. 86.02 and 80.00 dB re 20 µPa per g), or a measured table read
//! from the CSV file named by `acoustics.transfer_function_file` (a non-empty
//! path overrides the constants).
//!
//! # CSV format
//! A header row, then rows of numbers (blank lines and `#` comments skipped):
//! - `frequency_hz`: strictly increasing, ≥ 0;
//! - magnitude, for both directions: `magnitude_pa_per_g` (> 0) or `magnitude_db`
//!   (dB re 20 µPa per g); or per direction `magnitude_x_pa_per_g` /
//!   `magnitude_x_db` and `magnitude_y_pa_per_g` / `magnitude_y_db`
//!   (exactly one magnitude column must apply to each direction);
//! - optional phase in degrees: `phase_deg` (both directions) or
//!   `phase_x_deg` / `phase_y_deg` (a direction without one has phase 0).
//!
//! Between rows the magnitude is interpolated linearly in dB and the phase
//! linearly in degrees (give the phase unwrapped). At a row's frequency the
//! row's values are returned exactly. Evaluating outside
//! [first, last] frequency is an error naming the file, the requested
//! frequency and the covered range.

use std::path::Path;

use rustfft::num_complex::Complex;

use crate::config::typed::AcousticsParams;
use crate::error::{Error, Result};
use crate::excitation::csv::NumericCsv;

/// Reference sound pressure, Pa (20 µPa).
pub const P_REF_PA: f64 = 20.0e-6;

/// Parameter naming the transfer-function CSV file.
pub const FILE_PARAM: &str = "acoustics.transfer_function_file";

/// Parameter of the constant Γ_x, Pa/g.
pub const GAMMA_X_PARAM: &str = "acoustics.gamma_x_pa_per_g";

/// Parameter of the constant Γ_y, Pa/g.
pub const GAMMA_Y_PARAM: &str = "acoustics.gamma_y_pa_per_g";

/// Relative tolerance (of the covered span, or of the frequency for a one-row
/// table) within which a frequency just outside the table is taken as its edge.
const EDGE_TOLERANCE: f64 = 1.0e-9;

/// Convert a magnitude in Pa/g to dB re 20 µPa per g: 20 log10(Γ / 20 µPa).
/// Zero gives `f64::NEG_INFINITY`.
pub fn pa_per_g_to_db(gamma_pa_per_g: f64) -> f64 {
    20.0 * (gamma_pa_per_g / P_REF_PA).log10()
}

/// Convert a magnitude in dB re 20 µPa per g to Pa/g: 20 µPa · 10^(L/20).
pub fn db_to_pa_per_g(level_db: f64) -> f64 {
    P_REF_PA * 10f64.powf(level_db / 20.0)
}

/// A tabulated Γ(f) for one direction: magnitudes in dB re 20 µPa per g and
/// phases in degrees at the table's frequencies.
#[derive(Debug, Clone, PartialEq)]
struct Direction {
    magnitude_db: Vec<f64>,
    phase_deg: Vec<f64>,
}

/// A measured transfer-function table (docs/model.md §9).
#[derive(Debug, Clone, PartialEq)]
struct Table {
    /// Where the table came from (file path as given), for error messages.
    source: String,
    frequency_hz: Vec<f64>,
    x: Direction,
    y: Direction,
}

#[derive(Debug, Clone, PartialEq)]
enum Source {
    /// Frequency-independent Γ_x, Γ_y in Pa/g (real, phase 0).
    Constant {
        x_pa_per_g: f64,
        y_pa_per_g: f64,
    },
    Table(Table),
}

/// The transfer functions Γ_x(f) (line of action) and Γ_y(f) (off the line of
/// action), in Pa/g, complex (magnitude and phase). docs/model.md §9.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    source: Source,
}

/// Which direction of the mesh-point acceleration a value belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Along the line of action (a_px).
    X,
    /// Perpendicular to the line of action (a_py).
    Y,
}

impl TransferFunction {
    /// Constant, real transfer functions Γ_x, Γ_y in Pa/g (both ≥ 0, finite).
    pub fn constant(gamma_x_pa_per_g: f64, gamma_y_pa_per_g: f64) -> Result<Self> {
        for (name, v) in [
            (GAMMA_X_PARAM, gamma_x_pa_per_g),
            (GAMMA_Y_PARAM, gamma_y_pa_per_g),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(name, v, "a finite value >= 0 Pa/g"));
            }
        }
        Ok(TransferFunction {
            source: Source::Constant {
                x_pa_per_g: gamma_x_pa_per_g,
                y_pa_per_g: gamma_y_pa_per_g,
            },
        })
    }

    /// Build from the `acoustics.*` parameters: the CSV file when
    /// `acoustics.transfer_function_file` is non-empty, else the constants.
    pub fn from_params(a: &AcousticsParams) -> Result<Self> {
        match &a.transfer_function_file {
            None => Self::constant(a.gamma_x_pa_per_g, a.gamma_y_pa_per_g),
            Some(file) => Self::from_csv_file(file),
        }
    }

    /// Read a transfer-function CSV file (format in the module docs).
    pub fn from_csv_file(path: &Path) -> Result<Self> {
        let shown = path.display().to_string();
        let text = crate::files::read_text(path, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Error::file(FILE_PARAM, &shown, e))?;
        Self::from_csv_text(&text, &shown)
    }

    /// Parse transfer-function CSV text; `source` names it in errors.
    pub fn from_csv_text(text: &str, source: &str) -> Result<Self> {
        let csv = NumericCsv::parse(text, FILE_PARAM, source)?;
        let table = Table::from_csv(&csv, source)?;
        Ok(TransferFunction {
            source: Source::Table(table),
        })
    }

    /// The file the table was read from (`None` for constants).
    pub fn source_file(&self) -> Option<&str> {
        match &self.source {
            Source::Constant { .. } => None,
            Source::Table(t) => Some(&t.source),
        }
    }

    /// The covered frequency range [first, last] in Hz (`None` for constants,
    /// which cover every frequency).
    pub fn covered_range_hz(&self) -> Option<(f64, f64)> {
        match &self.source {
            Source::Constant { .. } => None,
            Source::Table(t) => Some((t.frequency_hz[0], t.frequency_hz[t.frequency_hz.len() - 1])),
        }
    }

    /// Γ for one direction at `frequency_hz`, complex, Pa/g.
    pub fn gamma(&self, axis: Axis, frequency_hz: f64) -> Result<Complex<f64>> {
        check_frequency(frequency_hz)?;
        match &self.source {
            // The constant itself, real (no dB round trip).
            Source::Constant {
                x_pa_per_g,
                y_pa_per_g,
            } => Ok(Complex::new(
                match axis {
                    Axis::X => *x_pa_per_g,
                    Axis::Y => *y_pa_per_g,
                },
                0.0,
            )),
            Source::Table(t) => {
                let (db, phase_deg) = t.eval(axis, frequency_hz)?;
                Ok(Complex::from_polar(
                    db_to_pa_per_g(db),
                    phase_deg.to_radians(),
                ))
            }
        }
    }

    /// Γ_x(f) and Γ_y(f), complex, Pa/g.
    pub fn gammas(&self, frequency_hz: f64) -> Result<(Complex<f64>, Complex<f64>)> {
        Ok((
            self.gamma(Axis::X, frequency_hz)?,
            self.gamma(Axis::Y, frequency_hz)?,
        ))
    }

    /// |Γ| in dB re 20 µPa per g and its phase in degrees, for one direction
    /// at `frequency_hz`. For a table these are the row values at a row's
    /// frequency and linear interpolations (dB, degrees) in between.
    pub fn magnitude_db_phase_deg(&self, axis: Axis, frequency_hz: f64) -> Result<(f64, f64)> {
        check_frequency(frequency_hz)?;
        match &self.source {
            Source::Constant {
                x_pa_per_g,
                y_pa_per_g,
            } => {
                let v = match axis {
                    Axis::X => *x_pa_per_g,
                    Axis::Y => *y_pa_per_g,
                };
                Ok((pa_per_g_to_db(v), 0.0))
            }
            Source::Table(t) => t.eval(axis, frequency_hz),
        }
    }

    /// |Γ_x(f)| and |Γ_y(f)| in dB re 20 µPa per g.
    pub fn magnitudes_db(&self, frequency_hz: f64) -> Result<(f64, f64)> {
        Ok((
            self.magnitude_db_phase_deg(Axis::X, frequency_hz)?.0,
            self.magnitude_db_phase_deg(Axis::Y, frequency_hz)?.0,
        ))
    }
}

fn check_frequency(frequency_hz: f64) -> Result<()> {
    if frequency_hz.is_finite() && frequency_hz >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "frequency_hz",
            crate::error::compact(frequency_hz),
            "a finite frequency >= 0 Hz",
        ))
    }
}

/// The magnitude column names for one direction, in Pa/g and in dB.
/// (name, is_db), direction-specific first, shared second.
fn magnitude_columns(axis: Axis) -> [(&'static str, bool); 4] {
    match axis {
        Axis::X => [
            ("magnitude_x_pa_per_g", false),
            ("magnitude_x_db", true),
            ("magnitude_pa_per_g", false),
            ("magnitude_db", true),
        ],
        Axis::Y => [
            ("magnitude_y_pa_per_g", false),
            ("magnitude_y_db", true),
            ("magnitude_pa_per_g", false),
            ("magnitude_db", true),
        ],
    }
}

fn phase_columns(axis: Axis) -> [&'static str; 2] {
    match axis {
        Axis::X => ["phase_x_deg", "phase_deg"],
        Axis::Y => ["phase_y_deg", "phase_deg"],
    }
}

const KNOWN_COLUMNS: &[&str] = &[
    "frequency_hz",
    "magnitude_pa_per_g",
    "magnitude_db",
    "magnitude_x_pa_per_g",
    "magnitude_y_pa_per_g",
    "magnitude_x_db",
    "magnitude_y_db",
    "phase_deg",
    "phase_x_deg",
    "phase_y_deg",
];

impl Table {
    fn from_csv(csv: &NumericCsv, source: &str) -> Result<Self> {
        let err = |reason: String| Error::file(FILE_PARAM, source, reason);
        for (i, c) in csv.columns.iter().enumerate() {
            if !KNOWN_COLUMNS.contains(&c.as_str()) {
                return Err(err(format!(
                    "unknown column `{}` (accepted: {})",
                    crate::files::snippet(c),
                    KNOWN_COLUMNS.join(", ")
                )));
            }
            if csv.columns[..i].contains(c) {
                return Err(err(format!(
                    "column `{}` appears twice",
                    crate::files::snippet(c)
                )));
            }
        }
        let f_col = csv.require("frequency_hz", FILE_PARAM, source)?;
        let frequency_hz: Vec<f64> = csv.rows.iter().map(|r| r[f_col]).collect();
        for (k, &f) in frequency_hz.iter().enumerate() {
            let line = csv.lines[k];
            if f < 0.0 {
                return Err(err(format!("line {line}: frequency_hz {f} is negative")));
            }
            if k > 0 && f <= frequency_hz[k - 1] {
                return Err(err(format!(
                    "line {line}: frequency_hz {f} does not increase strictly (previous {} on line {}); \
                     frequencies must increase strictly",
                    frequency_hz[k - 1],
                    csv.lines[k - 1]
                )));
            }
        }
        let x = Self::direction(csv, Axis::X, source)?;
        let y = Self::direction(csv, Axis::Y, source)?;
        Ok(Table {
            source: source.to_string(),
            frequency_hz,
            x,
            y,
        })
    }

    fn direction(csv: &NumericCsv, axis: Axis, source: &str) -> Result<Direction> {
        let err = |reason: String| Error::file(FILE_PARAM, source, reason);
        let name = match axis {
            Axis::X => "x",
            Axis::Y => "y",
        };
        let candidates = magnitude_columns(axis);
        let present: Vec<(usize, &str, bool)> = candidates
            .iter()
            .filter_map(|&(c, db)| csv.column(c).map(|i| (i, c, db)))
            .collect();
        let (col, col_name, is_db) = match present.as_slice() {
            [one] => *one,
            [] => {
                return Err(err(format!(
                    "no magnitude column for direction {name}: need one of {} (columns: {})",
                    candidates.map(|c| c.0).join(", "),
                    csv.columns.join(",")
                )))
            }
            many => {
                return Err(err(format!(
                    "ambiguous magnitude for direction {name}: columns {} all apply; keep one",
                    many.iter().map(|m| m.1).collect::<Vec<_>>().join(", ")
                )))
            }
        };
        let mut magnitude_db = Vec::with_capacity(csv.rows.len());
        for (row, &line) in csv.rows.iter().zip(&csv.lines) {
            let v = row[col];
            if is_db {
                magnitude_db.push(v);
            } else if v > 0.0 {
                magnitude_db.push(pa_per_g_to_db(v));
            } else {
                return Err(err(format!(
                    "line {line}: column `{col_name}`: {v} Pa/g must be > 0 (magnitudes are interpolated in dB)"
                )));
            }
        }
        let phases: Vec<usize> = phase_columns(axis)
            .iter()
            .filter_map(|c| csv.column(c))
            .collect();
        let phase_deg = match phases.as_slice() {
            [] => vec![0.0; csv.rows.len()],
            [p] => csv.rows.iter().map(|r| r[*p]).collect(),
            _ => {
                return Err(err(format!(
                    "ambiguous phase for direction {name}: both `phase_{name}_deg` and `phase_deg`; keep one"
                )))
            }
        };
        Ok(Direction {
            magnitude_db,
            phase_deg,
        })
    }

    fn eval(&self, axis: Axis, f: f64) -> Result<(f64, f64)> {
        let d = match axis {
            Axis::X => &self.x,
            Axis::Y => &self.y,
        };
        let fr = &self.frequency_hz;
        let (lo, hi) = (fr[0], fr[fr.len() - 1]);
        let tol = EDGE_TOLERANCE * if hi > lo { hi - lo } else { lo.max(1.0) };
        if f < lo - tol || f > hi + tol {
            return Err(Error::file(
                FILE_PARAM,
                &self.source,
                format!(
                    "Γ file not covering the needed frequencies: {f} Hz requested, \
                     the file covers {lo}–{hi} Hz"
                ),
            ));
        }
        let f = f.clamp(lo, hi);
        // First index with frequency >= f.
        let k = fr.partition_point(|&x| x < f);
        if fr[k] == f {
            return Ok((d.magnitude_db[k], d.phase_deg[k]));
        }
        let t = (f - fr[k - 1]) / (fr[k] - fr[k - 1]);
        let lerp = |v: &[f64]| v[k - 1] + t * (v[k] - v[k - 1]);
        Ok((lerp(&d.magnitude_db), lerp(&d.phase_deg)))
    }
}
