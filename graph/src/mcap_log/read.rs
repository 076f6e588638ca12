//! Reading a ferrolink MCAP back: channels, counts, time range, metadata, attachments,
//! and the decoded values of a channel (for `inspect`, `export`, `rerun` and tests).
//!
//! Nothing read from the file is trusted: every offset and length is checked against
//! the bytes there are ([`super::scan`]), a message's size against its schema, and a
//! log whose summary is missing or corrupt is read from the start instead
//! ([`super::recover`]), up to the first damage.

use std::collections::BTreeMap;

use mcap::records::{op, Record};

use super::recover::{group_digits, recover, Recovered};
use super::scan::{parse, record_at, walk, Damage, Flow};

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
    name: String,
    index: Index,
}

/// Where channels, metadata and attachments come from.
enum Index {
    /// The summary section, as written.
    Summary(mcap::read::Summary),
    /// A linear read of the file (the summary is missing or corrupt).
    Recovered(Recovered),
}

/// Parses a ferrolink ros2msg schema into its float64 fields: `float64 name` and
/// `float64[N] name` lines, and fields of nested ferrolink types (a subsystem
/// instance's blocks), flattened to dotted paths (`hgo.xhat`) in message order, which
/// is the order of their values in the CDR message. `None` for any other schema.
pub fn parse_schema(text: &str) -> Option<Vec<SchemaField>> {
    // The main definition, then `MSG: pkg/Type` sections after separator lines.
    let mut sections = text.split('\n').fold(vec![String::new()], |mut acc, line| {
        if line.len() >= 3 && line.trim_end().chars().all(|c| c == '=') {
            acc.push(String::new());
        } else {
            let last = acc.last_mut().expect("one section at least");
            last.push_str(line);
            last.push('\n');
        }
        acc
    });
    let main = sections.remove(0);
    let mut types: BTreeMap<String, String> = BTreeMap::new();
    for sec in sections {
        let sec = sec.trim_start();
        let (first, rest) = sec.split_once('\n').unwrap_or((sec, ""));
        let name = first.trim().strip_prefix("MSG:")?.trim();
        types.insert(short_type(name), rest.to_string());
    }
    let mut out = Vec::new();
    let mut budget = MAX_LINES;
    flatten(&main, "", &types, 0, &mut budget, &mut out)?;
    Some(out)
}

/// `pkg/msg/Type` and `pkg/Type` name the same type.
fn short_type(name: &str) -> String {
    match (name.split('/').next(), name.rsplit('/').next()) {
        (Some(pkg), Some(ty)) if pkg != ty => format!("{pkg}/{ty}"),
        _ => name.to_string(),
    }
}

/// Nesting deeper than this is not a ferrolink schema (nor is a cyclic one).
const MAX_DEPTH: usize = 32;
/// Lines read, over every expansion of every nested type: bounds what a corrupt schema
/// costs (a type used twice by a type used twice... doubles at each level).
const MAX_LINES: usize = 1 << 20;

fn flatten(
    def: &str,
    prefix: &str,
    types: &BTreeMap<String, String>,
    depth: usize,
    budget: &mut usize,
    out: &mut Vec<SchemaField>,
) -> Option<()> {
    if depth > MAX_DEPTH {
        return None;
    }
    for line in def
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
    {
        *budget = budget.checked_sub(1)?;
        let (ty, name) = line.split_once(' ')?;
        let name = format!("{prefix}{}", name.trim());
        let width = match ty {
            "float64" => 1,
            t if t.starts_with("float64[") => t
                .strip_prefix("float64[")?
                .strip_suffix(']')?
                .parse()
                .ok()?,
            t => {
                let inner = types.get(&short_type(t))?;
                flatten(inner, &format!("{name}."), types, depth + 1, budget, out)?;
                continue;
            }
        };
        out.push(SchemaField { name, width });
    }
    Some(())
}

impl LogReader {
    /// Reads and indexes `path`; an error if the log is damaged.
    pub fn open(path: &std::path::Path) -> Result<Self, String> {
        let bytes = read(path)?;
        Self::from_bytes(bytes, &path.display().to_string())
    }

    /// Reads and indexes `path`, keeping what can be read of a damaged log (see
    /// [`LogReader::recovery`]).
    pub fn open_recovering(path: &std::path::Path) -> Result<Self, String> {
        let bytes = read(path)?;
        Self::from_bytes_recovering(bytes, &path.display().to_string())
    }

    /// Indexes a log already read into memory; `name` is the file as errors show it. An
    /// error if the summary is unusable and the file is damaged before its data end.
    pub fn from_bytes(bytes: Vec<u8>, name: &str) -> Result<Self, String> {
        let log = Self::from_bytes_recovering(bytes, name)?;
        if let Index::Recovered(r) = &log.index {
            if r.damage.is_some() {
                return Err(format!(
                    "{name} is damaged: {}; read from the start, it {} \
                     (`ferrolink inspect` shows what can be recovered)",
                    r.why,
                    r.describe()
                ));
            }
        }
        Ok(log)
    }

    /// Like [`LogReader::from_bytes`], but a damaged log is indexed up to its damage.
    /// An error only when the file is not an MCAP file at all.
    pub fn from_bytes_recovering(bytes: Vec<u8>, name: &str) -> Result<Self, String> {
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(format!(
                "{name} is not a valid MCAP file: it does not start with the MCAP magic bytes"
            ));
        }
        let index = match mcap::read::Summary::read(&bytes) {
            Ok(Some(s)) => Index::Summary(s),
            Ok(None) => Index::Recovered(recover(
                &bytes,
                "it has no summary section (was the run interrupted before the log was finished?)"
                    .into(),
            )),
            Err(e) => Index::Recovered(recover(
                &bytes,
                format!("its summary section cannot be read ({e}; truncated or corrupt?)"),
            )),
        };
        Ok(LogReader {
            bytes,
            name: name.to_string(),
            index,
        })
    }

    /// How the log was read when its summary was unusable: why, what was recovered and
    /// where the damage is. `None` for a log read through its summary.
    pub fn recovery(&self) -> Option<&Recovered> {
        match &self.index {
            Index::Summary(_) => None,
            Index::Recovered(r) => Some(r),
        }
    }

    /// The raw bytes.
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// Every channel, by id.
    pub fn channels(&self) -> Vec<ChannelInfo> {
        let summary = match &self.index {
            Index::Summary(s) => s,
            Index::Recovered(r) => return r.channels.clone(),
        };
        let counts = summary
            .stats
            .as_ref()
            .map(|s| s.channel_message_counts.clone())
            .unwrap_or_default();
        let mut out: Vec<ChannelInfo> = summary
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
        match &self.index {
            Index::Summary(s) => s
                .stats
                .as_ref()
                .map(|s| (s.message_start_time, s.message_end_time, s.message_count)),
            Index::Recovered(r) => r.time_range,
        }
    }

    /// The record an index entry points at, checked to be one whole record of `want`.
    fn indexed(&self, offset: u64, length: u64, want: u8) -> Result<Record<'_>, String> {
        let at = usize::try_from(offset).unwrap_or(usize::MAX);
        let (opcode, body, end) = record_at(&self.bytes, at)?;
        if opcode != want || (end - at) as u64 != length {
            return Err(format!(
                "the summary's index points at a {} record of {} bytes, not a {} record of \
                 {length} bytes",
                super::scan::kind(opcode),
                end - at,
                super::scan::kind(want)
            ));
        }
        parse(opcode, body)
    }

    /// Every metadata record, in file order.
    pub fn metadata(&self) -> Result<Vec<MetadataRecord>, String> {
        let summary = match &self.index {
            Index::Summary(s) => s,
            Index::Recovered(r) => return Ok(r.metadata.clone()),
        };
        let mut out = Vec::new();
        for idx in &summary.metadata_indexes {
            let at = |e: String| format!("metadata `{}` at byte {}: {e}", idx.name, idx.offset);
            match self
                .indexed(idx.offset, idx.length, op::METADATA)
                .map_err(at)?
            {
                Record::Metadata(m) => out.push((m.name, m.metadata)),
                _ => return Err(at("not a metadata record".into())),
            }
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
        let summary = match &self.index {
            Index::Summary(s) => s,
            Index::Recovered(r) => return Ok(r.attachments.clone()),
        };
        let mut out = Vec::new();
        for idx in &summary.attachment_indexes {
            let at = |e: String| format!("attachment `{}` at byte {}: {e}", idx.name, idx.offset);
            match self
                .indexed(idx.offset, idx.length, op::ATTACHMENT)
                .map_err(at)?
            {
                Record::Attachment { header, data, .. } => out.push(Attached {
                    name: header.name,
                    media_type: header.media_type,
                    data: data.into_owned(),
                }),
                _ => return Err(at("not an attachment record".into())),
            }
        }
        Ok(out)
    }

    /// Every message of channel `id` decoded as float64s: (log time in ns, values).
    pub fn values(&self, id: u16) -> Result<Vec<(u64, Vec<f64>)>, String> {
        let mut all = self.values_of(&[id])?;
        Ok(all.remove(&id).unwrap_or_default())
    }

    /// The messages of every channel in `ids`, decoded as for [`LogReader::values`], in
    /// one pass over the file (each pass decompresses every chunk). An error at the
    /// first damage.
    pub fn values_of(&self, ids: &[u16]) -> Result<BTreeMap<u16, Messages>, String> {
        let (out, damage) = self.values_recovering(ids);
        match damage {
            None => Ok(out),
            Some(d) => Err(self.describe_damage(&out, &d)),
        }
    }

    /// What reading messages recovered before `d`, for an error message.
    pub fn describe_damage(&self, read: &BTreeMap<u16, Messages>, d: &Damage) -> String {
        let n: usize = read.values().map(Vec::len).sum();
        let total = match &self.index {
            Index::Summary(_) => {
                let channels = self.channels();
                let all: u64 = channels
                    .iter()
                    .filter(|c| read.contains_key(&c.id))
                    .map(|c| c.messages)
                    .sum();
                group_digits(all)
            }
            Index::Recovered(_) => "an unknown number of".into(),
        };
        format!(
            "{}: recovered {} of {total} messages before the damage {d}",
            self.name,
            group_digits(n as u64)
        )
    }

    /// Like [`LogReader::values_of`], but keeps the messages read before the first
    /// damage and returns the damage beside them.
    pub fn values_recovering(&self, ids: &[u16]) -> (BTreeMap<u16, Messages>, Option<Damage>) {
        let mut out: BTreeMap<u16, Messages> = ids.iter().map(|&id| (id, Vec::new())).collect();
        // Per channel: topic, and the CDR size its schema gives (None: not a ferrolink
        // schema, decoded leniently as before).
        let shapes: BTreeMap<u16, (String, Option<usize>)> = self
            .channels()
            .into_iter()
            .filter(|c| out.contains_key(&c.id))
            .map(|c| {
                let n: usize = c.fields.iter().map(|f| f.width).sum();
                let size = (!c.fields.is_empty()).then(|| n.saturating_mul(8).saturating_add(4));
                (c.id, (c.topic, size))
            })
            .collect();
        let damage = walk(&self.bytes, |_, record| {
            let Record::Message { header, data } = record else {
                return Ok(Flow::Continue);
            };
            let Some(list) = out.get_mut(&header.channel_id) else {
                return Ok(Flow::Continue);
            };
            let (topic, size) = shapes
                .get(&header.channel_id)
                .map_or(("?", None), |(t, s)| (t.as_str(), *s));
            let wrong = match size {
                Some(s) => data.len() != s,
                None => data.len() < 4,
            };
            if wrong {
                return Err(format!(
                    "message {} of channel {topic} (log time {} ns) has {} bytes, but its \
                     schema needs {}",
                    list.len(),
                    header.log_time,
                    data.len(),
                    size.map_or("a 4-byte CDR header".to_string(), |s| format!(
                        "{s} (a 4-byte CDR header and its float64s)"
                    ))
                ));
            }
            let v = data[4..]
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("chunks_exact(8)")))
                .collect();
            list.push((header.log_time, v));
            Ok(Flow::Continue)
        });
        (out, damage)
    }
}

fn read(path: &std::path::Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(text: &str) -> Option<Vec<(String, usize)>> {
        parse_schema(text).map(|f| f.into_iter().map(|f| (f.name, f.width)).collect())
    }

    #[test]
    fn nested_types_flatten_to_dotted_fields_in_message_order() {
        let sep = "=".repeat(80);
        let text = format!(
            "ferrolink/Pi a\nfloat64[2] both\nferrolink/msg/Pi b\n{sep}\nMSG: ferrolink/Pi\n\
             ferrolink/Gain p\nfloat64 x\n{sep}\nMSG: ferrolink/Gain\nfloat64 y\n"
        );
        let want = [
            ("a.p.y", 1),
            ("a.x", 1),
            ("both", 2),
            ("b.p.y", 1),
            ("b.x", 1),
        ];
        let want: Vec<(String, usize)> = want.iter().map(|(n, w)| (n.to_string(), *w)).collect();
        assert_eq!(names(&text), Some(want));
        assert_eq!(names("float64 y\nfloat64[3] z\n").unwrap().len(), 2);
    }

    #[test]
    fn other_and_cyclic_schemas_are_not_ferrolink_schemas() {
        assert_eq!(names(super::super::pose::TF_SCHEMA), None);
        let sep = "=".repeat(80);
        assert_eq!(
            names(&format!(
                "ferrolink/A a\n{sep}\nMSG: ferrolink/A\nferrolink/A a\n"
            )),
            None
        );
        assert_eq!(names("ferrolink/Missing m\n"), None);
        assert_eq!(names("string s\n"), None);
        // Each type uses the next twice: 2^30 fields, refused within the line budget.
        let mut text = String::from("ferrolink/T0 a\nferrolink/T0 b\n");
        for i in 0..30 {
            let next = format!("ferrolink/T{} a\nferrolink/T{} b\n", i + 1, i + 1);
            text += &format!("{sep}\nMSG: ferrolink/T{i}\n{next}");
        }
        text += &format!("{sep}\nMSG: ferrolink/T30\nfloat64 y\n");
        assert_eq!(names(&text), None);
    }
}
