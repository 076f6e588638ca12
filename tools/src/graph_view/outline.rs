//! The walk DOT and Mermaid share: an id for every block, the cluster tree depth-first
//! with one indentation step per level, then the wires. Each format only says how it
//! writes a block, a cluster's opening and closing, and a wire.

use super::ids::Ids;
use super::model::{BlockView, Cluster, Item, View};

/// How one text format writes the parts of an outline. Every method appends whole lines
/// to `s`; `pad` is the indentation of the line.
pub trait Syntax {
    /// Block `b`, drawn as node `node`.
    fn block(&self, s: &mut String, pad: &str, node: &str, b: &BlockView);
    /// The opening of cluster `c`, drawn with id `id`.
    fn open(&self, s: &mut String, pad: &str, id: &str, c: &Cluster);
    /// The closing of the cluster opened last.
    fn close(&self, s: &mut String, pad: &str);
    /// A wire from node `src` to node `dst`, labelled `label` (not escaped).
    fn wire(&self, s: &mut String, src: &str, dst: &str, label: &str);
}

/// Writes every block, cluster and wire of `view` to `s` in `syntax`, the top level
/// indented once; returns the node id of every block, in block order.
pub fn write(view: &View, syntax: &impl Syntax, s: &mut String) -> Vec<String> {
    let mut ids = Ids::default();
    // Block ids first, so a cluster's id never takes a block's.
    let nodes = ids.nodes(view.paths());
    cluster(view, syntax, &view.root, &nodes, &mut ids, 1, s);
    for w in &view.wires {
        syntax.wire(s, &nodes[w.src], &nodes[w.dst], &view.wire_label(w));
    }
    nodes
}

/// Writes the members of `c` at indentation `depth`, nested clusters between their
/// opening and closing.
fn cluster(
    view: &View,
    syntax: &impl Syntax,
    c: &Cluster,
    nodes: &[String],
    ids: &mut Ids,
    depth: usize,
    s: &mut String,
) {
    let pad = "  ".repeat(depth);
    for item in &c.items {
        match item {
            Item::Block(b) => syntax.block(s, &pad, &nodes[*b], &view.blocks[*b]),
            Item::Cluster(sub) => {
                let id = ids.fresh(&sub.path);
                syntax.open(s, &pad, &id, sub);
                cluster(view, syntax, sub, nodes, ids, depth + 1, s);
                syntax.close(s, &pad);
            }
        }
    }
}
