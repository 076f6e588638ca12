//! The rewiring examples stay true: every ```diff block of "Rewiring the loop" in
//! README.md and diagrams/README.md is read from the text, applied to
//! diagrams/paper_lissajous.yaml, compiled (subsystem files resolved from diagrams/),
//! checked for the new wiring, and flown for 25 s with all six disturbances.

use std::f64::consts::FRAC_PI_2;

use ferrolink::graph::compile::parse_overrides;
use ferrolink::graph::{compile_str, Plan, Status};

use crate::common::root;
use crate::flight::{fly, Flight};

/// The ```diff blocks of a markdown file, in order.
fn diff_blocks(markdown_file: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join(markdown_file)).unwrap();
    text.split("```diff\n")
        .skip(1)
        .filter_map(|b| b.split("```").next())
        .map(str::to_string)
        .collect()
}

/// Applies a diff block to `text`. Hunks are separated by lines starting with `@@`
/// (the rest of such a line is a label); in a hunk, a line starting with a space is
/// context, `-` removed, `+` added. The context and removed lines, in order, must occur
/// exactly once in `text`, as whole lines; they are replaced by the context and added
/// lines.
fn apply(text: &str, diff: &str) -> Result<String, String> {
    let mut out = text.to_string();
    let mut hunks: Vec<Vec<&str>> = vec![Vec::new()];
    for line in diff.lines() {
        if line.starts_with("@@") {
            hunks.push(Vec::new());
        } else {
            hunks.last_mut().unwrap().push(line);
        }
    }
    for hunk in hunks.into_iter().filter(|h| !h.is_empty()) {
        let (mut old, mut new) = (String::new(), String::new());
        for line in &hunk {
            let (tag, body) = line.split_at(line.chars().next().map_or(0, char::len_utf8));
            match tag {
                " " => {
                    old += &format!("{body}\n");
                    new += &format!("{body}\n");
                }
                "-" => old += &format!("{body}\n"),
                "+" => new += &format!("{body}\n"),
                _ => {
                    return Err(format!(
                        "line `{line}`: expected ' ', '-', '+' or '@@' first"
                    ))
                }
            }
        }
        // Whole lines: a match starts at the start of a line.
        let found: Vec<usize> = std::iter::once(0)
            .chain(out.match_indices('\n').map(|(i, _)| i + 1))
            .filter(|&i| out[i..].starts_with(&old))
            .collect();
        match found.as_slice() {
            [i] => out = format!("{}{new}{}", &out[..*i], &out[*i + old.len()..]),
            [] => return Err(format!("not found in the diagram:\n{old}")),
            _ => {
                return Err(format!(
                    "found {} times in the diagram:\n{old}",
                    found.len()
                ))
            }
        }
    }
    Ok(out)
}

/// The `i`-th diff block of `markdown_file` applied to the paper's Lissajous diagram,
/// compiled with a 25 s stop. `count` is how many diff blocks the file must have.
fn rewired(markdown_file: &str, count: usize, i: usize) -> Plan {
    let blocks = diff_blocks(markdown_file);
    assert_eq!(blocks.len(), count, "{markdown_file}: diff blocks");
    let original = std::fs::read_to_string(root().join("diagrams/paper_lissajous.yaml")).unwrap();
    let text = apply(&original, &blocks[i])
        .unwrap_or_else(|e| panic!("{markdown_file}, diff block {i}: {e}"));
    assert_ne!(text, original);
    let set = parse_overrides(&["sim.stop=25".to_string()]).unwrap();
    compile_str(&text, "rewired.yaml", &root().join("diagrams"), &set)
        .unwrap_or_else(|e| panic!("{markdown_file}, diff block {i}: {e}"))
}

/// The output element driving input element `input` (`block.port[i]`), as
/// `block.port[j]`: read from the plan's gathers, so it is the wiring that runs.
fn driver(plan: &Plan, input: &str) -> String {
    let (name, elem) = input
        .strip_suffix(']')
        .and_then(|n| n.rsplit_once('['))
        .map(|(n, e)| (n, e.parse::<usize>().unwrap()))
        .unwrap_or((input, 0));
    let (b, p) = name.rsplit_once('.').unwrap();
    let bi = plan
        .block_index(b)
        .unwrap_or_else(|| panic!("no block {b}"));
    let pb = &plan.blocks[bi];
    let pi = pb.block.spec().input_index(p).expect("input port");
    let at = pb.inputs.start + pb.block.spec().input_offsets()[pi] + elem;
    let g = plan.gathers[pb.gathers.clone()]
        .iter()
        .find(|g| (g.dst..g.dst + g.len).contains(&at))
        .unwrap_or_else(|| panic!("{input} is not driven"));
    let signal = g.src + (at - g.dst);
    let sb = (0..plan.blocks.len())
        .find(|&s| plan.blocks[s].outputs.contains(&signal))
        .unwrap();
    let spec = plan.blocks[sb].block.spec();
    let offs = spec.output_offsets();
    let rel = signal - plan.blocks[sb].outputs.start;
    let sp = (0..spec.outputs().len())
        .find(|&k| (offs[k]..offs[k + 1]).contains(&rel))
        .unwrap();
    format!(
        "{}.{}[{}]",
        plan.blocks[sb].path,
        spec.outputs()[sp].name,
        rel - offs[sp]
    )
}

// The unedited loop over the same window (seed 0, 20..25 s): RMSE 0.0097 / 0.0039 /
// 0.0354 m; z is the tail of the 5 m take-off (ERRATA S6) in every variant below.

/// Flies a rewired plan, measuring after 20 s, and checks it completed level enough.
fn fly_rewired(plan: &Plan) -> Flight {
    let (out, f) = fly(plan, 20.0, "mix.omega");
    eprintln!("{f:?}");
    assert_eq!(out.status, Status::Completed, "{:?}", out.status);
    assert!(f.max_tilt < FRAC_PI_2, "tilt {} rad", f.max_tilt);
    f
}

#[test]
fn the_readme_swap_of_the_x_and_y_disturbances() {
    let p = rewired("README.md", 1, 0);
    assert_eq!(driver(&p, "quad.d[3]"), "d_y.d[0]");
    assert_eq!(driver(&p, "quad.d[4]"), "d_x.d[0]");
    let f = fly_rewired(&p);
    assert_eq!(f.saturated_steps, 0);
    // Measured (seed 0, 20..25 s): 0.0041 / 0.0035 / 0.0356 m.
    f.assert_rmse_below([0.008, 0.007, 0.045], "README swap, 20..25 s");
}

#[test]
fn the_x_axis_swapped_to_a_pid() {
    let p = rewired("diagrams/README.md", 4, 0);
    assert_eq!(p.blocks[p.block_index("x_pid").unwrap()].kind, "pid");
    assert!(p.block_index("x.hgo").is_none(), "the x subsystem is gone");
    assert_eq!(driver(&p, "p2a.U_x"), "x_pid.u[0]");
    assert_eq!(driver(&p, "x_err.u2"), "quad.pos[0]");
    let f = fly_rewired(&p);
    assert_eq!(f.saturated_steps, 0);
    // Measured (seed 0, 20..25 s): 0.0328 / 0.0039 / 0.0354 m: the PID lags the
    // Lissajous by about 3 cm in x (mean error -0.029 m), y and z are unchanged.
    f.assert_rmse_below([0.05, 0.008, 0.045], "x on a PID, 20..25 s");
}

#[test]
fn the_committed_x_on_a_pid_diagram_is_the_readme_edit() {
    // diagrams/paper_x_pid.yaml (the rewired loop `run --compile` and the paper_loop bench
    // fly) is the edit above, below its own header comment and description.
    let original = std::fs::read_to_string(root().join("diagrams/paper_lissajous.yaml")).unwrap();
    let edited = apply(&original, &diff_blocks("diagrams/README.md")[0]).unwrap();
    let committed = std::fs::read_to_string(root().join("diagrams/paper_x_pid.yaml")).unwrap();
    let body = |t: &str| -> Vec<String> {
        t.lines()
            .skip_while(|l| l.starts_with('#'))
            .filter(|l| !l.starts_with("description:"))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(
        body(&committed),
        body(&edited),
        "diagrams/paper_x_pid.yaml is not the README's x-on-a-PID edit of paper_lissajous.yaml"
    );
}

#[test]
fn a_position_bias_shifts_the_flight_by_the_bias() {
    let p = rewired("diagrams/README.md", 4, 1);
    assert_eq!(p.blocks[p.block_index("gps").unwrap()].kind, "sensor");
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        assert_eq!(driver(&p, &format!("{axis}.hgo.y")), format!("gps.y[{i}]"));
    }
    let f = fly_rewired(&p);
    assert_eq!(f.saturated_steps, 0);
    // The loop tracks the reading, so the vehicle flies the bias off in x. Measured
    // (seed 0, 20..25 s): mean x error -0.0981 m; RMSE 0.0981 / 0.0038 / 0.0355 m.
    assert!(
        (-0.11..-0.09).contains(&f.mean_err[0]),
        "mean x error {} m",
        f.mean_err[0]
    );
    f.assert_rmse_below([0.11, 0.008, 0.045], "x bias, 20..25 s");
}

#[test]
fn without_the_observers_start_the_bias_makes_the_vehicle_fall() {
    // The same edit less its `x1_0` hunk, as the text says. Measured (seed 0,
    // 20..25 s): z RMSE 17.8 m, largest z error 21 m, rotors clamped from 0.874 s.
    let diff = &diff_blocks("diagrams/README.md")[1];
    let hunks: Vec<&str> = diff.split("@@").filter(|h| !h.contains("x1_0")).collect();
    assert_eq!(
        hunks.len() + 1,
        diff.split("@@").count(),
        "one hunk sets x1_0"
    );
    let original = std::fs::read_to_string(root().join("diagrams/paper_lissajous.yaml")).unwrap();
    let text = apply(&original, &hunks.join("@@")).unwrap();
    let set = parse_overrides(&["sim.stop=25".to_string()]).unwrap();
    let p = compile_str(&text, "rewired.yaml", &root().join("diagrams"), &set)
        .unwrap_or_else(|e| panic!("{e}"));
    let (out, f) = fly(&p, 20.0, "mix.omega");
    eprintln!("{f:?}");
    assert_eq!(out.status, Status::Completed);
    assert!(f.first_saturation.is_some_and(|t| t < 2.0), "{f:?}");
    assert!(f.max_err[2] > 5.0, "z error {} m", f.max_err[2]);
}

#[test]
fn the_step_disturbance_moved_to_z() {
    let p = rewired("diagrams/README.md", 4, 2);
    assert_eq!(driver(&p, "quad.d[4]"), "no_d.y[0]");
    assert_eq!(driver(&p, "quad.d[5]"), "d_yz.y[0]");
    assert_eq!(driver(&p, "d_yz.u1"), "d_y.d[0]");
    let f = fly_rewired(&p);
    assert_eq!(f.saturated_steps, 0);
    // Measured (seed 0, 20..25 s): 0.0073 / 0.0169 / 0.0240 m. y tracks worse without
    // its step: the SMC gain L̂ of y only grows, and without the step's transient it
    // stays below 0.03 over the 180 s flight (1.02 from 10 s on in the unedited loop).
    f.assert_rmse_below([0.012, 0.03, 0.035], "step on z, 20..25 s");
}

#[test]
fn the_x_axis_law_written_as_ode_and_expression_blocks() {
    let p = rewired("diagrams/README.md", 4, 3);
    assert!(p.block_index("x.hgo").is_none(), "the x subsystem is gone");
    assert_eq!(p.blocks[p.block_index("x_est").unwrap()].kind, "ode");
    assert_eq!(p.blocks[p.block_index("x_law").unwrap()].kind, "expression");
    assert_eq!(driver(&p, "p2a.U_x"), "x_law.u[0]");
    assert_eq!(driver(&p, "x_law.d"), "x_est.d_hat[0]");
    assert_eq!(driver(&p, "x_est.a"), "acc.acc[0]");
    // Feedthrough read from the formulas: d_hat names the velocity, not the
    // acceleration, which only its state's derivative reads.
    let est = p.blocks[p.block_index("x_est").unwrap()].block.spec();
    let (v, a, d) = (
        est.input_index("v").unwrap(),
        est.input_index("a").unwrap(),
        est.output_index("d_hat").unwrap(),
    );
    assert!(est.has_feedthrough(v, d) && !est.has_feedthrough(a, d));
    let f = fly_rewired(&p);
    assert_eq!(f.saturated_steps, 0);
    // Measured (seed 0, 20..25 s): 0.0022 / 0.0039 / 0.0360 m; over the whole 180 s
    // flight x is 0.47 cm after the ascent (the paper's loop 2.6 cm, the PID 6.7 cm).
    f.assert_rmse_below([0.005, 0.008, 0.045], "x law in the diagram, 20..25 s");
}

#[test]
fn a_diff_that_does_not_match_is_an_error() {
    let text = "a: 1\nb: 2\nb: 2\n";
    assert_eq!(apply(text, "-a: 1\n+a: 3\n").unwrap(), "a: 3\nb: 2\nb: 2\n");
    assert!(apply(text, "-c: 1\n").unwrap_err().contains("not found"));
    assert!(apply(text, "-b: 2\n").unwrap_err().contains("2 times"));
    assert!(
        apply(text, "-a: 1").is_ok(),
        "the diff's last line needs no newline"
    );
    assert!(apply(text, "x\n").unwrap_err().contains("expected"));
    // Whole lines only: `a: 1` does not match inside `aa: 1`.
    assert!(apply("aa: 1\n", "-a: 1\n").is_err());
}
