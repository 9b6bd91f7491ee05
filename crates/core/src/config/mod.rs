//! The one configuration format: ROS 2 parameter YAML with dotted names,
//! the `nasa-glenn` preset, `--set` overrides and validation.

pub mod registry;
pub mod typed;
mod values;
mod yaml;

pub use registry::{Kind, ParamSpec};
pub use typed::{choice, Params};
pub use values::{ParamSet, Value};
