//! The dynamic models (docs/model.md §6–§8): the gear system, LTV and LTI models,
//! time integration and periodic steady state. No I/O, no clocks.

pub mod coefficients;
pub mod equations;
pub mod grid;
pub mod lti;
pub mod peer;
pub mod periodic;
pub mod periodic_table;
pub mod propagator;
pub mod rk4;
mod series;
pub mod simulator;
mod simulator_ramp;
mod simulator_table;
mod simulator_taylor;
pub mod stability;
pub mod stage_grid;
mod stage_outputs;
pub mod system;
pub mod tooth_basis;

pub use equations::{Channel, State, ALL_CHANNELS, CHANNELS};
pub use periodic::{
    periodic_steady_state, Method, OperatingPoint, PeriodicSolution, SolverSettings,
};
pub use system::{Bearings, Excitation, Freeze, GearSystem, LtiDamping, ModelKind};
