//! The predicted stream of `gearnoise compare --replay`, by replaying the model on
//! the recorded run ([`super::replay::replay_bag`]): the fresh `VibrationBlock`
//! outputs, with the field picked by the same path extractor as a recorded stream.
//! It lives here, above `compare`, and reaches the comparison as the
//! [`crate::compare::Replay::predict`] of its options, so `compare` needs no session.

use std::path::Path;

use super::replay::replay_bag;
use super::Output;
use crate::compare::signal::{RawStream, StreamSpec};
use crate::compare::CompareError;
use crate::config::ParamSet;
use crate::messages::types::VIBRATION_BLOCK;
use crate::messages::{to_cdr_payload, Extractor, MsgSet, Shape};

/// Replays the bag at `path` with `params` and returns `field` of every
/// vibration block (e.g. `accel_px`), named `replay:<field>`.
pub fn replayed_stream(
    path: &Path,
    params: &ParamSet,
    field: &str,
) -> Result<RawStream, CompareError> {
    let name = format!("replay:{field}");
    let spec = StreamSpec {
        topic: "replay".into(),
        field: field.to_owned(),
    };
    let field_error = |reason: String| CompareError::Field {
        stream: name.clone(),
        reason,
    };
    let set = MsgSet::embedded().map_err(|e| field_error(e.to_string()))?;
    let extractor = Extractor::new(set, &VIBRATION_BLOCK.short_name(), &[field])
        .map_err(|e| field_error(e.to_string()))?;
    if extractor.shapes()[0] != Shape::Array {
        return Err(field_error(format!(
            "`{field}` is one number per block; accepted a sample array such as accel_px"
        )));
    }
    let mut stream = RawStream {
        name: name.clone(),
        ..RawStream::default()
    };
    let mut failure = None;
    let mut out = vec![Vec::new()];
    replay_bag(
        path,
        None,
        params,
        |e| {
            let Output::Vibration(block) = &e.output else {
                return;
            };
            out[0].clear();
            let extracted = to_cdr_payload(block)
                .map_err(|e| e.to_string())
                .and_then(|p| extractor.extract(&p, &mut out).map_err(|e| e.to_string()));
            if let Err(e) = extracted {
                failure.get_or_insert(e);
                return;
            }
            let start = stream.values.len();
            stream.values.extend_from_slice(&out[0]);
            stream.pieces.push((
                block.header.stamp.as_nanos(),
                Some(block.sample_rate_hz),
                start,
                out[0].len(),
            ));
        },
        |_, _| {},
    )?;
    if let Some(e) = failure {
        return Err(field_error(e));
    }
    if stream.values.is_empty() {
        return Err(CompareError::Topic {
            stream: spec.to_string(),
            reason: "the replay produced no vibration blocks".into(),
        });
    }
    Ok(stream)
}
