//! The view as Graphviz DOT: one node per block labelled with its local id and kind,
//! subsystem instances as nested `subgraph cluster_*`, one edge per port-level wire
//! labelled `srcport -> dstport`; discrete blocks dashed, continuous ones with state bold.

use std::fmt::Write as _;

use crate::escape::dot as escape;

use super::model::{BlockView, Cluster, Look, View};
use super::outline::{self, Syntax};

/// The view as Graphviz DOT.
pub fn render(view: &View) -> String {
    let mut s = String::new();
    s.push_str("// ferrolink block graph: dashed = discrete, bold = continuous with state\n");
    s.push_str("digraph ferrolink {\n");
    s.push_str("  rankdir=LR;\n");
    s.push_str("  node [shape=box, fontname=\"Helvetica\"];\n");
    s.push_str("  edge [fontname=\"Helvetica\", fontsize=10];\n");
    outline::write(view, &Dot, &mut s);
    s.push_str("}\n");
    s
}

/// DOT's [`Syntax`]: clusters as `subgraph cluster_*`.
struct Dot;

impl Syntax for Dot {
    fn block(&self, s: &mut String, pad: &str, node: &str, b: &BlockView) {
        let label = escape(&format!("{}\n{}", b.local(), b.kind));
        let style = match b.look {
            Look::Plain => "",
            Look::Discrete => ", style=dashed",
            Look::Stateful => ", style=bold",
        };
        let _ = writeln!(s, "{pad}{node} [label=\"{label}\"{style}];");
    }

    fn open(&self, s: &mut String, pad: &str, id: &str, c: &Cluster) {
        let _ = writeln!(s, "{pad}subgraph cluster_{id} {{");
        let _ = writeln!(s, "{pad}  label=\"{}\";", escape(&c.title));
    }

    fn close(&self, s: &mut String, pad: &str) {
        let _ = writeln!(s, "{pad}}}");
    }

    fn wire(&self, s: &mut String, src: &str, dst: &str, label: &str) {
        let _ = writeln!(s, "  {src} -> {dst} [label=\"{}\"];", escape(label));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph_view::fixtures::{flat, nested};

    /// [`render`] of the view of `plan`.
    fn to_dot(plan: &ferrolink_graph::Plan) -> String {
        render(&View::new(plan))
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
    fn output_is_deterministic() {
        assert_eq!(to_dot(&flat()), to_dot(&flat()));
        let plan = nested();
        assert_eq!(to_dot(&plan), to_dot(&plan));
    }
}
