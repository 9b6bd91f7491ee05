//! A CDR decoder driven by parsed `.msg` definitions: decodes the payload of
//! any message type in a [`MsgSet`] (e.g. one built from the `ros2msg`
//! schema text of an MCAP channel) into a dynamic [`Value`].
//!
//! Plain (XCDR1) CDR as ROS 2 uses it: primitives aligned to their size
//! (relative to the body start), `string` = u32 length including the
//! terminating NUL, then the bytes and NUL; sequences (`T[]`, `T[<=N]`) = u32
//! count then the elements; fixed arrays (`T[N]`) = the elements only; nested
//! messages = their fields in order, with no alignment of their own; a
//! message without fields = one `uint8` placeholder (rosidl's
//! `structure_needs_at_least_one_member`). `wstring` = u32 count of UTF-16
//! code units, then the units (as RustDDS writes them).

use super::cdr::{check_trailing, split_payload, Endian};
use super::cdr_cursor::Cursor;
use super::msg_schema::{ArrayKind, BaseType, FieldType, MsgSet, MsgSpec, Primitive, TypeName};
use super::{RosError, RosResult, Value};

/// Decodes a payload (4-byte encapsulation header, CDR_LE or CDR_BE, then the
/// body) of `type_name` (`pkg/Type` or `pkg/msg/Type`, defined in `set`).
/// Fails if the payload is shorter than the type needs or bytes are left over (more than
/// 3 of unannounced padding; any beyond announced padding, see [`split_payload`]).
pub fn decode_payload(set: &MsgSet, type_name: &str, payload: &[u8]) -> RosResult<Value> {
    let body = split_payload(payload)?;
    let (value, used) = decode_body(set, type_name, body.bytes, body.endian)?;
    check_trailing(&body, used).map_err(|reason| RosError::Decode {
        type_name: type_name.to_owned(),
        offset: used,
        reason,
    })?;
    Ok(value)
}

/// Decodes a CDR body (no encapsulation header) of `type_name`; returns the
/// value and the number of bytes used.
pub fn decode_body(
    set: &MsgSet,
    type_name: &str,
    body: &[u8],
    endian: Endian,
) -> RosResult<(Value, usize)> {
    let spec = set
        .get(type_name)
        .ok_or_else(|| RosError::UnknownType(type_name.to_owned()))?;
    let mut reader = Reader {
        set,
        cur: Cursor::new(type_name, body, endian == Endian::Little),
    };
    let value = reader.message(spec)?;
    Ok((value, reader.cur.pos))
}

struct Reader<'a> {
    set: &'a MsgSet,
    cur: Cursor<'a>,
}

impl<'a> Reader<'a> {
    fn primitive(&mut self, p: Primitive) -> RosResult<Value> {
        use Primitive::*;
        Ok(match p {
            Bool => match self.cur.take(1)?[0] {
                0 => Value::Bool(false),
                1 => Value::Bool(true),
                b => return Err(self.cur.error(format!("bool byte {b}; accepted 0 or 1"))),
            },
            Byte | Char | UInt8 => Value::U8(self.cur.take(1)?[0]),
            Int8 => Value::I8(i8::from_le_bytes([self.cur.take(1)?[0]])),
            Int16 => Value::I16(i16::from_le_bytes(self.cur.fixed()?)),
            UInt16 => Value::U16(u16::from_le_bytes(self.cur.fixed()?)),
            Int32 => Value::I32(i32::from_le_bytes(self.cur.fixed()?)),
            UInt32 => Value::U32(u32::from_le_bytes(self.cur.fixed()?)),
            Int64 => Value::I64(i64::from_le_bytes(self.cur.fixed()?)),
            UInt64 => Value::U64(u64::from_le_bytes(self.cur.fixed()?)),
            Float32 => Value::F32(f32::from_le_bytes(self.cur.fixed()?)),
            Float64 => Value::F64(f64::from_le_bytes(self.cur.fixed()?)),
        })
    }

    fn string(&mut self, bound: Option<usize>) -> RosResult<Value> {
        let len = self.cur.u32()? as usize;
        // Some writers send 0 for an empty string instead of 1 (the NUL alone).
        let bytes = self.cur.take(len)?;
        let text = match bytes.split_last() {
            None => &[][..],
            Some((0, text)) => text,
            Some(_) => return Err(self.cur.error("string without its terminating NUL")),
        };
        if let Some(max) = bound.filter(|&m| text.len() > m) {
            return Err(self
                .cur
                .error(format!("string of {} bytes; bound {max}", text.len())));
        }
        String::from_utf8(text.to_vec())
            .map(Value::String)
            .map_err(|_| self.cur.error("string is not UTF-8"))
    }

    fn wstring(&mut self, bound: Option<usize>) -> RosResult<Value> {
        let len = self.cur.u32()? as usize;
        if let Some(max) = bound.filter(|&m| len > m) {
            return Err(self
                .cur
                .error(format!("wstring of {len} code units; bound {max}")));
        }
        self.check_count(len, 2)?;
        let units = (0..len)
            .map(|_| self.cur.fixed::<2>().map(u16::from_le_bytes))
            .collect::<RosResult<Vec<u16>>>()?;
        String::from_utf16(&units)
            .map(Value::String)
            .map_err(|_| self.cur.error("wstring is not valid UTF-16"))
    }

    /// Guards allocations: `count` elements of at least `min_size` bytes must fit.
    fn check_count(&self, count: usize, min_size: usize) -> RosResult<()> {
        if count.saturating_mul(min_size) > self.cur.buf.len() - self.cur.pos {
            Err(self.cur.error(format!(
                "sequence of {count} element(s) does not fit in the {} byte(s) left",
                self.cur.buf.len() - self.cur.pos
            )))
        } else {
            Ok(())
        }
    }

    fn base(&mut self, base: &BaseType) -> RosResult<Value> {
        match base {
            BaseType::Primitive(p) => self.primitive(*p),
            BaseType::String(bound) => self.string(*bound),
            BaseType::WString(bound) => self.wstring(*bound),
            BaseType::Msg(t) => self.nested(t),
        }
    }

    fn nested(&mut self, t: &TypeName) -> RosResult<Value> {
        let spec = self
            .set
            .get_name(t)
            .ok_or_else(|| RosError::UnknownType(t.to_string()))?;
        self.message(spec)
    }

    fn message(&mut self, spec: &MsgSpec) -> RosResult<Value> {
        self.cur.enter(&spec.type_name)?;
        if spec.fields.is_empty() {
            self.cur.take(1)?;
        }
        let mut fields = Vec::with_capacity(spec.fields.len());
        for f in &spec.fields {
            fields.push((f.name.clone(), self.field(&f.ty)?));
        }
        self.cur.leave();
        Ok(Value::Struct(fields))
    }

    fn field(&mut self, ty: &FieldType) -> RosResult<Value> {
        let count = match ty.array {
            ArrayKind::Scalar => return self.base(&ty.base),
            ArrayKind::Fixed(n) => n,
            ArrayKind::Unbounded | ArrayKind::Bounded(_) => {
                let n = self.cur.u32()? as usize;
                if let ArrayKind::Bounded(max) = ty.array {
                    if n > max {
                        return Err(self
                            .cur
                            .error(format!("sequence of {n} elements; bound {max}")));
                    }
                }
                n
            }
        };
        let min_size = match &ty.base {
            BaseType::Primitive(p) => p.size(),
            BaseType::String(_) | BaseType::WString(_) => 4,
            BaseType::Msg(_) => 0,
        };
        self.check_count(count, min_size)?;
        let mut items = Vec::with_capacity(count.min(self.cur.buf.len() - self.cur.pos));
        for _ in 0..count {
            items.push(self.base(&ty.base)?);
        }
        Ok(Value::Array(items))
    }
}
