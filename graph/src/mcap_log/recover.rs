//! What a log without a usable summary holds, read from the start of the file up to the
//! first damage: channels, message counts, time range, metadata and attachments.

use std::collections::BTreeMap;

use mcap::records::Record;

use super::read::{parse_schema, Attached, ChannelInfo, MetadataRecord};
use super::scan::{walk, Damage, Flow};

/// The index of a log rebuilt by reading it linearly.
#[derive(Debug, Clone, Default)]
pub struct Recovered {
    /// Every channel seen, by id, with the messages read for it.
    pub channels: Vec<ChannelInfo>,
    /// The metadata records seen, in file order.
    pub metadata: Vec<MetadataRecord>,
    /// The attachments seen, in file order.
    pub attachments: Vec<Attached>,
    /// First and last log time and message count of the messages read.
    pub time_range: Option<(u64, u64, u64)>,
    /// Why the summary could not be used.
    pub why: String,
    /// Where reading stopped early, if it did.
    pub damage: Option<Damage>,
}

impl Recovered {
    /// Messages read before the end or the damage.
    pub fn messages(&self) -> u64 {
        self.time_range.map_or(0, |(_, _, n)| n)
    }

    /// One line for `inspect`: what was recovered and where reading stopped.
    pub fn describe(&self) -> String {
        let n = group_digits(self.messages());
        match &self.damage {
            Some(d) => {
                format!("recovered {n} of an unknown number of messages before the damage {d}")
            }
            None => format!("read {n} messages from the start of the file to its data end"),
        }
    }
}

/// `1234567` as `1 234 567`, for counts a person reads.
pub fn group_digits(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::with_capacity(s.len() + s.len() / 3);
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// Reads `bytes` from the start; `why` says why the summary is not used.
pub fn recover(bytes: &[u8], why: String) -> Recovered {
    let mut schemas: BTreeMap<u16, (String, Vec<u8>)> = BTreeMap::new();
    let mut channels: BTreeMap<u16, ChannelInfo> = BTreeMap::new();
    let mut out = Recovered {
        why,
        ..Recovered::default()
    };
    let mut time: Option<(u64, u64, u64)> = None;
    out.damage = walk(bytes, |_, record| {
        match record {
            Record::Schema { header, data } => {
                schemas.insert(header.id, (header.name, data.into_owned()));
            }
            Record::Channel(c) => {
                let (schema, fields) = match schemas.get(&c.schema_id) {
                    Some((name, data)) => (
                        name.clone(),
                        parse_schema(&String::from_utf8_lossy(data)).unwrap_or_default(),
                    ),
                    None => (String::new(), Vec::new()),
                };
                channels.insert(
                    c.id,
                    ChannelInfo {
                        id: c.id,
                        topic: c.topic,
                        schema,
                        fields,
                        metadata: c.metadata,
                        messages: 0,
                    },
                );
            }
            Record::Message { header, .. } => {
                if let Some(c) = channels.get_mut(&header.channel_id) {
                    c.messages += 1;
                }
                let t = header.log_time;
                time = Some(match time {
                    None => (t, t, 1),
                    Some((a, b, n)) => (a.min(t), b.max(t), n + 1),
                });
            }
            Record::Metadata(m) => out.metadata.push((m.name, m.metadata)),
            Record::Attachment { header, data, .. } => out.attachments.push(Attached {
                name: header.name,
                media_type: header.media_type,
                data: data.into_owned(),
            }),
            _ => {}
        }
        Ok(Flow::Continue)
    });
    out.channels = channels.into_values().collect();
    out.time_range = time;
    out
}
