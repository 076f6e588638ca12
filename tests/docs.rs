//! The documentation stays true: its YAML examples compile and run.

use crate::common::{root, run};
use ferrolink::graph::{compile_str, Status};

fn yaml_blocks(markdown: &str) -> Vec<String> {
    markdown
        .split("```yaml\n")
        .skip(1)
        .filter_map(|b| b.split("```").next())
        .map(str::to_string)
        .collect()
}

#[test]
fn the_annotated_example_compiles_and_runs() {
    let text = std::fs::read_to_string(root().join("diagrams/README.md")).unwrap();
    let blocks = yaml_blocks(&text);
    assert!(
        blocks.len() >= 2,
        "the README has the diagram and the subsystem examples"
    );
    let plan = compile_str(&blocks[0], "README example", &root().join("diagrams"), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        plan.block_index("pi.ki").is_some(),
        "the subsystem instance is expanded"
    );
    let (out, _) = run(&plan);
    assert_eq!(out.status, Status::Completed);
}

#[test]
fn the_subsystem_example_is_the_shipped_file() {
    let text = std::fs::read_to_string(root().join("diagrams/README.md")).unwrap();
    let shipped = std::fs::read_to_string(root().join("diagrams/subsystems/pi.yaml")).unwrap();
    assert_eq!(yaml_blocks(&text)[1], shipped);
}

#[test]
fn the_expression_and_ode_example_compiles_and_runs_as_written() {
    let text = std::fs::read_to_string(root().join("diagrams/README.md")).unwrap();
    let entries = yaml_blocks(&text)
        .into_iter()
        .find(|b| b.contains("kind: expression") && b.contains("kind: ode"))
        .expect("diagrams/README.md shows an expression and an ode block");
    // The README's entries as they are, in a diagram that drives their inputs.
    let diagram = format!(
        "version: 1\nsim: {{ dt: 0.001, stop: 2 }}\nblocks:\n  - {{ id: src, kind: step }}\n{entries}\
         connections:\n  - src.y -> osc.u\n  - osc.y -> law.e, law.v\n"
    );
    let plan = compile_str(&diagram, "README example", &root().join("diagrams"), &[])
        .unwrap_or_else(|e| panic!("{e}\n{diagram}"));
    let law = plan.blocks[plan.block_index("law").unwrap()].block.spec();
    assert!(law.has_feedthrough(0, 0) && law.has_feedthrough(1, 0));
    let (out, rec) = run(&plan);
    assert_eq!(out.status, Status::Completed);
    // u = kp e − kd v with e = v = y: 2 y.
    let y = crate::common::series(&plan, &rec, "osc.y");
    let u = crate::common::series(&plan, &rec, "law.u");
    assert!(y.last().unwrap().1 > 0.5);
    assert_eq!(
        u.last().unwrap().1,
        4.0 * y.last().unwrap().1 - 2.0 * y.last().unwrap().1
    );
}
