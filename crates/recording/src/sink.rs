//! What [`super::BagWriter`] writes into: a file that counts its bytes (for
//! splitting by size), and the check of a payload's CDR header.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// Why [`super::BagWriter::write`] refuses `payload`, `None` when it takes it: a payload must start
/// with a 4-byte CDR encapsulation header.
pub(crate) fn payload_problem(payload: &[u8]) -> Option<String> {
    (payload.len() < 4 || payload[0] != 0).then(|| {
        format!(
            "payload must start with a 4-byte CDR encapsulation header (00 01 00 00), got {:02x?}",
            &payload[..payload.len().min(4)]
        )
    })
}

/// A file that tracks how many bytes it holds (for splitting by size).
pub(crate) struct SizedFile {
    pub(crate) inner: BufWriter<File>,
    pub(crate) pos: u64,
    pub(crate) len: Arc<AtomicU64>,
}

impl Write for SizedFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.pos += n as u64;
        self.len.fetch_max(self.pos, Ordering::Relaxed);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

impl Seek for SizedFile {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        self.pos = self.inner.seek(to)?;
        Ok(self.pos)
    }
}
