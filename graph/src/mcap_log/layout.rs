//! The channel layout: one channel per logged block, one float64 field per port
//! (a fixed-size float64 array for a port wider than one), as ros2msg schemas
//! generated from the ports at run time.

use std::collections::BTreeMap;
use std::ops::Range;

use crate::passes::plan::Plan;
use crate::passes::rates::Rate;

/// One field of a channel's message: one output port.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Field name, sanitised to `[a-z][a-z0-9_]*` with no `__` and no trailing `_`.
    pub name: String,
    /// Number of float64 values.
    pub width: usize,
    /// Range of the port in the signal buffer.
    pub signals: Range<usize>,
}

/// One channel: a block's logged ports.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelPlan {
    /// Index of the block in the plan.
    pub block: usize,
    /// Topic, `/` + the block path with `.` replaced by `/`.
    pub topic: String,
    /// ros2msg schema name, `ferrolink/msg/<Kind>`.
    pub schema_name: String,
    /// ros2msg schema text.
    pub schema_text: String,
    /// The fields in message order.
    pub fields: Vec<Field>,
    /// Log every N-th step.
    pub every: u64,
    /// Channel metadata: block, kind, sample time, labels and units per field.
    pub metadata: BTreeMap<String, String>,
}

impl ChannelPlan {
    /// Number of float64 values per message.
    pub fn n_values(&self) -> usize {
        self.fields.iter().map(|f| f.width).sum()
    }
}

/// Makes a port or label name acceptable to Foxglove's and Python's ros2msg parsers.
pub fn sanitize(name: &str) -> String {
    let mut s = String::with_capacity(name.len() + 1);
    for c in name.chars() {
        let c = c.to_ascii_lowercase();
        let c = if c.is_ascii_lowercase() || c.is_ascii_digit() {
            c
        } else {
            '_'
        };
        if !(c == '_' && (s.is_empty() || s.ends_with('_'))) {
            s.push(c);
        }
    }
    while s.ends_with('_') {
        s.pop();
    }
    if !s.starts_with(|c: char| c.is_ascii_lowercase()) {
        s.insert_str(0, if s.is_empty() { "value" } else { "p" });
    }
    s
}

fn camel(kind: &str) -> String {
    kind.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next().map_or(String::new(), |f| {
                f.to_ascii_uppercase().to_string() + c.as_str()
            })
        })
        .collect()
}

/// The channels of every logged block, in file order.
pub fn channel_plans(plan: &Plan) -> Vec<ChannelPlan> {
    let mut out = Vec::new();
    let mut schemas: Vec<(&str, String, String)> = Vec::new();
    for (b, pb) in plan.blocks.iter().enumerate() {
        let Some(every) = pb.log_every else { continue };
        let spec = pb.block.spec();
        let mut fields: Vec<Field> = Vec::new();
        let mut metadata = BTreeMap::new();
        for (p, port) in spec.outputs().iter().enumerate() {
            if !pb.log_ports[p] {
                continue;
            }
            let mut name = sanitize(&port.name);
            let base = name.clone();
            let mut n = 2;
            while fields.iter().any(|f| f.name == name) {
                name = format!("{base}_{n}");
                n += 1;
            }
            metadata.insert(format!("labels.{name}"), port.labels_joined(","));
            if !port.unit.is_empty() {
                metadata.insert(format!("unit.{name}"), port.unit.clone());
            }
            if name != port.name {
                metadata.insert(format!("port.{name}"), port.name.clone());
            }
            fields.push(Field {
                name,
                width: port.width,
                signals: plan.output_range(b, p),
            });
        }
        if fields.is_empty() {
            continue;
        }
        let schema_text: String = fields
            .iter()
            .map(|f| {
                if f.width == 1 {
                    format!("float64 {}\n", f.name)
                } else {
                    format!("float64[{}] {}\n", f.width, f.name)
                }
            })
            .collect();
        // One schema per distinct layout of a kind; instances with equal ports share it.
        let known = schemas
            .iter()
            .find(|(k, t, _)| *k == pb.kind && *t == schema_text);
        let schema_name = match known {
            Some((_, _, n)) => n.clone(),
            None => {
                let base = format!("ferrolink/msg/{}", camel(pb.kind));
                let same_kind = schemas.iter().filter(|(k, _, _)| *k == pb.kind).count();
                let name = if same_kind == 0 {
                    base
                } else {
                    format!("{base}{}", same_kind + 1)
                };
                schemas.push((pb.kind, schema_text.clone(), name.clone()));
                name
            }
        };
        metadata.insert("block".into(), pb.path.clone());
        metadata.insert("kind".into(), pb.kind.to_string());
        metadata.insert("every".into(), every.to_string());
        metadata.insert(
            "sample_time".into(),
            match pb.rate {
                Rate::Continuous => "continuous".into(),
                Rate::Discrete { period, offset } => format!(
                    "period {} s, offset {} s",
                    period as f64 * plan.sim.dt,
                    offset as f64 * plan.sim.dt
                ),
            },
        );
        out.push(ChannelPlan {
            block: b,
            topic: format!("/{}", pb.path.replace('.', "/")),
            schema_name,
            schema_text,
            fields,
            every,
            metadata,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_valid_ros2msg_fields() {
        assert_eq!(sanitize("omegaX"), "omegax");
        assert_eq!(sanitize("Thrust"), "thrust");
        assert_eq!(sanitize("u__1_"), "u_1");
        assert_eq!(sanitize("1st"), "p1st");
        assert_eq!(sanitize("_"), "value");
        assert_eq!(camel("first_order_lag"), "FirstOrderLag");
    }
}
