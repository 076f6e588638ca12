//! An MCAP file written front to back: the header, schemas and channels, attachments
//! and metadata, sealed chunks, then the data end, the summary (schemas, channels,
//! statistics, chunk, attachment and metadata indexes, summary offsets) and the footer.
//! Every length is known before a record is written, so the file needs no seeking; it
//! tracks its own offset and the CRCs the data end and footer carry.

use std::collections::BTreeMap;
use std::io::{self, Write};

use mcap::records::op;

use super::chunk::Sealed;
use super::records::{self, ChunkIndex, Statistics};

/// A file being written.
pub struct McapFile<W: Write> {
    out: W,
    /// Bytes written so far.
    pos: u64,
    /// CRC-32 of the data section so far.
    crc: crc32fast::Hasher,
    /// A small record being encoded.
    buf: Vec<u8>,
    /// The schema and channel records, repeated in the summary.
    schemas: Vec<u8>,
    channels: Vec<u8>,
    schema_count: u16,
    channel_count: u16,
    chunk_indexes: Vec<u8>,
    chunk_count: u32,
    attachment_indexes: Vec<u8>,
    attachment_count: u32,
    metadata_indexes: Vec<u8>,
    metadata_count: u32,
    per_channel: BTreeMap<u16, u64>,
    /// Earliest and latest message log time.
    bounds: Option<(u64, u64)>,
}

impl<W: Write> McapFile<W> {
    /// Writes the magic and the header; `library` names the writer.
    pub fn create(out: W, library: &str) -> io::Result<Self> {
        let mut f = McapFile {
            out,
            pos: 0,
            crc: crc32fast::Hasher::new(),
            buf: Vec::new(),
            schemas: Vec::new(),
            channels: Vec::new(),
            schema_count: 0,
            channel_count: 0,
            chunk_indexes: Vec::new(),
            chunk_count: 0,
            attachment_indexes: Vec::new(),
            attachment_count: 0,
            metadata_indexes: Vec::new(),
            metadata_count: 0,
            per_channel: BTreeMap::new(),
            bounds: None,
        };
        f.put(mcap::MAGIC)?;
        records::header(&mut f.buf, "", library);
        f.put_buf()?;
        Ok(f)
    }

    fn put(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.out.write_all(bytes)?;
        self.crc.update(bytes);
        self.pos += bytes.len() as u64;
        Ok(())
    }

    /// Writes `buf` and empties it; returns its offset and length.
    fn put_buf(&mut self) -> io::Result<(u64, u64)> {
        let buf = std::mem::take(&mut self.buf);
        let at = self.pos;
        let r = self.put(&buf);
        self.buf = buf;
        self.buf.clear();
        r.map(|()| (at, self.pos - at))
    }

    /// Writes a schema record; returns its id (from 1: 0 means no schema).
    pub fn add_schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> io::Result<u16> {
        self.schema_count += 1;
        let id = self.schema_count;
        records::schema(&mut self.buf, id, name, encoding, data);
        self.schemas.extend_from_slice(&self.buf);
        self.put_buf()?;
        Ok(id)
    }

    /// Writes a channel record; returns its id (from 0).
    pub fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        encoding: &str,
        metadata: &BTreeMap<String, String>,
    ) -> io::Result<u16> {
        let id = self.channel_count;
        self.channel_count += 1;
        records::channel(&mut self.buf, id, schema_id, topic, encoding, metadata);
        self.channels.extend_from_slice(&self.buf);
        self.put_buf()?;
        Ok(id)
    }

    /// Writes an attachment (times 0) and indexes it.
    pub fn attach(&mut self, name: &str, media_type: &str, data: &[u8]) -> io::Result<()> {
        records::attachment(&mut self.buf, name, media_type, data);
        let (at, len) = self.put_buf()?;
        let idx = &mut self.attachment_indexes;
        records::attachment_index(idx, at, len, data.len() as u64, name, media_type);
        self.attachment_count += 1;
        Ok(())
    }

    /// Writes a metadata record and indexes it.
    pub fn metadata(&mut self, name: &str, m: &BTreeMap<String, String>) -> io::Result<()> {
        records::metadata(&mut self.buf, name, m);
        let (at, len) = self.put_buf()?;
        records::metadata_index(&mut self.metadata_indexes, at, len, name);
        self.metadata_count += 1;
        Ok(())
    }

    /// Writes a sealed chunk and its message indexes, and indexes it.
    pub fn chunk(&mut self, c: &Sealed) -> io::Result<()> {
        let at = self.pos;
        self.put(&c.head)?;
        self.put(&c.packed)?;
        let index_at = self.pos;
        self.put(&c.index)?;
        let mut offsets = BTreeMap::new();
        for &(id, rel, n) in &c.index_at {
            offsets.insert(id, index_at + rel);
            *self.per_channel.entry(id).or_insert(0) += n;
        }
        self.bounds = Some(match self.bounds {
            None => (c.start, c.end),
            Some((s, e)) => (s.min(c.start), e.max(c.end)),
        });
        records::chunk_index(
            &mut self.chunk_indexes,
            &ChunkIndex {
                start: c.start,
                end: c.end,
                offset: at,
                length: index_at - at,
                message_index_offsets: offsets,
                message_index_length: c.index.len() as u64,
                compression: c.compression,
                compressed_size: c.packed.len() as u64,
                uncompressed_size: c.uncompressed_size,
            },
        );
        self.chunk_count += 1;
        Ok(())
    }

    /// Empties the write buffer to the file.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }

    /// Writes the data end, the summary and the footer; returns the output.
    pub fn finish(mut self) -> io::Result<W> {
        let crc = std::mem::take(&mut self.crc).finalize();
        records::data_end(&mut self.buf, crc);
        self.put_buf()?;
        let summary_start = self.pos;
        let (start, end) = self.bounds.unwrap_or((0, 0));
        let mut stats = Vec::new();
        records::statistics(
            &mut stats,
            &Statistics {
                messages: self.per_channel.values().sum(),
                schemas: self.schema_count,
                channels: u32::from(self.channel_count),
                attachments: self.attachment_count,
                metadata: self.metadata_count,
                chunks: self.chunk_count,
                start,
                end,
                per_channel: &self.per_channel,
            },
        );
        let groups = [
            (op::SCHEMA, std::mem::take(&mut self.schemas)),
            (op::CHANNEL, std::mem::take(&mut self.channels)),
            (op::STATISTICS, stats),
            (op::CHUNK_INDEX, std::mem::take(&mut self.chunk_indexes)),
            (
                op::ATTACHMENT_INDEX,
                std::mem::take(&mut self.attachment_indexes),
            ),
            (
                op::METADATA_INDEX,
                std::mem::take(&mut self.metadata_indexes),
            ),
        ];
        // The summary section's CRC starts here, the data section's is done.
        let mut summary = crc32fast::Hasher::new();
        let mut offsets = Vec::new();
        for (opcode, bytes) in groups.iter().filter(|(_, b)| !b.is_empty()) {
            records::summary_offset(&mut offsets, *opcode, self.pos, bytes.len() as u64);
            self.out.write_all(bytes)?;
            summary.update(bytes);
            self.pos += bytes.len() as u64;
        }
        let summary_offset_start = self.pos;
        let mut tail = offsets;
        records::footer_without_crc(&mut tail, summary_start, summary_offset_start);
        summary.update(&tail);
        tail.extend_from_slice(&summary.finalize().to_le_bytes());
        tail.extend_from_slice(mcap::MAGIC);
        self.out.write_all(&tail)?;
        self.out.flush()?;
        Ok(self.out)
    }
}
