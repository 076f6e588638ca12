//! What every drawing shows: blocks with their ports, port-level wires, and subsystem
//! instances as a tree of clusters. Built once from a [`Plan`], in block order, so every
//! renderer's output depends only on the plan.

use ferrolink_graph::passes::rates::Rate;
use ferrolink_graph::Plan;

/// How a block is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// Continuous without state.
    Plain,
    /// Discrete (dashed).
    Discrete,
    /// Continuous with state, continuous or discrete (bold).
    Stateful,
}

/// A block as drawn.
#[derive(Debug, Clone)]
pub struct BlockView {
    /// Hierarchical path, e.g. `roll.smc`.
    pub path: String,
    /// Block kind, e.g. `sliding_mode`.
    pub kind: String,
    /// Line style.
    pub look: Look,
    /// Input port names, in port order.
    pub inputs: Vec<String>,
    /// Per input: some output follows it directly (it has direct feedthrough).
    pub direct: Vec<bool>,
    /// Output port names, in port order.
    pub outputs: Vec<String>,
    /// Per output: computed from the block's state alone (no input feeds it directly).
    pub from_state: Vec<bool>,
}

impl BlockView {
    /// The block's id inside its subsystem: the last segment of its path.
    pub fn local(&self) -> &str {
        local(&self.path)
    }
}

/// One port-level wire: output `src_port` of block `src` into input `dst_port` of `dst`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wire {
    /// Source block index.
    pub src: usize,
    /// Source output port.
    pub src_port: usize,
    /// Destination block index.
    pub dst: usize,
    /// Destination input port.
    pub dst_port: usize,
}

/// A subsystem instance (or the whole diagram) as drawn: its blocks and nested clusters.
#[derive(Debug, Default)]
pub struct Cluster {
    /// Hierarchical path of the instance (empty at the top level).
    pub path: String,
    /// `roll (subsystems/axis.yaml)`; empty at the top level.
    pub title: String,
    /// Members, in block order of first appearance.
    pub items: Vec<Item>,
}

/// A member of a [`Cluster`].
#[derive(Debug)]
pub enum Item {
    /// A block, by index in [`View::blocks`].
    Block(usize),
    /// A nested subsystem instance.
    Cluster(Cluster),
}

/// The drawable content of a plan.
#[derive(Debug)]
pub struct View {
    /// Every block, in plan order.
    pub blocks: Vec<BlockView>,
    /// Every wire, ordered by source block, ports and destination.
    pub wires: Vec<Wire>,
    /// The top-level cluster: the diagram itself.
    pub root: Cluster,
}

impl View {
    /// The view of `plan`.
    pub fn new(plan: &Plan) -> View {
        let blocks = plan
            .blocks
            .iter()
            .map(|pb| {
                let spec = pb.block.spec();
                BlockView {
                    path: pb.path.clone(),
                    kind: pb.kind.to_string(),
                    look: match pb.rate {
                        Rate::Discrete { .. } => Look::Discrete,
                        // A delay's history (discrete state of a continuous block)
                        // is state too.
                        Rate::Continuous if !pb.xc.is_empty() || !pb.xd.is_empty() => {
                            Look::Stateful
                        }
                        Rate::Continuous => Look::Plain,
                    },
                    inputs: spec.inputs().iter().map(|p| p.name.clone()).collect(),
                    direct: (0..spec.inputs().len())
                        .map(|i| spec.input_has_feedthrough(i))
                        .collect(),
                    outputs: spec.outputs().iter().map(|p| p.name.clone()).collect(),
                    from_state: (0..spec.outputs().len())
                        .map(|o| (0..spec.inputs().len()).all(|i| !spec.has_feedthrough(i, o)))
                        .collect(),
                }
            })
            .collect();
        View {
            blocks,
            wires: wires(plan),
            root: cluster_tree(plan),
        }
    }

    /// `srcport -> dstport`, the label of wire `w`.
    pub fn wire_label(&self, w: &Wire) -> String {
        format!(
            "{} -> {}",
            self.blocks[w.src].outputs[w.src_port], self.blocks[w.dst].inputs[w.dst_port]
        )
    }

    /// Whether wire `w` may run backwards without hiding an algebraic dependency: its
    /// source is computed from state alone, or its destination feeds no output directly.
    /// Control loops close through such wires.
    pub fn delayed(&self, w: &Wire) -> bool {
        self.blocks[w.src].from_state[w.src_port] || !self.blocks[w.dst].direct[w.dst_port]
    }

    /// The block paths, in block order.
    pub fn paths(&self) -> impl Iterator<Item = &str> {
        self.blocks.iter().map(|b| b.path.as_str())
    }
}

/// Every port-level wire of `plan`, ordered by source block, ports and destination (the
/// edge index breaks ties, so the order never depends on the graph's storage).
fn wires(plan: &Plan) -> Vec<Wire> {
    let g = &plan.graph;
    let mut out: Vec<(usize, usize, usize, usize, usize)> = g
        .edge_indices()
        .filter_map(|e| {
            let (a, b) = g.edge_endpoints(e)?;
            let w = &g[e];
            Some((g[a], w.src_port, g[b], w.dst_port, e.index()))
        })
        .collect();
    out.sort_unstable();
    out.into_iter()
        .map(|(src, src_port, dst, dst_port, _)| Wire {
            src,
            src_port,
            dst,
            dst_port,
        })
        .collect()
}

/// The cluster tree of `plan`: every block sits in the cluster of its path's prefix.
fn cluster_tree(plan: &Plan) -> Cluster {
    let mut root = Cluster::default();
    for (bi, b) in plan.blocks.iter().enumerate() {
        let segs: Vec<&str> = b.path.split('.').collect();
        let mut node = &mut root;
        for depth in 1..segs.len() {
            let prefix = segs[..depth].join(".");
            let pos = match node
                .items
                .iter()
                .position(|it| matches!(it, Item::Cluster(c) if c.path == prefix))
            {
                Some(p) => p,
                None => {
                    node.items.push(Item::Cluster(Cluster {
                        title: cluster_title(plan, &prefix),
                        path: prefix,
                        items: Vec::new(),
                    }));
                    node.items.len() - 1
                }
            };
            node = match &mut node.items[pos] {
                Item::Cluster(c) => c,
                Item::Block(_) => unreachable!("position() only matched clusters"),
            };
        }
        node.items.push(Item::Block(bi));
    }
    root
}

/// The last segment of a hierarchical path.
pub fn local(path: &str) -> &str {
    path.rsplit('.').next().unwrap_or(path)
}

/// The title of the cluster of instance `path`: `roll (subsystems/axis.yaml)`.
fn cluster_title(plan: &Plan, path: &str) -> String {
    match plan.subsystems.iter().find(|s| s.path == path) {
        Some(s) => format!("{} ({})", local(path), s.file),
        None => local(path).to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph_view::fixtures::{flat, nested};

    #[test]
    fn blocks_carry_kind_look_and_ports() {
        let v = View::new(&flat());
        let k = &v.blocks[1];
        assert_eq!((k.path.as_str(), k.kind.as_str()), ("k", "gain"));
        assert_eq!(
            (k.inputs.clone(), k.outputs.clone()),
            (vec!["u".to_string()], vec!["y".to_string()])
        );
        let looks: Vec<Look> = v.blocks.iter().map(|b| b.look).collect();
        assert_eq!(
            looks,
            [Look::Plain, Look::Plain, Look::Stateful, Look::Discrete]
        );
        // An integrator's output is its state; a gain's follows its input.
        assert_eq!(
            (v.blocks[2].from_state.clone(), k.from_state.clone()),
            (vec![true], vec![false])
        );
        assert_eq!(
            (v.blocks[2].direct.clone(), k.direct.clone()),
            (vec![false], vec![true])
        );
        assert_eq!(v.wires.len(), 3);
        assert_eq!(v.wire_label(&v.wires[0]), "y -> u");
    }

    #[test]
    fn clusters_nest_by_path_prefix_with_titles() {
        let v = View::new(&nested());
        let outer = v
            .root
            .items
            .iter()
            .find_map(|i| match i {
                Item::Cluster(c) => Some(c),
                Item::Block(_) => None,
            })
            .expect("a top-level cluster");
        assert_eq!(outer.path, "outer");
        assert!(
            outer.title.starts_with("outer (") && outer.title.ends_with("outer.yaml)"),
            "{}",
            outer.title
        );
        let inner = outer
            .items
            .iter()
            .find_map(|i| match i {
                Item::Cluster(c) => Some(c),
                Item::Block(_) => None,
            })
            .expect("a nested cluster");
        assert_eq!(inner.path, "outer.inner");
        assert!(inner.title.ends_with("leaf.yaml)"), "{}", inner.title);
        assert!(
            matches!(inner.items[..], [Item::Block(b)] if v.blocks[b].path == "outer.inner.amp")
        );
    }
}
