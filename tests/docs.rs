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
