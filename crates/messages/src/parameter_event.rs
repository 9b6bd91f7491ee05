//! Serde mirrors of `rcl_interfaces/ParameterEvent` and its parts
//! (`msgs/standard/rcl_interfaces/`): how a node announces parameter changes
//! on `/parameter_events`, and how a bag keeps them, so that a replay applies
//! them when the live run did.

use serde::{Deserialize, Serialize};

use super::types::{RosMessage, RosTypeName, Time};
use crate::config::Value;

/// `rcl_interfaces/msg/ParameterEvent`.
pub const PARAMETER_EVENT: RosTypeName = RosTypeName::new("rcl_interfaces", "ParameterEvent");
/// `rcl_interfaces/msg/Parameter`.
pub const PARAMETER: RosTypeName = RosTypeName::new("rcl_interfaces", "Parameter");
/// `rcl_interfaces/msg/ParameterValue`.
pub const PARAMETER_VALUE: RosTypeName = RosTypeName::new("rcl_interfaces", "ParameterValue");

/// `rcl_interfaces/ParameterEvent`: parameters of one node added, changed or
/// removed at one instant.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterEvent {
    /// When the change took effect (node clock).
    pub stamp: Time,
    /// Fully qualified name of the node, e.g. `/gearnoise`.
    pub node: String,
    pub new_parameters: Vec<Parameter>,
    pub changed_parameters: Vec<Parameter>,
    pub deleted_parameters: Vec<Parameter>,
}

/// `rcl_interfaces/Parameter`: a name and a value.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Parameter {
    pub name: String,
    pub value: ParameterValue,
}

/// `rcl_interfaces/ParameterValue`: `kind` (the `.msg`'s `type`) says which
/// field holds the value.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ParameterValue {
    #[serde(rename = "type")]
    pub kind: u8,
    pub bool_value: bool,
    pub integer_value: i64,
    pub double_value: f64,
    pub string_value: String,
    pub byte_array_value: Vec<u8>,
    pub bool_array_value: Vec<bool>,
    pub integer_array_value: Vec<i64>,
    pub double_array_value: Vec<f64>,
    pub string_array_value: Vec<String>,
}

impl ParameterValue {
    /// `rcl_interfaces/ParameterType` values.
    pub const NOT_SET: u8 = 0;
    pub const BOOL: u8 = 1;
    pub const INTEGER: u8 = 2;
    pub const DOUBLE: u8 = 3;
    pub const STRING: u8 = 4;
    pub const BYTE_ARRAY: u8 = 5;
    pub const BOOL_ARRAY: u8 = 6;
    pub const INTEGER_ARRAY: u8 = 7;
    pub const DOUBLE_ARRAY: u8 = 8;
    pub const STRING_ARRAY: u8 = 9;

    /// A gearnoise parameter value as a ROS parameter value.
    pub fn of(v: &Value) -> Self {
        let mut p = ParameterValue::default();
        match v {
            Value::Bool(b) => (p.kind, p.bool_value) = (Self::BOOL, *b),
            Value::Int(i) => (p.kind, p.integer_value) = (Self::INTEGER, *i),
            Value::Float(f) => (p.kind, p.double_value) = (Self::DOUBLE, *f),
            Value::Word(w) => (p.kind, p.string_value) = (Self::STRING, w.clone()),
            Value::FloatList(l) => (p.kind, p.double_array_value) = (Self::DOUBLE_ARRAY, l.clone()),
            Value::WordList(l) => (p.kind, p.string_array_value) = (Self::STRING_ARRAY, l.clone()),
        }
        p
    }

    /// The value in the YAML flow syntax `--set` takes, or why it has none.
    pub fn to_flow(&self) -> Result<String, String> {
        let list = |items: Vec<String>| format!("[{}]", items.join(", "));
        Ok(match self.kind {
            Self::BOOL => self.bool_value.to_string(),
            Self::INTEGER => self.integer_value.to_string(),
            Self::DOUBLE => Value::Float(self.double_value).to_yaml_flow(),
            Self::STRING => Value::Word(self.string_value.clone()).to_yaml_flow(),
            Self::INTEGER_ARRAY => list(
                self.integer_array_value
                    .iter()
                    .map(i64::to_string)
                    .collect(),
            ),
            Self::DOUBLE_ARRAY => Value::FloatList(self.double_array_value.clone()).to_yaml_flow(),
            Self::STRING_ARRAY => list(
                self.string_array_value
                    .iter()
                    .map(|s| Value::Word(s.clone()).to_yaml_flow())
                    .collect(),
            ),
            other => {
                return Err(format!(
                    "parameter type {other}: accepted 1–4 (bool, integer, double, string) \
                     and 7–9 (integer, double and string arrays)"
                ))
            }
        })
    }
}

/// The ros2-client form (what the node's parameter services receive).
#[cfg(feature = "dds")]
impl From<&ros2_client::ParameterValue> for ParameterValue {
    fn from(v: &ros2_client::ParameterValue) -> Self {
        use ros2_client::ParameterValue as R;
        let mut p = ParameterValue::default();
        match v {
            R::NotSet => {}
            R::Boolean(b) => (p.kind, p.bool_value) = (Self::BOOL, *b),
            R::Integer(i) => (p.kind, p.integer_value) = (Self::INTEGER, *i),
            R::Double(f) => (p.kind, p.double_value) = (Self::DOUBLE, *f),
            R::String(s) => (p.kind, p.string_value) = (Self::STRING, s.clone()),
            R::ByteArray(l) => (p.kind, p.byte_array_value) = (Self::BYTE_ARRAY, l.clone()),
            R::BooleanArray(l) => (p.kind, p.bool_array_value) = (Self::BOOL_ARRAY, l.clone()),
            R::IntegerArray(l) => {
                (p.kind, p.integer_array_value) = (Self::INTEGER_ARRAY, l.clone())
            }
            R::DoubleArray(l) => (p.kind, p.double_array_value) = (Self::DOUBLE_ARRAY, l.clone()),
            R::StringArray(l) => (p.kind, p.string_array_value) = (Self::STRING_ARRAY, l.clone()),
        }
        p
    }
}

#[cfg(feature = "dds")]
impl ros2_client::Message for ParameterEvent {}
#[cfg(feature = "dds")]
impl ros2_client::Message for Parameter {}
#[cfg(feature = "dds")]
impl ros2_client::Message for ParameterValue {}
impl RosMessage for ParameterEvent {
    const TYPE: RosTypeName = PARAMETER_EVENT;
}
impl RosMessage for Parameter {
    const TYPE: RosTypeName = PARAMETER;
}
impl RosMessage for ParameterValue {
    const TYPE: RosTypeName = PARAMETER_VALUE;
}
