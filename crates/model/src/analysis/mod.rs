//! Offline analysis of operating points: steady-state harmonic tables
//! (docs/model.md §8–§9), built on the dynamics and acoustics modules, and
//! sweeps of them over parameter grids.

pub mod applicability;
pub mod harmonics;
pub mod relative;
pub mod sweep;

pub use applicability::inapplicable_parameters;
pub use harmonics::{analyze, analyze_system, AnalysisReport, HarmonicRow};
pub use relative::{
    level_differences, LevelDifference, NO_EXCITATION_FLOOR_MPS2, NO_EXCITATION_RELATIVE_FLOOR_DB,
};
pub use sweep::{run_sweep, sweep_csv, sweep_json, Axis, Grid, SweepPoint};
