//! A bounds-checked walk over the records of an MCAP file, chunks expanded, that stops
//! at the first damage and says where it is.
//!
//! Every length read from the file is checked against the bytes that remain before
//! anything is sliced or allocated: `MessageStream` trusts a chunk's record lengths and
//! grows its buffer to whatever a corrupt length says ("capacity overflow"), and
//! `parse_record` slices an attachment's body before checking that its CRC fits. Chunks
//! go through the crate's sans-io reader with a record length limit and CRC
//! prevalidation, which bound what it allocates.

use std::fmt;

use mcap::records::{op, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

/// Where a log stops being readable, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Damage {
    /// Byte offset of the record (or chunk) that could not be read.
    pub at: u64,
    /// What is wrong there.
    pub what: String,
}

impl fmt::Display for Damage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at byte {}: {}", self.at, self.what)
    }
}

/// Whether the walk goes on after a record.
pub enum Flow {
    /// Read the next record.
    Continue,
    /// Stop here, without damage (the caller has what it wants).
    Stop,
}

/// Opcode (1 byte) + record length (8 bytes).
const RECORD_HEADER: usize = 9;

/// The record length limit for the chunk reader: no record can be longer than the file,
/// except inside a compressed chunk, where the floor leaves room for well-compressed
/// chunks (the writer cuts chunks far below it) while bounding a corrupt size.
fn record_limit(file_len: usize) -> usize {
    file_len.max(64 << 20)
}

/// The name of a record kind, for messages.
pub fn kind(opcode: u8) -> String {
    match opcode {
        op::HEADER => "header".into(),
        op::FOOTER => "footer".into(),
        op::SCHEMA => "schema".into(),
        op::CHANNEL => "channel".into(),
        op::MESSAGE => "message".into(),
        op::CHUNK => "chunk".into(),
        op::MESSAGE_INDEX => "message index".into(),
        op::CHUNK_INDEX => "chunk index".into(),
        op::ATTACHMENT => "attachment".into(),
        op::ATTACHMENT_INDEX => "attachment index".into(),
        op::STATISTICS => "statistics".into(),
        op::METADATA => "metadata".into(),
        op::METADATA_INDEX => "metadata index".into(),
        op::SUMMARY_OFFSET => "summary offset".into(),
        op::DATA_END => "data end".into(),
        o => format!("unknown (opcode {o:#04x})"),
    }
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(
        b.get(at..at.checked_add(4)?)?.try_into().ok()?,
    ))
}

fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(
        b.get(at..at.checked_add(8)?)?.try_into().ok()?,
    ))
}

/// Checks that an attachment body holds its header, its data and its CRC:
/// `parse_record` slices `body[header..len - 4]` before checking, and panics when a
/// corrupt length leaves less than the CRC after the header.
fn check_attachment(body: &[u8]) -> Result<(), String> {
    let short = || format!("an attachment body of {} bytes is too short", body.len());
    let name_len = u32_at(body, 16).ok_or_else(short)? as usize;
    let media_at = 20usize.checked_add(name_len).ok_or_else(short)?;
    let media_len = u32_at(body, media_at).ok_or_else(short)? as usize;
    let data_len_at = (media_at + 4).checked_add(media_len).ok_or_else(short)?;
    let data_len = u64_at(body, data_len_at).ok_or_else(short)?;
    let need = (data_len_at as u64 + 8)
        .checked_add(data_len)
        .and_then(|n| n.checked_add(4));
    match need {
        Some(n) if n <= body.len() as u64 => Ok(()),
        _ => Err(format!(
            "an attachment says it holds {data_len} bytes of data, more than its {} byte body",
            body.len()
        )),
    }
}

/// Parses one record's body, checked first where the crate would panic.
pub fn parse(opcode: u8, body: &[u8]) -> Result<Record<'_>, String> {
    if opcode == op::ATTACHMENT {
        check_attachment(body)?;
    }
    mcap::parse_record(opcode, body).map_err(|e| format!("bad {} record: {e}", kind(opcode)))
}

/// The record at `pos` of `bytes`: opcode, body, and the offset after it.
pub fn record_at(bytes: &[u8], pos: usize) -> Result<(u8, &[u8], usize), String> {
    let remaining = bytes.len().saturating_sub(pos);
    if remaining < RECORD_HEADER {
        return Err(format!(
            "the file ends {remaining} bytes into a record header (truncated?)"
        ));
    }
    let opcode = bytes[pos];
    let len = u64_at(bytes, pos + 1).unwrap_or(u64::MAX);
    let available = (remaining - RECORD_HEADER) as u64;
    if len > available {
        return Err(format!(
            "a {} record says it is {len} bytes long but only {available} bytes remain \
             (the file is truncated or the length is corrupt)",
            kind(opcode)
        ));
    }
    let start = pos + RECORD_HEADER;
    let end = start + len as usize;
    Ok((opcode, &bytes[start..end], end))
}

/// Walks the data section of `bytes` in file order, calling `each` with every record
/// (the records of a chunk one by one, with the chunk's offset), until the data end
/// record, a [`Flow::Stop`], or the first damage, which it returns.
pub fn walk(
    bytes: &[u8],
    mut each: impl FnMut(u64, Record<'_>) -> Result<Flow, String>,
) -> Option<Damage> {
    if !bytes.starts_with(mcap::MAGIC) {
        return Some(Damage {
            at: 0,
            what: "the file does not start with the MCAP magic bytes".into(),
        });
    }
    let mut pos = mcap::MAGIC.len();
    loop {
        let at = pos as u64;
        let damage = |what: String| Some(Damage { at, what });
        if pos == bytes.len() {
            return damage("the file ends here, before its data end record (truncated?)".into());
        }
        let (opcode, body, end) = match record_at(bytes, pos) {
            Ok(r) => r,
            Err(what) => return damage(what),
        };
        let flow = match opcode {
            op::DATA_END | op::FOOTER => return None,
            op::CHUNK => match walk_chunk(&bytes[pos..end], bytes.len(), &mut |r| each(at, r)) {
                Ok(flow) => flow,
                Err(what) => return damage(format!("in the chunk starting here: {what}")),
            },
            _ => match parse(opcode, body).and_then(|r| each(at, r)) {
                Ok(flow) => flow,
                Err(what) => return damage(what),
            },
        };
        if let Flow::Stop = flow {
            return None;
        }
        pos = end;
    }
}

/// The records of one chunk record (`chunk` is the whole record, opcode included),
/// decompressed and CRC-checked by the crate's sans-io reader, which bounds every
/// length it reads by the record length limit.
fn walk_chunk(
    chunk: &[u8],
    file_len: usize,
    each: &mut dyn FnMut(Record<'_>) -> Result<Flow, String>,
) -> Result<Flow, String> {
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_start_magic(true)
            .with_skip_end_magic(true)
            .with_emit_chunks(false)
            .with_record_length_limit(record_limit(file_len))
            .with_validate_chunk_crcs(true)
            .with_prevalidate_chunk_crcs(true),
    );
    let mut src = chunk;
    let mut index = 0usize;
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            LinearReadEvent::ReadRequest(n) => {
                let n = n.min(src.len());
                reader.insert(n).copy_from_slice(&src[..n]);
                reader.notify_read(n);
                src = &src[n..];
            }
            LinearReadEvent::Record { data, opcode } => {
                let record = parse(opcode, data).map_err(|e| format!("record {index}: {e}"))?;
                if let Flow::Stop = each(record)? {
                    return Ok(Flow::Stop);
                }
                index += 1;
            }
        }
    }
    Ok(Flow::Continue)
}
