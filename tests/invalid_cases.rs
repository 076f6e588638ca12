//! The table of invalid diagrams: every `tests/cases/invalid-*.yaml` must fail to compile
//! with exactly the diagnostics its header declares.
//!
//! A case file starts with comment lines:
//!
//! ```text
//! # What the case is about (free text).
//! # set: lag.tau=-2                  (optional, repeatable: a `--set` argument)
//! # expect: 11:12 substring          (one per diagnostic, in the order reported)
//! # expect: subsystems/x.yaml:4:13 substring   (a diagnostic in another file)
//! # expect: --set lag.tau=-2 substring         (a diagnostic on the command line)
//! # expect-note: substring           (optional, repeatable: in some note of the first)
//! ```
//!
//! A location `L:C` is in the case file itself; `PATH:L:C` is in the file whose path ends
//! with `PATH` (a subsystem under `tests/cases/`). The number of `expect:` lines must be
//! the number of diagnostics. A case listed in [`KNOWN_GAPS`] states what a user should
//! see where the compiler does not (yet) say it: its mismatch is printed, not failed on,
//! and once it passes the entry must be removed.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use ferrolink_graph::compile::{compile_file, compile_str, parse_overrides};
use ferrolink_graph::diag::Diagnostic;

/// Cases whose expectation is what a user should see, not (yet) what the compiler says:
/// (file name, what is wrong).
const KNOWN_GAPS: &[(&str, &str)] = &[];

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("cases")
}

/// Every `invalid-*.yaml` of the cases folder, sorted.
fn case_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(cases_dir())
        .expect("tests/cases exists")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| {
            let name = file_name(p);
            name.starts_with("invalid-") && name.ends_with(".yaml")
        })
        .collect();
    files.sort();
    files
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Where an expected diagnostic is.
#[derive(Debug)]
enum Loc {
    /// In a file: the case itself (`None`) or one whose path ends with the given one.
    File {
        file: Option<String>,
        line: usize,
        col: usize,
    },
    /// On the command line: `--set ARG`.
    CommandLine(String),
}

#[derive(Debug)]
struct Expect {
    loc: Loc,
    message: String,
}

#[derive(Debug, Default)]
struct Header {
    sets: Vec<String>,
    expects: Vec<Expect>,
    notes: Vec<String>,
}

/// Reads the leading comment lines of a case.
fn parse_header(text: &str) -> Result<Header, String> {
    let mut h = Header::default();
    for line in text.lines().take_while(|l| l.starts_with('#')) {
        let body = line.trim_start_matches('#').trim();
        if let Some(rest) = body.strip_prefix("expect-note:") {
            h.notes.push(rest.trim().to_string());
        } else if let Some(rest) = body.strip_prefix("expect:") {
            h.expects.push(parse_expect(rest.trim())?);
        } else if let Some(rest) = body.strip_prefix("set:") {
            h.sets.push(rest.trim().to_string());
        } else if body.starts_with("expect") || body.starts_with("set ") {
            return Err(format!("malformed header line `{line}`"));
        }
    }
    if h.expects.is_empty() {
        return Err("the header has no `# expect:` line".into());
    }
    Ok(h)
}

fn parse_expect(s: &str) -> Result<Expect, String> {
    let bad = || {
        format!("malformed `expect: {s}`: want `L:C message`, `PATH:L:C message` or `--set ARG message`")
    };
    if let Some(rest) = s.strip_prefix("--set ") {
        let (arg, message) = rest.trim_start().split_once(' ').ok_or_else(bad)?;
        return Ok(Expect {
            loc: Loc::CommandLine(arg.to_string()),
            message: message.trim().to_string(),
        });
    }
    let (loc, message) = s.split_once(' ').ok_or_else(bad)?;
    let mut parts = loc.rsplitn(3, ':');
    let col = parts.next().and_then(|c| c.parse().ok()).ok_or_else(bad)?;
    let line = parts.next().and_then(|l| l.parse().ok()).ok_or_else(bad)?;
    let file = parts.next().map(str::to_string);
    Ok(Expect {
        loc: Loc::File { file, line, col },
        message: message.trim().to_string(),
    })
}

/// Why diagnostic `d` does not match `e`, if it does not.
fn mismatch(case: &Path, e: &Expect, d: &Diagnostic) -> Option<String> {
    let loc_ok = match &e.loc {
        Loc::CommandLine(arg) => d.location == format!("--set {arg}"),
        Loc::File { file, line, col } => {
            let file_ok = match file {
                None => d.file == case.display().to_string(),
                Some(f) => Path::new(&d.file).ends_with(f),
            };
            file_ok
                && (d.pos.line, d.pos.col) == (*line, *col)
                && d.location == format!("{}:{line}:{col}", d.file)
        }
    };
    let msg_ok = d.message.contains(&e.message);
    if loc_ok && msg_ok {
        return None;
    }
    let want = match &e.loc {
        Loc::CommandLine(arg) => format!("--set {arg}"),
        Loc::File {
            file: None,
            line,
            col,
        } => format!("{line}:{col}"),
        Loc::File {
            file: Some(f),
            line,
            col,
        } => format!("{f}:{line}:{col}"),
    };
    Some(format!(
        "expected `{want}` with `{}`, got `{}`: {}",
        e.message, d.location, d.message
    ))
}

/// Compiles one case and compares its diagnostics with the header.
fn run_case(case: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(case).map_err(|e| format!("cannot read: {e}"))?;
    let header = parse_header(&text)?;
    let diagnostics = match parse_overrides(&header.sets) {
        Err(ds) => ds.0,
        Ok(overrides) => match catch_unwind(AssertUnwindSafe(|| compile_file(case, &overrides))) {
            Err(panic) => {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                return Err(format!("the compiler panicked: {what}"));
            }
            Ok(Ok(_)) => return Err("compiled without error".into()),
            Ok(Err(e)) => e.diagnostics.0,
        },
    };
    let mut problems = Vec::new();
    if diagnostics.len() != header.expects.len() {
        problems.push(format!(
            "expected {} diagnostic(s), got {}",
            header.expects.len(),
            diagnostics.len()
        ));
    }
    for (i, (e, d)) in header.expects.iter().zip(&diagnostics).enumerate() {
        if let Some(m) = mismatch(case, e, d) {
            problems.push(format!("diagnostic {}: {m}", i + 1));
        }
    }
    if let Some(first) = diagnostics.first() {
        for n in &header.notes {
            if !first.notes.iter().any(|have| have.contains(n.as_str())) {
                problems.push(format!(
                    "no note of the first diagnostic contains `{n}` (notes: {:?})",
                    first.notes
                ));
            }
        }
    }
    if problems.is_empty() {
        return Ok(());
    }
    let rendered: Vec<String> = diagnostics.iter().map(|d| d.to_string()).collect();
    Err(format!(
        "{}\n  the compiler said:\n{}",
        problems.join("\n  "),
        indent(&rendered.join("\n"))
    ))
}

fn indent(s: &str) -> String {
    s.lines()
        .map(|l| format!("    {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn invalid_diagrams_fail_with_the_declared_diagnostics() {
    let cases = case_files();
    let names: Vec<String> = cases.iter().map(|p| file_name(p)).collect();
    let mut failures = Vec::new();
    let mut gaps = Vec::new();
    for (case, name) in cases.iter().zip(&names) {
        let gap = KNOWN_GAPS.iter().find(|(n, _)| n == name);
        match (run_case(case), gap) {
            (Ok(()), None) => {}
            (Ok(()), Some(_)) => {
                failures.push(format!("{name}: passes now; remove it from KNOWN_GAPS"));
            }
            (Err(e), None) => failures.push(format!("{name}: {e}")),
            (Err(e), Some((_, why))) => gaps.push(format!("{name} (known gap: {why}):\n  {e}")),
        }
    }
    for (n, _) in KNOWN_GAPS {
        if !names.iter().any(|have| have == n) {
            failures.push(format!(
                "KNOWN_GAPS names `{n}`, which is not a case in tests/cases"
            ));
        }
    }
    if !gaps.is_empty() {
        eprintln!(
            "{} known gap(s), not failed on:\n\n{}\n",
            gaps.len(),
            gaps.join("\n\n")
        );
    }
    assert!(
        failures.is_empty(),
        "{} of {} invalid cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_table_holds_at_least_twenty_cases() {
    let n = case_files().len();
    assert!(n >= 20, "tests/cases holds only {n} invalid-*.yaml cases");
}

#[test]
fn headers_are_read_as_documented() {
    let h = parse_header(
        "# about\n# set: a.b=[1, 2]\n# expect: 5:11 unknown `x`\n# expect: sub/s.yaml:2:3 m\n\
         # expect: --set a.b=[1, 2] bad\n# expect-note: did you\nversion: 1\n# expect: 1:1 ignored\n",
    )
    .unwrap();
    assert_eq!(h.sets, ["a.b=[1, 2]"]);
    assert_eq!(h.notes, ["did you"]);
    assert_eq!(h.expects.len(), 3);
    assert!(matches!(
        &h.expects[0].loc,
        Loc::File {
            file: None,
            line: 5,
            col: 11
        }
    ));
    assert_eq!(h.expects[0].message, "unknown `x`");
    assert!(
        matches!(&h.expects[1].loc, Loc::File { file: Some(f), line: 2, col: 3 } if f == "sub/s.yaml")
    );
    // An argument with spaces cannot be written in the `--set ARG` form: ARG ends at a space.
    assert!(matches!(&h.expects[2].loc, Loc::CommandLine(a) if a == "a.b=[1,"));
    assert!(parse_header("# expect 5:11 no colon\n").is_err());
    assert!(parse_header("# only a comment\nversion: 1\n").is_err());
}

/// A loop `r -> e (sum) -> mid -> g (gain) -> e` with `mid` given as YAML block lines.
fn feedback_loop(mid: &str) -> String {
    format!(
        "version: 1\n\
         sim: {{ dt: 0.001, stop: 1 }}\n\
         blocks:\n\
         \x20 - id: r\n\
         \x20   kind: constant\n\
         \x20 - id: e\n\
         \x20   kind: sum\n\
         \x20   params: {{ signs: \"+-\" }}\n\
         \x20 - id: mid\n\
         {mid}\n\
         \x20 - id: g\n\
         \x20   kind: gain\n\
         \x20   params: {{ k: 2 }}\n\
         connections:\n\
         \x20 - r.y -> e.u1\n\
         \x20 - e.y -> mid.u\n\
         \x20 - mid.y -> g.u\n\
         \x20 - g.y -> e.u2\n"
    )
}

/// The 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle in text")
        + 1
}

fn compile_text(text: &str) -> Result<ferrolink_graph::Plan, ferrolink_graph::CompileError> {
    compile_str(text, "loop.yaml", &cases_dir(), &[])
}

#[test]
fn a_loop_through_a_block_without_feedthrough_is_no_algebraic_loop() {
    let observers = [
        ("integrator", "    kind: integrator"),
        (
            "state_space with D = 0",
            "    kind: state_space\n    params: { A: [[-1]], B: [[1]], C: [[1]], D: [[0]] }",
        ),
        (
            "first_order_lag",
            "    kind: first_order_lag\n    params: { tau: 0.1 }",
        ),
        ("unit_delay", "    kind: unit_delay\n    sample_time: 0.01"),
    ];
    for (what, mid) in observers {
        let text = feedback_loop(mid);
        match compile_text(&text) {
            Ok(plan) => {
                // Every block has an output, so every block is scheduled.
                assert_eq!(plan.blocks.len(), 4, "{what}");
                for b in ["r", "e", "mid", "g"] {
                    let i = plan
                        .block_index(b)
                        .unwrap_or_else(|| panic!("{what}: no block {b}"));
                    assert!(plan.schedule.contains(&i), "{what}: `{b}` is not scheduled");
                }
            }
            Err(e) => panic!("a feedback loop through a {what} was rejected:\n{e}"),
        }
    }
}

#[test]
fn the_same_loop_through_a_feedthrough_block_is_an_algebraic_loop() {
    let feedthrough = [
        ("gain", "    kind: gain"),
        (
            "state_space with D != 0",
            "    kind: state_space\n    params: { A: [[-1]], B: [[1]], C: [[1]], D: [[0.5]] }",
        ),
    ];
    for (what, mid) in feedthrough {
        let text = feedback_loop(mid);
        let err = match compile_text(&text) {
            Ok(_) => panic!("a feedback loop through a {what} compiled"),
            Err(e) => e,
        };
        let ds = &err.diagnostics.0;
        assert_eq!(ds.len(), 1, "{what}: one loop, one error:\n{err}");
        let d = &ds[0];
        assert!(
            d.message.starts_with("algebraic loop: "),
            "{what}: {}",
            d.message
        );
        assert!(
            d.message
                .contains("e.y -> mid.u -> mid.y -> g.u -> g.y -> e.u2 -> e.y"),
            "{what}: the message should name the cycle: {}",
            d.message
        );
        // At the first wire of the cycle, and one note per wire with its line.
        assert_eq!(
            d.pos.line,
            line_of(&text, "e.y -> mid.u"),
            "{what}: {}",
            d.location
        );
        for wire in ["e.y -> mid.u", "mid.y -> g.u", "g.y -> e.u2"] {
            let line = line_of(&text, wire);
            assert!(
                d.notes
                    .iter()
                    .any(|n| n.contains(wire) && n.contains(&format!("wire on line {line} "))),
                "{what}: no note for `{wire}` on line {line}: {:?}",
                d.notes
            );
        }
    }
}
