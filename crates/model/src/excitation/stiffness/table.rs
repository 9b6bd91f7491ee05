//! Tabulated pair stiffness vs ū, optionally at several torques (docs/model.md §3, source 2).

use std::path::Path;

use crate::error::{Error, Result};
use crate::excitation::csv::NumericCsv;
use crate::gear::GearPair;

const PARAM: &str = "mesh.stiffness.table_file";

/// Pair stiffness at one torque level: k_pair at increasing ū.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessCurve {
    /// Pinion torque of this curve, N·m (0 for a load-independent table).
    pub torque_nm: f64,
    /// Increasing positions ū, mesh cycles.
    pub ubar: Vec<f64>,
    /// Pair stiffness at `ubar`, N/m.
    pub stiffness: Vec<f64>,
}

impl StiffnessCurve {
    /// Linear interpolation; zero outside [0, σ], end values held between the
    /// table's ends and the ends of the path.
    #[inline]
    fn eval(&self, ubar: f64) -> f64 {
        let x = &self.ubar;
        let j = x.partition_point(|&v| v <= ubar);
        if j == 0 {
            return self.stiffness[0];
        }
        if j == x.len() {
            return self.stiffness[x.len() - 1];
        }
        let t = (ubar - x[j - 1]) / (x[j] - x[j - 1]);
        self.stiffness[j - 1] + t * (self.stiffness[j] - self.stiffness[j - 1])
    }

    /// Slope of [`Self::eval`] in ū, N/m per mesh cycle (0 where values are held).
    #[inline]
    fn slope(&self, ubar: f64) -> f64 {
        let x = &self.ubar;
        let j = x.partition_point(|&v| v <= ubar);
        if j == 0 || j == x.len() {
            return 0.0;
        }
        (self.stiffness[j] - self.stiffness[j - 1]) / (x[j] - x[j - 1])
    }
}

/// A per-pair stiffness table, linear in ū and in torque (clamped at the end levels).
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessTable {
    /// Curves at increasing torque.
    pub curves: Vec<StiffnessCurve>,
    /// Contact ratio σ of the pair the table is for.
    pub contact_ratio: f64,
}

impl StiffnessTable {
    /// A table from curves; checks ordering, coverage of [0, σ] and signs.
    pub fn new(mut curves: Vec<StiffnessCurve>, contact_ratio: f64, source: &str) -> Result<Self> {
        let bad = |why: String| Error::file(PARAM, source, why);
        if curves.is_empty() {
            return Err(bad("no stiffness rows".into()));
        }
        curves.sort_by(|a, b| a.torque_nm.total_cmp(&b.torque_nm));
        for c in &curves {
            if c.ubar.len() < 2 {
                return Err(bad(format!(
                    "torque {} N·m: fewer than 2 rows",
                    c.torque_nm
                )));
            }
            if c.ubar.windows(2).any(|w| w[1] <= w[0]) {
                return Err(bad(format!(
                    "torque {} N·m: positions must increase strictly",
                    c.torque_nm
                )));
            }
            if let Some(k) = c.stiffness.iter().find(|k| **k < 0.0) {
                return Err(bad(format!("negative stiffness {k} N/m; accepted ≥ 0")));
            }
            if c.stiffness.iter().all(|k| *k == 0.0) {
                return Err(bad(format!(
                    "torque {} N·m: stiffness is zero everywhere; accepted > 0 somewhere",
                    c.torque_nm
                )));
            }
            let tol = 0.02;
            let (lo, hi) = (c.ubar[0], c.ubar[c.ubar.len() - 1]);
            if lo > tol || hi < contact_ratio - tol || lo < -tol || hi > contact_ratio + tol {
                return Err(bad(format!(
                    "torque {} N·m: positions span [{lo:.4}, {hi:.4}] mesh cycles; they must \
                     cover the path of contact [0, σ = {contact_ratio:.4}] (±{tol})",
                    c.torque_nm
                )));
            }
        }
        if curves.windows(2).any(|w| w[0].torque_nm == w[1].torque_nm) {
            return Err(bad("two curves at the same torque".into()));
        }
        Ok(StiffnessTable {
            curves,
            contact_ratio,
        })
    }

    /// Parse CSV text: `roll_position` (mesh cycles, 0..σ) or `roll_angle_deg`
    /// (pinion roll angle), `stiffness_n_per_m`, optional `torque_nm`.
    pub fn from_csv_text(text: &str, pair: &GearPair, source: &str) -> Result<Self> {
        let csv = NumericCsv::parse(text, PARAM, source)?;
        let k_col = csv.require("stiffness_n_per_m", PARAM, source)?;
        let (pos_col, is_angle) = match (csv.column("roll_position"), csv.column("roll_angle_deg"))
        {
            (Some(c), None) => (c, false),
            (None, Some(c)) => (c, true),
            _ => {
                return Err(Error::file(
                    PARAM,
                    source,
                    format!(
                        "line {}: exactly one of the columns `roll_position` or \
                         `roll_angle_deg` is needed",
                        csv.header_line
                    ),
                ))
            }
        };
        let t_col = csv.column("torque_nm");
        let mut curves: Vec<StiffnessCurve> = Vec::new();
        for (row, &line) in csv.rows.iter().zip(&csv.lines) {
            let torque = t_col.map_or(0.0, |c| row[c]);
            let ubar = if is_angle {
                pair.ubar(row[pos_col].to_radians() * pair.base_radius_p)
            } else {
                row[pos_col]
            };
            if row[k_col] < 0.0 {
                return Err(Error::file(
                    PARAM,
                    source,
                    format!(
                        "line {line}: column `stiffness_n_per_m`: {} is negative; accepted ≥ 0",
                        row[k_col]
                    ),
                ));
            }
            let curve = match curves.iter_mut().find(|c| c.torque_nm == torque) {
                Some(c) => c,
                None => {
                    curves.push(StiffnessCurve {
                        torque_nm: torque,
                        ubar: Vec::new(),
                        stiffness: Vec::new(),
                    });
                    curves.last_mut().expect("just pushed")
                }
            };
            if curve.ubar.last().is_some_and(|&prev| ubar <= prev) {
                return Err(Error::file(
                    PARAM,
                    source,
                    format!(
                        "line {line}: column `{}`: {} is not above the previous position \
                         at torque {torque} N·m; accepted strictly increasing positions",
                        csv.columns[pos_col], row[pos_col]
                    ),
                ));
            }
            curve.ubar.push(ubar);
            curve.stiffness.push(row[k_col]);
        }
        Self::new(curves, pair.contact_ratio, source)
    }

    /// Read a CSV file (see [`StiffnessTable::from_csv_text`]).
    pub fn from_csv_file(path: &Path, pair: &GearPair) -> Result<Self> {
        let shown = path.display().to_string();
        let text = crate::files::read_text(path, crate::files::MAX_TEXT_BYTES)
            .map_err(|e| Error::file(PARAM, &shown, e))?;
        Self::from_csv_text(&text, pair, &shown)
    }

    /// The table as CSV text (`roll_position`, `stiffness_n_per_m`, `torque_nm`).
    pub fn to_csv(&self) -> String {
        let mut out = String::from("roll_position,stiffness_n_per_m,torque_nm\n");
        for c in &self.curves {
            for (u, k) in c.ubar.iter().zip(&c.stiffness) {
                out.push_str(&format!("{u:?},{k:?},{:?}\n", c.torque_nm));
            }
        }
        out
    }

    /// k_pair(ū, T), N/m; zero outside [0, σ].
    #[inline]
    pub fn pair_stiffness(&self, ubar: f64, torque_nm: f64) -> f64 {
        if !(ubar >= 0.0 && ubar <= self.contact_ratio) {
            return 0.0;
        }
        let c = &self.curves;
        let j = c.partition_point(|l| l.torque_nm <= torque_nm);
        if j == 0 {
            return c[0].eval(ubar);
        }
        if j == c.len() {
            return c[c.len() - 1].eval(ubar);
        }
        let (a, b) = (&c[j - 1], &c[j]);
        let t = (torque_nm - a.torque_nm) / (b.torque_nm - a.torque_nm);
        a.eval(ubar) + t * (b.eval(ubar) - a.eval(ubar))
    }

    /// dk_pair/dū at (ū, T), N/m per mesh cycle; zero outside [0, σ].
    #[inline]
    pub fn pair_stiffness_slope(&self, ubar: f64, torque_nm: f64) -> f64 {
        if !(0.0..=self.contact_ratio).contains(&ubar) {
            return 0.0;
        }
        let c = &self.curves;
        let j = c.partition_point(|l| l.torque_nm <= torque_nm);
        if j == 0 {
            return c[0].slope(ubar);
        }
        if j == c.len() {
            return c[c.len() - 1].slope(ubar);
        }
        let (a, b) = (&c[j - 1], &c[j]);
        let t = (torque_nm - a.torque_nm) / (b.torque_nm - a.torque_nm);
        a.slope(ubar) + t * (b.slope(ubar) - a.slope(ubar))
    }

    /// Every tabulated position (kinks of the linear interpolation) within [0, σ].
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut all: Vec<f64> = self
            .curves
            .iter()
            .flat_map(|c| c.ubar.iter().copied())
            .chain([0.0, self.contact_ratio])
            .filter(|u| (0.0..=self.contact_ratio).contains(u))
            .collect();
        all.sort_by(f64::total_cmp);
        all.dedup();
        all
    }
}
