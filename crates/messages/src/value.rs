//! A dynamic ROS message value: what the schema-driven CDR decoder
//! ([`super::cdr_decode`]) produces, and what [`to_value`] makes of any serde
//! type, so that a typed message and a decoded payload compare field by
//! field, names, order and primitive widths included.

use serde::ser::{self, Serialize};

use super::{RosError, RosResult};

/// A ROS message value. Primitive variants keep the width of the ROS type
/// (`byte` and `char` are `U8`, as their Rust mirrors are `u8`).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `bool`.
    Bool(bool),
    /// `int8`.
    I8(i8),
    /// `uint8`, `byte`, `char`.
    U8(u8),
    /// `int16`.
    I16(i16),
    /// `uint16`.
    U16(u16),
    /// `int32`.
    I32(i32),
    /// `uint32`.
    U32(u32),
    /// `int64`.
    I64(i64),
    /// `uint64`.
    U64(u64),
    /// `float32`.
    F32(f32),
    /// `float64`.
    F64(f64),
    /// `string` or `wstring`.
    String(String),
    /// A fixed-size, bounded or unbounded array.
    Array(Vec<Value>),
    /// A nested message: (field name, value) in definition order.
    Struct(Vec<(String, Value)>),
}

impl Value {
    /// The field `name` of a struct value.
    pub fn get(&self, name: &str) -> Option<&Value> {
        match self {
            Value::Struct(fields) => fields.iter().find(|(n, _)| n == name).map(|(_, v)| v),
            _ => None,
        }
    }

    /// The value at a dotted path of field names, e.g. `header.stamp.sec`.
    pub fn path(&self, path: &str) -> Option<&Value> {
        path.split('.').try_fold(self, |v, name| v.get(name))
    }

    /// A numeric value as f64 (integers converted, possibly rounded).
    pub fn as_f64(&self) -> Option<f64> {
        Some(match *self {
            Value::I8(v) => v.into(),
            Value::U8(v) => v.into(),
            Value::I16(v) => v.into(),
            Value::U16(v) => v.into(),
            Value::I32(v) => v.into(),
            Value::U32(v) => v.into(),
            Value::I64(v) => v as f64,
            Value::U64(v) => v as f64,
            Value::F32(v) => v.into(),
            Value::F64(v) => v,
            _ => return None,
        })
    }

    /// A string value.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    /// The elements of an array value.
    pub fn as_array(&self) -> Option<&[Value]> {
        match self {
            Value::Array(a) => Some(a),
            _ => None,
        }
    }

    /// A numeric array as f64 values (`None` if any element is not numeric).
    pub fn to_f64_vec(&self) -> Option<Vec<f64>> {
        self.as_array()?.iter().map(Value::as_f64).collect()
    }
}

/// The [`Value`] of any serde value shaped like a ROS message: structs,
/// sequences, tuples and fixed arrays, strings, and the primitives. Maps,
/// options, enums, unit types and `i128`/`u128` fail (ROS has none of them);
/// a `char` becomes a one-character string.
pub fn to_value<T: Serialize + ?Sized>(value: &T) -> RosResult<Value> {
    value.serialize(ValueSerializer)
}

struct ValueSerializer;

/// Collects the elements of a sequence, tuple or fixed array.
struct SeqBuilder(Vec<Value>);

/// Collects the fields of a struct.
struct StructBuilder(Vec<(String, Value)>);

fn unsupported(what: &str) -> RosError {
    RosError::Value(format!(
        "{what} has no ROS message equivalent; accepted structs, sequences, strings and primitives"
    ))
}

impl ser::Serializer for ValueSerializer {
    type Ok = Value;
    type Error = RosError;
    type SerializeSeq = SeqBuilder;
    type SerializeTuple = SeqBuilder;
    type SerializeTupleStruct = SeqBuilder;
    type SerializeTupleVariant = ser::Impossible<Value, RosError>;
    type SerializeMap = ser::Impossible<Value, RosError>;
    type SerializeStruct = StructBuilder;
    type SerializeStructVariant = ser::Impossible<Value, RosError>;

    fn serialize_bool(self, v: bool) -> RosResult<Value> {
        Ok(Value::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> RosResult<Value> {
        Ok(Value::I8(v))
    }
    fn serialize_i16(self, v: i16) -> RosResult<Value> {
        Ok(Value::I16(v))
    }
    fn serialize_i32(self, v: i32) -> RosResult<Value> {
        Ok(Value::I32(v))
    }
    fn serialize_i64(self, v: i64) -> RosResult<Value> {
        Ok(Value::I64(v))
    }
    fn serialize_u8(self, v: u8) -> RosResult<Value> {
        Ok(Value::U8(v))
    }
    fn serialize_u16(self, v: u16) -> RosResult<Value> {
        Ok(Value::U16(v))
    }
    fn serialize_u32(self, v: u32) -> RosResult<Value> {
        Ok(Value::U32(v))
    }
    fn serialize_u64(self, v: u64) -> RosResult<Value> {
        Ok(Value::U64(v))
    }
    fn serialize_f32(self, v: f32) -> RosResult<Value> {
        Ok(Value::F32(v))
    }
    fn serialize_f64(self, v: f64) -> RosResult<Value> {
        Ok(Value::F64(v))
    }
    fn serialize_char(self, v: char) -> RosResult<Value> {
        Ok(Value::String(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> RosResult<Value> {
        Ok(Value::String(v.to_owned()))
    }
    fn serialize_bytes(self, v: &[u8]) -> RosResult<Value> {
        Ok(Value::Array(v.iter().map(|&b| Value::U8(b)).collect()))
    }
    fn serialize_none(self) -> RosResult<Value> {
        Err(unsupported("an Option"))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> RosResult<Value> {
        Err(unsupported("an Option"))
    }
    fn serialize_unit(self) -> RosResult<Value> {
        Err(unsupported("()"))
    }
    fn serialize_unit_struct(self, name: &'static str) -> RosResult<Value> {
        Err(unsupported(&format!("unit struct {name}")))
    }
    fn serialize_unit_variant(
        self,
        name: &'static str,
        _: u32,
        _: &'static str,
    ) -> RosResult<Value> {
        Err(unsupported(&format!("enum {name}")))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> RosResult<Value> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> RosResult<Value> {
        Err(unsupported(&format!("enum {name}")))
    }
    fn serialize_seq(self, len: Option<usize>) -> RosResult<SeqBuilder> {
        Ok(SeqBuilder(Vec::with_capacity(len.unwrap_or(0))))
    }
    fn serialize_tuple(self, len: usize) -> RosResult<SeqBuilder> {
        Ok(SeqBuilder(Vec::with_capacity(len)))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> RosResult<SeqBuilder> {
        Ok(SeqBuilder(Vec::with_capacity(len)))
    }
    fn serialize_tuple_variant(
        self,
        name: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> RosResult<Self::SerializeTupleVariant> {
        Err(unsupported(&format!("enum {name}")))
    }
    fn serialize_map(self, _: Option<usize>) -> RosResult<Self::SerializeMap> {
        Err(unsupported("a map"))
    }
    fn serialize_struct(self, _: &'static str, len: usize) -> RosResult<StructBuilder> {
        Ok(StructBuilder(Vec::with_capacity(len)))
    }
    fn serialize_struct_variant(
        self,
        name: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> RosResult<Self::SerializeStructVariant> {
        Err(unsupported(&format!("enum {name}")))
    }
}

impl SeqBuilder {
    fn push<T: Serialize + ?Sized>(&mut self, value: &T) -> RosResult<()> {
        self.0.push(value.serialize(ValueSerializer)?);
        Ok(())
    }
}

impl ser::SerializeSeq for SeqBuilder {
    type Ok = Value;
    type Error = RosError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> RosResult<()> {
        self.push(value)
    }
    fn end(self) -> RosResult<Value> {
        Ok(Value::Array(self.0))
    }
}

impl ser::SerializeTuple for SeqBuilder {
    type Ok = Value;
    type Error = RosError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> RosResult<()> {
        self.push(value)
    }
    fn end(self) -> RosResult<Value> {
        Ok(Value::Array(self.0))
    }
}

impl ser::SerializeTupleStruct for SeqBuilder {
    type Ok = Value;
    type Error = RosError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> RosResult<()> {
        self.push(value)
    }
    fn end(self) -> RosResult<Value> {
        Ok(Value::Array(self.0))
    }
}

impl ser::SerializeStruct for StructBuilder {
    type Ok = Value;
    type Error = RosError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> RosResult<()> {
        self.0
            .push((key.to_owned(), value.serialize(ValueSerializer)?));
        Ok(())
    }
    fn skip_field(&mut self, key: &'static str) -> RosResult<()> {
        Err(RosError::Value(format!(
            "field `{key}` is skipped; CDR is positional, accepted only structs that serialise every field"
        )))
    }
    fn end(self) -> RosResult<Value> {
        Ok(Value::Struct(self.0))
    }
}
