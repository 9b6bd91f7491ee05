//! `.msg` definitions: the set of definitions the crate embeds
//! (`msgs/msg/` and `msgs/standard/`, via `include_str!`, so nothing is read
//! at run time), and the `ros2msg` schema text of MCAP: the main definition,
//! then for each transitive dependency a line of 80 `=`, a line
//! `MSG: pkg/Type` and its definition. The parser is in
//! [`super::msg_parse`], re-exported here.

use std::collections::BTreeMap;
use std::sync::OnceLock;

pub use super::msg_parse::{
    parse_msg, parse_type, ArrayKind, BaseType, Constant, Field, FieldType, MsgSpec, Primitive,
    TypeName,
};
use super::{RosError, RosResult};

/// The line separating definitions in a `ros2msg` schema text.
pub const SCHEMA_SEPARATOR: &str =
    "================================================================================";

/// A set of parsed definitions with their texts, keyed by `pkg/Type`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MsgSet {
    defs: BTreeMap<TypeName, (MsgSpec, String)>,
}

fn known(type_name: &str) -> RosResult<TypeName> {
    TypeName::parse(type_name).ok_or_else(|| RosError::UnknownType(type_name.to_owned()))
}

macro_rules! embed {
    ($package:literal, $name:literal, $path:literal) => {
        (
            $package,
            $name,
            include_str!(concat!("../../../msgs/", $path)),
        )
    };
}

/// The definitions embedded in the crate: (package, type, `.msg` text).
pub const EMBEDDED: [(&str, &str, &str); 25] = [
    embed!("gearnoise_msgs", "ShaftState", "msg/ShaftState.msg"),
    embed!("gearnoise_msgs", "SurfaceProfile", "msg/SurfaceProfile.msg"),
    embed!("gearnoise_msgs", "VibrationBlock", "msg/VibrationBlock.msg"),
    embed!("gearnoise_msgs", "HarmonicLevel", "msg/HarmonicLevel.msg"),
    embed!("gearnoise_msgs", "HarmonicSpl", "msg/HarmonicSpl.msg"),
    embed!(
        "gearnoise_msgs",
        "HarmonicComparison",
        "msg/HarmonicComparison.msg"
    ),
    embed!(
        "builtin_interfaces",
        "Time",
        "standard/builtin_interfaces/Time.msg"
    ),
    embed!("std_msgs", "Header", "standard/std_msgs/Header.msg"),
    embed!(
        "sensor_msgs",
        "JointState",
        "standard/sensor_msgs/JointState.msg"
    ),
    embed!("rosgraph_msgs", "Clock", "standard/rosgraph_msgs/Clock.msg"),
    embed!(
        "diagnostic_msgs",
        "DiagnosticArray",
        "standard/diagnostic_msgs/DiagnosticArray.msg"
    ),
    embed!(
        "diagnostic_msgs",
        "DiagnosticStatus",
        "standard/diagnostic_msgs/DiagnosticStatus.msg"
    ),
    embed!(
        "diagnostic_msgs",
        "KeyValue",
        "standard/diagnostic_msgs/KeyValue.msg"
    ),
    embed!("sensor_msgs", "Imu", "standard/sensor_msgs/Imu.msg"),
    embed!(
        "geometry_msgs",
        "Vector3",
        "standard/geometry_msgs/Vector3.msg"
    ),
    embed!(
        "geometry_msgs",
        "Quaternion",
        "standard/geometry_msgs/Quaternion.msg"
    ),
    embed!("geometry_msgs", "Accel", "standard/geometry_msgs/Accel.msg"),
    embed!(
        "geometry_msgs",
        "AccelStamped",
        "standard/geometry_msgs/AccelStamped.msg"
    ),
    embed!(
        "std_msgs",
        "Float64MultiArray",
        "standard/std_msgs/Float64MultiArray.msg"
    ),
    embed!(
        "std_msgs",
        "MultiArrayLayout",
        "standard/std_msgs/MultiArrayLayout.msg"
    ),
    embed!(
        "std_msgs",
        "MultiArrayDimension",
        "standard/std_msgs/MultiArrayDimension.msg"
    ),
    embed!("std_msgs", "String", "standard/std_msgs/String.msg"),
    embed!(
        "rcl_interfaces",
        "ParameterEvent",
        "standard/rcl_interfaces/ParameterEvent.msg"
    ),
    embed!(
        "rcl_interfaces",
        "Parameter",
        "standard/rcl_interfaces/Parameter.msg"
    ),
    embed!(
        "rcl_interfaces",
        "ParameterValue",
        "standard/rcl_interfaces/ParameterValue.msg"
    ),
];

impl MsgSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// The embedded definitions ([`EMBEDDED`]), parsed once.
    pub fn embedded() -> RosResult<&'static MsgSet> {
        static SET: OnceLock<RosResult<MsgSet>> = OnceLock::new();
        SET.get_or_init(|| {
            let mut set = MsgSet::new();
            for (package, name, text) in EMBEDDED {
                set.add(&format!("{package}/{name}"), text)?;
            }
            Ok(set)
        })
        .as_ref()
        .map_err(Clone::clone)
    }

    /// Parses `text` as the definition of `type_name` (`pkg/Type` or
    /// `pkg/msg/Type`) and adds it, replacing an earlier one.
    pub fn add(&mut self, type_name: &str, text: &str) -> RosResult<&MsgSpec> {
        let t = TypeName::parse(type_name).ok_or_else(|| RosError::MsgParse {
            type_name: type_name.to_owned(),
            line: 0,
            reason: "accepted a type name `pkg/Type` or `pkg/msg/Type`".into(),
        })?;
        let spec = parse_msg(&t, text)?;
        self.defs.insert(t.clone(), (spec, text.to_owned()));
        Ok(&self.defs[&t].0)
    }

    /// The definitions of a `ros2msg` schema text (as MCAP carries it) whose
    /// main type is `main_type`.
    pub fn from_ros2msg_schema(main_type: &str, schema: &str) -> RosResult<MsgSet> {
        let mut set = MsgSet::new();
        let mut name = main_type.to_owned();
        let mut text = String::new();
        let mut expect_header = false;
        for (i, line) in schema.lines().enumerate() {
            if expect_header {
                let t = line
                    .trim()
                    .strip_prefix("MSG:")
                    .ok_or_else(|| RosError::MsgParse {
                        type_name: main_type.to_owned(),
                        line: i + 1,
                        reason: format!("`{line}` after a separator; accepted `MSG: pkg/Type`"),
                    })?;
                name = t.trim().to_owned();
                expect_header = false;
            } else if line.trim_end() == SCHEMA_SEPARATOR {
                set.add(&name, &text)?;
                text.clear();
                expect_header = true;
            } else {
                text.push_str(line);
                text.push('\n');
            }
        }
        if expect_header {
            return Err(RosError::MsgParse {
                type_name: main_type.to_owned(),
                line: schema.lines().count(),
                reason: "the schema text ends with a separator; accepted `MSG: pkg/Type` after it"
                    .into(),
            });
        }
        set.add(&name, &text)?;
        Ok(set)
    }

    /// The definition of `type_name` (`pkg/Type` or `pkg/msg/Type`).
    pub fn get(&self, type_name: &str) -> Option<&MsgSpec> {
        self.get_name(&TypeName::parse(type_name)?)
    }

    /// The definition of `type_name`.
    pub fn get_name(&self, type_name: &TypeName) -> Option<&MsgSpec> {
        self.defs.get(type_name).map(|(s, _)| s)
    }

    /// The `.msg` text of `type_name`.
    pub fn text(&self, type_name: &str) -> Option<&str> {
        self.defs
            .get(&TypeName::parse(type_name)?)
            .map(|(_, t)| t.as_str())
    }

    /// All types defined, sorted.
    pub fn types(&self) -> impl Iterator<Item = &TypeName> {
        self.defs.keys()
    }

    /// The transitive dependencies of `type_name`, each once, depth first in
    /// field order. Fails if one is not in the set or a type contains itself.
    pub fn dependencies(&self, type_name: &str) -> RosResult<Vec<TypeName>> {
        let root = known(type_name)?;
        let mut out = Vec::new();
        let mut path = Vec::new();
        self.collect(&root, &mut path, &mut out)?;
        Ok(out)
    }

    fn collect(
        &self,
        t: &TypeName,
        path: &mut Vec<TypeName>,
        out: &mut Vec<TypeName>,
    ) -> RosResult<()> {
        let spec = self
            .get_name(t)
            .ok_or_else(|| RosError::UnknownType(t.to_string()))?;
        path.push(t.clone());
        for dep in spec.direct_dependencies() {
            if path.contains(dep) {
                return Err(RosError::MsgParse {
                    type_name: t.to_string(),
                    line: 0,
                    reason: format!("`{dep}` contains itself; accepted non-recursive types"),
                });
            }
            if !out.contains(dep) {
                out.push(dep.clone());
                self.collect(dep, path, out)?;
            }
        }
        path.pop();
        Ok(())
    }

    /// The `ros2msg` schema text of `type_name`: its definition, then for every
    /// transitive dependency [`SCHEMA_SEPARATOR`], `MSG: pkg/Type` and its definition.
    pub fn ros2msg_schema(&self, type_name: &str) -> RosResult<String> {
        let root = known(type_name)?;
        let text_of = |t: &TypeName| {
            self.defs
                .get(t)
                .map(|(_, text)| text.trim_end())
                .ok_or_else(|| RosError::UnknownType(t.to_string()))
        };
        let mut out = String::from(text_of(&root)?);
        out.push('\n');
        for dep in self.dependencies(type_name)? {
            out.push_str(SCHEMA_SEPARATOR);
            out.push_str("\nMSG: ");
            out.push_str(&dep.to_string());
            out.push('\n');
            out.push_str(text_of(&dep)?);
            out.push('\n');
        }
        Ok(out)
    }
}

impl MsgSet {
    /// How the CDR layout of `type_name` in `self` differs from its layout in
    /// `other`: the first field (dotted path) whose name, type or array kind
    /// differs, recursively through nested messages; None when they encode
    /// alike (constants, comments and defaults do not matter).
    pub fn layout_difference(&self, other: &MsgSet, type_name: &str) -> Option<String> {
        let Some(t) = TypeName::parse(type_name) else {
            return Some(format!("`{type_name}` is no pkg/Type name"));
        };
        self.layout_difference_at(other, &t, "")
    }

    fn layout_difference_at(&self, other: &MsgSet, t: &TypeName, path: &str) -> Option<String> {
        let (Some(a), Some(b)) = (self.get_name(t), other.get_name(t)) else {
            return Some(format!("{t} is not defined in both"));
        };
        if a.fields.len() != b.fields.len() {
            return Some(format!(
                "{t} has {} field(s), expected {}",
                a.fields.len(),
                b.fields.len()
            ));
        }
        for (i, (fa, fb)) in a.fields.iter().zip(&b.fields).enumerate() {
            let at = format!("{path}{}", fa.name);
            if fa.name != fb.name || fa.ty != fb.ty {
                return Some(format!(
                    "field {} of {t} is `{} {}`, expected `{} {}`",
                    i + 1,
                    type_text(&fa.ty),
                    at,
                    type_text(&fb.ty),
                    format_args!("{path}{}", fb.name)
                ));
            }
            if let BaseType::Msg(nested) = &fa.ty.base {
                if let Some(d) = self.layout_difference_at(other, nested, &format!("{at}.")) {
                    return Some(d);
                }
            }
        }
        None
    }
}

/// A field type as a `.msg` file writes it (`float64`, `string<=8`, `std_msgs/Header[]`).
fn type_text(ty: &FieldType) -> String {
    let base = match &ty.base {
        BaseType::Primitive(p) => p.name().to_owned(),
        BaseType::String(None) => "string".into(),
        BaseType::String(Some(n)) => format!("string<={n}"),
        BaseType::WString(None) => "wstring".into(),
        BaseType::WString(Some(n)) => format!("wstring<={n}"),
        BaseType::Msg(t) => t.to_string(),
    };
    match ty.array {
        ArrayKind::Scalar => base,
        ArrayKind::Fixed(n) => format!("{base}[{n}]"),
        ArrayKind::Unbounded => format!("{base}[]"),
        ArrayKind::Bounded(n) => format!("{base}[<={n}]"),
    }
}

/// The `ros2msg` schema text of an embedded type (`pkg/Type` or `pkg/msg/Type`).
pub fn ros2msg_schema(type_name: &str) -> RosResult<String> {
    MsgSet::embedded()?.ros2msg_schema(type_name)
}
