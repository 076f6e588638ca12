//! A chunk being filled with message records, and its sealing: compressed in one call,
//! with the message index records that follow it in the file. A chunk's bytes depend
//! only on the messages in it, so sealing can happen on another thread without the file
//! depending on timing.

use super::records::{self, ChunkHead};

/// How chunks are compressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    /// Stored as they are.
    None,
    /// zstd at this level (negative levels are zstd's fast modes).
    Zstd(i32),
}

impl Compression {
    /// The name the chunk record carries.
    pub fn name(self) -> &'static str {
        match self {
            Compression::None => "",
            Compression::Zstd(_) => "zstd",
        }
    }
}

/// Messages gathered for one chunk: their records, uncompressed, and per channel the
/// message index entries.
pub struct Chunk {
    /// The message records, as they will be when decompressed.
    pub records: Vec<u8>,
    /// Per channel slot: (log time, offset in `records`) pairs, 16 bytes each.
    index: Vec<Vec<u8>>,
    /// The channel id of each slot.
    ids: Vec<u16>,
    start: u64,
    end: u64,
}

impl Chunk {
    /// An empty chunk for channels `ids` (one slot each), with room for `capacity` bytes
    /// of records.
    pub fn new(ids: Vec<u16>, capacity: usize) -> Self {
        let n = ids.len();
        Chunk {
            records: Vec::with_capacity(capacity),
            index: vec![Vec::new(); n],
            ids,
            start: u64::MAX,
            end: 0,
        }
    }

    /// Empties the chunk, keeping its buffers.
    pub fn clear(&mut self) {
        self.records.clear();
        self.index.iter_mut().for_each(Vec::clear);
        (self.start, self.end) = (u64::MAX, 0);
    }

    /// Bytes of records so far.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether it holds no message.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// The channel id of `slot`.
    pub fn id(&self, slot: usize) -> u16 {
        self.ids[slot]
    }

    /// Starts a message of channel `slot` whose data is `data_len` bytes, and returns
    /// the buffer to append exactly that data to.
    #[inline]
    pub fn message(
        &mut self,
        slot: usize,
        sequence: u32,
        log_time: u64,
        data_len: usize,
    ) -> &mut Vec<u8> {
        let at = self.records.len() as u64;
        let entry = &mut self.index[slot];
        entry.extend_from_slice(&log_time.to_le_bytes());
        entry.extend_from_slice(&at.to_le_bytes());
        self.start = self.start.min(log_time);
        self.end = self.end.max(log_time);
        records::message_header(
            &mut self.records,
            self.ids[slot],
            sequence,
            log_time,
            data_len,
        );
        &mut self.records
    }
}

/// A chunk ready for the file: its record in three pieces (written one after another)
/// and what its chunk index needs.
#[derive(Default)]
pub struct Sealed {
    /// The chunk record up to its records.
    pub head: Vec<u8>,
    /// The records, compressed.
    pub packed: Vec<u8>,
    /// The message index records, in channel-id order.
    pub index: Vec<u8>,
    /// (channel id, offset of its message index record within `index`, messages).
    pub index_at: Vec<(u16, u64, u64)>,
    /// Earliest message log time.
    pub start: u64,
    /// Latest message log time.
    pub end: u64,
    /// Bytes of the records before compression.
    pub uncompressed_size: u64,
    /// The compression's name in the chunk record.
    pub compression: &'static str,
}

/// Compresses chunks; keeps its zstd context from chunk to chunk.
pub struct Sealer {
    compression: Compression,
    zstd: Option<zstd::bulk::Compressor<'static>>,
    /// Slots in channel-id order.
    order: Vec<usize>,
}

impl Sealer {
    /// A sealer for chunks of channels `ids`.
    pub fn new(compression: Compression, ids: &[u16]) -> std::io::Result<Self> {
        let zstd = match compression {
            Compression::Zstd(level) => Some(zstd::bulk::Compressor::new(level)?),
            Compression::None => None,
        };
        let mut order: Vec<usize> = (0..ids.len()).collect();
        order.sort_by_key(|&s| ids[s]);
        Ok(Sealer {
            compression,
            zstd,
            order,
        })
    }

    /// Seals `chunk` into `out` (whose buffers are reused).
    pub fn seal(&mut self, chunk: &Chunk, out: &mut Sealed) -> std::io::Result<()> {
        let raw = &chunk.records;
        out.packed.clear();
        match &mut self.zstd {
            Some(z) => {
                out.packed
                    .reserve(zstd::zstd_safe::compress_bound(raw.len()));
                z.compress_to_buffer(raw.as_slice(), &mut out.packed)?;
            }
            None => out.packed.extend_from_slice(raw),
        }
        (out.start, out.end) = (chunk.start, chunk.end);
        out.uncompressed_size = raw.len() as u64;
        out.compression = self.compression.name();
        out.head.clear();
        records::chunk_head(
            &mut out.head,
            &ChunkHead {
                start: chunk.start,
                end: chunk.end,
                uncompressed_size: raw.len() as u64,
                uncompressed_crc: crc32fast::hash(raw),
                compression: self.compression.name(),
            },
            out.packed.len(),
        );
        out.index.clear();
        out.index_at.clear();
        for &slot in &self.order {
            if chunk.index[slot].is_empty() {
                continue;
            }
            let entries = &chunk.index[slot];
            out.index_at.push((
                chunk.ids[slot],
                out.index.len() as u64,
                entries.len() as u64 / 16,
            ));
            records::message_index(&mut out.index, chunk.ids[slot], entries);
        }
        Ok(())
    }
}
