//! `ferrolink graph`: the block graph as DOT or Mermaid.
//!
//! One node per block, identified by its sanitised hierarchical path and labelled with
//! its local id and kind; blocks of a subsystem instance sit in a (nested) cluster; one
//! edge per port-level wire, labelled `srcport -> dstport`. Discrete blocks are drawn
//! dashed, continuous blocks with state bold. The output depends only on the plan, in
//! block order, so it is stable from run to run.

use std::collections::HashSet;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use ferrolink_graph::passes::rates::Rate;
use ferrolink_graph::Plan;

/// Output format of `ferrolink graph`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Graphviz DOT.
    Dot,
    /// Mermaid flowchart.
    Mermaid,
}

/// Prints the graph of `file`.
pub fn graph(file: &Path, format: Format, set: &[String]) -> u8 {
    match crate::compile(file, set) {
        Ok(plan) => {
            let text = render(&plan, format);
            // A closed pipe (`ferrolink graph d.yaml | head`) is not an error.
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            crate::OK
        }
        Err(code) => code,
    }
}

/// The drawing of `plan` in `format`.
fn render(plan: &Plan, format: Format) -> String {
    match format {
        Format::Dot => to_dot(plan),
        Format::Mermaid => to_mermaid(plan),
    }
}

/// Words that cannot be bare node ids in DOT or Mermaid (compared case-insensitively).
const RESERVED: &[&str] = &[
    "graph",
    "digraph",
    "subgraph",
    "node",
    "edge",
    "strict",
    "end",
    "flowchart",
    "style",
    "class",
    "classdef",
    "click",
    "linkstyle",
    "direction",
    "call",
    "href",
    "default",
];

/// Hands out unique identifiers that are valid in DOT and Mermaid without quoting.
#[derive(Default)]
struct Ids {
    /// Identifiers handed out so far.
    used: HashSet<String>,
}

impl Ids {
    /// A fresh identifier for `raw`: its letters, digits and `_`, every other character
    /// replaced by `_`, prefixed with `n_` when it would start with a digit or be a
    /// keyword, and suffixed `_2`, `_3`, ... when already taken.
    fn fresh(&mut self, raw: &str) -> String {
        let mut id: String = raw
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let starts_badly = id.chars().next().is_none_or(|c| c.is_ascii_digit());
        if starts_badly || RESERVED.iter().any(|r| r.eq_ignore_ascii_case(&id)) {
            id.insert_str(0, "n_");
        }
        let mut candidate = id.clone();
        let mut n = 2;
        while self.used.contains(&candidate) {
            candidate = format!("{id}_{n}");
            n += 1;
        }
        self.used.insert(candidate.clone());
        candidate
    }
}

/// A subsystem instance (or the whole diagram) as drawn: its blocks and nested clusters.
#[derive(Default)]
struct Cluster {
    /// Hierarchical path of the instance (empty at the top level).
    path: String,
    /// Members, in block order of first appearance.
    items: Vec<Item>,
}

/// A member of a [`Cluster`].
enum Item {
    /// A block, by index in [`Plan::blocks`].
    Block(usize),
    /// A nested subsystem instance.
    Cluster(Cluster),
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
fn local(path: &str) -> &str {
    path.rsplit('.').next().unwrap_or(path)
}

/// The title of the cluster of instance `path`: `roll (subsystems/axis.yaml)`.
fn cluster_title(plan: &Plan, path: &str) -> String {
    match plan.subsystems.iter().find(|s| s.path == path) {
        Some(s) => format!("{} ({})", local(path), s.file),
        None => local(path).to_string(),
    }
}

/// How a block is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Look {
    /// Continuous without state.
    Plain,
    /// Discrete (dashed).
    Discrete,
    /// Continuous with state (bold).
    Stateful,
}

/// How block `b` of `plan` is drawn.
fn look(plan: &Plan, b: usize) -> Look {
    let pb = &plan.blocks[b];
    match pb.rate {
        Rate::Discrete { .. } => Look::Discrete,
        Rate::Continuous if !pb.xc.is_empty() => Look::Stateful,
        Rate::Continuous => Look::Plain,
    }
}

/// One wire as drawn: source block, destination block and the port-pair label.
struct Edge {
    /// Source block index.
    src: usize,
    /// Destination block index.
    dst: usize,
    /// `srcport -> dstport`.
    label: String,
}

/// Every port-level wire of `plan`, ordered by source block, ports and destination.
fn edges(plan: &Plan) -> Vec<Edge> {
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
        .map(|(src, sp, dst, dp, _)| {
            let so = &plan.blocks[src].block.spec().outputs()[sp].name;
            let di = &plan.blocks[dst].block.spec().inputs()[dp].name;
            Edge {
                src,
                dst,
                label: format!("{so} -> {di}"),
            }
        })
        .collect()
}

/// Node identifiers of every block (in block order), allocated from `ids`.
fn node_ids(plan: &Plan, ids: &mut Ids) -> Vec<String> {
    plan.blocks.iter().map(|b| ids.fresh(&b.path)).collect()
}

/// `s` as the inside of a DOT double-quoted string (a newline becomes `\n`).
fn dot_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '"' => out.push_str("\\\""),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out
}

/// The graph as Graphviz DOT.
fn to_dot(plan: &Plan) -> String {
    let mut ids = Ids::default();
    let nodes = node_ids(plan, &mut ids);
    let mut s = String::new();
    s.push_str("// ferrolink block graph: dashed = discrete, bold = continuous with state\n");
    s.push_str("digraph ferrolink {\n");
    s.push_str("  rankdir=LR;\n");
    s.push_str("  node [shape=box, fontname=\"Helvetica\"];\n");
    s.push_str("  edge [fontname=\"Helvetica\", fontsize=10];\n");
    dot_cluster(plan, &cluster_tree(plan), &nodes, &mut ids, 1, &mut s);
    for e in edges(plan) {
        let _ = writeln!(
            s,
            "  {} -> {} [label=\"{}\"];",
            nodes[e.src],
            nodes[e.dst],
            dot_escape(&e.label)
        );
    }
    s.push_str("}\n");
    s
}

/// Writes the members of `c` at indentation `depth`, nested clusters as `subgraph cluster_*`.
fn dot_cluster(
    plan: &Plan,
    c: &Cluster,
    nodes: &[String],
    ids: &mut Ids,
    depth: usize,
    s: &mut String,
) {
    let pad = "  ".repeat(depth);
    for item in &c.items {
        match item {
            Item::Block(b) => {
                let pb = &plan.blocks[*b];
                let label = dot_escape(&format!("{}\n{}", local(&pb.path), pb.kind));
                let style = match look(plan, *b) {
                    Look::Plain => "",
                    Look::Discrete => ", style=dashed",
                    Look::Stateful => ", style=bold",
                };
                let _ = writeln!(s, "{pad}{} [label=\"{label}\"{style}];", nodes[*b]);
            }
            Item::Cluster(sub) => {
                let id = ids.fresh(&sub.path);
                let _ = writeln!(s, "{pad}subgraph cluster_{id} {{");
                let _ = writeln!(
                    s,
                    "{pad}  label=\"{}\";",
                    dot_escape(&cluster_title(plan, &sub.path))
                );
                dot_cluster(plan, sub, nodes, ids, depth + 1, s);
                let _ = writeln!(s, "{pad}}}");
            }
        }
    }
}

/// `s` as the inside of a Mermaid double-quoted label (entity codes for `"`, `<`, `#`;
/// a newline becomes `<br/>`).
fn mermaid_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '"' => out.push_str("#quot;"),
            '#' => out.push_str("#35;"),
            '<' => out.push_str("#lt;"),
            '\n' => out.push_str("<br/>"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out
}

/// The graph as a Mermaid flowchart.
fn to_mermaid(plan: &Plan) -> String {
    let mut ids = Ids::default();
    let nodes = node_ids(plan, &mut ids);
    let mut s = String::new();
    s.push_str("flowchart LR\n");
    s.push_str("  %% ferrolink block graph: dashed = discrete, bold = continuous with state\n");
    mermaid_cluster(plan, &cluster_tree(plan), &nodes, &mut ids, 1, &mut s);
    for e in edges(plan) {
        let _ = writeln!(
            s,
            "  {} -->|\"{}\"| {}",
            nodes[e.src],
            mermaid_escape(&e.label),
            nodes[e.dst]
        );
    }
    let of = |l: Look| -> Vec<&str> {
        (0..plan.blocks.len())
            .filter(|&b| look(plan, b) == l)
            .map(|b| nodes[b].as_str())
            .collect()
    };
    let (discrete, stateful) = (of(Look::Discrete), of(Look::Stateful));
    if !discrete.is_empty() {
        s.push_str("  classDef discrete stroke-dasharray: 5 5\n");
        let _ = writeln!(s, "  class {} discrete", discrete.join(","));
    }
    if !stateful.is_empty() {
        s.push_str("  classDef stateful stroke-width: 3px\n");
        let _ = writeln!(s, "  class {} stateful", stateful.join(","));
    }
    s
}

/// Writes the members of `c` at indentation `depth`, nested clusters as `subgraph ... end`.
fn mermaid_cluster(
    plan: &Plan,
    c: &Cluster,
    nodes: &[String],
    ids: &mut Ids,
    depth: usize,
    s: &mut String,
) {
    let pad = "  ".repeat(depth);
    for item in &c.items {
        match item {
            Item::Block(b) => {
                let pb = &plan.blocks[*b];
                let label = mermaid_escape(&format!("{}\n{}", local(&pb.path), pb.kind));
                let _ = writeln!(s, "{pad}{}[\"{label}\"]", nodes[*b]);
            }
            Item::Cluster(sub) => {
                let id = ids.fresh(&sub.path);
                let _ = writeln!(
                    s,
                    "{pad}subgraph {id} [\"{}\"]",
                    mermaid_escape(&cluster_title(plan, &sub.path))
                );
                mermaid_cluster(plan, sub, nodes, ids, depth + 1, s);
                let _ = writeln!(s, "{pad}end");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat diagram: a step into a gain into an integrator, and a unit delay.
    const FLAT: &str = "\
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: step
  - id: k
    kind: gain
    params: { k: 2 }
  - id: end
    kind: integrator
  - id: z
    kind: unit_delay
    sample_time: 0.1
connections:
  - src.y -> k.u
  - k.y -> end.u
  - end.y -> z.u
";

    /// [`FLAT`], compiled.
    fn flat() -> Plan {
        ferrolink_graph::compile_str(FLAT, "t.yaml", Path::new("."), &[])
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// A diagram with instance `outer` of a subsystem that holds instance `inner` of
    /// another, written to a fresh temp dir.
    fn nested() -> Plan {
        // One folder per call: tests run in parallel and each removes its own.
        static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("ferrolink-graph-test-{}-{n}", std::process::id()));
        std::fs::create_dir_all(dir.join("subs")).unwrap();
        std::fs::write(
            dir.join("subs/leaf.yaml"),
            "\
version: 1
params: { k: 1.0 }
inports: { u: 1 }
outports: { y: 1 }
blocks:
  - id: amp
    kind: gain
    params: { k: $k }
connections:
  - in.u -> amp.u
  - amp.y -> out.y
",
        )
        .unwrap();
        std::fs::write(
            dir.join("subs/outer.yaml"),
            "\
version: 1
inports: { u: 1 }
outports: { y: 1 }
blocks:
  - id: inner
    kind: subsystem
    file: leaf.yaml
    params: { k: 3 }
  - id: acc
    kind: integrator
connections:
  - in.u -> inner.u
  - inner.y -> acc.u
  - acc.y -> out.y
",
        )
        .unwrap();
        std::fs::write(
            dir.join("top.yaml"),
            "\
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: src
    kind: step
  - id: outer
    kind: subsystem
    file: subs/outer.yaml
  - id: k
    kind: gain
connections:
  - src.y -> outer.u
  - outer.y -> k.u
",
        )
        .unwrap();
        let plan = ferrolink_graph::compile_file(&dir.join("top.yaml"), &[])
            .unwrap_or_else(|e| panic!("{e}"));
        let _ = std::fs::remove_dir_all(&dir);
        plan
    }

    #[test]
    fn dot_has_one_node_per_block_with_id_and_kind() {
        let dot = to_dot(&flat());
        assert!(dot.contains("digraph ferrolink {"), "{dot}");
        assert!(dot.contains("  src [label=\"src\\nstep\"];"), "{dot}");
        assert!(dot.contains("  k [label=\"k\\ngain\"];"), "{dot}");
        assert!(dot.trim_end().ends_with('}'), "{dot}");
        assert_eq!(
            dot.matches("[label=\"").count(),
            4 + 3,
            "4 nodes and 3 edges: {dot}"
        );
    }

    #[test]
    fn dot_styles_discrete_dashed_and_stateful_bold() {
        let dot = to_dot(&flat());
        assert!(
            dot.contains("z [label=\"z\\nunit_delay\", style=dashed];"),
            "{dot}"
        );
        // `end` is a keyword, so its id is prefixed; the label keeps the real id.
        assert!(
            dot.contains("n_end [label=\"end\\nintegrator\", style=bold];"),
            "{dot}"
        );
    }

    #[test]
    fn dot_edges_are_labelled_with_port_names() {
        let dot = to_dot(&flat());
        assert!(dot.contains("  src -> k [label=\"y -> u\"];"), "{dot}");
        assert!(dot.contains("  k -> n_end [label=\"y -> u\"];"), "{dot}");
        assert!(dot.contains("  n_end -> z [label=\"y -> u\"];"), "{dot}");
    }

    #[test]
    fn dot_nests_subsystem_instances_in_clusters() {
        let plan = nested();
        let paths: Vec<&str> = plan.blocks.iter().map(|b| b.path.as_str()).collect();
        assert!(paths.contains(&"outer.inner.amp"), "{paths:?}");
        let dot = to_dot(&plan);
        let outer = dot
            .find("  subgraph cluster_outer {\n    label=\"outer (")
            .expect(&dot);
        let inner = dot
            .find("    subgraph cluster_outer_inner {\n      label=\"inner (")
            .expect(&dot);
        let amp = dot
            .find("      outer_inner_amp [label=\"amp\\ngain\"];")
            .expect(&dot);
        let acc = dot
            .find("    outer_acc [label=\"acc\\nintegrator\", style=bold];")
            .expect(&dot);
        assert!(outer < inner && inner < amp && amp < acc, "{dot}");
        assert!(dot.contains("outer.yaml)\";"), "{dot}");
        assert!(dot.contains("leaf.yaml)\";"), "{dot}");
        // Wires through subsystem ports join the inner blocks directly.
        assert!(
            dot.contains("  src -> outer_inner_amp [label=\"y -> u\"];"),
            "{dot}"
        );
        assert!(
            dot.contains("  outer_inner_amp -> outer_acc [label=\"y -> u\"];"),
            "{dot}"
        );
        assert!(
            dot.contains("  outer_acc -> k [label=\"y -> u\"];"),
            "{dot}"
        );
        // Braces balance: every cluster is closed.
        assert_eq!(dot.matches('{').count(), dot.matches('}').count(), "{dot}");
    }

    #[test]
    fn mermaid_is_a_flowchart_with_quoted_labels() {
        let m = to_mermaid(&flat());
        assert!(m.starts_with("flowchart LR\n"), "{m}");
        assert!(m.contains("  src[\"src<br/>step\"]\n"), "{m}");
        assert!(m.contains("  n_end[\"end<br/>integrator\"]\n"), "{m}");
        assert!(m.contains("  src -->|\"y -> u\"| k\n"), "{m}");
        assert!(m.contains("  class z discrete\n"), "{m}");
        assert!(m.contains("  class n_end stateful\n"), "{m}");
        // No bare `end` node: the only `end` lines would close subgraphs, and there are none.
        assert!(!m.lines().any(|l| l.trim() == "end"), "{m}");
    }

    #[test]
    fn mermaid_nests_subgraphs_and_closes_them() {
        let m = to_mermaid(&nested());
        assert!(m.contains("  subgraph outer [\"outer ("), "{m}");
        assert!(m.contains("    subgraph outer_inner [\"inner ("), "{m}");
        assert!(
            m.contains("      outer_inner_amp[\"amp<br/>gain\"]\n"),
            "{m}"
        );
        let opens = m
            .lines()
            .filter(|l| l.trim_start().starts_with("subgraph "))
            .count();
        let closes = m.lines().filter(|l| l.trim() == "end").count();
        assert_eq!((opens, closes), (2, 2), "{m}");
        assert!(m.contains("  outer_acc -->|\"y -> u\"| k\n"), "{m}");
    }

    #[test]
    fn ids_are_sanitised_and_unique() {
        let mut ids = Ids::default();
        assert_eq!(ids.fresh("roll.smc"), "roll_smc");
        assert_eq!(ids.fresh("roll_smc"), "roll_smc_2");
        assert_eq!(ids.fresh("1st"), "n_1st");
        assert_eq!(ids.fresh("End"), "n_End");
        assert_eq!(ids.fresh("a-b"), "a_b");
    }

    #[test]
    fn labels_are_escaped() {
        assert_eq!(dot_escape("a \"b\" \\ c\nd"), "a \\\"b\\\" \\\\ c\\nd");
        assert_eq!(
            mermaid_escape("a \"b\" <c> #1\nd"),
            "a #quot;b#quot; #lt;c> #35;1<br/>d"
        );
    }

    #[test]
    fn output_is_deterministic() {
        assert_eq!(to_dot(&flat()), to_dot(&flat()));
        assert_eq!(render(&flat(), Format::Mermaid), to_mermaid(&flat()));
    }
}
