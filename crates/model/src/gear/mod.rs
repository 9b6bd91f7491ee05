//! Gear pair geometry and mesh kinematics (docs/model.md §1–§2). Pure, no state.

mod geometry;
mod kinematics;

pub use geometry::{ContactVelocities, GearBlank, GearPair, PairSpec};
pub use kinematics::{pair_slots, rpm_to_rad_per_s, MeshPhase, MeshPosition, PairSlot, MAX_PAIRS};
