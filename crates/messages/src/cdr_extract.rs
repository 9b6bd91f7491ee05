//! Picking numeric fields out of CDR payloads by field path, without decoding
//! the rest: an [`Extractor`] is compiled once per message type from dotted
//! paths such as `linear_acceleration.x`, `accel.accel.linear.x`, `accel_px`,
//! `data`, `velocity[0]` or `harmonics.accel_px`, and then walks each payload,
//! skipping every field no path needs (a `float64[]` it does not need costs one
//! length read). The wire rules are those of [`super::cdr_decode`], whose
//! [`Value`](super::Value) output it matches field for field.
//!
//! A path step names a field; `name[i]` takes element `i` of an array. A step
//! through an array of messages without an index visits every element, and a
//! numeric array at the end of a path yields all its elements, so one payload
//! may give any number of values per path (a scalar gives one).

use super::cdr::{split_payload, Endian};
use super::cdr_cursor::Cursor;
use super::msg_schema::{ArrayKind, BaseType, FieldType, MsgSet, MsgSpec, Primitive, TypeName};
use super::{RosError, RosResult};

/// One step of a field path: a field name and an optional array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PathStep {
    /// Field name.
    pub name: String,
    /// Element index into an array field.
    pub index: Option<usize>,
}

/// Parses a dotted field path (`a.b[2].c`). Fails on empty steps, bad
/// indices or characters outside `[A-Za-z0-9_]`.
pub fn parse_path(path: &str) -> Result<Vec<PathStep>, String> {
    if path.trim().is_empty() {
        return Err("empty field path; accepted e.g. `linear_acceleration.x`".into());
    }
    path.split('.')
        .map(|step| {
            let (name, index) = match step.split_once('[') {
                Some((name, rest)) => {
                    let digits = rest
                        .strip_suffix(']')
                        .ok_or_else(|| format!("`{step}`: unclosed `[`; accepted `name[N]`"))?;
                    let i = digits.parse::<usize>().map_err(|_| {
                        format!("`{step}`: index `{digits}` is not a non-negative integer")
                    })?;
                    (name, Some(i))
                }
                None => (step, None),
            };
            let ok = !name.is_empty()
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ok {
                return Err(format!(
                    "`{step}` in `{path}` is not a field name; accepted letters, digits, `_` and an optional `[N]`"
                ));
            }
            Ok(PathStep {
                name: name.to_owned(),
                index,
            })
        })
        .collect()
}

/// What a field path ends in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// Exactly one value per message.
    Scalar,
    /// Any number of values per message (an array, or a path through an
    /// unindexed array of messages).
    Array,
}

/// Field paths compiled against one message type; see the [module docs](self).
#[derive(Debug, Clone)]
pub struct Extractor {
    set: MsgSet,
    type_name: String,
    root: Node,
    shapes: Vec<Shape>,
}

/// What to do with each field of a message, in field order.
#[derive(Debug, Clone)]
struct Node {
    type_name: TypeName,
    fields: Vec<Vec<Want>>,
}

#[derive(Debug, Clone)]
struct Want {
    index: Option<usize>,
    target: Target,
}

#[derive(Debug, Clone)]
enum Target {
    /// Append the numeric value(s) to output slot `usize`.
    Leaf(usize),
    /// Descend into the nested message.
    Sub(Node),
}

fn field_names(spec: &MsgSpec) -> String {
    let names: Vec<&str> = spec.fields.iter().map(|f| f.name.as_str()).collect();
    names.join(", ")
}

fn is_numeric(p: Primitive) -> bool {
    p != Primitive::Bool
}

impl Extractor {
    /// Compiles `paths` for `type_name` (defined in `set`, with its
    /// dependencies). Each path must exist and end in a numeric primitive
    /// (integer or float, scalar or array); the error says which step fails
    /// and what the type offers instead.
    pub fn new(set: &MsgSet, type_name: &str, paths: &[&str]) -> RosResult<Extractor> {
        let spec = set
            .get(type_name)
            .ok_or_else(|| RosError::UnknownType(type_name.to_owned()))?;
        let mut root = Node {
            type_name: spec.type_name.clone(),
            fields: vec![Vec::new(); spec.fields.len()],
        };
        let mut shapes = Vec::with_capacity(paths.len());
        for (slot, path) in paths.iter().enumerate() {
            let steps = parse_path(path).map_err(|reason| path_error(type_name, path, reason))?;
            let shape = insert(set, spec, &mut root, &steps, slot)
                .map_err(|reason| path_error(type_name, path, reason))?;
            shapes.push(shape);
        }
        Ok(Extractor {
            set: set.clone(),
            type_name: type_name.to_owned(),
            root,
            shapes,
        })
    }

    /// The shape of each compiled path, in the order given.
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    /// Appends the values of every path in `payload` (encapsulation header,
    /// then the CDR body) to `out[slot]` (`out` has one vector per path).
    pub fn extract(&self, payload: &[u8], out: &mut [Vec<f64>]) -> RosResult<()> {
        let body = split_payload(payload)?;
        let mut w = Walker {
            cur: Cursor::new(&self.type_name, body.bytes, body.endian == Endian::Little),
        };
        w.message_plan(&self.set, &self.root, out)
    }
}

fn path_error(type_name: &str, path: &str, reason: String) -> RosError {
    RosError::Value(format!("field path `{path}` of {type_name}: {reason}"))
}

/// Adds one path to the plan under `node` (a message of type `spec`).
fn insert(
    set: &MsgSet,
    spec: &MsgSpec,
    node: &mut Node,
    steps: &[PathStep],
    slot: usize,
) -> Result<Shape, String> {
    let step = &steps[0];
    let (i, field) = spec
        .fields
        .iter()
        .enumerate()
        .find(|(_, f)| f.name == step.name)
        .ok_or_else(|| {
            format!(
                "no field `{}` in {}; it has: {}",
                step.name,
                spec.type_name,
                field_names(spec)
            )
        })?;
    let is_array = field.ty.array != ArrayKind::Scalar;
    if step.index.is_some() && !is_array {
        return Err(format!("`{}` is not an array; drop the index", step.name));
    }
    if let (Some(idx), ArrayKind::Fixed(n)) = (step.index, field.ty.array) {
        if idx >= n {
            return Err(format!(
                "`{}[{idx}]`: the array has {n} elements",
                step.name
            ));
        }
    }
    let fans_out = is_array && step.index.is_none();
    let rest = &steps[1..];
    match &field.ty.base {
        BaseType::Msg(t) => {
            let sub_spec = set
                .get_name(t)
                .ok_or_else(|| format!("type {t} of `{}` is not defined", step.name))?;
            if rest.is_empty() {
                return Err(format!(
                    "`{}` is a message {t}, not a number; pick one of its fields: {}",
                    step.name,
                    field_names(sub_spec)
                ));
            }
            let wants = &mut node.fields[i];
            let existing = wants
                .iter_mut()
                .find_map(|w| match (&mut w.target, w.index) {
                    (Target::Sub(sub), idx) if idx == step.index => Some(sub),
                    _ => None,
                });
            let shape = match existing {
                Some(sub) => insert(set, sub_spec, sub, rest, slot)?,
                None => {
                    let mut sub = Node {
                        type_name: sub_spec.type_name.clone(),
                        fields: vec![Vec::new(); sub_spec.fields.len()],
                    };
                    let shape = insert(set, sub_spec, &mut sub, rest, slot)?;
                    wants.push(Want {
                        index: step.index,
                        target: Target::Sub(sub),
                    });
                    shape
                }
            };
            Ok(if fans_out { Shape::Array } else { shape })
        }
        base => {
            if let Some(next) = rest.first() {
                return Err(format!(
                    "`{}` is a {}, it has no field `{}`",
                    step.name,
                    base_name(base),
                    next.name
                ));
            }
            match base {
                BaseType::Primitive(p) if is_numeric(*p) => {}
                other => {
                    return Err(format!(
                        "`{}` is a {}, not numeric; accepted integer and float fields",
                        step.name,
                        base_name(other)
                    ))
                }
            }
            node.fields[i].push(Want {
                index: step.index,
                target: Target::Leaf(slot),
            });
            Ok(if fans_out {
                Shape::Array
            } else {
                Shape::Scalar
            })
        }
    }
}

fn base_name(base: &BaseType) -> String {
    match base {
        BaseType::Primitive(p) => p.name().to_owned(),
        BaseType::String(_) => "string".into(),
        BaseType::WString(_) => "wstring".into(),
        BaseType::Msg(t) => t.to_string(),
    }
}

struct Walker<'a> {
    cur: Cursor<'a>,
}

impl<'a> Walker<'a> {
    fn error(&self, reason: impl Into<String>) -> RosError {
        self.cur.error(reason)
    }

    fn align(&mut self, n: usize) -> RosResult<()> {
        self.cur.align(n)
    }

    fn advance(&mut self, n: usize) -> RosResult<&'a [u8]> {
        self.cur.take(n)
    }

    fn u32(&mut self) -> RosResult<u32> {
        self.cur.u32()
    }

    /// Reads one numeric primitive as f64 (already aligned).
    fn number(&self, p: Primitive, b: &[u8]) -> f64 {
        macro_rules! num {
            ($t:ty) => {{
                let a = b.try_into().unwrap_or([0; std::mem::size_of::<$t>()]);
                (if self.cur.little {
                    <$t>::from_le_bytes(a)
                } else {
                    <$t>::from_be_bytes(a)
                }) as f64
            }};
        }
        use Primitive::*;
        match p {
            Bool | Byte | Char | UInt8 => f64::from(b[0]),
            Int8 => f64::from(b[0] as i8),
            Int16 => num!(i16),
            UInt16 => num!(u16),
            Int32 => num!(i32),
            UInt32 => num!(u32),
            Int64 => num!(i64),
            UInt64 => num!(u64),
            Float32 => num!(f32),
            Float64 => num!(f64),
        }
    }

    /// The element count of an array field (reads the length of sequences).
    fn count(&mut self, ty: &FieldType) -> RosResult<usize> {
        Ok(match ty.array {
            ArrayKind::Scalar => 1,
            ArrayKind::Fixed(n) => n,
            ArrayKind::Unbounded | ArrayKind::Bounded(_) => {
                let n = self.u32()? as usize;
                if let ArrayKind::Bounded(max) = ty.array {
                    if n > max {
                        return Err(self.error(format!("sequence of {n} elements; bound {max}")));
                    }
                }
                n
            }
        })
    }

    fn skip_base(&mut self, base: &BaseType, set: &MsgSet) -> RosResult<()> {
        match base {
            BaseType::Primitive(p) => {
                self.align(p.size())?;
                self.advance(p.size())?;
            }
            BaseType::String(_) => {
                let n = self.u32()? as usize;
                self.advance(n)?;
            }
            BaseType::WString(_) => {
                let n = self.u32()? as usize;
                if n > 0 {
                    self.align(2)?;
                    self.advance(n.saturating_mul(2))?;
                }
            }
            BaseType::Msg(t) => {
                let spec = set
                    .get_name(t)
                    .ok_or_else(|| RosError::UnknownType(t.to_string()))?;
                self.skip_message(spec, set)?;
            }
        }
        Ok(())
    }

    fn skip_message(&mut self, spec: &MsgSpec, set: &MsgSet) -> RosResult<()> {
        self.cur.enter(&spec.type_name)?;
        if spec.fields.is_empty() {
            self.advance(1)?;
        }
        for f in &spec.fields {
            self.skip_field(&f.ty, set)?;
        }
        self.cur.leave();
        Ok(())
    }

    fn skip_field(&mut self, ty: &FieldType, set: &MsgSet) -> RosResult<()> {
        let n = self.count(ty)?;
        if let BaseType::Primitive(p) = ty.base {
            if n > 0 {
                self.align(p.size())?;
                self.advance(n.saturating_mul(p.size()))?;
            }
            return Ok(());
        }
        for _ in 0..n {
            self.skip_base(&ty.base, set)?;
        }
        Ok(())
    }

    fn message_plan(&mut self, set: &MsgSet, node: &Node, out: &mut [Vec<f64>]) -> RosResult<()> {
        let spec = set
            .get_name(&node.type_name)
            .ok_or_else(|| RosError::UnknownType(node.type_name.to_string()))?;
        self.cur.enter(&spec.type_name)?;
        if spec.fields.is_empty() {
            self.advance(1)?;
        }
        for (f, wants) in spec.fields.iter().zip(&node.fields) {
            if wants.is_empty() {
                self.skip_field(&f.ty, set)?;
            } else {
                self.wanted_field(set, &f.ty, wants, out)?;
            }
        }
        self.cur.leave();
        Ok(())
    }

    fn wanted_field(
        &mut self,
        set: &MsgSet,
        ty: &FieldType,
        wants: &[Want],
        out: &mut [Vec<f64>],
    ) -> RosResult<()> {
        let scalar = ty.array == ArrayKind::Scalar;
        let n = self.count(ty)?;
        if let BaseType::Primitive(p) = ty.base {
            if n == 0 {
                return Ok(());
            }
            self.align(p.size())?;
            let bytes = self.advance(n.saturating_mul(p.size()))?;
            for w in wants {
                let Target::Leaf(slot) = w.target else {
                    continue;
                };
                match w.index {
                    None => {
                        out[slot].extend(bytes.chunks_exact(p.size()).map(|b| self.number(p, b)))
                    }
                    Some(i) if i < n => {
                        let b = &bytes[i * p.size()..(i + 1) * p.size()];
                        out[slot].push(self.number(p, b));
                    }
                    Some(i) => {
                        return Err(self.error(format!("index {i} into an array of {n} elements")))
                    }
                }
            }
            return Ok(());
        }
        for k in 0..n {
            // An indexed and an unindexed path through the same array of
            // messages both read element k, each from its start.
            let element_start = self.cur.pos;
            let mut used = false;
            for w in wants {
                if let Target::Sub(sub) = &w.target {
                    if scalar || w.index.is_none() || w.index == Some(k) {
                        self.cur.pos = element_start;
                        self.message_plan(set, sub, out)?;
                        used = true;
                    }
                }
            }
            if !used {
                self.skip_base(&ty.base, set)?;
            }
        }
        for w in wants {
            if let Some(i) = w.index.filter(|&i| i >= n) {
                return Err(self.error(format!("index {i} into an array of {n} elements")));
            }
        }
        Ok(())
    }
}
