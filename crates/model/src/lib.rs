//! gearnoise-model: the spur-gear physics of `docs/model.md` (section numbers
//! are cited in the docs of each item): gear geometry and kinematics, the
//! excitations (mesh stiffness, undulation, friction), the 6DOF/1DOF LTV
//! dynamics and its solvers, the acoustics (SPL) and the steady-state
//! analyses. Pure: explicit state and parameters in, results out; no DDS, no
//! recording, no plotting, no clock.
#![forbid(unsafe_code)]

pub mod acoustics;
pub mod analysis;
pub mod dynamics;
pub mod excitation;
pub mod gear;

// The layer below, under the names the modules here use (`crate::config`, …).
use gearnoise_core::{config, error, files};
