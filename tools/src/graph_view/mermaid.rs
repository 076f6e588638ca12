//! The view as a Mermaid flowchart: the same nodes, clusters and edges as [`super::dot`],
//! with `classDef`s for discrete (dashed) and stateful (thick) blocks.

use std::fmt::Write as _;

use crate::escape::mermaid as escape;

use super::model::{BlockView, Cluster, Look, View};
use super::outline::{self, Syntax};

/// The view as a Mermaid flowchart.
pub fn render(view: &View) -> String {
    let mut s = String::new();
    s.push_str("flowchart LR\n");
    s.push_str("  %% ferrolink block graph: dashed = discrete, bold = continuous with state\n");
    let nodes = outline::write(view, &Mermaid, &mut s);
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

/// Mermaid's [`Syntax`]: clusters as `subgraph ... end`.
struct Mermaid;

impl Syntax for Mermaid {
    fn block(&self, s: &mut String, pad: &str, node: &str, b: &BlockView) {
        let label = escape(&format!("{}\n{}", b.local(), b.kind));
        let _ = writeln!(s, "{pad}{node}[\"{label}\"]");
    }

    fn open(&self, s: &mut String, pad: &str, id: &str, c: &Cluster) {
        let _ = writeln!(s, "{pad}subgraph {id} [\"{}\"]", escape(&c.title));
    }

    fn close(&self, s: &mut String, pad: &str) {
        let _ = writeln!(s, "{pad}end");
    }

    fn wire(&self, s: &mut String, src: &str, dst: &str, label: &str) {
        let _ = writeln!(s, "  {src} -->|\"{}\"| {dst}", escape(label));
    }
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
}
