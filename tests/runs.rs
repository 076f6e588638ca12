//! Whole runs: determinism, failure reports, multi-rate holds, wiring features,
//! subsystems and overrides.

use ferrolink::graph::{SimError, Status};

use crate::common::{plan, plan_file, root, run, series};

#[test]
fn the_same_diagram_twice_gives_identical_signals() {
    let path = root().join("diagrams/demo_servo.yaml");
    let p1 = plan_file(&path, &[]);
    let p2 = plan_file(&path, &[]);
    let (o1, r1) = run(&p1);
    let (o2, r2) = run(&p2);
    assert_eq!(o1, o2);
    assert_eq!(r1.steps, r2.steps);
    let bits = |r: &ferrolink::graph::recorder::MemoryRecorder| {
        r.data.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&r1), bits(&r2), "bit-identical signals");
    assert!(r1.data.len() > 1000);
}

#[test]
fn a_non_finite_output_stops_the_run_naming_block_port_and_time() {
    let p = plan(
        "version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: one, kind: constant }
  - { id: den, kind: step, params: { time: 0.5, before: 1, after: 0 } }
  - { id: div, kind: product, params: { ops: '*/' } }
  - { id: g, kind: gain, params: { k: 2 } }
connections:
  - one.y -> div.u1
  - den.y -> div.u2
  - div.y -> g.u
",
    );
    let (out, rec) = run(&p);
    match out.status {
        Status::Failed(SimError::NonFiniteOutput {
            block,
            port,
            elem,
            t,
            value,
        }) => {
            assert_eq!((block.as_str(), port.as_str(), elem), ("div", "y", 0));
            assert_eq!(t, 0.5);
            assert!(value.is_infinite());
        }
        s => panic!("expected a non-finite failure, got {s:?}"),
    }
    assert_eq!(out.step, 500);
    assert_eq!(
        *rec.steps.last().unwrap(),
        499,
        "steps before the failure were recorded"
    );
}

#[test]
fn a_discrete_gain_holds_its_output_between_hits() {
    let p = plan(
        "version: 1
sim: { dt: 0.001, stop: 0.1 }
blocks:
  - { id: s, kind: sine, params: { frequency: 5 } }
  - { id: g, kind: gain, params: { k: 2 }, sample_time: 0.01 }
connections:
  - s.y -> g.u
",
    );
    let (_, rec) = run(&p);
    let s = series(&p, &rec, "s.y");
    let g = series(&p, &rec, "g.y");
    for (k, &(_, gk)) in g.iter().enumerate() {
        let hit = k / 10 * 10;
        assert_eq!(gk, 2.0 * s[hit].1, "step {k} holds the value of step {hit}");
    }
}

#[test]
fn selections_fan_out_and_destination_elements() {
    let p = plan(
        "version: 1
sim: { dt: 0.1, stop: 0.1 }
blocks:
  - { id: c, kind: constant, params: { value: [1, 2, 3, 4] } }
  - { id: g, kind: gain, params: { k: 10, width: 2 } }
  - { id: h, kind: gain, params: { k: 1, width: 3 } }
connections:
  - c.y[1..3] -> g.u
  - c.y[0] -> h.u[2]
  - c.y[3] -> h.u[0], h.u[1]
",
    );
    let (_, rec) = run(&p);
    assert_eq!(series(&p, &rec, "g.y[0]")[0].1, 20.0);
    assert_eq!(series(&p, &rec, "g.y[1]")[0].1, 30.0);
    let h: Vec<f64> = (0..3)
        .map(|i| series(&p, &rec, &format!("h.y[{i}]"))[0].1)
        .collect();
    assert_eq!(h, vec![4.0, 4.0, 1.0]);
}

#[test]
fn subsystem_instances_get_their_own_parameters_and_hierarchical_names() {
    let path = root().join("tests/fixtures/two_pi.yaml");
    let p = plan_file(&path, &[]);
    let names: Vec<&str> = p.blocks.iter().map(|b| b.path.as_str()).collect();
    for n in ["a.p", "a.i", "a.ki", "a.sum", "b.p", "b.sum"] {
        assert!(names.contains(&n), "{n} in {names:?}");
    }
    assert_eq!(p.subsystems.len(), 2);
    let (out, rec) = run(&p);
    assert_eq!(out.status, Status::Completed);
    // a: u = 1·2 + 0.5·2t = 2 + t; b: u = 3·2 = 6.
    let a = series(&p, &rec, "out.y[0]");
    let b = series(&p, &rec, "out.y[1]");
    let (t, ua) = *a.last().unwrap();
    assert!((ua - (2.0 + t)).abs() < 1e-12, "a.u = {ua} at t = {t}");
    assert_eq!(b.last().unwrap().1, 6.0);
}

#[test]
fn overrides_reach_diagram_params_instance_params_and_inner_blocks() {
    let path = root().join("tests/fixtures/two_pi.yaml");
    let last = |set: &[&str], sig: &str| {
        let p = plan_file(&path, set);
        let (_, rec) = run(&p);
        series(&p, &rec, sig).last().unwrap().1
    };
    assert_eq!(last(&["gain_b=5"], "out.y[1]"), 10.0);
    assert_eq!(last(&["b.kp=0.5"], "out.y[1]"), 1.0);
    assert_eq!(last(&["b.p.k=-1"], "out.y[1]"), -2.0);
    // 200 RK4 steps of a constant derivative accumulate a few ulps of rounding.
    approx::assert_relative_eq!(
        last(&["sim.stop=2", "a.ki=1"], "out.y[0]"),
        2.0 + 2.0 * 2.0,
        max_relative = 1e-12
    );
}

#[test]
fn every_diagram_in_the_diagrams_folder_compiles() {
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("diagrams")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            plan_file(&path, &[]);
            n += 1;
        }
    }
    assert!(n >= 1, "no diagrams found");
}
