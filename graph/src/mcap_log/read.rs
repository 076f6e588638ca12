//! Reading a ferrolink MCAP back: channels, counts, time range, metadata, attachments,
//! and the decoded values of a channel (for `inspect`, `export`, `rerun` and tests).

use std::collections::BTreeMap;

/// A field of a channel's schema: name and width.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SchemaField {
    /// Field name.
    pub name: String,
    /// Number of float64 values.
    pub width: usize,
}

/// One channel of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelInfo {
    /// Channel id.
    pub id: u16,
    /// Topic.
    pub topic: String,
    /// Schema name.
    pub schema: String,
    /// Fields parsed from the schema (empty when it is not a ferrolink schema).
    pub fields: Vec<SchemaField>,
    /// Channel metadata.
    pub metadata: BTreeMap<String, String>,
    /// Message count.
    pub messages: u64,
}

/// The decoded messages of a channel: (log time in ns, values).
pub type Messages = Vec<(u64, Vec<f64>)>;

/// A metadata record: its name and its key-value pairs.
pub type MetadataRecord = (String, BTreeMap<String, String>);

/// An attachment: name, media type and content.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Attached {
    /// Attachment name (`source/<file>` or `resolved_params.yaml`).
    pub name: String,
    /// Media type.
    pub media_type: String,
    /// Content.
    pub data: Vec<u8>,
}

/// A log file read into memory.
pub struct LogReader {
    bytes: Vec<u8>,
    summary: mcap::read::Summary,
}

/// Parses a ferrolink ros2msg schema (`float64 name` / `float64[N] name` lines).
pub fn parse_schema(text: &str) -> Option<Vec<SchemaField>> {
    let mut out = Vec::new();
    for line in text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
    {
        let (ty, name) = line.split_once(' ')?;
        let width = match ty {
            "float64" => 1,
            t => t
                .strip_prefix("float64[")?
                .strip_suffix(']')?
                .parse()
                .ok()?,
        };
        out.push(SchemaField {
            name: name.trim().to_string(),
            width,
        });
    }
    Some(out)
}

impl LogReader {
    /// Reads and indexes `path`.
    pub fn open(path: &std::path::Path) -> Result<Self, String> {
        let bytes =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Self::from_bytes(bytes, &path.display().to_string())
    }

    /// Indexes a log already read into memory; `name` is the file as errors show it.
    pub fn from_bytes(bytes: Vec<u8>, name: &str) -> Result<Self, String> {
        let summary = mcap::read::Summary::read(&bytes)
            .map_err(|e| format!("{name} is not a valid MCAP file: {e}"))?
            .ok_or_else(|| format!("{name} has no summary section (was the run interrupted before the log was finished?)"))?;
        Ok(LogReader { bytes, summary })
    }

    /// The raw bytes.
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// Every channel, by id.
    pub fn channels(&self) -> Vec<ChannelInfo> {
        let counts = self
            .summary
            .stats
            .as_ref()
            .map(|s| s.channel_message_counts.clone())
            .unwrap_or_default();
        let mut out: Vec<ChannelInfo> = self
            .summary
            .channels
            .values()
            .map(|c| {
                let (schema, fields) = match &c.schema {
                    Some(s) => (
                        s.name.clone(),
                        parse_schema(&String::from_utf8_lossy(&s.data)).unwrap_or_default(),
                    ),
                    None => (String::new(), Vec::new()),
                };
                ChannelInfo {
                    id: c.id,
                    topic: c.topic.clone(),
                    schema,
                    fields,
                    metadata: c.metadata.clone(),
                    messages: counts.get(&c.id).copied().unwrap_or(0),
                }
            })
            .collect();
        out.sort_by_key(|c| c.id);
        out
    }

    /// First and last message time in nanoseconds, and the message count.
    pub fn time_range(&self) -> Option<(u64, u64, u64)> {
        self.summary
            .stats
            .as_ref()
            .map(|s| (s.message_start_time, s.message_end_time, s.message_count))
    }

    /// Every metadata record, in file order.
    pub fn metadata(&self) -> Result<Vec<MetadataRecord>, String> {
        let mut out = Vec::new();
        for idx in &self.summary.metadata_indexes {
            let m = mcap::read::metadata(&self.bytes, idx).map_err(|e| e.to_string())?;
            out.push((m.name, m.metadata));
        }
        Ok(out)
    }

    /// The metadata record called `name`.
    pub fn metadata_named(&self, name: &str) -> Option<BTreeMap<String, String>> {
        self.metadata()
            .ok()?
            .into_iter()
            .find(|(n, _)| n == name)
            .map(|(_, m)| m)
    }

    /// Every attachment, in file order.
    pub fn attachments(&self) -> Result<Vec<Attached>, String> {
        let mut out = Vec::new();
        for idx in &self.summary.attachment_indexes {
            let a = mcap::read::attachment(&self.bytes, idx).map_err(|e| e.to_string())?;
            out.push(Attached {
                name: a.name,
                media_type: a.media_type,
                data: a.data.into_owned(),
            });
        }
        Ok(out)
    }

    /// Every message of channel `id` decoded as float64s: (log time in ns, values).
    pub fn values(&self, id: u16) -> Result<Vec<(u64, Vec<f64>)>, String> {
        let mut all = self.values_of(&[id])?;
        Ok(all.remove(&id).unwrap_or_default())
    }

    /// The messages of every channel in `ids`, decoded as for [`LogReader::values`], in
    /// one pass over the file (each pass decompresses every chunk).
    pub fn values_of(&self, ids: &[u16]) -> Result<BTreeMap<u16, Messages>, String> {
        let mut out: BTreeMap<u16, Messages> = ids.iter().map(|&id| (id, Vec::new())).collect();
        for m in mcap::MessageStream::new(&self.bytes).map_err(|e| e.to_string())? {
            let m = m.map_err(|e| e.to_string())?;
            let Some(list) = out.get_mut(&m.channel.id) else {
                continue;
            };
            let data = m
                .data
                .get(4..)
                .ok_or("message shorter than its CDR header")?;
            let v = data
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect();
            list.push((m.log_time, v));
        }
        Ok(out)
    }
}
