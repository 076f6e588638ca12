//! MCAP records encoded into a byte buffer (little-endian, as the MCAP specification
//! lays them out). Our own encoder rather than the `mcap` crate's writer: that writer
//! serialises each message header field by field through its CRC and compression
//! streams, which cost about twice the compression itself per message; here a message is
//! one contiguous append and a chunk is compressed in one call.

use std::collections::BTreeMap;

use mcap::records::op;

/// The bytes a record's opcode and length take.
pub const RECORD_HEADER: usize = 9;

/// The bytes of a message record before its data: opcode, length, channel id,
/// sequence, log time and publish time.
pub const MESSAGE_HEADER: usize = RECORD_HEADER + 2 + 4 + 8 + 8;

fn str(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// A `map<string, string>`: its length in bytes, then the pairs in key order.
fn string_map(out: &mut Vec<u8>, m: &BTreeMap<String, String>) {
    let len: usize = m.iter().map(|(k, v)| 8 + k.len() + v.len()).sum();
    out.extend_from_slice(&(len as u32).to_le_bytes());
    for (k, v) in m {
        str(out, k);
        str(out, v);
    }
}

/// A `map<uint16, uint64>`: its length in bytes, then the pairs in key order.
fn id_map(out: &mut Vec<u8>, m: &BTreeMap<u16, u64>) {
    out.extend_from_slice(&((m.len() * 10) as u32).to_le_bytes());
    for (k, v) in m {
        out.extend_from_slice(&k.to_le_bytes());
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// Appends one record: the opcode, then its length once `body` has written it.
fn record(out: &mut Vec<u8>, opcode: u8, body: impl FnOnce(&mut Vec<u8>)) {
    out.push(opcode);
    let len_at = out.len();
    out.extend_from_slice(&[0; 8]);
    body(out);
    let len = (out.len() - len_at - 8) as u64;
    out[len_at..len_at + 8].copy_from_slice(&len.to_le_bytes());
}

/// The header record.
pub fn header(out: &mut Vec<u8>, profile: &str, library: &str) {
    record(out, op::HEADER, |o| {
        str(o, profile);
        str(o, library);
    });
}

/// A schema record.
pub fn schema(out: &mut Vec<u8>, id: u16, name: &str, encoding: &str, data: &[u8]) {
    record(out, op::SCHEMA, |o| {
        o.extend_from_slice(&id.to_le_bytes());
        str(o, name);
        str(o, encoding);
        o.extend_from_slice(&(data.len() as u32).to_le_bytes());
        o.extend_from_slice(data);
    });
}

/// A channel record.
pub fn channel(
    out: &mut Vec<u8>,
    id: u16,
    schema_id: u16,
    topic: &str,
    encoding: &str,
    metadata: &BTreeMap<String, String>,
) {
    record(out, op::CHANNEL, |o| {
        o.extend_from_slice(&id.to_le_bytes());
        o.extend_from_slice(&schema_id.to_le_bytes());
        str(o, topic);
        str(o, encoding);
        string_map(o, metadata);
    });
}

/// The first [`MESSAGE_HEADER`] bytes of a message record whose data is `data_len`
/// bytes; the caller appends the data. `log_time` is also the publish time.
#[inline]
pub fn message_header(
    out: &mut Vec<u8>,
    channel: u16,
    sequence: u32,
    log_time: u64,
    data_len: usize,
) {
    let mut h = [0u8; MESSAGE_HEADER];
    h[0] = op::MESSAGE;
    h[1..9].copy_from_slice(&((MESSAGE_HEADER - RECORD_HEADER + data_len) as u64).to_le_bytes());
    h[9..11].copy_from_slice(&channel.to_le_bytes());
    h[11..15].copy_from_slice(&sequence.to_le_bytes());
    h[15..23].copy_from_slice(&log_time.to_le_bytes());
    h[23..31].copy_from_slice(&log_time.to_le_bytes());
    out.extend_from_slice(&h);
}

/// The fields of a chunk record before its compressed records.
pub struct ChunkHead<'a> {
    /// Earliest message log time.
    pub start: u64,
    /// Latest message log time.
    pub end: u64,
    /// Bytes of the records before compression.
    pub uncompressed_size: u64,
    /// CRC-32 of the records before compression.
    pub uncompressed_crc: u32,
    /// `zstd`, or empty for none.
    pub compression: &'a str,
}

/// The bytes of a chunk record before its `records_len` bytes of (compressed) records.
pub fn chunk_head(out: &mut Vec<u8>, h: &ChunkHead<'_>, records_len: usize) {
    out.push(op::CHUNK);
    let len = 8 + 8 + 8 + 4 + 4 + h.compression.len() + 8 + records_len;
    out.extend_from_slice(&(len as u64).to_le_bytes());
    out.extend_from_slice(&h.start.to_le_bytes());
    out.extend_from_slice(&h.end.to_le_bytes());
    out.extend_from_slice(&h.uncompressed_size.to_le_bytes());
    out.extend_from_slice(&h.uncompressed_crc.to_le_bytes());
    str(out, h.compression);
    out.extend_from_slice(&(records_len as u64).to_le_bytes());
}

/// A message index record; `entries` are (log time, offset in the chunk's records)
/// pairs already encoded, 16 bytes each.
pub fn message_index(out: &mut Vec<u8>, channel: u16, entries: &[u8]) {
    record(out, op::MESSAGE_INDEX, |o| {
        o.extend_from_slice(&channel.to_le_bytes());
        o.extend_from_slice(&(entries.len() as u32).to_le_bytes());
        o.extend_from_slice(entries);
    });
}

/// A chunk index record.
pub struct ChunkIndex {
    /// Earliest message log time.
    pub start: u64,
    /// Latest message log time.
    pub end: u64,
    /// Offset of the chunk record in the file.
    pub offset: u64,
    /// Bytes of the chunk record.
    pub length: u64,
    /// Offset of each channel's message index record.
    pub message_index_offsets: BTreeMap<u16, u64>,
    /// Bytes of the message index records after the chunk.
    pub message_index_length: u64,
    /// `zstd`, or empty for none.
    pub compression: &'static str,
    /// Bytes of the compressed records.
    pub compressed_size: u64,
    /// Bytes of the records before compression.
    pub uncompressed_size: u64,
}

/// Appends a chunk index record.
pub fn chunk_index(out: &mut Vec<u8>, c: &ChunkIndex) {
    record(out, op::CHUNK_INDEX, |o| {
        for v in [c.start, c.end, c.offset, c.length] {
            o.extend_from_slice(&v.to_le_bytes());
        }
        id_map(o, &c.message_index_offsets);
        o.extend_from_slice(&c.message_index_length.to_le_bytes());
        str(o, c.compression);
        o.extend_from_slice(&c.compressed_size.to_le_bytes());
        o.extend_from_slice(&c.uncompressed_size.to_le_bytes());
    });
}

/// An attachment record, its CRC over every field before it.
pub fn attachment(out: &mut Vec<u8>, name: &str, media_type: &str, data: &[u8]) {
    record(out, op::ATTACHMENT, |o| {
        let start = o.len();
        // log_time and create_time 0: nothing of the wall clock enters the file.
        o.extend_from_slice(&[0; 16]);
        str(o, name);
        str(o, media_type);
        o.extend_from_slice(&(data.len() as u64).to_le_bytes());
        o.extend_from_slice(data);
        let crc = crc32fast::hash(&o[start..]);
        o.extend_from_slice(&crc.to_le_bytes());
    });
}

/// An attachment index record for an attachment at `offset`, `length` bytes long.
pub fn attachment_index(
    out: &mut Vec<u8>,
    offset: u64,
    length: u64,
    data_size: u64,
    name: &str,
    media_type: &str,
) {
    record(out, op::ATTACHMENT_INDEX, |o| {
        for v in [offset, length, 0, 0, data_size] {
            o.extend_from_slice(&v.to_le_bytes());
        }
        str(o, name);
        str(o, media_type);
    });
}

/// A metadata record.
pub fn metadata(out: &mut Vec<u8>, name: &str, m: &BTreeMap<String, String>) {
    record(out, op::METADATA, |o| {
        str(o, name);
        string_map(o, m);
    });
}

/// A metadata index record.
pub fn metadata_index(out: &mut Vec<u8>, offset: u64, length: u64, name: &str) {
    record(out, op::METADATA_INDEX, |o| {
        o.extend_from_slice(&offset.to_le_bytes());
        o.extend_from_slice(&length.to_le_bytes());
        str(o, name);
    });
}

/// The counts of a statistics record.
pub struct Statistics<'a> {
    /// Messages in the file.
    pub messages: u64,
    /// Schemas.
    pub schemas: u16,
    /// Channels.
    pub channels: u32,
    /// Attachments.
    pub attachments: u32,
    /// Metadata records.
    pub metadata: u32,
    /// Chunks.
    pub chunks: u32,
    /// Earliest and latest message log time.
    pub start: u64,
    /// Latest message log time.
    pub end: u64,
    /// Messages per channel.
    pub per_channel: &'a BTreeMap<u16, u64>,
}

/// A statistics record.
pub fn statistics(out: &mut Vec<u8>, s: &Statistics<'_>) {
    record(out, op::STATISTICS, |o| {
        o.extend_from_slice(&s.messages.to_le_bytes());
        o.extend_from_slice(&s.schemas.to_le_bytes());
        for v in [s.channels, s.attachments, s.metadata, s.chunks] {
            o.extend_from_slice(&v.to_le_bytes());
        }
        o.extend_from_slice(&s.start.to_le_bytes());
        o.extend_from_slice(&s.end.to_le_bytes());
        id_map(o, s.per_channel);
    });
}

/// A summary offset record: where the group of `opcode` records starts and its length.
pub fn summary_offset(out: &mut Vec<u8>, opcode: u8, start: u64, length: u64) {
    record(out, op::SUMMARY_OFFSET, |o| {
        o.push(opcode);
        o.extend_from_slice(&start.to_le_bytes());
        o.extend_from_slice(&length.to_le_bytes());
    });
}

/// The data end record.
pub fn data_end(out: &mut Vec<u8>, data_section_crc: u32) {
    record(out, op::DATA_END, |o| {
        o.extend_from_slice(&data_section_crc.to_le_bytes())
    });
}

/// The footer record up to (not including) its CRC, which covers these bytes too.
pub fn footer_without_crc(out: &mut Vec<u8>, summary_start: u64, summary_offset_start: u64) {
    out.push(op::FOOTER);
    out.extend_from_slice(&20u64.to_le_bytes());
    out.extend_from_slice(&summary_start.to_le_bytes());
    out.extend_from_slice(&summary_offset_start.to_le_bytes());
}
