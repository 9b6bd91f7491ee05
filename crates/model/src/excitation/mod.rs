//! Mesh excitation sources (docs/model.md §3–§5): stiffness, friction, undulation,
//! tip relief, load sharing, and their evaluation per pair and instant.

pub mod csv;
pub mod friction;
pub mod load_sharing;
pub mod mesh;
pub mod stiffness;
pub mod tip_relief;
pub mod undulation;

pub use friction::FrictionModel;
pub use load_sharing::{solve_static_contact, static_contact_at, StaticContact};
pub use mesh::{mean_mesh_stiffness, MeshInstant, MeshModel, PairInstant};
pub use stiffness::StiffnessSource;
pub use tip_relief::TipRelief;
pub use undulation::{Coordinate, GearSide, ToothSurface};
