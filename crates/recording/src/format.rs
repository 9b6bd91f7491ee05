//! MCAP records at known offsets: framing, the summary, and decoding of chunks (with their CRC
//! checked) and of runs of messages outside chunks. The walks of the data section are in
//! [`super::scan`].
//!
//! The mcap crate parses each record body ([`mcap::parse_record`]) and decompresses and
//! CRC-checks chunks ([`mcap::sans_io::LinearReader`], fed from the memory map); the framing (opcode, length, body) is done
//! here so that every error can name the byte offset where it was found, and so that a scan can
//! stop cleanly at the last complete record of a truncated file.

use std::collections::BTreeMap;

use mcap::records::{op, Record};

use super::metadata::Span;

/// A problem at a byte offset of a file.
pub(crate) type Problem = (u64, String);

/// MCAP magic bytes.
pub(crate) const MAGIC: &[u8] = mcap::MAGIC;
/// Largest uncompressed chunk accepted (a corrupt size field must not allocate without bound).
pub(crate) const MAX_CHUNK_BYTES: u64 = 1 << 30;
/// Footer record: opcode, length, summary_start, summary_offset_start, summary_crc.
const FOOTER_LEN: usize = 1 + 8 + 8 + 8 + 4;

/// One framed record: its offset, opcode and body.
pub(crate) struct RawRecord<'a> {
    pub op: u8,
    pub body: &'a [u8],
    /// Offset of the record following this one.
    pub next: usize,
}

/// Frames the record starting at `offset`.
pub(crate) fn record_at(buf: &[u8], offset: usize) -> Result<RawRecord<'_>, Problem> {
    let at = offset as u64;
    let rest = buf.len().saturating_sub(offset);
    if rest < 9 {
        return Err((
            at,
            format!("record header cut off ({rest} of 9 bytes left)"),
        ));
    }
    let op = buf[offset];
    let mut len8 = [0u8; 8];
    len8.copy_from_slice(&buf[offset + 1..offset + 9]);
    let len = u64::from_le_bytes(len8);
    if op == op::CHUNK && len == u64::MAX {
        return Err((
            at,
            "unfinished chunk (placeholder header: the writer stopped before closing it)".into(),
        ));
    }
    if len > (rest - 9) as u64 {
        return Err((
            at,
            format!(
                "record 0x{op:02x} declares {len} bytes but only {} remain (file truncated?)",
                rest - 9
            ),
        ));
    }
    let end = offset + 9 + len as usize;
    Ok(RawRecord {
        op,
        body: &buf[offset + 9..end],
        next: end,
    })
}

/// Parses a framed record with the mcap crate.
pub(crate) fn parse(rec: &RawRecord<'_>, offset: usize) -> Result<Record<'static>, Problem> {
    parse_body(rec.op, rec.body)
        .map(|r| r.into_owned())
        .map_err(|e| (offset as u64, format!("record 0x{:02x}: {e}", rec.op)))
}

/// [`mcap::parse_record`], with the one check it lacks made first: mcap 0.26 slices an
/// attachment's body up to its last 4 bytes (the crc) before checking that 4 bytes follow the
/// `data_len` field, and panics on a body that ends sooner (a crasher found by libFuzzer,
/// kept in tests/fuzz/regressions).
fn parse_body(opcode: u8, body: &[u8]) -> Result<Record<'_>, String> {
    if opcode == op::ATTACHMENT {
        let u32_at = |at: usize| {
            let bytes = body.get(at..at.checked_add(4)?)?;
            Some(u32::from_le_bytes(bytes.try_into().ok()?) as usize)
        };
        // log_time, create_time (8 bytes each), then the name and media_type strings (a u32
        // length and the bytes), then data_len (u64). A body too short for these is the mcap
        // crate's own error.
        let name_at = 16;
        let media_type_at = u32_at(name_at).map(|n| name_at.saturating_add(4).saturating_add(n));
        let data_len_at = media_type_at.and_then(|at| Some(at.saturating_add(4 + u32_at(at)?)));
        if let Some(data_at) = data_len_at.map(|at| at.saturating_add(8)) {
            if data_at <= body.len() && body.len() - data_at < 4 {
                return Err(format!(
                    "attachment record: {} byte(s) after its data_len field, at least 4 needed \
                     (data_len bytes of data, then the 4-byte crc)",
                    body.len() - data_at
                ));
            }
        }
    }
    mcap::parse_record(opcode, body).map_err(|e| e.to_string())
}

/// A schema record.
#[derive(Debug, Clone)]
pub(crate) struct SchemaDef {
    pub name: String,
    pub encoding: String,
    pub text: String,
    /// Where the record was found (the enclosing chunk for schemas inside chunks).
    pub offset: u64,
}

/// A channel record.
#[derive(Debug, Clone)]
pub(crate) struct ChannelDef {
    pub schema_id: u16,
    pub topic: String,
    pub message_encoding: String,
    pub metadata: BTreeMap<String, String>,
    pub offset: u64,
}

/// A block of messages read as a unit: a chunk record, or a run of message records outside
/// chunks (an unchunked file), and the first log time of its messages.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChunkRef {
    /// Offset of the chunk record, or of the run's first record.
    pub offset: u64,
    /// Smallest log time in the block, ns.
    pub start: u64,
    /// `Some(end)`: a run of records outside chunks, from `offset` to `end` (exclusive).
    pub loose_end: Option<u64>,
}

impl ChunkRef {
    /// A chunk record at `offset`.
    pub fn chunk(offset: u64, start: u64) -> Self {
        ChunkRef {
            offset,
            start,
            loose_end: None,
        }
    }

    /// Bytes of the file the block occupies (0 when it cannot be framed).
    pub fn len_in(&self, buf: &[u8]) -> u64 {
        match self.loose_end {
            Some(end) => end.saturating_sub(self.offset),
            None => usize::try_from(self.offset)
                .ok()
                .and_then(|at| record_at(buf, at).ok().map(|r| (r.next - at) as u64))
                .unwrap_or(0),
        }
    }
}

/// What a file holds: from its summary, or from a linear scan.
#[derive(Debug, Default)]
pub(crate) struct FileIndex {
    pub profile: String,
    pub schemas: BTreeMap<u16, SchemaDef>,
    pub channels: BTreeMap<u16, ChannelDef>,
    pub chunks: Vec<ChunkRef>,
    /// Messages per channel.
    pub counts: BTreeMap<u16, u64>,
    /// Metadata records by name (the first of each name).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Span of all messages.
    pub span: Span,
    /// True when the summary was used (no scan).
    pub from_summary: bool,
    /// Problems skipped over (tolerant mode only).
    pub damage: Vec<Problem>,
}

/// A decoded chunk.
pub(crate) struct DecodedChunk {
    pub schemas: Vec<(u16, SchemaDef)>,
    pub channels: Vec<(u16, ChannelDef)>,
    pub messages: Vec<(mcap::records::MessageHeader, Vec<u8>)>,
}

pub(crate) fn schema_def(
    header: mcap::records::SchemaHeader,
    data: &[u8],
    offset: u64,
) -> Result<(u16, SchemaDef), Problem> {
    let text = String::from_utf8(data.to_vec()).map_err(|_| {
        (
            offset,
            format!("schema {} `{}`: text is not UTF-8", header.id, header.name),
        )
    })?;
    Ok((
        header.id,
        SchemaDef {
            name: header.name,
            encoding: header.encoding,
            text,
            offset,
        },
    ))
}

pub(crate) fn channel_def(c: mcap::records::Channel, offset: u64) -> (u16, ChannelDef) {
    (
        c.id,
        ChannelDef {
            schema_id: c.schema_id,
            topic: c.topic,
            message_encoding: c.message_encoding,
            metadata: c.metadata,
            offset,
        },
    )
}

/// Decodes a block: [`decode_chunk`] or [`decode_loose`].
pub(crate) fn decode_block(buf: &[u8], block: ChunkRef) -> Result<DecodedChunk, Problem> {
    match block.loose_end {
        Some(end) => decode_loose(buf, block.offset, end),
        None => decode_chunk(buf, block.offset),
    }
}

/// The message records of the run of records outside chunks from `offset` to `end`; other
/// records in it (schemas, channels: indexed when the file was opened) are skipped.
pub(crate) fn decode_loose(buf: &[u8], offset: u64, end: u64) -> Result<DecodedChunk, Problem> {
    let range = |o: u64| usize::try_from(o).map_err(|_| (o, "offset out of range".to_string()));
    let (mut at, end) = (range(offset)?, range(end)?.min(buf.len()));
    let mut out = DecodedChunk {
        schemas: Vec::new(),
        channels: Vec::new(),
        messages: Vec::new(),
    };
    while at < end {
        let rec = record_at(&buf[..end], at)?;
        if rec.op == op::MESSAGE {
            if let Record::Message { header, data } = parse(&rec, at)? {
                out.messages.push((header, data.into_owned()));
            }
        }
        at = rec.next;
    }
    Ok(out)
}

/// Decompresses the chunk record at `offset`, checking its CRC, and returns its records.
pub(crate) fn decode_chunk(buf: &[u8], offset: u64) -> Result<DecodedChunk, Problem> {
    let at = usize::try_from(offset).map_err(|_| (offset, "offset out of range".to_string()))?;
    let rec = record_at(buf, at)?;
    if rec.op != op::CHUNK {
        return Err((
            offset,
            format!("expected a chunk record, found opcode 0x{:02x}", rec.op),
        ));
    }
    // Parsed in place: the compressed data stays borrowed from the map.
    let parsed =
        parse_body(rec.op, rec.body).map_err(|e| (offset, format!("chunk record: {e}")))?;
    let Record::Chunk { header, data } = parsed else {
        return Err((offset, "chunk record did not parse as a chunk".into()));
    };
    // The decompressor allocates the declared size up front: check it first.
    if header.compression.is_empty() && header.uncompressed_size != header.compressed_size {
        return Err((
            offset,
            format!(
                "uncompressed chunk declares {} bytes but holds {}",
                header.uncompressed_size, header.compressed_size
            ),
        ));
    }
    // The mcap crate's reader of an uncompressed chunk subtracts each inner record's length
    // from the bytes left without checking it (0.26, `linear_reader.rs:745`: an overflow
    // panic with debug assertions, a wrapped count without): the records must tile the data.
    if header.compression.is_empty() {
        uncompressed_records_fit(&data)
            .map_err(|e| (offset, format!("uncompressed chunk: {e}")))?;
    }
    if header.uncompressed_size > MAX_CHUNK_BYTES {
        return Err((
            offset,
            format!(
                "chunk declares {} uncompressed bytes (limit {MAX_CHUNK_BYTES})",
                header.uncompressed_size
            ),
        ));
    }
    // The chunk record goes through the mcap crate's sans-io linear reader, which decompresses
    // it, checks its CRC, and bounds every inner record by `limit` (the mcap::read::ChunkReader
    // has no such bound, and a corrupt inner length would make it allocate without limit).
    let limit = header.uncompressed_size.max(rec.body.len() as u64) as usize;
    let options = mcap::sans_io::LinearReaderOptions::default()
        .with_skip_start_magic(true)
        .with_skip_end_magic(true)
        .with_validate_chunk_crcs(true)
        .with_record_length_limit(limit);
    let mut reader = mcap::sans_io::LinearReader::new_with_options(options);
    let mut input = &buf[at..rec.next];
    let mut out = DecodedChunk {
        schemas: Vec::new(),
        channels: Vec::new(),
        messages: Vec::new(),
    };
    let fail = |e: mcap::McapError| (offset, format!("chunk: {e}"));
    while let Some(event) = reader.next_event() {
        match event.map_err(fail)? {
            mcap::sans_io::LinearReadEvent::ReadRequest(n) => {
                let k = n.min(input.len());
                reader.insert(k).copy_from_slice(&input[..k]);
                reader.notify_read(k);
                input = &input[k..];
            }
            mcap::sans_io::LinearReadEvent::Record { data, opcode } => {
                match parse_body(opcode, data).map_err(|e| (offset, format!("chunk: {e}")))? {
                    Record::Message { header, data } => {
                        out.messages.push((header, data.into_owned()))
                    }
                    Record::Schema { header, data } => {
                        out.schemas.push(schema_def(header, &data, offset)?)
                    }
                    Record::Channel(c) => out.channels.push(channel_def(c, offset)),
                    _ => {}
                }
            }
        }
    }
    Ok(out)
}

/// Checks that the records of an uncompressed chunk's data (opcode, u64 length, body) end
/// exactly where the data ends.
fn uncompressed_records_fit(data: &[u8]) -> Result<(), String> {
    let mut at = 0usize;
    while at < data.len() {
        let left = data.len() - at;
        let Some(len) = data
            .get(at + 1..at + 9)
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
        else {
            return Err(format!(
                "{left} byte(s) at {at} of its {} bytes of records, too few for a record's \
                 opcode and length (9)",
                data.len()
            ));
        };
        if len > (left - 9) as u64 {
            return Err(format!(
                "record 0x{:02x} at {at} of its {} bytes of records declares {len} bytes, \
                 {} left",
                data[at],
                data.len(),
                left - 9
            ));
        }
        at += 9 + len as usize;
    }
    Ok(())
}

/// Keeps the first metadata record of each name.
pub(crate) fn add_metadata(idx: &mut FileIndex, md: mcap::records::Metadata) {
    idx.metadata.entry(md.name).or_insert(md.metadata);
}

/// Checks the leading magic and reads the header record's profile.
pub(crate) fn read_header(buf: &[u8]) -> Result<String, Problem> {
    if !buf.starts_with(MAGIC) {
        return Err((0, "not an MCAP file (no MCAP magic at the start)".into()));
    }
    let rec = record_at(buf, MAGIC.len())?;
    match parse(&rec, MAGIC.len())? {
        Record::Header(h) => Ok(h.profile),
        _ => Err((
            MAGIC.len() as u64,
            format!("expected the header record, found opcode 0x{:02x}", rec.op),
        )),
    }
}

/// Reads the summary through the footer. `Ok(None)`: the file has no footer (truncated), its
/// footer declares no summary, or the summary lacks statistics or chunk indexes, so the data
/// section has to be scanned.
pub(crate) fn read_summary(buf: &[u8]) -> Result<Option<FileIndex>, Problem> {
    let len = buf.len();
    let Some((mut idx, Some(stats))) = read_summary_section(buf)? else {
        // Without statistics the counts come from a scan.
        return Ok(None);
    };
    if stats.chunk_count as usize != idx.chunks.len() {
        // Chunk indexes missing: scan instead.
        return Ok(None);
    }
    idx.counts = stats.channel_message_counts;
    if stats.message_count > 0 {
        idx.span.add(
            stats.message_start_time,
            stats.message_end_time,
            stats.message_count,
        );
    }
    for c in &idx.chunks {
        if c.offset as usize >= len {
            return Err((
                c.offset,
                "chunk index points past the end of the file".into(),
            ));
        }
    }
    Ok(Some(idx))
}

/// The records of the summary section (schemas, channels, chunk indexes, metadata) and its
/// statistics, its CRC checked. `Ok(None)`: no footer, or no summary.
pub(crate) fn read_summary_section(
    buf: &[u8],
) -> Result<Option<(FileIndex, Option<mcap::records::Statistics>)>, Problem> {
    let len = buf.len();
    if len < 2 * MAGIC.len() + FOOTER_LEN || !buf.ends_with(MAGIC) {
        return Ok(None);
    }
    let footer_at = len - MAGIC.len() - FOOTER_LEN;
    let rec = record_at(buf, footer_at)?;
    let Record::Footer(footer) = parse(&rec, footer_at)? else {
        return Err((
            footer_at as u64,
            "expected the footer record before the end magic".into(),
        ));
    };
    if footer.summary_start == 0 {
        return Ok(None);
    }
    let start = footer.summary_start as usize;
    if footer.summary_start >= footer_at as u64 || start < MAGIC.len() {
        return Err((
            footer_at as u64,
            format!(
                "footer points to a summary at {} outside the file",
                footer.summary_start
            ),
        ));
    }
    if footer.summary_crc != 0 {
        let calculated = crc32fast::hash(&buf[start..footer_at + 1 + 8 + 8 + 8]);
        if calculated != footer.summary_crc {
            return Err((
                footer.summary_start,
                format!(
                    "summary CRC mismatch (stored {:08x}, computed {calculated:08x})",
                    footer.summary_crc
                ),
            ));
        }
    }
    let mut idx = FileIndex {
        from_summary: true,
        ..FileIndex::default()
    };
    let mut stats = None;
    let mut at = start;
    while at < footer_at {
        let rec = record_at(&buf[..footer_at], at)?;
        match parse(&rec, at)? {
            Record::Schema { header, data } => {
                let (id, s) = schema_def(header, &data, at as u64)?;
                idx.schemas.insert(id, s);
            }
            Record::Channel(c) => {
                let (id, c) = channel_def(c, at as u64);
                idx.channels.insert(id, c);
            }
            Record::ChunkIndex(c) => idx
                .chunks
                .push(ChunkRef::chunk(c.chunk_start_offset, c.message_start_time)),
            Record::Statistics(s) => stats = Some(s),
            Record::MetadataIndex(m) => {
                let offset = usize::try_from(m.offset).unwrap_or(usize::MAX);
                if offset >= start {
                    return Err((
                        at as u64,
                        format!(
                            "metadata index `{}` points outside the data section",
                            m.name
                        ),
                    ));
                }
                let rec = record_at(&buf[..start], offset)?;
                match parse(&rec, offset)? {
                    Record::Metadata(md) => add_metadata(&mut idx, md),
                    _ => {
                        return Err((
                            m.offset,
                            format!(
                                "metadata index `{}` does not point to a metadata record",
                                m.name
                            ),
                        ))
                    }
                }
            }
            Record::SummaryOffset(_) => break,
            _ => {}
        }
        at = rec.next;
    }
    Ok(Some((idx, stats)))
}
