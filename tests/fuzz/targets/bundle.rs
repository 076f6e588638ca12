//! Diagrams and test cases with the files they include: an input is a *bundle*, the
//! main file followed by each subsystem or data file it names (transitively), so the
//! mutations reach the subsystem files' text too. A probe writes the bundle into a
//! fresh folder and compiles the main file from there, as `ferrolink run` would.

use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use ferrolink_graph::compile::compile_file_shown_as;
use ferrolink_graph::passes::parse::Role;

use super::{compiled, first_line, run_briefly, yaml_files};
use crate::fuzz::harness::Target;
use crate::fuzz::mutate;

/// The line that starts each further file of a bundle, followed by its path relative to
/// the main file. A YAML comment, so a damaged marker leaves text the parser reads.
const MARK: &str = "#%% file ";

/// The relative paths after `file:` keys in `text`.
fn references(text: &str) -> Vec<String> {
    text.match_indices("file:")
        .map(|(i, _)| {
            let rest = text[i + 5..].trim_start_matches([' ', '"', '\'']);
            let end = rest
                .find([',', '}', '\n', ' ', '"', '\'', '#'])
                .unwrap_or(rest.len());
            rest[..end].to_string()
        })
        .filter(|r| safe(r))
        .collect()
}

/// A relative path that stays inside the case folder.
fn safe(rel: &str) -> bool {
    !rel.is_empty()
        && rel.len() < 200
        && Path::new(rel)
            .components()
            .all(|c| matches!(c, Component::Normal(_)))
}

/// The bundle of `main`: its text, then each file it names that exists, once.
pub fn bundle(main: &Path) -> Vec<u8> {
    let dir = main.parent().expect("a file has a folder");
    let mut out = std::fs::read(main).expect("seed readable");
    let mut done: Vec<PathBuf> = Vec::new();
    let mut todo: Vec<(PathBuf, String)> = references(&String::from_utf8_lossy(&out))
        .into_iter()
        .map(|r| (PathBuf::new(), r))
        .collect();
    while let Some((from, rel)) = todo.pop() {
        let name = from.join(&rel);
        if done.contains(&name) {
            continue;
        }
        let Ok(text) = std::fs::read(dir.join(&name)) else {
            continue; // a seed about a missing file
        };
        done.push(name.clone());
        let here = name.parent().map(Path::to_path_buf).unwrap_or_default();
        todo.extend(
            references(&String::from_utf8_lossy(&text))
                .into_iter()
                .map(|r| (here.clone(), r)),
        );
        out.extend_from_slice(format!("\n{MARK}{}\n", name.display()).as_bytes());
        out.extend_from_slice(&text);
    }
    out
}

/// Writes `input` into a fresh folder; returns the folder and the main file. A file
/// whose (mutated) name is unsafe is dropped: the main file then names a missing file.
fn unpack(input: &[u8]) -> (PathBuf, PathBuf) {
    static N: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir()
        .join(format!("ferrolink-fuzz-{}", std::process::id()))
        .join(N.fetch_add(1, Ordering::Relaxed).to_string());
    std::fs::create_dir_all(&dir).expect("create a fuzz case folder");
    let text = String::from_utf8_lossy(input);
    let sep = format!("\n{MARK}");
    let mut parts = text.split(sep.as_str());
    let main = dir.join("main.yaml");
    std::fs::write(&main, parts.next().unwrap_or("")).expect("write the fuzz case");
    for part in parts {
        let (name, body) = part.split_once('\n').unwrap_or((part, ""));
        if safe(name) {
            let path = dir.join(name);
            if let Some(p) = path.parent() {
                let _ = std::fs::create_dir_all(p);
            }
            let _ = std::fs::write(path, body);
        }
    }
    (dir, main)
}

/// Runs `f` on the unpacked bundle, then removes the folder.
fn with_unpacked(input: &[u8], f: impl FnOnce(&Path) -> String) -> String {
    let (dir, main) = unpack(input);
    let out = f(&main);
    let _ = std::fs::remove_dir_all(&dir);
    out
}

fn diagram_seeds() -> Vec<Vec<u8>> {
    ["diagrams", "tests/fixtures", "tests/cases"]
        .iter()
        .flat_map(|d| yaml_files(d))
        .map(|f| bundle(&f))
        .collect()
}

fn diagram_probe(input: &[u8]) -> String {
    with_unpacked(input, |main| {
        let r = compile_file_shown_as(main, "main.yaml", &[], Role::Diagram);
        compiled(r.map(|(plan, _)| plan))
    })
}

/// Diagram text with its subsystem and data files, compiled and run for 1024 steps.
pub const DIAGRAM: Target = Target {
    name: "diagram",
    ext: "yaml",
    seeds: diagram_seeds,
    mutate: mutate::text,
    probe: diagram_probe,
    keep_below: 16 << 10,
};

fn test_case_seeds() -> Vec<Vec<u8>> {
    ["tests/block_cases", "tests/block_cases_failing"]
        .iter()
        .flat_map(|d| yaml_files(d))
        .map(|f| bundle(&f))
        .collect()
}

/// Steps beyond which a case is only run briefly: `ferrolink test` records every step
/// of the whole run, and a mutated `stop` may ask for 2^40 of them.
const CASE_STEPS: u64 = 20_000;

fn test_case_probe(input: &[u8]) -> String {
    with_unpacked(input, |main| {
        let plan = match compile_file_shown_as(main, "case.yaml", &[], Role::TestCase) {
            Ok((plan, _)) => plan,
            Err(e) => return first_line(&e),
        };
        if plan.stop_steps > CASE_STEPS {
            return format!("long case: {}", run_briefly(&plan));
        }
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = ferrolink_tools::run_test_case(main, &mut out, &mut err);
        let (out, err) = (String::from_utf8_lossy(&out), String::from_utf8_lossy(&err));
        // `ferrolink test` reports a block's panic as a failed simulation.
        let panicked = |l: &&str| l.contains("panicked at t =") || l.contains("panic at t =");
        if let Some(l) = out
            .lines()
            .filter(|l| l.starts_with("  error: "))
            .find(panicked)
        {
            panic!("{l}");
        }
        let line = err
            .lines()
            .next()
            .or_else(|| out.lines().find(|l| l.contains("FAIL ")))
            .unwrap_or("");
        if code == 0 {
            "ok".into()
        } else {
            format!("exit {code}: {line}")
        }
    })
}

/// YAML test cases with their subsystem files, run through `ferrolink test`'s own code
/// (compile, `expect` checked, run, assertions evaluated).
pub const TEST_CASE: Target = Target {
    name: "test_case",
    ext: "yaml",
    seeds: test_case_seeds,
    mutate: mutate::text,
    probe: test_case_probe,
    keep_below: 8 << 10,
};
