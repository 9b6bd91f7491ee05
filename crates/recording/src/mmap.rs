//! Read-only memory maps of bag files (the unsafe call lives in the
//! `mapped_file` crate of this workspace, so this crate forbids unsafe code).

use std::path::Path;

pub(crate) use mapped_file::Mmap;

use crate::error::{RecordingError, Result};

/// Maps `path` read-only; an empty file yields `None`.
///
/// Files are only ever read through the map; a file truncated by another process while mapped
/// would raise SIGBUS, which is why bags are not read while they are being written (a live
/// recording is read through its own writer, never through a map).
pub(crate) fn map(path: &Path) -> Result<Option<Mmap>> {
    mapped_file::map(path)
        .map_err(|e| RecordingError::new(path, None, format!("cannot memory-map: {e}")))
}

/// Drops the pages of `len` bytes at `offset` from the resident set (they are
/// re-read from the file if touched again): see `mapped_file::release`.
pub(crate) fn release(map: &Mmap, offset: u64, len: u64) {
    if let (Ok(o), Ok(l)) = (usize::try_from(offset), usize::try_from(len)) {
        mapped_file::release(map, o, l);
    }
}
