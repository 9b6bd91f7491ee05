//! Harmonic extraction, transfer functions and sound pressure levels (docs/model.md §8–§9).

pub mod spectrum;
pub mod spl;
pub mod transfer;

pub use spl::{harmonic_spl, spl_at, SplLevels, STANDARD_GRAVITY};
pub use transfer::{Axis, TransferFunction, P_REF_PA};
