//! Measured per-tooth profile traces of kind `measured` (docs/model.md §4): a
//! deviation h (m) at increasing profile coordinate ζ (m) for every tooth,
//! linearly interpolated, end values held outside the trace.

use std::path::Path;

use crate::error::{Error, Result};
use crate::excitation::csv::NumericCsv;

/// Column names of a trace file.
pub const TOOTH_COLUMN: &str = "tooth";
/// Profile coordinate ζ in mm (the one chosen by `undulation.<side>.coordinate`).
pub const COORDINATE_COLUMN: &str = "coordinate_mm";
/// Deviation h in µm, positive = material added.
pub const DEVIATION_COLUMN: &str = "deviation_um";

/// The traces of all teeth of one gear, stored flat (no allocation on lookup).
#[derive(Debug, Clone, PartialEq)]
pub struct ToothTraces {
    /// Tooth j's points are `offsets[j]..offsets[j + 1]`; length z + 1.
    offsets: Vec<usize>,
    /// Profile coordinates ζ, m, strictly increasing within each tooth.
    coordinate: Vec<f64>,
    /// Deviations h, m.
    deviation: Vec<f64>,
}

impl ToothTraces {
    /// Traces from per-tooth lists of (ζ in m, h in m), tooth 0 first. Each
    /// tooth needs at least 2 points with strictly increasing ζ, all finite.
    /// `param` and `source` only name things in errors.
    pub fn new(per_tooth: &[Vec<(f64, f64)>], param: &str, source: &str) -> Result<Self> {
        let bad = |why: String| Error::file(param, source, why);
        if per_tooth.is_empty() {
            return Err(bad("no teeth".into()));
        }
        let total = per_tooth.iter().map(Vec::len).sum();
        let mut offsets = Vec::with_capacity(per_tooth.len() + 1);
        let mut coordinate = Vec::with_capacity(total);
        let mut deviation = Vec::with_capacity(total);
        offsets.push(0);
        for (tooth, points) in per_tooth.iter().enumerate() {
            if points.len() < 2 {
                return Err(bad(format!(
                    "tooth {tooth} has {} point(s); every tooth 0..={} needs at least 2",
                    points.len(),
                    per_tooth.len() - 1
                )));
            }
            if points
                .iter()
                .any(|(z, h)| !(z.is_finite() && h.is_finite()))
            {
                return Err(bad(format!("tooth {tooth}: non-finite values")));
            }
            if points.windows(2).any(|w| w[1].0 <= w[0].0) {
                return Err(bad(format!(
                    "tooth {tooth}: coordinates must increase strictly"
                )));
            }
            coordinate.extend(points.iter().map(|p| p.0));
            deviation.extend(points.iter().map(|p| p.1));
            offsets.push(coordinate.len());
        }
        Ok(ToothTraces {
            offsets,
            coordinate,
            deviation,
        })
    }

    /// Parse a trace CSV (columns `tooth`, `coordinate_mm`, `deviation_um`, in
    /// any order; rows of different teeth may interleave, but each tooth's rows
    /// must come in strictly increasing coordinate) for a gear of `teeth` teeth.
    pub fn from_csv_text(text: &str, teeth: u32, param: &str, source: &str) -> Result<Self> {
        let csv = NumericCsv::parse(text, param, source)?;
        let t_col = csv.require(TOOTH_COLUMN, param, source)?;
        let c_col = csv.require(COORDINATE_COLUMN, param, source)?;
        let d_col = csv.require(DEVIATION_COLUMN, param, source)?;
        let bad = |why: String| Error::file(param, source, why);
        let mut per_tooth: Vec<Vec<(f64, f64)>> = vec![Vec::new(); teeth as usize];
        for (row, &line) in csv.rows.iter().zip(&csv.lines) {
            let t = row[t_col];
            if !(t >= 0.0 && t < f64::from(teeth) && t.fract() == 0.0) {
                return Err(bad(format!(
                    "line {line}: column `{TOOTH_COLUMN}`: {t} is not a tooth of this gear; \
                     accepted integers 0..={} (z = {teeth})",
                    teeth - 1
                )));
            }
            let points = &mut per_tooth[t as usize];
            let zeta = row[c_col] * 1e-3;
            if let Some(&(previous, _)) = points.last() {
                if zeta <= previous {
                    return Err(bad(format!(
                        "line {line}: tooth {t}: `{COORDINATE_COLUMN}` {} does not exceed the \
                         previous {} of that tooth; accepted strictly increasing coordinates",
                        row[c_col],
                        previous * 1e3
                    )));
                }
            }
            points.push((zeta, row[d_col] * 1e-6));
        }
        if let Some(missing) = per_tooth.iter().position(Vec::is_empty) {
            return Err(bad(format!(
                "tooth {missing} is missing; every tooth 0..={} needs at least 2 rows",
                teeth - 1
            )));
        }
        Self::new(&per_tooth, param, source)
    }

    /// Read and parse a trace file (see [`ToothTraces::from_csv_text`]).
    pub fn from_csv_file(path: &Path, teeth: u32, param: &str) -> Result<Self> {
        let shown = path.display().to_string();
        let text = crate::files::read_text(path, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Error::file(param, &shown, e))?;
        Self::from_csv_text(&text, teeth, param, &shown)
    }

    /// Number of teeth.
    pub fn teeth(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Tooth j's trace: (ζ in m, h in m).
    ///
    /// # Panics
    /// If `tooth` ≥ [`Self::teeth`].
    pub fn trace(&self, tooth: usize) -> (&[f64], &[f64]) {
        let range = self.offsets[tooth]..self.offsets[tooth + 1];
        (&self.coordinate[range.clone()], &self.deviation[range])
    }

    /// True when every tooth has the same trace.
    pub fn is_uniform(&self) -> bool {
        let first = self.trace(0);
        (1..self.teeth()).all(|j| self.trace(j) == first)
    }

    /// h (m) and dh/dζ (m/m) of `tooth` at ζ (m): linear interpolation by binary
    /// search; outside the trace the end value is held (slope 0). At a knot the
    /// slope of the segment that starts there is returned.
    #[inline]
    pub fn eval(&self, tooth: usize, zeta: f64) -> (f64, f64) {
        let (x, y) = self.trace(tooth);
        let j = x.partition_point(|&v| v <= zeta);
        if j == 0 {
            return (y[0], 0.0);
        }
        if j == x.len() {
            return (y[j - 1], 0.0);
        }
        let slope = (y[j] - y[j - 1]) / (x[j] - x[j - 1]);
        (y[j - 1] + slope * (zeta - x[j - 1]), slope)
    }
}
