//! Walks of a file's data section, record by record: the scan of a file without a usable
//! summary, and the check of one with a summary. Both verify the data-section CRC of the
//! data-end record (when the writer stored one), find the messages outside chunks (unchunked
//! MCAP, as rosbag2's `fastwrite` preset writes it) and notice bytes after the end magic.

use mcap::records::{op, Record};

use super::format::{self, ChunkRef, FileIndex, Problem, RawRecord, MAGIC};
use super::metadata::Span;

/// Largest run of message records outside chunks read as one block, in bytes: such a run is
/// decoded and merged like a chunk, so this bounds what an unchunked file holds in memory.
pub(crate) const LOOSE_RUN_BYTES: u64 = 1 << 20;

/// Bytes walked between two releases of the walked pages from the resident set.
const RELEASE_BYTES: usize = 8 << 20;

/// How to walk a data section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Walk {
    /// The summary gave schemas, channels, chunks and counts: check the data-section CRC and
    /// add the runs of messages outside chunks; chunks are not decoded. Problems are errors.
    CheckSummary,
    /// No summary: decode every chunk for its schemas, channels and counts. The first problem
    /// is an error.
    Strict,
    /// As `Strict`, but a record or chunk that cannot be read is noted as damage and skipped,
    /// and the walk stops at the first record that cannot be framed (a truncated file).
    Tolerant,
}

/// A run of message records outside chunks being collected.
struct Run {
    offset: u64,
    end: u64,
    start: u64,
}

/// State of one walk.
struct Walker<'a> {
    buf: &'a [u8],
    how: Walk,
    crc: crc32fast::Hasher,
    run: Option<Run>,
    /// A chunk failed to decode (tolerant mode): a data-section CRC mismatch is then expected.
    chunk_damage: bool,
}

impl Walker<'_> {
    /// In tolerant mode notes `p` and returns `Ok`; otherwise returns it as the error.
    fn problem(&mut self, idx: &mut FileIndex, p: Problem) -> Result<(), Problem> {
        if self.how != Walk::Tolerant {
            return Err(p);
        }
        idx.damage.push(p);
        Ok(())
    }

    fn close_run(&mut self, idx: &mut FileIndex) {
        if let Some(r) = self.run.take() {
            idx.chunks.push(ChunkRef {
                offset: r.offset,
                start: r.start,
                loose_end: Some(r.end),
            });
        }
    }

    /// A message record outside any chunk: joins the open run (or starts one).
    fn loose_message(
        &mut self,
        idx: &mut FileIndex,
        rec: &RawRecord<'_>,
        at: usize,
    ) -> Result<(), Problem> {
        let header = match format::parse(rec, at) {
            Ok(Record::Message { header, .. }) => header,
            Ok(_) => return Ok(()),
            Err(p) => {
                self.close_run(idx);
                return self.problem(idx, p);
            }
        };
        if self.how != Walk::CheckSummary {
            *idx.counts.entry(header.channel_id).or_default() += 1;
            idx.span.add(header.log_time, header.log_time, 1);
        }
        let run = self.run.get_or_insert(Run {
            offset: at as u64,
            end: at as u64,
            start: header.log_time,
        });
        run.end = rec.next as u64;
        run.start = run.start.min(header.log_time);
        if run.end - run.offset >= LOOSE_RUN_BYTES {
            self.close_run(idx);
        }
        Ok(())
    }

    /// A chunk record: decoded for its schemas, channels and counts (not when checking a
    /// summary, which indexes the chunks).
    fn chunk(&mut self, idx: &mut FileIndex, at: usize) -> Result<(), Problem> {
        if self.how == Walk::CheckSummary {
            return Ok(());
        }
        let chunk = match format::decode_chunk(self.buf, at as u64) {
            Ok(c) => c,
            Err(p) => {
                self.chunk_damage = true;
                return self.problem(idx, p);
            }
        };
        idx.schemas.extend(chunk.schemas);
        idx.channels.extend(chunk.channels);
        let mut span = Span::default();
        for (h, _) in &chunk.messages {
            *idx.counts.entry(h.channel_id).or_default() += 1;
            span.add(h.log_time, h.log_time, 1);
        }
        if let Some((start, end)) = span.bounds {
            idx.span.add(start, end, span.count);
            idx.chunks.push(ChunkRef::chunk(at as u64, start));
        }
        Ok(())
    }

    /// A schema, channel or metadata record outside chunks.
    fn definition(
        &mut self,
        idx: &mut FileIndex,
        rec: &RawRecord<'_>,
        at: usize,
    ) -> Result<(), Problem> {
        if self.how == Walk::CheckSummary {
            return Ok(());
        }
        match format::parse(rec, at) {
            Ok(Record::Schema { header, data }) => {
                let (id, s) = format::schema_def(header, &data, at as u64)?;
                idx.schemas.insert(id, s);
            }
            Ok(Record::Channel(c)) => {
                let (id, c) = format::channel_def(c, at as u64);
                idx.channels.insert(id, c);
            }
            Ok(Record::Metadata(md)) => format::add_metadata(idx, md),
            Ok(_) => {}
            Err(p) => return self.problem(idx, p),
        }
        Ok(())
    }

    /// The data-end record at `at`: its CRC against the bytes walked, then the end of the file.
    fn data_end(
        &mut self,
        idx: &mut FileIndex,
        rec: &RawRecord<'_>,
        at: usize,
    ) -> Result<(), Problem> {
        let stored = match format::parse(rec, at) {
            Ok(Record::DataEnd(d)) => d.data_section_crc,
            Ok(_) => 0,
            Err(p) => return self.problem(idx, p),
        };
        let computed = self.crc.clone().finalize();
        if stored != 0 && stored != computed {
            let crc =
                format!("data section CRC mismatch (stored {stored:08x}, computed {computed:08x})");
            // Metadata records have no CRC of their own: after a mismatch
            // they may be damaged (even when a failed chunk explains it),
            // so none comes out of a tolerant read as if it were intact.
            let dropped = match self.how {
                Walk::Tolerant => dropped_metadata(idx),
                _ => String::new(),
            };
            match self.how {
                // A failed chunk explains the mismatch, and is noted already.
                Walk::Tolerant if self.chunk_damage => {
                    if !dropped.is_empty() {
                        idx.damage.push((at as u64, format!("{crc}: {dropped}")));
                    }
                }
                Walk::Tolerant => idx.damage.push((
                    at as u64,
                    format!("{crc}: a record outside the chunks (metadata, schema, channel, index) is damaged; schemas and channels were kept as read{}{dropped}", if dropped.is_empty() { "" } else { ", " }),
                )),
                Walk::Strict => {
                    return Err((
                        at as u64,
                        format!("{crc}: a record outside the chunks (metadata, schema, channel, index) is damaged; `recover` salvages the file"),
                    ))
                }
                Walk::CheckSummary => return Err(self.locate(idx, at, &crc)),
            }
        }
        if let Some(end) = end_of_file(self.buf, rec.next) {
            if end < self.buf.len() {
                let p = (
                    end as u64,
                    format!(
                        "{} bytes after the end of the MCAP file (another file appended?) were not read",
                        self.buf.len() - end
                    ),
                );
                self.problem(idx, p)?;
            }
        }
        Ok(())
    }

    /// The error for a data-section CRC mismatch of a file indexed by its summary: the first
    /// chunk failing its own CRC, or else a record outside the chunks.
    fn locate(&self, idx: &FileIndex, data_end: usize, crc: &str) -> Problem {
        let chunks = idx.chunks.iter().filter(|c| c.loose_end.is_none());
        for c in chunks {
            if let Err((o, r)) = format::decode_chunk(self.buf, c.offset) {
                return (
                    o,
                    format!("{r} ({crc}); `recover` salvages the other chunks"),
                );
            }
        }
        (
            data_end as u64,
            format!("{crc}: a record outside the chunks (metadata, schema, channel, index) is damaged; `recover` salvages the file"),
        )
    }
}

/// Where the file ends: after the footer following the data-end record (walking the summary
/// records from `from`) and the end magic. `None` when that cannot be framed (the summary is
/// not needed by a walk, and its own reader reports a damaged one).
fn end_of_file(buf: &[u8], mut at: usize) -> Option<usize> {
    loop {
        let rec = format::record_at(buf, at).ok()?;
        if rec.op == op::FOOTER {
            return buf[rec.next..]
                .starts_with(MAGIC)
                .then_some(rec.next + MAGIC.len());
        }
        at = rec.next;
    }
}

/// Walks the data section of `buf` (a file whose header was checked) into `idx`, as `how`
/// says. `release(offset, len)` is called for the walked bytes, a few MB at a time, so that
/// their pages can leave the resident set.
pub(crate) fn walk(
    buf: &[u8],
    idx: &mut FileIndex,
    how: Walk,
    release: &mut dyn FnMut(usize, usize),
) -> Result<(), Problem> {
    let mut w = Walker {
        buf,
        how,
        crc: crc32fast::Hasher::new(),
        run: None,
        chunk_damage: false,
    };
    let mut at = MAGIC.len();
    w.crc.update(&buf[..at]);
    let mut released = 0;
    let result = loop {
        if at >= buf.len() {
            let p = (
                at as u64,
                "file ends without a data-end record (truncated)".to_string(),
            );
            break w.problem(idx, p);
        }
        let rec = match format::record_at(buf, at) {
            Ok(r) => r,
            Err(p) => break w.problem(idx, p),
        };
        if rec.op == op::DATA_END {
            w.close_run(idx);
            break w.data_end(idx, &rec, at);
        }
        if rec.op == op::FOOTER {
            break Ok(());
        }
        w.crc.update(&buf[at..rec.next]);
        let step = match rec.op {
            op::MESSAGE => w.loose_message(idx, &rec, at),
            // Records that may sit between the messages of a run.
            op::SCHEMA | op::CHANNEL => w.definition(idx, &rec, at),
            other => {
                w.close_run(idx);
                match other {
                    op::CHUNK => w.chunk(idx, at),
                    op::METADATA => w.definition(idx, &rec, at),
                    _ => Ok(()),
                }
            }
        };
        if let Err(p) = step {
            break Err(p);
        }
        at = rec.next;
        if at - released >= RELEASE_BYTES {
            release(released, at - released);
            released = at;
        }
    };
    w.close_run(idx);
    release(released, at.min(buf.len()) - released);
    result
}

/// Scans the data section of a file without a usable summary into a new index.
pub(crate) fn scan(
    buf: &[u8],
    profile: String,
    tolerant: bool,
    release: &mut dyn FnMut(usize, usize),
) -> Result<FileIndex, Problem> {
    let mut idx = FileIndex {
        profile,
        ..FileIndex::default()
    };
    let how = if tolerant {
        Walk::Tolerant
    } else {
        Walk::Strict
    };
    walk(buf, &mut idx, how, release)?;
    Ok(idx)
}

/// Drops the metadata records of `idx` (after a data-section CRC mismatch)
/// and says which, or "" when it had none.
fn dropped_metadata(idx: &mut FileIndex) -> String {
    // (The rosbag2 record is rewritten by every writer: not worth a word.)
    let names: Vec<String> = std::mem::take(&mut idx.metadata)
        .into_keys()
        .filter(|n| n != super::ROSBAG2_METADATA_RECORD)
        .map(|n| format!("`{}`", crate::snippet::snippet(&n, 64)))
        .collect();
    if names.is_empty() {
        return String::new();
    }
    format!(
        "the metadata records {} were dropped (no CRC of their own vouches for them)",
        names.join(", ")
    )
}
