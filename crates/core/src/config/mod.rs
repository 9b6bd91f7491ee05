//! The one configuration format: ROS 2 parameter YAML with dotted names,
//! the `nasa-glenn` preset, `--set` overrides and validation.

pub mod registry;
mod values;
mod yaml;

pub use registry::{Kind, ParamSpec};
pub use values::{ParamSet, Value};
