//! Parser of the rosidl `.msg` syntax, one item per line, `#` starting a
//! comment:
//! - fields `TYPE name` or `TYPE name default`, TYPE a primitive (`bool`,
//!   `byte`, `char`, `float32`, `float64`, `int8` … `uint64`), `string`,
//!   `wstring` (optionally bounded, `string<=N`), or a message `pkg/Type`,
//!   `pkg/msg/Type` or `Type` (same package); each optionally an array
//!   `T[]`, `T[N]` or bounded `T[<=N]`;
//! - constants `TYPE NAME=value` of a primitive or string type.
//!
//! Names are checked as rosidl does: packages and fields lowercase
//! snake_case, types CamelCase, constants UPPER_CASE.

use super::{RosError, RosResult};

/// A message type name, `package/Type`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TypeName {
    /// ROS package.
    pub package: String,
    /// Message name within it.
    pub name: String,
}

impl TypeName {
    /// Parses `pkg/Type` or `pkg/msg/Type`.
    pub fn parse(full: &str) -> Option<TypeName> {
        let parts: Vec<&str> = full.split('/').collect();
        let (package, name) = match parts.as_slice() {
            [p, n] | [p, "msg", n] => (*p, *n),
            _ => return None,
        };
        (is_package_name(package) && is_type_name(name)).then(|| TypeName {
            package: package.to_owned(),
            name: name.to_owned(),
        })
    }
}

impl std::fmt::Display for TypeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.package, self.name)
    }
}

/// A rosidl primitive type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// `bool`, 1 byte.
    Bool,
    /// `byte` (octet), 1 byte.
    Byte,
    /// `char` (unsigned), 1 byte.
    Char,
    /// `float32`.
    Float32,
    /// `float64`.
    Float64,
    /// `int8`.
    Int8,
    /// `uint8`.
    UInt8,
    /// `int16`.
    Int16,
    /// `uint16`.
    UInt16,
    /// `int32`.
    Int32,
    /// `uint32`.
    UInt32,
    /// `int64`.
    Int64,
    /// `uint64`.
    UInt64,
}

const PRIMITIVES: [(&str, Primitive); 13] = [
    ("bool", Primitive::Bool),
    ("byte", Primitive::Byte),
    ("char", Primitive::Char),
    ("float32", Primitive::Float32),
    ("float64", Primitive::Float64),
    ("int8", Primitive::Int8),
    ("uint8", Primitive::UInt8),
    ("int16", Primitive::Int16),
    ("uint16", Primitive::UInt16),
    ("int32", Primitive::Int32),
    ("uint32", Primitive::UInt32),
    ("int64", Primitive::Int64),
    ("uint64", Primitive::UInt64),
];

impl Primitive {
    /// The primitive named `name` in a `.msg` file.
    pub fn from_name(name: &str) -> Option<Primitive> {
        PRIMITIVES.iter().find(|(n, _)| *n == name).map(|(_, p)| *p)
    }

    /// Its name in a `.msg` file.
    pub fn name(self) -> &'static str {
        PRIMITIVES
            .iter()
            .find(|(_, p)| *p == self)
            .map_or("", |(n, _)| n)
    }

    /// Size (and CDR alignment), bytes.
    pub fn size(self) -> usize {
        use Primitive::*;
        match self {
            Bool | Byte | Char | Int8 | UInt8 => 1,
            Int16 | UInt16 => 2,
            Float32 | Int32 | UInt32 => 4,
            Float64 | Int64 | UInt64 => 8,
        }
    }
}

/// The element type of a field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BaseType {
    /// A primitive.
    Primitive(Primitive),
    /// `string` or `string<=N` (bound in bytes).
    String(Option<usize>),
    /// `wstring` or `wstring<=N` (bound in UTF-16 code units).
    WString(Option<usize>),
    /// A nested message.
    Msg(TypeName),
}

/// Whether and how a field is an array.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArrayKind {
    /// A single value.
    Scalar,
    /// `T[N]`: exactly N elements, no length on the wire.
    Fixed(usize),
    /// `T[]`: a sequence, u32 length on the wire.
    Unbounded,
    /// `T[<=N]`: a sequence of at most N elements.
    Bounded(usize),
}

/// A field's type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldType {
    /// Element type.
    pub base: BaseType,
    /// Array kind.
    pub array: ArrayKind,
}

/// A field of a message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    /// Field name (lowercase snake_case).
    pub name: String,
    /// Type.
    pub ty: FieldType,
    /// Default value as written, if any.
    pub default: Option<String>,
    /// The comment lines directly above the field and its trailing comment, joined by newlines.
    pub comment: String,
}

/// A constant of a message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Constant {
    /// Constant name (UPPER_CASE).
    pub name: String,
    /// Type (a primitive or string scalar).
    pub ty: FieldType,
    /// Value as written (quotes of strings kept).
    pub value: String,
}

/// A parsed `.msg` definition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MsgSpec {
    /// The type defined.
    pub type_name: TypeName,
    /// Fields in definition (and CDR) order.
    pub fields: Vec<Field>,
    /// Constants in definition order.
    pub constants: Vec<Constant>,
}

impl MsgSpec {
    /// The field `name`.
    pub fn field(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// The constant `name`.
    pub fn constant(&self, name: &str) -> Option<&Constant> {
        self.constants.iter().find(|c| c.name == name)
    }

    /// The message types its fields refer to, each once, in field order.
    pub fn direct_dependencies(&self) -> Vec<&TypeName> {
        let mut out: Vec<&TypeName> = Vec::new();
        for f in &self.fields {
            if let BaseType::Msg(t) = &f.ty.base {
                if !out.contains(&t) {
                    out.push(t);
                }
            }
        }
        out
    }
}

fn is_package_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|c| c.is_ascii_lowercase())
        && c.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && !s.contains("__")
        && !s.ends_with('_')
}

fn is_type_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|c| c.is_ascii_uppercase()) && c.all(|c| c.is_ascii_alphanumeric())
}

fn is_field_name(s: &str) -> bool {
    is_package_name(s)
}

fn is_constant_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|c| c.is_ascii_uppercase())
        && c.all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        && !s.contains("__")
        && !s.ends_with('_')
}

/// Splits a line at its comment: the first `#` outside single or double quotes.
fn split_comment(line: &str) -> (&str, Option<&str>) {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '#') => return (&line[..i], Some(&line[i + 1..])),
            _ => {}
        }
    }
    (line, None)
}

fn parse_bound(s: &str) -> Result<usize, String> {
    s.parse::<usize>()
        .ok()
        .filter(|&n| n > 0)
        .ok_or_else(|| format!("bound `{s}`; accepted a positive integer"))
}

/// Parses a type token, e.g. `float64[]`, `string<=8`, `std_msgs/Header`,
/// `HarmonicLevel[<=4]`; unqualified message names belong to `package`.
pub fn parse_type(token: &str, package: &str) -> Result<FieldType, String> {
    let (base, array) = match token.find('[') {
        None => (token, ArrayKind::Scalar),
        Some(i) => {
            let inner = token[i + 1..]
                .strip_suffix(']')
                .ok_or_else(|| format!("type `{token}`: array suffix must end with `]`"))?;
            let array = if inner.is_empty() {
                ArrayKind::Unbounded
            } else if let Some(n) = inner.strip_prefix("<=") {
                ArrayKind::Bounded(parse_bound(n)?)
            } else {
                ArrayKind::Fixed(parse_bound(inner)?)
            };
            (&token[..i], array)
        }
    };
    let base = if let Some(p) = Primitive::from_name(base) {
        BaseType::Primitive(p)
    } else if base == "string" {
        BaseType::String(None)
    } else if base == "wstring" {
        BaseType::WString(None)
    } else if let Some(n) = base.strip_prefix("string<=") {
        BaseType::String(Some(parse_bound(n)?))
    } else if let Some(n) = base.strip_prefix("wstring<=") {
        BaseType::WString(Some(parse_bound(n)?))
    } else if is_type_name(base) {
        BaseType::Msg(TypeName {
            package: package.to_owned(),
            name: base.to_owned(),
        })
    } else if let Some(t) = TypeName::parse(base) {
        BaseType::Msg(t)
    } else {
        return Err(format!(
            "unknown type `{base}`; accepted a primitive (bool, byte, char, float32, float64, \
             int8..uint64), string, wstring, string<=N, or a message pkg/Type"
        ));
    };
    Ok(FieldType { base, array })
}

/// Checks that `value` is a valid literal of the scalar primitive or string type `ty`.
fn check_literal(ty: &FieldType, value: &str) -> Result<(), String> {
    let ok = match &ty.base {
        BaseType::Primitive(p) => {
            use Primitive::*;
            match p {
                Bool => matches!(value, "true" | "false" | "True" | "False" | "1" | "0"),
                Float32 | Float64 => value.parse::<f64>().is_ok(),
                Byte | Char | UInt8 => value.parse::<u8>().is_ok(),
                Int8 => value.parse::<i8>().is_ok(),
                Int16 => value.parse::<i16>().is_ok(),
                UInt16 => value.parse::<u16>().is_ok(),
                Int32 => value.parse::<i32>().is_ok(),
                UInt32 => value.parse::<u32>().is_ok(),
                Int64 => value.parse::<i64>().is_ok(),
                UInt64 => value.parse::<u64>().is_ok(),
            }
        }
        BaseType::String(_) | BaseType::WString(_) => true,
        BaseType::Msg(_) => false,
    };
    if ok {
        Ok(())
    } else {
        Err(format!("value `{value}` is not a literal of its type"))
    }
}

/// Parses the text of `pkg/Type.msg`.
pub fn parse_msg(type_name: &TypeName, text: &str) -> RosResult<MsgSpec> {
    let mut spec = MsgSpec {
        type_name: type_name.clone(),
        fields: Vec::new(),
        constants: Vec::new(),
    };
    let mut comment: Vec<&str> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let err = |reason: String| RosError::MsgParse {
            type_name: type_name.to_string(),
            line: i + 1,
            reason,
        };
        let (code, trailing) = split_comment(raw);
        let code = code.trim();
        if code.is_empty() {
            match trailing {
                Some(c) => comment.push(c.trim()),
                None => comment.clear(),
            }
            continue;
        }
        let (ty_token, rest) = code.split_once(char::is_whitespace).ok_or_else(|| {
            err(format!(
                "`{code}`: accepted `TYPE name` or `TYPE NAME=value`"
            ))
        })?;
        let ty = parse_type(ty_token, &type_name.package).map_err(err)?;
        let rest = rest.trim();
        let name_of = |n: &str| n.trim().to_owned();
        let taken = |n: &str| spec.field(n).is_some() || spec.constant(n).is_some();
        if let Some((name, value)) = rest.split_once('=') {
            let (name, value) = (name_of(name), value.trim().to_owned());
            if !is_constant_name(&name) {
                return Err(err(format!(
                    "constant name `{name}`; accepted UPPER_CASE letters, digits and single underscores"
                )));
            }
            if ty.array != ArrayKind::Scalar || matches!(ty.base, BaseType::Msg(_)) {
                return Err(err(format!(
                    "constant `{name}` of type `{ty_token}`; accepted primitive or string scalars"
                )));
            }
            check_literal(&ty, &value).map_err(|e| err(format!("constant `{name}`: {e}")))?;
            if taken(&name) {
                return Err(err(format!("`{name}` is defined twice")));
            }
            spec.constants.push(Constant { name, ty, value });
        } else {
            let (name, default) = match rest.split_once(char::is_whitespace) {
                Some((n, d)) => (name_of(n), Some(d.trim().to_owned())),
                None => (name_of(rest), None),
            };
            if !is_field_name(&name) {
                return Err(err(format!(
                    "field name `{name}`; accepted lowercase snake_case starting with a letter"
                )));
            }
            if taken(&name) {
                return Err(err(format!("`{name}` is defined twice")));
            }
            if let (Some(d), ArrayKind::Scalar) = (&default, ty.array) {
                check_literal(&ty, d).map_err(|e| err(format!("default of `{name}`: {e}")))?;
            }
            comment.extend(trailing.map(str::trim));
            spec.fields.push(Field {
                name,
                ty,
                default,
                comment: comment.join("\n"),
            });
        }
        comment.clear();
    }
    Ok(spec)
}
