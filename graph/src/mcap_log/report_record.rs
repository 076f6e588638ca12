//! The `report` metadata record: the diagram's resolved `report:` section, so that a log
//! is reported without its diagram.
//!
//! Keys (all values strings, as MCAP metadata is):
//!
//! - `version`: `1`;
//! - `ascent`: the initial ascent in s, left out of the "after ascent" metrics;
//! - `roles`: the roles present, comma-separated, in report order;
//! - one key per role (`position`, `disturbance_estimate`, ...): a JSON array with one
//!   object per element, in order: `{"name": "quad.pos[0]", "topic": "/quad", "field":
//!   "pos", "index": 0, "label": "x", "unit": "m"}`. The element's samples are value
//!   `index` of field `field` of the messages on `topic` (a `float64` or `float64[N]` field
//!   of the channel's ros2msg schema), at their log times.
//!
//! JSON is also YAML, so [`decode`] reads it with serde_yaml; Python's `json` reads it too.

use std::collections::BTreeMap;

use crate::mcap_log::layout::ChannelPlan;
use crate::passes::plan::Plan;
use crate::report_spec::Role;

/// Name of the metadata record.
pub const RECORD: &str = "report";

/// One element of a role as the log holds it.
#[derive(Debug, Clone, PartialEq, Eq, serde::Deserialize)]
pub struct LoggedElement {
    /// The element as named in the diagram (`quad.pos[0]`, `x.hgo.x1_hat`).
    pub name: String,
    /// Channel topic.
    pub topic: String,
    /// Field of the channel's message.
    pub field: String,
    /// Element of that field (0 for a float64 field).
    pub index: usize,
    /// Element label, or `name` when the port has none.
    pub label: String,
    /// Unit (may be empty).
    pub unit: String,
}

/// The decoded record.
#[derive(Debug, Clone, PartialEq)]
pub struct LoggedReport {
    /// Initial ascent (s).
    pub ascent: f64,
    /// The elements of each role present, in order.
    pub roles: BTreeMap<Role, Vec<LoggedElement>>,
}

/// The record of `plan`'s report, given the channels being written; `None` without a
/// `report:` section.
pub fn encode(plan: &Plan, channels: &[ChannelPlan]) -> Option<BTreeMap<String, String>> {
    let report = plan.report.as_ref()?;
    let mut m = BTreeMap::new();
    m.insert("version".into(), "1".into());
    m.insert("ascent".into(), report.ascent.to_string());
    let keys: Vec<&str> = report.roles.keys().map(|r| r.key()).collect();
    m.insert("roles".into(), keys.join(","));
    for (role, elements) in &report.roles {
        let items: Vec<String> = elements
            .iter()
            .map(|e| {
                // The plan pass checked that every report signal is logged.
                let (topic, field, index) = channels
                    .iter()
                    .find_map(|c| {
                        c.fields
                            .iter()
                            .find(|f| f.block == e.block && f.signals.contains(&e.signal))
                            .map(|f| (c.topic.as_str(), f.name.as_str(), e.signal - f.signals.start))
                    })
                    .unwrap_or(("", "", 0));
                format!(
                    "{{\"name\": {}, \"topic\": {}, \"field\": {}, \"index\": {index}, \"label\": {}, \"unit\": {}}}",
                    json_str(&e.name),
                    json_str(topic),
                    json_str(field),
                    json_str(&e.label),
                    json_str(&e.unit)
                )
            })
            .collect();
        m.insert(role.key().into(), format!("[{}]", items.join(", ")));
    }
    Some(m)
}

/// Reads a `report` record back.
pub fn decode(meta: &BTreeMap<String, String>) -> Result<LoggedReport, String> {
    match meta.get("version").map(String::as_str) {
        Some("1") => {}
        Some(v) => {
            return Err(format!(
                "`report` record version {v}: this ferrolink reads version 1"
            ))
        }
        None => return Err("the `report` record has no `version`".into()),
    }
    let ascent = meta
        .get("ascent")
        .and_then(|a| a.parse::<f64>().ok())
        .filter(|a| a.is_finite() && *a >= 0.0)
        .ok_or("the `report` record has no valid `ascent`")?;
    let mut roles = BTreeMap::new();
    let listed = meta.get("roles").map(String::as_str).unwrap_or("");
    for key in listed.split(',').filter(|k| !k.is_empty()) {
        let role = Role::from_key(key)
            .ok_or_else(|| format!("the `report` record names an unknown role `{key}`"))?;
        let text = meta
            .get(key)
            .ok_or_else(|| format!("the `report` record lists `{key}` but has no such key"))?;
        let elements: Vec<LoggedElement> = serde_yaml::from_str(text)
            .map_err(|e| format!("the `report` record's `{key}` is malformed: {e}"))?;
        roles.insert(role, elements);
    }
    Ok(LoggedReport { ascent, roles })
}

/// `s` as a JSON string literal.
fn json_str(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_strings_escape_what_json_requires() {
        assert_eq!(json_str("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
        assert_eq!(json_str("N, N m"), "\"N, N m\"");
    }

    #[test]
    fn a_record_decodes_and_bad_ones_say_why() {
        let mut m = BTreeMap::new();
        m.insert("version".to_string(), "1".to_string());
        m.insert("ascent".to_string(), "20".to_string());
        m.insert("roles".to_string(), "position,power".to_string());
        m.insert(
            "position".to_string(),
            format!(
                "[{{\"name\": \"q.pos[0]\", \"topic\": \"/q\", \"field\": \"pos\", \"index\": 0, \"label\": {}, \"unit\": \"m\"}}]",
                json_str("x: \"odd\", label")
            ),
        );
        m.insert("power".to_string(), "[]".to_string());
        let r = decode(&m).unwrap();
        assert_eq!(r.ascent, 20.0);
        assert_eq!(r.roles[&Role::Position][0].label, "x: \"odd\", label");
        assert_eq!(r.roles[&Role::Position][0].topic, "/q");
        assert!(r.roles[&Role::Power].is_empty());
        m.insert("roles".to_string(), "position,positon".to_string());
        assert!(decode(&m).unwrap_err().contains("unknown role `positon`"));
        m.insert("version".to_string(), "2".to_string());
        assert!(decode(&m).unwrap_err().contains("version 2"));
    }
}
