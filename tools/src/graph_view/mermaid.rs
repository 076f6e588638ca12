//! The view as a Mermaid flowchart: the same nodes, clusters and edges as [`super::dot`],
//! with `classDef`s for discrete (dashed) and stateful (thick) blocks.

use std::fmt::Write as _;

use super::ids::Ids;
use super::model::{Cluster, Item, Look, View};

/// The view as a Mermaid flowchart.
pub fn render(view: &View) -> String {
    let mut ids = Ids::default();
    let nodes = ids.nodes(view.paths());
    let mut s = String::new();
    s.push_str("flowchart LR\n");
    s.push_str("  %% ferrolink block graph: dashed = discrete, bold = continuous with state\n");
    cluster(view, &view.root, &nodes, &mut ids, 1, &mut s);
    for w in &view.wires {
        let _ = writeln!(
            s,
            "  {} -->|\"{}\"| {}",
            nodes[w.src],
            escape(&view.wire_label(w)),
            nodes[w.dst]
        );
    }
    let of = |l: Look| -> Vec<&str> {
        view.blocks
            .iter()
            .zip(&nodes)
            .filter(|(b, _)| b.look == l)
            .map(|(_, n)| n.as_str())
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
fn cluster(
    view: &View,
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
                let bv = &view.blocks[*b];
                let label = escape(&format!("{}\n{}", bv.local(), bv.kind));
                let _ = writeln!(s, "{pad}{}[\"{label}\"]", nodes[*b]);
            }
            Item::Cluster(sub) => {
                let id = ids.fresh(&sub.path);
                let _ = writeln!(s, "{pad}subgraph {id} [\"{}\"]", escape(&sub.title));
                cluster(view, sub, nodes, ids, depth + 1, s);
                let _ = writeln!(s, "{pad}end");
            }
        }
    }
}

/// `s` as the inside of a Mermaid double-quoted label (entity codes for `"`, `<`, `#`;
/// a newline becomes `<br/>`).
fn escape(s: &str) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph_view::fixtures::{flat, nested};

    /// [`render`] of the view of `plan`.
    fn to_mermaid(plan: &ferrolink_graph::Plan) -> String {
        render(&View::new(plan))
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
    fn labels_are_escaped() {
        assert_eq!(
            escape("a \"b\" <c> #1\nd"),
            "a #quot;b#quot; #lt;c> #35;1<br/>d"
        );
    }
}
