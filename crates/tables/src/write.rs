//! Parquet files of record batches.

use std::fs::File;
use std::path::Path;

use arrow_array::RecordBatch;
use arrow_ipc::writer::StreamWriter;
use gearnoise_core::error::{Error, Result};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::properties::WriterProperties;

/// Fails early, before a long run, when `path` cannot be a new file: its
/// folder is missing or it names a folder. (`option` names the flag.)
pub fn check_destination(option: &str, path: &Path) -> Result<()> {
    let fail = |reason: &str| Err(Error::file(option, path.display().to_string(), reason));
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !folder.is_dir() {
        return fail("its folder does not exist");
    }
    if path.is_dir() {
        return fail("is a folder: accepted a file path");
    }
    Ok(())
}

/// Writes `batch` to `path` (replacing it) as one zstd-compressed Parquet
/// file; the Arrow schema, field units included, is kept in its metadata.
/// `option` names the flag in errors (`--parquet`).
pub fn write_parquet(option: &str, path: &Path, batch: &RecordBatch) -> Result<()> {
    let shown = path.display().to_string();
    let fail = |e: &dyn std::fmt::Display| Error::file(option, &shown, e);
    let file = File::create(path).map_err(|e| fail(&e))?;
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::default()))
        .build();
    let mut writer =
        ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(|e| fail(&e))?;
    writer.write(batch).map_err(|e| fail(&e))?;
    writer.close().map_err(|e| fail(&e))?;
    Ok(())
}

/// `batch` as an Arrow IPC stream (schema, field metadata and the one batch,
/// uncompressed): the exact buffers, which `pyarrow.ipc.open_stream` reads
/// back bit for bit (the Python package hands tables over this way).
pub fn ipc_stream(batch: &RecordBatch) -> Result<Vec<u8>> {
    let fail = |e: arrow_schema::ArrowError| Error::Unsupported(format!("Arrow IPC: {e}"));
    let mut out = Vec::new();
    let mut writer = StreamWriter::try_new(&mut out, &batch.schema()).map_err(fail)?;
    writer.write(batch).map_err(fail)?;
    writer.finish().map_err(fail)?;
    drop(writer);
    Ok(out)
}
