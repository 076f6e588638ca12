//! Small diagrams the renderers' tests draw.

use std::path::Path;

use ferrolink_graph::Plan;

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
pub fn flat() -> Plan {
    ferrolink_graph::compile_str(FLAT, "t.yaml", Path::new("."), &[])
        .unwrap_or_else(|e| panic!("{e}"))
}

/// A diagram with instance `outer` of a subsystem that holds instance `inner` of
/// another, written to a fresh temp dir.
pub fn nested() -> Plan {
    // One folder per call: tests run in parallel and each removes its own.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("ferrolink-graph-test-{}-{n}", std::process::id()));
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
    let plan =
        ferrolink_graph::compile_file(&dir.join("top.yaml"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let _ = std::fs::remove_dir_all(&dir);
    plan
}

/// A diagram of the repository's `diagrams/` folder, compiled.
pub fn diagram(name: &str) -> Plan {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../diagrams")
        .join(name);
    ferrolink_graph::compile_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"))
}
