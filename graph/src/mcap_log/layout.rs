//! The channel layout: one channel per top-level block, and one per subsystem
//! instance carrying all its logged blocks, so a step costs one message per top-level
//! entry of the diagram instead of one per block (message count drives the writer's
//! time and the file's size: each message is a record header and a 16-byte index
//! entry). Schemas are ros2msg, generated from the ports at run time: a block is a
//! message type with one float64 field per port (a fixed-size float64 array for a port
//! wider than one); a subsystem instance is a message type with one field per inner
//! block or nested instance, so Foxglove addresses a port as `/x/hgo/xhat`'s path
//! `/x.hgo.xhat[0]`, picked from the message's field tree like any field.
//!
//! A block whose log rate differs from the first logged block of its instance keeps a
//! channel of its own, `/x/blk`.

use std::collections::BTreeMap;
use std::ops::Range;

use crate::passes::plan::Plan;
use crate::passes::rates::Rate;

/// One field of a channel's message: one output port.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Field path in the message: the port name, behind the names of the inner blocks
    /// and instances that lead to it (`hgo.xhat`), each sanitised to `[a-z][a-z0-9_]*`
    /// with no `__` and no trailing `_`.
    pub name: String,
    /// Number of float64 values.
    pub width: usize,
    /// Range of the port in the signal buffer.
    pub signals: Range<usize>,
    /// Index of the block in the plan.
    pub block: usize,
}

/// One channel: a block's logged ports, or a subsystem instance's.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelPlan {
    /// Topic: `/` + the block path (or the instance's) with `.` replaced by `/`.
    pub topic: String,
    /// ros2msg schema name, `ferrolink/msg/<Type>`.
    pub schema_name: String,
    /// ros2msg schema text, with the definitions of nested types after it.
    pub schema_text: String,
    /// The fields in message order.
    pub fields: Vec<Field>,
    /// Log every N-th step.
    pub every: u64,
    /// Channel metadata: block (or instance), kind, sample time, labels and units per
    /// field; for an instance, kind and sample time per inner block.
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

/// A ros2msg type name (`[A-Z][A-Za-z0-9]*`) from a kind or file name.
fn camel(kind: &str) -> String {
    sanitize(kind)
        .split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next().map_or(String::new(), |f| {
                f.to_ascii_uppercase().to_string() + c.as_str()
            })
        })
        .collect()
}

/// The ros2msg types of one file: each name stands for one definition; kinds or
/// subsystems whose definitions differ get `Name`, `Name2`, ...
#[derive(Default)]
struct Types {
    /// (name, definition) in order of creation.
    defs: Vec<(String, String)>,
}

impl Types {
    /// The name of `text` for a type named after `base`: the first of `base`, `base2`,
    /// ... that is free or already stands for `text`.
    fn name(&mut self, base: &str, text: &str) -> String {
        for i in 1.. {
            let name = if i == 1 {
                base.to_string()
            } else {
                format!("{base}{i}")
            };
            match self.defs.iter().find(|(n, _)| *n == name) {
                None => {
                    self.defs.push((name.clone(), text.to_string()));
                    return name;
                }
                Some((_, t)) if t == text => return name,
                Some(_) => {}
            }
        }
        unreachable!("some name is free")
    }

    fn text(&self, name: &str) -> &str {
        self.defs
            .iter()
            .find(|(n, _)| n == name)
            .map_or("", |(_, t)| t.as_str())
    }
}

/// A logged block's ports as fields, and the channel metadata of those fields.
fn block_fields(
    plan: &Plan,
    b: usize,
    prefix: &str,
    meta: &mut BTreeMap<String, String>,
) -> Vec<Field> {
    let pb = &plan.blocks[b];
    let mut fields: Vec<Field> = Vec::new();
    for (p, port) in pb.block.spec().outputs().iter().enumerate() {
        if !pb.log_ports[p] {
            continue;
        }
        let own = unique(sanitize(&port.name), |n| {
            fields.iter().any(|f| f.name[prefix.len()..] == *n)
        });
        let name = format!("{prefix}{own}");
        meta.insert(format!("labels.{name}"), port.labels_joined(","));
        if !port.unit.is_empty() {
            meta.insert(format!("unit.{name}"), port.unit.clone());
        }
        if own != port.name {
            meta.insert(format!("port.{name}"), port.name.clone());
        }
        fields.push(Field {
            name,
            width: port.width,
            signals: plan.output_range(b, p),
            block: b,
        });
    }
    fields
}

/// `name`, or `name_2`, `name_3`, ... the first that `taken` says is free.
fn unique(name: String, taken: impl Fn(&str) -> bool) -> String {
    let mut out = name.clone();
    let mut n = 2;
    while taken(&out) {
        out = format!("{name}_{n}");
        n += 1;
    }
    out
}

/// The ros2msg definition of a block type: one line per port.
fn leaf_text(fields: &[Field], prefix: &str) -> String {
    fields
        .iter()
        .map(|f| {
            let name = &f.name[prefix.len()..];
            if f.width == 1 {
                format!("float64 {name}\n")
            } else {
                format!("float64[{}] {name}\n", f.width)
            }
        })
        .collect()
}

fn sample_time(plan: &Plan, b: usize) -> String {
    match plan.blocks[b].rate {
        Rate::Continuous => "continuous".into(),
        Rate::Discrete { period, offset } => format!(
            "period {} s, offset {} s",
            period as f64 * plan.sim.dt,
            offset as f64 * plan.sim.dt
        ),
    }
}

/// A subsystem instance (or the part of one) being laid out: its members in block
/// order, each an inner block or a nested instance.
struct Node {
    /// Path of the instance (`x`, `x.inner`).
    path: String,
    members: Vec<(String, Member)>,
}

enum Member {
    Block(usize),
    Instance(Node),
}

impl Node {
    /// Adds block `b` under the member its path names (creating nested instances).
    fn insert(&mut self, b: usize, rest: &str) {
        match rest.split_once('.') {
            None => self.members.push((rest.to_string(), Member::Block(b))),
            Some((head, tail)) => {
                let found = self
                    .members
                    .iter_mut()
                    .find(|(n, m)| n == head && matches!(m, Member::Instance(_)));
                match found {
                    Some((_, Member::Instance(node))) => node.insert(b, tail),
                    _ => {
                        let mut node = Node {
                            path: format!("{}.{head}", self.path),
                            members: Vec::new(),
                        };
                        node.insert(b, tail);
                        self.members
                            .push((head.to_string(), Member::Instance(node)));
                    }
                }
            }
        }
    }

    /// Lays the node out under field `prefix`: appends its fields and metadata, and
    /// returns its type name; `deps` collects the nested types in first-use order.
    fn lay_out(
        &self,
        plan: &Plan,
        types: &mut Types,
        prefix: &str,
        fields: &mut Vec<Field>,
        meta: &mut BTreeMap<String, String>,
        deps: &mut Vec<String>,
    ) -> String {
        let mut text = String::new();
        let mut names: Vec<String> = Vec::new();
        for (member, m) in &self.members {
            let name = unique(sanitize(member), |n| names.iter().any(|x| x == n));
            names.push(name.clone());
            let inner = format!("{prefix}{name}.");
            let ty = match m {
                Member::Block(b) => {
                    let pb = &plan.blocks[*b];
                    let own = block_fields(plan, *b, &inner, meta);
                    let path = &inner[..inner.len() - 1];
                    meta.insert(format!("kind.{path}"), pb.kind.to_string());
                    meta.insert(format!("sample_time.{path}"), sample_time(plan, *b));
                    let ty = types.name(&camel(pb.kind), &leaf_text(&own, &inner));
                    fields.extend(own);
                    ty
                }
                Member::Instance(node) => node.lay_out(plan, types, &inner, fields, meta, deps),
            };
            if !deps.contains(&ty) {
                deps.push(ty.clone());
            }
            text += &format!("ferrolink/{ty} {name}\n");
        }
        types.name(&camel(&subsystem_stem(plan, &self.path)), &text)
    }
}

/// The file name of the subsystem behind instance `path`, without folder and extension
/// (`position_axis`), or `subsystem`.
fn subsystem_stem(plan: &Plan, path: &str) -> String {
    plan.subsystems
        .iter()
        .find(|s| s.path == path)
        .and_then(|s| {
            let file = s.file.rsplit(['/', '\\']).next()?;
            Some(file.split('.').next().unwrap_or(file).to_string())
        })
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "subsystem".into())
}

/// The ros2msg separator between a definition and the next nested one.
const SEPARATOR: &str =
    "================================================================================\n";

/// The channels of every logged top-level block and subsystem instance, in the order
/// of their first logged block.
pub fn channel_plans(plan: &Plan) -> Vec<ChannelPlan> {
    // Top-level entries in order: a block alone, or an instance with its blocks.
    enum Entry {
        Block(usize),
        Instance(Node, u64),
    }
    let mut entries: Vec<Entry> = Vec::new();
    for (b, pb) in plan.blocks.iter().enumerate() {
        let Some(every) = pb.log_every else { continue };
        if !pb.log_ports.iter().any(|&p| p) {
            continue;
        }
        let Some((top, rest)) = pb.path.split_once('.') else {
            entries.push(Entry::Block(b));
            continue;
        };
        let at = entries
            .iter()
            .position(|e| matches!(e, Entry::Instance(n, _) if n.path == top));
        match at {
            Some(i) => match &mut entries[i] {
                Entry::Instance(node, e) if *e == every => node.insert(b, rest),
                // Another rate than its instance's: a channel of its own.
                _ => entries.push(Entry::Block(b)),
            },
            None => {
                let mut node = Node {
                    path: top.to_string(),
                    members: Vec::new(),
                };
                node.insert(b, rest);
                entries.push(Entry::Instance(node, every));
            }
        }
    }
    let mut types = Types::default();
    let mut out = Vec::new();
    for e in entries {
        let mut metadata = BTreeMap::new();
        let (path, every, ty, text, fields) = match e {
            Entry::Block(b) => {
                let pb = &plan.blocks[b];
                let fields = block_fields(plan, b, "", &mut metadata);
                let text = leaf_text(&fields, "");
                let ty = types.name(&camel(pb.kind), &text);
                metadata.insert("kind".into(), pb.kind.to_string());
                metadata.insert("sample_time".into(), sample_time(plan, b));
                (pb.path.clone(), pb.log_every.unwrap_or(1), ty, text, fields)
            }
            Entry::Instance(node, every) => {
                let mut fields = Vec::new();
                let mut deps = Vec::new();
                let ty = node.lay_out(plan, &mut types, "", &mut fields, &mut metadata, &mut deps);
                let mut text = types.text(&ty).to_string();
                for d in &deps {
                    text += SEPARATOR;
                    text += &format!("MSG: ferrolink/{d}\n");
                    text += types.text(d);
                }
                metadata.insert("kind".into(), "subsystem".into());
                if let Some(s) = plan.subsystems.iter().find(|s| s.path == node.path) {
                    metadata.insert("file".into(), s.file.clone());
                }
                (node.path, every, ty, text, fields)
            }
        };
        metadata.insert("block".into(), path.clone());
        metadata.insert("every".into(), every.to_string());
        out.push(ChannelPlan {
            topic: format!("/{}", path.replace('.', "/")),
            schema_name: format!("ferrolink/msg/{ty}"),
            schema_text: text,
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
