//! Tooth-pair mesh stiffness k_pair(ū) (docs/model.md §3).

mod analytical;
mod simplified;
mod table;

pub use analytical::{analytical_table, AnalyticalOptions};
pub use simplified::SimplifiedStiffness;
pub use table::StiffnessTable;

use crate::config::choice::StiffnessModel;
use crate::config::typed::StiffnessParams;
use crate::error::{Error, Result};
use crate::gear::GearPair;

/// A source of the stiffness of one tooth pair along the path of contact.
#[derive(Debug, Clone, PartialEq)]
pub enum StiffnessSource {
    /// The thesis's simplified trapezoidal variation.
    Simplified(SimplifiedStiffness),
    /// A per-pair table (from CSV, or built by the analytical method).
    Table(StiffnessTable),
}

impl StiffnessSource {
    /// Build the source chosen by `mesh.stiffness.model`.
    pub fn from_params(s: &StiffnessParams, pair: &GearPair) -> Result<Self> {
        match s.model {
            StiffnessModel::Simplified => Ok(StiffnessSource::Simplified(
                SimplifiedStiffness::from_params(s, pair)?,
            )),
            StiffnessModel::Table => {
                let Some(path) = &s.table_file else {
                    return Err(Error::invalid(
                        "mesh.stiffness.table_file",
                        "\"\"",
                        "a CSV file when mesh.stiffness.model = table",
                    ));
                };
                Ok(StiffnessSource::Table(StiffnessTable::from_csv_file(
                    path, pair,
                )?))
            }
            StiffnessModel::Analytical => Ok(StiffnessSource::Table(analytical_table(
                pair,
                &AnalyticalOptions::default(),
            )?)),
        }
    }

    /// Stiffness of one tooth pair at ū ∈ [0, σ] under pinion torque T (N·m), N/m.
    /// Zero outside the path of contact.
    #[inline]
    pub fn pair_stiffness(&self, ubar: f64, torque_nm: f64) -> f64 {
        match self {
            StiffnessSource::Simplified(s) => s.pair_stiffness(ubar),
            StiffnessSource::Table(t) => t.pair_stiffness(ubar, torque_nm),
        }
    }

    /// dk_pair/dū at (ū, T), N/m per mesh cycle (k_pair is piecewise linear in ū).
    #[inline]
    pub fn pair_stiffness_slope(&self, ubar: f64, torque_nm: f64) -> f64 {
        match self {
            StiffnessSource::Simplified(s) => s.pair_stiffness_slope(ubar),
            StiffnessSource::Table(t) => t.pair_stiffness_slope(ubar, torque_nm),
        }
    }

    /// The ū values in [0, σ] where k_pair has kinks (for event-aligned integration).
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            StiffnessSource::Simplified(s) => s.breakpoints().to_vec(),
            StiffnessSource::Table(t) => t.breakpoints(),
        }
    }
}
