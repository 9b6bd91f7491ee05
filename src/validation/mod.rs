//! `gearnoise validate`: the model against the thesis's published numbers on
//! the NASA Glenn 28/28 pair (issue 19 item 3). Every check runs the model
//! with the defaults (simplified stiffness, physical damping) for its rows and
//! tolerances, and again with each stiffness × damping combination, to say
//! which one comes closest to each table.
//!
//! - [`thesis`]: the published numbers, with their sources.
//! - [`checks`]: what each check computes, its tolerance and why.
//! - [`speeds`]: the same for Tables A.9–A.11 (other speeds).
//! - [`render`]: the text table, Markdown (`docs/validation.md`) and JSON.
//! - [`plots`]: thesis against model per check, as charts beside the Markdown.

pub mod checks;
pub mod plots;
pub mod render;
pub mod speeds;
pub mod thesis;

use serde::Serialize;

use crate::config::ParamSet;
use crate::error::Result;

/// How a row's difference is measured, with its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measure {
    /// 100 (model/thesis − 1), %.
    Percent(f64),
    /// 20 log10(model/thesis) of an amplitude, dB.
    AmplitudeDb(f64),
    /// model − thesis of a level or level change, dB.
    LevelDb(f64),
    /// model − thesis, µm (for printed values near zero).
    Micrometre(f64),
    /// model − thesis of a mesh-harmonic index (tolerance 0: the same harmonic).
    Harmonic,
}

impl Measure {
    /// The difference of `model` from `thesis`.
    pub fn difference(self, thesis: f64, model: f64) -> f64 {
        match self {
            Measure::Percent(_) => 100.0 * (model / thesis - 1.0),
            Measure::AmplitudeDb(_) => 20.0 * (model / thesis).log10(),
            Measure::LevelDb(_) | Measure::Micrometre(_) | Measure::Harmonic => model - thesis,
        }
    }

    /// The model values this tolerance accepts around `thesis`, (low, high)
    /// in the quantity's own unit (what the plots draw as the tolerance band).
    pub fn accepted(self, thesis: f64) -> (f64, f64) {
        let t = self.tolerance();
        match self {
            Measure::Percent(_) => {
                let (a, b) = (thesis * (1.0 - t / 100.0), thesis * (1.0 + t / 100.0));
                (a.min(b), a.max(b))
            }
            Measure::AmplitudeDb(_) => {
                let f = 10f64.powf(t / 20.0);
                let (a, b) = (thesis / f, thesis * f);
                (a.min(b), a.max(b))
            }
            _ => (thesis - t, thesis + t),
        }
    }

    /// The largest accepted |difference|.
    pub fn tolerance(self) -> f64 {
        match self {
            Measure::Percent(t)
            | Measure::AmplitudeDb(t)
            | Measure::LevelDb(t)
            | Measure::Micrometre(t) => t,
            Measure::Harmonic => 0.0,
        }
    }

    /// The unit of the difference and the tolerance.
    pub fn unit(self) -> &'static str {
        match self {
            Measure::Percent(_) => "%",
            Measure::AmplitudeDb(_) | Measure::LevelDb(_) => "dB",
            Measure::Micrometre(_) => "µm",
            Measure::Harmonic => "harmonic",
        }
    }

    /// Whether the row's difference counts in the check's closeness score
    /// (the dB and % rows; not absolute µm near zero or harmonic indices).
    fn scored(self) -> bool {
        matches!(
            self,
            Measure::Percent(_) | Measure::AmplitudeDb(_) | Measure::LevelDb(_)
        )
    }
}

/// One computed quantity next to the thesis's value.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// What it is, with its unit, e.g. "ξ, ω̄ = 1 [µm]".
    pub quantity: String,
    pub thesis: f64,
    pub model: f64,
    pub measure: Measure,
}

/// One row of the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Row {
    pub quantity: String,
    pub thesis: f64,
    pub model: f64,
    pub difference: f64,
    pub tolerance: f64,
    /// Unit of `difference` and `tolerance`: "%", "dB", "µm" or "harmonic".
    pub difference_unit: &'static str,
    pub pass: bool,
    /// The model values the tolerance accepts, (low, high) in the quantity's
    /// unit ([`Measure::accepted`]; drawn by [`plots`], not in the JSON).
    #[serde(skip)]
    pub accepted: (f64, f64),
}

impl Row {
    fn of(s: &Sample) -> Self {
        let difference = s.measure.difference(s.thesis, s.model);
        let tolerance = s.measure.tolerance();
        Row {
            quantity: s.quantity.clone(),
            thesis: s.thesis,
            model: s.model,
            difference,
            tolerance,
            difference_unit: s.measure.unit(),
            accepted: s.measure.accepted(s.thesis),
            // A rounding margin below the printed resolution of the table.
            pass: difference.abs() <= tolerance + 1e-9,
        }
    }
}

/// A stiffness source × damping model of the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Combination {
    /// `mesh.stiffness.model`.
    pub stiffness: &'static str,
    /// `analysis.damping`.
    pub damping: &'static str,
}

/// The default first, then the alternatives `validate` measures.
pub const COMBINATIONS: [Combination; 4] = [
    Combination {
        stiffness: "simplified",
        damping: "physical",
    },
    Combination {
        stiffness: "simplified",
        damping: "modal",
    },
    Combination {
        stiffness: "analytical",
        damping: "physical",
    },
    Combination {
        stiffness: "analytical",
        damping: "modal",
    },
];

impl Combination {
    /// The preset with this combination applied.
    pub fn params(self) -> Result<ParamSet> {
        let mut p = ParamSet::nasa_glenn();
        p.apply_set(&format!("mesh.stiffness.model={}", self.stiffness))?;
        p.apply_set(&format!("analysis.damping={}", self.damping))?;
        Ok(p)
    }
}

/// How close one combination comes to a check's thesis values.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Score {
    #[serde(flatten)]
    pub combination: Combination,
    /// Root mean square of the scored differences (the check's unit).
    pub rms_difference: f64,
    /// Largest |difference| among them.
    pub max_difference: f64,
}

/// One check: a table, figure or trend of the thesis against the model.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Check {
    pub title: &'static str,
    /// Table, figure or section of the thesis.
    pub source: &'static str,
    /// Operating point and model settings.
    pub conditions: &'static str,
    /// Why model and thesis differ where they do, and what the tolerance rests on.
    pub why: &'static str,
    /// The defaults' rows.
    pub rows: Vec<Row>,
    /// Every combination's closeness, in [`COMBINATIONS`] order.
    pub scores: Vec<Score>,
    /// The combination with the smallest rms difference.
    pub closest: Combination,
}

/// The whole comparison.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Report {
    pub checks: Vec<Check>,
    /// Rows inside their tolerance, and all rows.
    pub passed_rows: usize,
    pub total_rows: usize,
    /// True when every row is inside its tolerance.
    pub pass: bool,
}

/// Run every check of [`checks::all`].
pub fn validate() -> Result<Report> {
    let mut out = Vec::new();
    for spec in checks::all() {
        let mut scores = Vec::with_capacity(COMBINATIONS.len());
        let mut rows = Vec::new();
        for (i, combination) in COMBINATIONS.iter().enumerate() {
            let samples = (spec.compute)(&combination.params()?)?;
            let diffs: Vec<f64> = samples
                .iter()
                .filter(|s| s.measure.scored())
                .map(|s| s.measure.difference(s.thesis, s.model))
                .collect();
            let n = diffs.len().max(1) as f64;
            scores.push(Score {
                combination: *combination,
                rms_difference: (diffs.iter().map(|d| d * d).sum::<f64>() / n).sqrt(),
                max_difference: diffs.iter().fold(0.0, |m: f64, d| m.max(d.abs())),
            });
            if i == 0 {
                rows = samples.iter().map(Row::of).collect();
            }
        }
        let closest = scores
            .iter()
            .min_by(|a, b| a.rms_difference.total_cmp(&b.rms_difference))
            .map_or(COMBINATIONS[0], |s| s.combination);
        out.push(Check {
            title: spec.title,
            source: spec.source,
            conditions: spec.conditions,
            why: spec.why,
            rows,
            scores,
            closest,
        });
    }
    let total_rows = out.iter().map(|c| c.rows.len()).sum();
    let passed_rows = out.iter().flat_map(|c| &c.rows).filter(|r| r.pass).count();
    Ok(Report {
        checks: out,
        passed_rows,
        total_rows,
        pass: passed_rows == total_rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(thesis: f64, model: f64, measure: Measure) -> Row {
        Row::of(&Sample {
            quantity: "q".into(),
            thesis,
            model,
            measure,
        })
    }

    #[test]
    fn a_row_outside_its_tolerance_fails() {
        assert!(row(100.0, 100.4, Measure::Percent(0.5)).pass);
        assert!(!row(100.0, 100.6, Measure::Percent(0.5)).pass);
        let r = row(1.0, 2.0, Measure::AmplitudeDb(6.0));
        assert!((r.difference - 6.0206).abs() < 1e-4 && !r.pass);
        assert!(row(85.0, 95.0, Measure::LevelDb(10.0)).pass);
        assert!(!row(85.0, 95.1, Measure::LevelDb(10.0)).pass);
        assert!(!row(2.0, 3.0, Measure::Harmonic).pass);
        assert!(row(0.0, 0.05, Measure::Micrometre(0.1)).pass);
    }

    #[test]
    fn the_accepted_band_ends_exactly_at_the_tolerance() {
        for m in [
            Measure::Percent(0.5),
            Measure::AmplitudeDb(6.0),
            Measure::LevelDb(2.0),
            Measure::Micrometre(0.1),
        ] {
            let (lo, hi) = m.accepted(1.8);
            assert!(lo < 1.8 && 1.8 < hi, "{m:?}");
            for edge in [lo, hi] {
                let d = m.difference(1.8, edge).abs();
                assert!((d - m.tolerance()).abs() < 1e-9, "{m:?}: {d}");
            }
        }
        assert_eq!(Measure::Harmonic.accepted(3.0), (3.0, 3.0));
    }
}
