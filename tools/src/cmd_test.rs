//! `ferrolink test CASE.yaml...`: YAML test cases.
//!
//! A case is a diagram (`version`, `sim`, `params`, `blocks`, `connections`, `log`)
//! plus a top-level `expect` list of assertions on its signals (see
//! [`crate::test_expect`] for the forms). Each case is compiled as
//! [`Role::TestCase`], simulated with every step recorded in memory, and every
//! assertion evaluated:
//!
//! ```text
//! PASS tests/block_cases/first_order_lag.yaml (first-order lag step response)
//!   ok   lag.y at t=0.5: 0.632121 (expected 0.632121 ± 1e-9)
//! FAIL tests/block_cases_failing/wrong.yaml
//!   FAIL lag.y at t=0.5: 0.632121 (expected 0.500000 ± 1e-3)
//! 1 passed, 1 failed
//! ```
//!
//! Exit code: 0 when every assertion holds; 1 when one fails or a simulation fails; 2
//! when a case does not compile or has a bad `expect` (its diagnostics go to stderr and
//! the other cases still run). The final line counts assertions.

use std::io::Write;
use std::path::{Path, PathBuf};

use ferrolink_graph::diag::{did_you_mean, one_of, Diagnostic, Diagnostics};
use ferrolink_graph::passes::parse::Role;
use ferrolink_graph::recorder::MemoryRecorder;
use ferrolink_graph::source::FileId;
use ferrolink_graph::{Plan, RunOptions, Simulator, Status};

use crate::test_expect::{self, Check, Expectation, Grid, Problem};

/// Assertion counts over all cases.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct Tally {
    /// Assertions that held.
    passed: usize,
    /// Assertions that did not hold or could not be evaluated.
    failed: usize,
}

/// Runs the cases, printing a report; returns the exit code.
pub fn test(cases: &[PathBuf]) -> u8 {
    let mut tally = Tally::default();
    let mut code = crate::OK;
    for case in cases {
        let mut out = std::io::stdout().lock();
        code = code.max(run_case(case, &mut tally, &mut out, &mut std::io::stderr()));
    }
    println!("{} passed, {} failed", tally.passed, tally.failed);
    code
}

/// Runs one YAML test case as `ferrolink test CASE` does, writing its report (the
/// `PASS`/`FAIL` lines) to `out` and its diagnostics to `err`; returns the exit code.
/// A write error is ignored, as the report is only for reading.
pub fn run_test_case(path: &Path, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    run_case(path, &mut Tally::default(), out, err)
}

/// Compiles, runs and checks one case; returns its exit code.
fn run_case(path: &Path, tally: &mut Tally, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    let shown = path.display();
    let (plan, doc) = match crate::compiler().file_as(path, &[], Role::TestCase) {
        Ok(x) => x,
        Err(e) => {
            let _ = writeln!(out, "FAIL {shown}");
            let _ = writeln!(err, "{e}");
            return crate::DIAGRAM_ERROR;
        }
    };
    let (expectations, mut problems) =
        test_expect::parse_partial(doc.expect.as_ref(), &plan.params);
    let grid = Grid {
        dt: plan.sim.dt,
        stop_steps: plan.stop_steps,
    };
    problems.extend(test_expect::check_times(&expectations, &grid));
    for e in &expectations {
        problems.extend(check_signal(&plan, &e.signal, signal_path(e.index, false)));
        if let Check::Rmse { reference, .. } = &e.check {
            problems.extend(check_signal(&plan, reference, signal_path(e.index, true)));
        }
    }
    let expectations = if problems.is_empty() {
        Ok(expectations)
    } else {
        Err(problems)
    };
    let mut expectations = match expectations {
        Ok(e) => e,
        Err(problems) => {
            let _ = writeln!(out, "FAIL {shown}");
            let _ = writeln!(err, "{}", diagnostics(&plan, doc.file, problems));
            return crate::DIAGRAM_ERROR;
        }
    };
    // Snap each `at` time to its grid time k·dt, computed as the recorder computes it.
    for e in &mut expectations {
        if let Check::At { t, .. } = &mut e.check {
            *t = grid.time(grid.step_at(*t).expect("times were checked"));
        }
    }

    // MemoryRecorder::new(1) asks the run loop for every step, whatever `log` says.
    let mut rec = MemoryRecorder::new(1);
    let outcome = Simulator::new(&plan).run(&mut rec, RunOptions::default());
    let failure = match &outcome.status {
        Status::Completed => None,
        Status::Failed(e) => Some(format!("simulation failed: {e}")),
        Status::Cancelled => Some(format!("simulation cancelled at t = {} s", outcome.t)),
    };
    if let Some(why) = failure {
        let _ = writeln!(out, "FAIL {shown}");
        let _ = writeln!(out, "  error: {why}");
        for e in &expectations {
            let _ = writeln!(out, "  FAIL {}: not evaluated", label(e));
        }
        tally.failed += expectations.len();
        return crate::SIM_FAILED;
    }

    let end = plan.stop_steps as f64 * plan.sim.dt;
    let series = |name: &str| {
        rec.named(&plan, name)
            .expect("signals were checked before the run")
    };
    let verdicts: Vec<_> = expectations
        .iter()
        .map(|e| {
            let reference = match &e.check {
                Check::Rmse { reference, .. } => Some(series(reference)),
                _ => None,
            };
            test_expect::evaluate(e, &series(&e.signal), reference.as_deref(), end)
        })
        .collect();
    let failed = verdicts.iter().filter(|v| !v.pass).count();
    tally.failed += failed;
    tally.passed += verdicts.len() - failed;
    if failed == 0 {
        let _ = match description(&plan, doc.file) {
            Some(d) => writeln!(out, "PASS {shown} ({d})"),
            None => writeln!(out, "PASS {shown}"),
        };
    } else {
        let _ = writeln!(out, "FAIL {shown}");
    }
    for v in &verdicts {
        let _ = writeln!(out, "  {} {}", if v.pass { "ok  " } else { "FAIL" }, v.text);
    }
    if failed == 0 {
        crate::OK
    } else {
        crate::SIM_FAILED
    }
}

/// The signal and check of `e`, for a line that could not be evaluated.
fn label(e: &Expectation) -> String {
    let what = match &e.check {
        Check::At { t, .. } => format!("at t={}", test_expect::fmt_time(*t)),
        Check::Bounds { .. } => "bounds".into(),
        Check::Rmse { reference, .. } => format!("rmse vs {reference}"),
    };
    match &e.name {
        Some(n) => format!("{n}: {} {what}", e.signal),
        None => format!("{} {what}", e.signal),
    }
}

/// The YAML path of entry `index`'s `signal` (or of its `rmse.reference`).
fn signal_path(index: usize, reference: bool) -> Vec<ferrolink_blocks::params::PathSeg> {
    use ferrolink_blocks::params::PathSeg;
    let mut p = vec![PathSeg::Key("expect".into()), PathSeg::Index(index)];
    if reference {
        p.push(PathSeg::Key("rmse".into()));
        p.push(PathSeg::Key("reference".into()));
    } else {
        p.push(PathSeg::Key("signal".into()));
    }
    p
}

/// Checks that `name` (`block.port` or `block.port[i]`) names an output element of the
/// plan, explaining which part is wrong.
fn check_signal(
    plan: &Plan,
    name: &str,
    path: Vec<ferrolink_blocks::params::PathSeg>,
) -> Option<Problem> {
    let (base, elem) = match test_expect::split_signal(name) {
        Ok(x) => x,
        Err(msg) => return Some(Problem::new(path, false, msg)),
    };
    let (block, port) = base.rsplit_once('.').expect("split_signal checked the dot");
    let Some(b) = plan.block_index(block) else {
        if plan.subsystems.iter().any(|s| s.path == block) {
            // An instance is flattened: its outports are the outputs of inner blocks.
            let prefix = format!("{block}.");
            let inner: Vec<&str> = plan
                .blocks
                .iter()
                .map(|b| b.path.as_str())
                .filter(|p| p.starts_with(&prefix))
                .collect();
            let msg = format!(
                "`{block}` is a subsystem instance, flattened into its blocks: name the inner block whose output you mean, `{block}.<id>.<port>`"
            );
            return Some(
                Problem::new(path, false, msg)
                    .note(format!("blocks of `{block}`: {}", one_of(&inner))),
            );
        }
        let paths: Vec<&str> = plan.blocks.iter().map(|b| b.path.as_str()).collect();
        let mut p = Problem::new(path, false, format!("no block `{block}` in this case"));
        if let Some(s) = did_you_mean(block, paths.iter().copied()) {
            p = p.help(format!("did you mean `{s}`?"));
        }
        return Some(p.note(format!("blocks: {}", one_of(&paths))));
    };
    let pb = &plan.blocks[b];
    let outputs = pb.block.spec().outputs();
    let Some(pi) = pb.block.spec().output_index(port) else {
        let names: Vec<&str> = outputs.iter().map(|o| o.name.as_str()).collect();
        let mut p = Problem::new(
            path,
            false,
            format!("block `{block}` ({}) has no output `{port}`", pb.kind),
        );
        if let Some(s) = did_you_mean(port, names.iter().copied()) {
            p = p.help(format!("did you mean `{block}.{s}`?"));
        }
        return Some(p.note(format!("outputs of `{block}`: {}", one_of(&names))));
    };
    let width = outputs[pi].width;
    (elem >= width).then(|| {
        Problem::new(
            path,
            false,
            format!(
                "`{base}` has {width} element{}: element [{elem}] is out of range",
                if width == 1 { "" } else { "s" }
            ),
        )
    })
}

/// Turns problems into located diagnostics in `file`.
fn diagnostics(plan: &Plan, file: FileId, problems: Vec<Problem>) -> Diagnostics {
    let list = problems
        .into_iter()
        .map(|p| {
            let mut d = Diagnostic::at(&plan.sources, file, &p.path, p.key, p.message);
            d.notes.extend(p.notes);
            d
        })
        .collect();
    Diagnostics(list).sorted()
}

/// The case's top-level `description`, if any.
fn description(plan: &Plan, file: FileId) -> Option<String> {
    let root: serde_yaml::Value = serde_yaml::from_str(&plan.sources.get(file).text).ok()?;
    root.get("description")?.as_str().map(str::to_string)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferrolink_graph::compile::compile_file_as;

    /// [`run_case`] with its report thrown away: the tests assert on the code and tally.
    fn run_quietly(path: &Path, tally: &mut Tally) -> u8 {
        run_case(path, tally, &mut std::io::sink(), &mut std::io::sink())
    }

    /// The repository root.
    fn root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    /// The `*.yaml` files of a folder under the root, sorted.
    fn cases_in(dir: &str) -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .unwrap_or_else(|e| panic!("{dir}: {e}"))
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        v.sort();
        v
    }

    /// Writes `text` to a fresh file in the temp folder.
    fn temp_case(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("ferrolink-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// A unit step into a lag with tau = 0.5; cases append an `expect`.
    const LAG: &str = "version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: u, kind: step, params: { time: 0 } }
  - { id: lag, kind: first_order_lag, params: { tau: 0.5 } }
connections:
  - u.y -> lag.u
";

    /// The block cases pass.
    #[test]
    fn the_block_cases_pass() {
        let cases = cases_in("tests/block_cases");
        assert!(cases.len() >= 6, "{cases:?}");
        assert_eq!(test(&cases), crate::OK);
    }

    /// The failing case fails.
    #[test]
    fn the_failing_case_fails() {
        let cases = cases_in("tests/block_cases_failing");
        assert_eq!(cases.len(), 1, "{cases:?}");
        assert_eq!(test(&cases), crate::SIM_FAILED);
    }

    /// Counts assertions and reports failures.
    #[test]
    fn counts_assertions_and_reports_failures() {
        let text = format!(
            "{LAG}expect:
  - {{ signal: lag.y, at: 0.5, value: 0.6321205588285577, tol: 1e-6 }}
  - {{ signal: lag.y, max: 0.5 }}
  - {{ signal: lag.y, rmse: {{ reference: u.y, max: 10 }}, from: 0.5 }}
"
        );
        let p = temp_case("mixed.yaml", &text);
        let mut tally = Tally::default();
        assert_eq!(run_quietly(&p, &mut tally), crate::SIM_FAILED);
        assert_eq!(
            tally,
            Tally {
                passed: 2,
                failed: 1
            }
        );
    }

    /// Bad expect is a diagram error and other cases still run.
    #[test]
    fn bad_expect_is_a_diagram_error_and_other_cases_still_run() {
        let bad = [
            LAG.to_string(),
            format!("{LAG}expect: []\n"),
            format!("{LAG}expect:\n  - {{ signal: lag.y, at: 0.5, value: 1, max: 2 }}\n"),
            format!("{LAG}expect:\n  - {{ signal: lag.y, at: 0.5, vale: 1 }}\n"),
            format!("{LAG}expect:\n  - {{ signal: lag.x, min: 0 }}\n"),
            format!("{LAG}expect:\n  - {{ signal: lgs.y, min: 0 }}\n"),
            format!("{LAG}expect:\n  - {{ signal: 'lag.y[1]', min: 0 }}\n"),
            format!("{LAG}expect:\n  - {{ signal: lag.y, at: 0.0005, value: 0 }}\n"),
            format!(
                "{LAG}expect:\n  - {{ signal: lag.y, rmse: {{ reference: nope.y, max: 1 }} }}\n"
            ),
            format!("{LAG}expect:\n  - {{ signal: lag.y, min: 0, to: 3 }}\n"),
        ];
        let good = temp_case(
            "good.yaml",
            &format!("{LAG}expect:\n  - {{ signal: lag.y, min: 0, max: 1 }}\n"),
        );
        for (i, text) in bad.iter().enumerate() {
            let p = temp_case(&format!("bad{i}.yaml"), text);
            let mut tally = Tally::default();
            assert_eq!(run_quietly(&p, &mut tally), crate::DIAGRAM_ERROR, "{text}");
            assert_eq!(tally, Tally::default());
            assert_eq!(test(&[p, good.clone()]), crate::DIAGRAM_ERROR);
        }
        let mut tally = Tally::default();
        assert_eq!(run_quietly(&good, &mut tally), crate::OK);
        assert_eq!(
            tally,
            Tally {
                passed: 1,
                failed: 0
            }
        );
    }

    /// Signal problems name the wrong part.
    #[test]
    fn signal_problems_name_the_wrong_part() {
        let p = temp_case(
            "sig.yaml",
            &format!("{LAG}expect:\n  - {{ signal: lag.y, min: 0 }}\n"),
        );
        let (plan, _) = compile_file_as(&p, &[], Role::TestCase).unwrap();
        assert!(check_signal(&plan, "lag.y", vec![]).is_none());
        assert!(check_signal(&plan, "lag.y[0]", vec![]).is_none());
        let e = check_signal(&plan, "lga.y", vec![]).unwrap();
        assert!(e.message.contains("no block `lga`"));
        assert!(
            e.notes.contains(&"help: did you mean `lag`?".to_string()),
            "{e:?}"
        );
        let e = check_signal(&plan, "lag.u", vec![]).unwrap();
        assert!(e.message.contains("has no output `u`"), "{e:?}");
        let e = check_signal(&plan, "lag.y[2]", vec![]).unwrap();
        assert!(e.message.contains("1 element"), "{e:?}");
        // A subsystem's outport is named by the inner block that drives it.
        let case = root().join("tests/block_cases/subsystem_pi.yaml");
        let (plan, _) = compile_file_as(&case, &[], Role::TestCase).unwrap();
        assert!(check_signal(&plan, "step_pi.sum.y", vec![]).is_none());
        let e = check_signal(&plan, "step_pi.u", vec![]).unwrap();
        assert!(e.message.contains("is a subsystem instance"), "{e:?}");
        assert!(e.notes[0].contains("`step_pi.sum`"), "{e:?}");
    }

    /// Diagnostics are located in the case.
    #[test]
    fn diagnostics_are_located_in_the_case() {
        let text = format!("{LAG}expect:\n  - {{ signal: lag.y, at: 0.5, vale: 1 }}\n");
        let p = temp_case("loc.yaml", &text);
        let (plan, doc) = compile_file_as(&p, &[], Role::TestCase).unwrap();
        let (_, problems) = test_expect::parse_partial(doc.expect.as_ref(), &plan.params);
        let d = diagnostics(&plan, doc.file, problems);
        let shown = d.to_string();
        // Line 9 of the case, at `vale`.
        assert!(
            shown.contains(":9:31: error: unknown key `vale`"),
            "{shown}"
        );
        assert!(shown.contains("help: did you mean `value`?"), "{shown}");
    }

    /// A simulation failure fails every assertion.
    #[test]
    fn a_simulation_failure_fails_every_assertion() {
        let text = "version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: one, kind: constant, params: { value: 1 } }
  - { id: zero, kind: step, params: { time: 0.5, before: 1, after: 0 } }
  - { id: q, kind: product, params: { ops: '*/' } }
connections:
  - one.y -> q.u1
  - zero.y -> q.u2
expect:
  - { signal: q.y, max: 2 }
  - { signal: q.y, at: 0.1, value: 1 }
";
        let p = temp_case("simfail.yaml", text);
        let mut tally = Tally::default();
        assert_eq!(run_quietly(&p, &mut tally), crate::SIM_FAILED);
        assert_eq!(
            tally,
            Tally {
                passed: 0,
                failed: 2
            }
        );
    }
}
