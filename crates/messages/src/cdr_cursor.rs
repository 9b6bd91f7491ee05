//! The read position in a CDR body shared by the schema-driven decoder
//! ([`super::cdr_decode`]) and the field-path extractor
//! ([`super::cdr_extract`]): alignment relative to the body start, bounds
//! checks, byte order, nesting depth, and errors naming the offset.

use super::{RosError, RosResult};

/// Nesting deeper than this is taken as a malformed (recursive) set.
pub(crate) const MAX_DEPTH: usize = 64;

pub(crate) struct Cursor<'a> {
    /// `pkg/Type` of the outermost message, for errors.
    pub root: &'a str,
    pub buf: &'a [u8],
    pub pos: usize,
    pub little: bool,
    pub depth: usize,
}

impl<'a> Cursor<'a> {
    pub fn new(root: &'a str, buf: &'a [u8], little: bool) -> Self {
        Cursor {
            root,
            buf,
            pos: 0,
            little,
            depth: 0,
        }
    }

    pub fn error(&self, reason: impl Into<String>) -> RosError {
        RosError::Decode {
            type_name: self.root.to_owned(),
            offset: self.pos,
            reason: reason.into(),
        }
    }

    pub fn align(&mut self, n: usize) -> RosResult<()> {
        let aligned = self.pos.div_ceil(n) * n;
        if aligned > self.buf.len() {
            return Err(self.error(format!(
                "the body ends ({} bytes) inside the padding before a {n}-byte value",
                self.buf.len()
            )));
        }
        self.pos = aligned;
        Ok(())
    }

    pub fn take(&mut self, n: usize) -> RosResult<&'a [u8]> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.buf.len());
        match end {
            Some(end) => {
                let bytes = &self.buf[self.pos..end];
                self.pos = end;
                Ok(bytes)
            }
            None => Err(self.error(format!(
                "needs {n} more byte(s), the body has {} left",
                self.buf.len() - self.pos
            ))),
        }
    }

    /// N aligned bytes in little-endian order.
    pub fn fixed<const N: usize>(&mut self) -> RosResult<[u8; N]> {
        self.align(N)?;
        let mut bytes: [u8; N] = self.take(N)?.try_into().unwrap_or([0; N]);
        if !self.little {
            bytes.reverse();
        }
        Ok(bytes)
    }

    pub fn u32(&mut self) -> RosResult<u32> {
        self.fixed::<4>().map(u32::from_le_bytes)
    }

    /// One level deeper into `what`; fails beyond [`MAX_DEPTH`].
    pub fn enter(&mut self, what: &dyn std::fmt::Display) -> RosResult<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error(format!("nesting deeper than {MAX_DEPTH} levels at {what}")));
        }
        Ok(())
    }

    pub fn leave(&mut self) {
        self.depth -= 1;
    }
}
