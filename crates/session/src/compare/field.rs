//! [`FieldReader`]: one numeric field of a message type read out of CDR
//! payloads by its dotted path, with the stamp and block sample rate that go
//! with it (the same reading for a bag's messages and for the node's live
//! subscription).

use super::signal::{Request, StreamSpec};
use super::CompareError;
use crate::messages::{Extractor, MsgSet, Shape};

/// The field a block's sample rate is read from, when the type has it.
pub const RATE_FIELD: &str = "sample_rate_hz";

/// One numeric field read out of CDR payloads of one message type, with the
/// stamp and block sample rate that go with it (the same reading for a bag's
/// messages and for the node's live subscription).
#[derive(Debug, Clone)]
pub struct FieldReader {
    spec: StreamSpec,
    type_name: String,
    extractor: Extractor,
    has_stamp: bool,
    has_rate: bool,
    shape: Shape,
    scale: f64,
    sample_rate_hz: Option<f64>,
    scratch: Vec<Vec<f64>>,
    /// The last block's own `sample_rate_hz`, when the given rate replaced a different one.
    replaced: Option<f64>,
}

/// What one message holds of a [`FieldReader`]'s field.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// `header.stamp`, ns (None when the type has no header).
    pub stamp: Option<i64>,
    /// Sample rate of the block, Hz (None for a scalar field).
    pub rate: Option<f64>,
    /// The values, already scaled.
    pub values: Vec<f64>,
}

fn field_error(spec: &StreamSpec, reason: impl Into<String>) -> CompareError {
    CompareError::Field {
        stream: spec.to_string(),
        reason: reason.into(),
    }
}

impl FieldReader {
    /// A reader of `req`'s field from messages of `type_name`, whose
    /// `ros2msg` schema text is `schema_text`. `rate_hint` names where a
    /// missing sample rate is given (an option or a parameter).
    pub fn new(
        type_name: &str,
        schema_text: &str,
        req: &Request,
        rate_hint: &str,
    ) -> Result<FieldReader, CompareError> {
        let set = MsgSet::from_ros2msg_schema(type_name, schema_text)
            .map_err(|e| field_error(&req.spec, format!("schema of {type_name}: {e}")))?;
        let spec = set
            .get(type_name)
            .ok_or_else(|| field_error(&req.spec, format!("no definition of {type_name}")))?;
        let has_stamp = spec.field("header").is_some_and(
            |f| matches!(&f.ty.base, crate::messages::msg_schema::BaseType::Msg(t) if t.name == "Header"),
        );
        let has_rate = spec.field(RATE_FIELD).is_some();
        let mut paths = vec![req.spec.field.as_str()];
        if has_stamp {
            paths.extend(["header.stamp.sec", "header.stamp.nanosec"]);
        }
        if has_rate {
            paths.push(RATE_FIELD);
        }
        let extractor = Extractor::new(&set, type_name, &paths)
            .map_err(|e| field_error(&req.spec, e.to_string()))?;
        let shape = extractor.shapes()[0];
        if shape == Shape::Array && !has_rate && req.sampling.sample_rate_hz.is_none() {
            return Err(field_error(
                &req.spec,
                format!(
                    "`{}` is an array and {type_name} has no `{RATE_FIELD}` field; give its sample rate ({rate_hint})",
                    req.spec.field
                ),
            ));
        }
        Ok(FieldReader {
            spec: req.spec.clone(),
            type_name: type_name.to_owned(),
            extractor,
            has_stamp,
            has_rate,
            shape,
            scale: req.scaling.scale,
            sample_rate_hz: req.sampling.sample_rate_hz,
            scratch: vec![Vec::new(); 4],
            replaced: None,
        })
    }

    /// The message type read.
    pub fn type_name(&self) -> &str {
        &self.type_name
    }

    /// Whether the field is one value per message or a block.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// The own `sample_rate_hz` of the block last read, Hz, when the given
    /// sample rate replaced it with a different one (by more than 1e-6):
    /// levels and times follow the given rate, which the caller reports.
    pub fn replaced_rate(&self) -> Option<f64> {
        self.replaced
    }

    /// Reads one CDR payload.
    pub fn read(&mut self, payload: &[u8]) -> Result<Piece, CompareError> {
        self.scratch.iter_mut().for_each(Vec::clear);
        self.replaced = None;
        self.extractor
            .extract(payload, &mut self.scratch)
            .map_err(|e| field_error(&self.spec, e.to_string()))?;
        // sec (int32) and nanosec (uint32) are exact in f64.
        let stamp = self
            .has_stamp
            .then(|| self.scratch[1][0] as i64 * 1_000_000_000 + self.scratch[2][0] as i64);
        let rate = match self.shape {
            Shape::Scalar => None,
            Shape::Array => {
                let rate_slot = if self.has_stamp { 3 } else { 1 };
                let own = self.has_rate.then(|| self.scratch[rate_slot][0]);
                self.replaced = own.filter(|own| {
                    self.sample_rate_hz.is_some_and(|given| {
                        let off = (own / given - 1.0).abs();
                        off.is_nan() || off > 1e-6
                    })
                });
                let (low, high) = super::SAMPLE_RATE_RANGE_HZ;
                match self.sample_rate_hz.or(own) {
                    Some(r) if (low..=high).contains(&r) => Some(r),
                    r => {
                        let r = r.map_or("none".into(), super::short_number);
                        return Err(field_error(
                            &self.spec,
                            format!(
                                "block {RATE_FIELD} {r} Hz; {}",
                                super::accepted_range((low, high), "Hz")
                            ),
                        ));
                    }
                }
            }
        };
        let s = self.scale;
        Ok(Piece {
            stamp,
            rate,
            values: self.scratch[0].iter().map(|v| v * s).collect(),
        })
    }
}
