//! CDR payloads as DDS and MCAP carry them: a 4-byte encapsulation header
//! (representation identifier CDR_LE `00 01` or CDR_BE `00 00`, then 2 bytes
//! of options) followed by the plain (XCDR1) CDR body, via the `cdr-encoding`
//! crate that RustDDS uses.

use byteorder::{BigEndian, LittleEndian};
use serde::{de::DeserializeOwned, Serialize};

use super::{RosError, RosResult};

/// Encapsulation header of a little-endian CDR payload (what this crate writes).
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];
/// Encapsulation header of a big-endian CDR payload (accepted when reading).
pub const CDR_BE_HEADER: [u8; 4] = [0x00, 0x00, 0x00, 0x00];

/// At most this many bytes may follow the body when the writer does not say how many
/// padding bytes it appended (options 0, as RTPS 2.3 writers and RustDDS send: RTPS pads
/// payloads to 4 bytes).
pub(crate) const MAX_TRAILING_PADDING: usize = 3;

/// Byte order of a CDR body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endian {
    /// Little-endian (representation identifier `00 01`).
    Little,
    /// Big-endian (representation identifier `00 00`).
    Big,
}

/// The body of a payload: its byte order, the bytes, and whether its end is exact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Body<'a> {
    pub endian: Endian,
    /// The CDR body, announced padding removed.
    pub bytes: &'a [u8],
    /// The writer announced its padding (XTypes 1.3 §7.6.3.1.2: the low 2 bits of the
    /// options' second byte count the padding bytes), so the message must use the body
    /// exactly; otherwise up to [`MAX_TRAILING_PADDING`] bytes may follow it.
    pub exact: bool,
}

/// The body of a payload (4-byte encapsulation header, then the CDR body). Accepts plain
/// CDR only (XCDR2 and parameter-list encodings are rejected). Padding announced in the
/// options is removed when it was appended (the payload a multiple of 4 bytes long); a
/// payload that does not end on 4 bytes must lack exactly the announced padding. So a
/// message cut by 1–3 bytes and zero-padded back to the same length (which decodes as
/// valid without the padding bits) no longer decodes.
pub fn split_payload(payload: &[u8]) -> RosResult<Body<'_>> {
    if payload.len() < 4 {
        return Err(RosError::Payload(format!(
            "{} byte(s); accepted at least the 4-byte encapsulation header",
            payload.len()
        )));
    }
    let endian = match [payload[0], payload[1]] {
        [0x00, 0x01] => Endian::Little,
        [0x00, 0x00] => Endian::Big,
        [a, b] => {
            let accepted = "accepted 00 01 (CDR_LE) or 00 00 (CDR_BE)";
            let reason = format!("representation identifier {a:02x} {b:02x}; {accepted}");
            return Err(RosError::Payload(reason));
        }
    };
    let body = &payload[4..];
    let pad = usize::from(payload[3] & 0b11);
    if pad == 0 {
        return Ok(Body {
            endian,
            bytes: body,
            exact: false,
        });
    }
    let bytes = if payload.len().is_multiple_of(4) {
        body.len()
            .checked_sub(pad)
            .map(|n| &body[..n])
            .ok_or_else(|| {
                RosError::Payload(format!(
                    "{pad} padding byte(s) announced after a body of {} byte(s)",
                    body.len()
                ))
            })?
    } else if (payload.len() + pad).is_multiple_of(4) {
        body
    } else {
        return Err(RosError::Payload(format!(
            "{pad} padding byte(s) announced, but a payload of {} bytes needs {}; \
             accepted the padding to the next multiple of 4",
            payload.len(),
            (4 - payload.len() % 4) % 4
        )));
    };
    Ok(Body {
        endian,
        bytes,
        exact: true,
    })
}

/// The CDR payload of a message: [`CDR_LE_HEADER`] then the little-endian
/// CDR body. Fails only for values CDR cannot carry (maps, enums with data,
/// sequences longer than u32::MAX).
pub fn to_cdr_payload<T: Serialize>(value: &T) -> RosResult<Vec<u8>> {
    let mut out = Vec::with_capacity(64);
    out.extend_from_slice(&CDR_LE_HEADER);
    // The serializer counts its own bytes, so alignment is relative to the
    // body start, as CDR requires.
    cdr_encoding::to_writer::<T, LittleEndian, _>(&mut out, value)
        .map_err(|e| RosError::Cdr(e.to_string()))?;
    Ok(out)
}

/// A message from its CDR payload (either byte order). Fails on a missing or
/// unknown encapsulation header, a body that does not decode as `T`, or bytes left over
/// after it (more than 3 when the padding is not announced: a sign of a type mismatch).
pub fn from_cdr_payload<T: DeserializeOwned>(payload: &[u8]) -> RosResult<T> {
    let body = split_payload(payload)?;
    let (value, used) = match body.endian {
        Endian::Little => cdr_encoding::from_bytes::<T, LittleEndian>(body.bytes),
        Endian::Big => cdr_encoding::from_bytes::<T, BigEndian>(body.bytes),
    }
    .map_err(|e| RosError::Cdr(e.to_string()))?;
    check_trailing(&body, used).map_err(RosError::Cdr)?;
    Ok(value)
}

/// Checks that the message of `used` bytes ends the body: exactly when the padding was
/// announced, else with at most [`MAX_TRAILING_PADDING`] bytes after it.
pub(crate) fn check_trailing(body: &Body<'_>, used: usize) -> Result<(), String> {
    let left = body.bytes.len() - used;
    let allowed = if body.exact { 0 } else { MAX_TRAILING_PADDING };
    if left > allowed {
        Err(format!(
            "{left} byte(s) left after the message ({used} of {} used); accepted at most \
             {allowed} byte(s) of padding",
            body.bytes.len()
        ))
    } else {
        Ok(())
    }
}
