//! The SVG drawing: well-formed, complete, and laid out so that it can be read.

use super::geom::{Point, Rect};
use super::layout::{layout, Scene};
use super::metrics;
use super::render;
use crate::graph_view::fixtures::{diagram, flat, nested};
use crate::graph_view::model::{Cluster, Item, View};

/// The elements of `doc` with class `class` (among others).
fn of_class<'a>(doc: &'a roxmltree::Document, class: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| {
            n.attribute("class")
                .is_some_and(|c| c.split(' ').any(|c| c == class))
        })
        .collect()
}

/// The texts of `n`'s descendants.
fn texts(n: roxmltree::Node) -> Vec<String> {
    n.descendants()
        .filter(|d| d.has_tag_name("text"))
        .filter_map(|d| d.text().map(str::to_string))
        .collect()
}

#[test]
fn svg_is_well_formed_with_one_element_per_block_wire_and_instance() {
    for plan in [flat(), nested(), diagram("paper_lissajous.yaml")] {
        let view = View::new(&plan);
        let svg = render(&view);
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
        assert!(doc.root_element().has_tag_name("svg"));
        let blocks = of_class(&doc, "block");
        assert_eq!(blocks.len(), view.blocks.len());
        for (g, b) in blocks.iter().zip(&view.blocks) {
            let t = texts(*g);
            assert_eq!(t[..2], [b.local().to_string(), b.kind.clone()], "{t:?}");
            // Every port is named on the box, inputs first.
            assert_eq!(t[2..].len(), b.inputs.len() + b.outputs.len(), "{t:?}");
            assert_eq!(t[2..2 + b.inputs.len()], b.inputs[..], "{t:?}");
        }
        let wires = of_class(&doc, "wire");
        assert_eq!(wires.len(), view.wires.len());
        for (p, w) in wires.iter().zip(&view.wires) {
            let title = p
                .children()
                .find(|c| c.has_tag_name("title"))
                .and_then(|t| t.text())
                .unwrap_or_default()
                .to_string();
            let (src, dst) = (&view.blocks[w.src], &view.blocks[w.dst]);
            assert_eq!(
                title,
                format!(
                    "{}.{} -> {}.{}",
                    src.path, src.outputs[w.src_port], dst.path, dst.inputs[w.dst_port]
                )
            );
        }
        assert_eq!(of_class(&doc, "cluster").len(), plan.subsystems.len());
    }
}

#[test]
fn svg_is_deterministic() {
    // Each render lays out afresh (dagre numbers its dummy nodes from a counter that
    // keeps counting across layouts), and must not differ.
    let view = View::new(&diagram("paper_lissajous.yaml"));
    let first = render(&view);
    for _ in 0..2 {
        assert!(render(&view) == first, "two renders of one view differ");
    }
}

/// The (transitive) cluster tree of `c` as (path, block indices at any depth).
fn instances(c: &Cluster, out: &mut Vec<(String, Vec<usize>)>) -> Vec<usize> {
    let mut all = Vec::new();
    for item in &c.items {
        match item {
            Item::Block(b) => all.push(*b),
            Item::Cluster(sub) => {
                let inner = instances(sub, out);
                out.push((sub.path.clone(), inner.clone()));
                all.extend(inner);
            }
        }
    }
    all
}

/// Asserts what makes `scene` readable for `view`: boxes apart and inside their
/// instances, wires from port to port and never through a box.
fn assert_readable(view: &View, scene: &Scene) {
    let all = Rect {
        x: 0.0,
        y: 0.0,
        w: scene.width,
        h: scene.height,
    };
    for (i, a) in scene.blocks.iter().enumerate() {
        assert!(
            all.contains(a),
            "{} outside the drawing",
            view.blocks[i].path
        );
        for (j, b) in scene.blocks.iter().enumerate().skip(i + 1) {
            assert!(
                !a.overlaps(b),
                "{} and {} overlap",
                view.blocks[i].path,
                view.blocks[j].path
            );
        }
    }
    // Every instance's box holds its blocks and no other block.
    let mut tree = Vec::new();
    instances(&view.root, &mut tree);
    assert_eq!(tree.len(), scene.clusters.len());
    let boxes: Vec<(Rect, &Vec<usize>)> = tree
        .iter()
        .map(|(path, members)| {
            let c = scene
                .clusters
                .iter()
                .find(|c| &c.path == path)
                .unwrap_or_else(|| panic!("no box for {path}"));
            (c.rect, members)
        })
        .collect();
    for ((path, _), (rect, members)) in tree.iter().zip(&boxes) {
        for (b, r) in scene.blocks.iter().enumerate() {
            if members.contains(&b) {
                assert!(rect.contains(r), "{} outside {path}", view.blocks[b].path);
            } else {
                assert!(!rect.overlaps(r), "{} inside {path}", view.blocks[b].path);
            }
        }
    }
    for (w, path) in view.wires.iter().zip(&scene.wires) {
        let (s, d) = (scene.blocks[w.src], scene.blocks[w.dst]);
        let name = view.wire_label(w);
        let first = path.points[0];
        let last = path.points[path.points.len() - 1];
        assert_eq!(
            first,
            Point::new(s.right(), s.y + metrics::port_y(w.src_port)),
            "{name}"
        );
        assert_eq!(
            last,
            Point::new(d.x, d.y + metrics::port_y(w.dst_port)),
            "{name}"
        );
        // A wire only passes through the instances it comes out of or goes into.
        let foreign: Vec<Rect> = boxes
            .iter()
            .filter(|(_, m)| !m.contains(&w.src) && !m.contains(&w.dst))
            .map(|(r, _)| *r)
            .collect();
        for q in samples(&path.points) {
            assert!(
                !foreign.iter().any(|r| r.holds(q)),
                "wire {name} from {} crosses an instance it is not part of at {q:?}",
                view.blocks[w.src].path
            );
            for (b, r) in scene.blocks.iter().enumerate() {
                let inner = Rect {
                    x: r.x + 1.0,
                    y: r.y + 1.0,
                    w: r.w - 2.0,
                    h: r.h - 2.0,
                };
                assert!(
                    !inner.holds(q),
                    "wire {} -> {} ({name}) passes through {} at {q:?}",
                    view.blocks[w.src].path,
                    view.blocks[w.dst].path,
                    view.blocks[b].path
                );
            }
        }
    }
}

/// Points along the drawn wire through `pts`, as the SVG path draws it: straight steps
/// where horizontal or vertical, else the curve that leaves and arrives horizontally.
fn samples(pts: &[Point]) -> Vec<Point> {
    let mut out = vec![pts[0]];
    for pair in pts.windows(2) {
        let (p, q) = (pair[0], pair[1]);
        let xm = (p.x + q.x) / 2.0;
        for k in 1..=32 {
            let t = f64::from(k) / 32.0;
            let u = 1.0 - t;
            // Control points (xm, p.y) and (xm, q.y): a straight step is the same curve.
            let x = u * u * u * p.x + 3.0 * u * u * t * xm + 3.0 * u * t * t * xm + t * t * t * q.x;
            let y =
                u * u * u * p.y + 3.0 * u * u * t * p.y + 3.0 * u * t * t * q.y + t * t * t * q.y;
            out.push(Point::new(x, y));
        }
    }
    out
}

#[test]
fn the_paper_diagram_is_laid_out_readably() {
    let view = View::new(&diagram("paper_lissajous.yaml"));
    assert_readable(&view, &layout(&view));
}

#[test]
fn small_and_nested_diagrams_are_laid_out_readably() {
    for plan in [flat(), nested(), diagram("demo_servo.yaml")] {
        let view = View::new(&plan);
        assert_readable(&view, &layout(&view));
    }
}

#[test]
fn the_paper_loops_close_through_the_plant() {
    let view = View::new(&diagram("paper_lissajous.yaml"));
    let scene = layout(&view);
    let mut sources: Vec<&str> = view
        .wires
        .iter()
        .zip(&scene.wires)
        .filter(|(_, p)| p.feedback)
        .map(|(w, _)| view.blocks[w.src].path.as_str())
        .collect();
    sources.dedup();
    // The quadrotor's measurements and the realised acceleration computed from them
    // loop back; everything else flows left to right.
    assert_eq!(sources, ["quad", "acc"]);
    for (w, p) in view.wires.iter().zip(&scene.wires) {
        let leftwards = p.points.windows(2).any(|s| s[1].x < s[0].x - 0.5);
        assert_eq!(leftwards, p.feedback, "{}", view.wire_label(w));
    }
    // Figure 3's order: trajectory left of the position axes, left of the attitude
    // axes, left of the mixer, left of the plant; x above y above z.
    let at = |path: &str| scene.blocks[view.blocks.iter().position(|b| b.path == path).unwrap()];
    let chain = ["traj", "x.filt", "p2a", "roll.filt", "mix", "quad"];
    for pair in chain.windows(2) {
        assert!(at(pair[0]).right() < at(pair[1]).x, "{pair:?}");
    }
    assert!(at("x.law").bottom() < at("y.law").y && at("y.law").bottom() < at("z.law").y);
}

#[test]
fn the_demo_servo_feeds_back_only_the_motor_angle() {
    let view = View::new(&diagram("demo_servo.yaml"));
    let scene = layout(&view);
    let feedback: Vec<String> = view
        .wires
        .iter()
        .zip(&scene.wires)
        .filter(|(_, p)| p.feedback)
        .map(|(w, _)| {
            format!(
                "{} -> {}.{}",
                view.blocks[w.src].path,
                view.blocks[w.dst].path,
                view.blocks[w.dst].inputs[w.dst_port]
            )
        })
        .collect();
    // The motor's angle is the one measurement fed back (into error.u2).
    assert_eq!(feedback, ["motor -> error.u2"]);
}

#[test]
fn an_empty_diagram_is_an_empty_picture() {
    let plan = ferrolink_graph::compile_str(
        "version: 1\nsim: { dt: 0.01, stop: 1 }\nblocks: []\n",
        "empty.yaml",
        std::path::Path::new("."),
        &[],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let svg = render(&View::new(&plan));
    let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
    assert_eq!(of_class(&doc, "block").len(), 0);
    assert_eq!(of_class(&doc, "legend").len(), 1);
}
