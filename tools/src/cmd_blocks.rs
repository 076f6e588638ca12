//! `ferrolink blocks [KIND]`: the registry, documented.
//!
//! Without a kind: one line per kind (name and summary) in registry order, which groups
//! them (sources, math, routing, dynamics, discrete, subsystem). With a kind: its doc,
//! its parameter table, and the ports, feedthrough, states and sample time of the block
//! built with default parameters.

use std::fmt::Write as _;
use std::io::Write as _;

use ferrolink_blocks::{BlockSpec, KindInfo, PortSpec};
use serde_yaml::Value;

/// Lists every kind, or documents one.
pub fn blocks(kind: Option<&str>) -> u8 {
    let kinds = crate::registry().kinds();
    match kind {
        None => {
            emit(&list_text(kinds));
            crate::OK
        }
        Some(name) => match kinds.iter().find(|k| k.name == name) {
            Some(k) => {
                emit(&kind_text(k));
                crate::OK
            }
            None => {
                eprint!("{}", unknown_kind_text(name, kinds));
                crate::DIAGRAM_ERROR
            }
        },
    }
}

/// Writes `text` to stdout; a closed pipe (`ferrolink blocks | head`) is not an error.
fn emit(text: &str) {
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

/// The table of every kind: name, then the first line of its doc.
fn list_text(kinds: &[KindInfo]) -> String {
    let w = kinds.iter().map(|k| k.name.len()).max().unwrap_or(0);
    let mut s = String::new();
    let _ = writeln!(s, "{} block kinds:\n", kinds.len());
    for k in kinds {
        let _ = writeln!(s, "  {:<w$}  {}", k.name, k.summary());
    }
    s.push_str(
        "\nRun `ferrolink blocks KIND` for a kind's parameters, ports, feedthrough and states.\n",
    );
    s
}

/// The full documentation of kind `k`: doc, parameters, and ports as built by default.
fn kind_text(k: &KindInfo) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}\n{}\n", k.name, "=".repeat(k.name.chars().count()));
    s.push_str(k.doc.trim_end());
    s.push_str("\n\n");
    s.push_str(&params_text(k));
    s.push('\n');
    match k.build_default() {
        Ok(block) => s.push_str(&ports_text(block.spec())),
        Err(e) => {
            let _ = writeln!(s, "Ports: none with default parameters ({e}).");
        }
    }
    s
}

/// The "Parameters" table of `k`: name, unit, default (one-line YAML) and doc.
fn params_text(k: &KindInfo) -> String {
    let docs = (k.params)();
    let mut s = String::new();
    if docs.is_empty() {
        s.push_str("Parameters: none\n");
        return s;
    }
    s.push_str("Parameters\n");
    let rows: Vec<[String; 4]> = docs
        .iter()
        .map(|p| {
            let unit = if p.unit.is_empty() {
                "-".to_string()
            } else {
                p.unit.to_string()
            };
            // A multi-line doc comment becomes one paragraph.
            let doc = p
                .doc
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect::<Vec<_>>()
                .join(" ");
            [p.name.to_string(), unit, yaml_inline(&p.default), doc]
        })
        .collect();
    table(&mut s, ["name", "unit", "default", "doc"], &rows);
    s
}

/// The "Ports with default parameters" section of a built block's spec.
fn ports_text(spec: &BlockSpec) -> String {
    let mut s = String::from("Ports with default parameters\n");
    let mut rows: Vec<[String; 5]> = Vec::new();
    let mut add = |dir: &str, ports: &[PortSpec]| {
        for p in ports {
            let unit = if p.unit.is_empty() {
                "-".to_string()
            } else {
                p.unit.clone()
            };
            rows.push([
                dir.to_string(),
                p.name.clone(),
                p.width.to_string(),
                unit,
                p.labels_joined(", "),
            ]);
        }
    };
    add("in", spec.inputs());
    add("out", spec.outputs());
    if rows.is_empty() {
        s.push_str("  none\n");
    } else {
        table(&mut s, ["dir", "port", "width", "unit", "labels"], &rows);
    }
    s.push_str("\n  Feedthrough:\n");
    let mut any = false;
    for (i, ip) in spec.inputs().iter().enumerate() {
        for (o, op) in spec.outputs().iter().enumerate() {
            if spec.has_feedthrough(i, o) {
                let _ = writeln!(s, "    {} -> {}", ip.name, op.name);
                any = true;
            }
        }
    }
    if !any {
        s.push_str("    none\n");
    }
    let _ = writeln!(
        s,
        "  States: {} continuous, {} discrete",
        spec.n_continuous(),
        spec.n_discrete()
    );
    let _ = writeln!(s, "  Sample time: {}", spec.sample());
    s
}

/// Appends a left-aligned table with a header row, indented two spaces; the last column
/// is not padded.
fn table<const N: usize>(s: &mut String, header: [&str; N], rows: &[[String; N]]) {
    let mut widths: [usize; N] = header.map(|h| h.chars().count());
    for r in rows {
        for (w, cell) in widths.iter_mut().zip(r) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut line = |cells: Vec<&str>| {
        let mut l = String::from(" ");
        for (i, c) in cells.iter().enumerate() {
            l.push(' ');
            l.push_str(c);
            if i + 1 < N {
                l.push_str(&" ".repeat(widths[i] - c.chars().count() + 1));
            }
        }
        s.push_str(l.trim_end());
        s.push('\n');
    };
    line(header.to_vec());
    for r in rows {
        line(r.iter().map(String::as_str).collect());
    }
}

/// `value` as compact one-line YAML: flow style for sequences and mappings.
fn yaml_inline(value: &Value) -> String {
    match value {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => yaml_string(s),
        Value::Sequence(items) => format!(
            "[{}]",
            items.iter().map(yaml_inline).collect::<Vec<_>>().join(", ")
        ),
        Value::Mapping(m) => {
            let pairs: Vec<String> = m
                .iter()
                .map(|(k, v)| format!("{}: {}", yaml_inline(k), yaml_inline(v)))
                .collect();
            if pairs.is_empty() {
                "{}".into()
            } else {
                format!("{{ {} }}", pairs.join(", "))
            }
        }
        Value::Tagged(t) => format!("{} {}", t.tag, yaml_inline(&t.value)),
    }
}

/// A string scalar, plain when that reads back as the same string inside a flow
/// collection, else double-quoted.
fn yaml_string(s: &str) -> String {
    let plain_chars = !s.is_empty()
        && s.chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '+' | '.' | '/' | '$'))
        && !s.starts_with(['-', '+', '.']);
    let reads_back =
        || matches!(serde_yaml::from_str::<Value>(s), Ok(Value::String(ref r)) if r == s);
    if plain_chars && reads_back() {
        return s.to_string();
    }
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The message for an unknown kind: the error, a did-you-mean and every kind.
fn unknown_kind_text(name: &str, kinds: &[KindInfo]) -> String {
    let names: Vec<&str> = kinds.iter().map(|k| k.name).collect();
    let mut s = format!("error: unknown block kind `{name}`\n");
    if let Some(m) = ferrolink_graph::diag::did_you_mean(name, names.iter().copied()) {
        let _ = writeln!(s, "  = help: did you mean `{m}`?");
    }
    let _ = writeln!(
        s,
        "  = note: kinds: {}",
        ferrolink_graph::diag::one_of(&names)
    );
    s.push_str("  = note: run `ferrolink blocks` for the list with summaries\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The registry entry `name`.
    fn kind(name: &str) -> &'static KindInfo {
        ferrolink_blocks::find_kind(name).unwrap_or_else(|| panic!("no kind `{name}`"))
    }

    #[test]
    fn list_has_every_kind_with_its_summary() {
        let kinds = crate::registry().kinds();
        let text = list_text(kinds);
        let gain = text
            .lines()
            .find(|l| l.trim_start().starts_with("gain "))
            .expect(&text);
        assert!(gain.ends_with(kind("gain").summary()), "{gain}");
        for k in kinds {
            assert!(
                text.lines()
                    .any(|l| l.split_whitespace().next() == Some(k.name)),
                "{} missing:\n{text}",
                k.name
            );
        }
        assert!(
            text.trim_end().ends_with("feedthrough and states."),
            "{text}"
        );
        // Registry order is kept.
        let pos = |n: &str| text.find(&format!("  {n} ")).expect(n);
        assert!(pos(kinds[0].name) < pos(kinds[kinds.len() - 1].name));
    }

    #[test]
    fn gain_details_show_doc_params_and_feedthrough() {
        let text = kind_text(kind("gain"));
        assert!(text.starts_with("gain\n====\n\n"), "{text}");
        assert!(text.contains(kind("gain").doc.trim_end()), "{text}");
        let params = text.find("\nParameters\n").expect(&text);
        let k = text.lines().find(|l| l.starts_with("  k ")).expect(&text);
        assert!(k.contains(" 1.0 "), "default of k: {k}");
        assert!(text.contains("  width "), "{text}");
        let ports = text.find("\nPorts with default parameters\n").expect(&text);
        assert!(params < ports, "{text}");
        assert!(text.contains("\n  Feedthrough:\n    u -> y\n"), "{text}");
        assert!(
            text.contains("  States: 0 continuous, 0 discrete"),
            "{text}"
        );
        assert!(
            text.trim_end().ends_with("  Sample time: continuous"),
            "{text}"
        );
        let u = text.lines().find(|l| l.starts_with("  in ")).expect(&text);
        assert_eq!(
            u.split_whitespace().collect::<Vec<_>>(),
            ["in", "u", "1", "-", "u"]
        );
    }

    #[test]
    fn stateful_kind_reports_states_and_no_feedthrough() {
        let text = kind_text(kind("integrator"));
        assert!(text.contains("\n  Feedthrough:\n    none\n"), "{text}");
        assert!(text.contains("States: 1 continuous, 0 discrete"), "{text}");
    }

    #[test]
    fn subsystem_shows_doc_and_params_only() {
        let text = kind_text(kind("subsystem"));
        assert!(text.contains("Parameters"), "{text}");
        assert!(!text.contains("Ports with default parameters"), "{text}");
        assert!(
            text.contains("Ports: none with default parameters ("),
            "{text}"
        );
    }

    #[test]
    fn unknown_kind_suggests_and_lists() {
        let kinds = crate::registry().kinds();
        let text = unknown_kind_text("gian", kinds);
        assert!(
            text.starts_with("error: unknown block kind `gian`\n"),
            "{text}"
        );
        assert!(text.contains("did you mean `gain`?"), "{text}");
        assert!(text.contains("`integrator`"), "{text}");
        assert!(!unknown_kind_text("zzzzzzzz", kinds).contains("did you mean"));
    }

    #[test]
    fn every_kind_documents_itself() {
        for k in ferrolink_blocks::kinds() {
            let text = kind_text(k);
            assert!(text.starts_with(&format!("{}\n", k.name)), "{text}");
            assert!(text.contains(k.summary()), "{text}");
            for p in (k.params)() {
                assert!(
                    text.lines()
                        .any(|l| l.split_whitespace().next() == Some(p.name)),
                    "{}.{}:\n{text}",
                    k.name,
                    p.name
                );
            }
        }
        let text = kind_text(kind("unit_delay"));
        assert!(text.contains("  Sample time: discrete"), "{text}");
    }

    #[test]
    fn unknown_kind_is_a_diagram_error() {
        assert_eq!(blocks(Some("gian")), crate::DIAGRAM_ERROR);
    }

    #[test]
    fn defaults_render_as_one_line_yaml() {
        let v: Value = serde_yaml::from_str(
            "{ a: [1, 2.5, [3]], b: hello, c: '++', d: 'x, y', e: null, f: true }",
        )
        .unwrap();
        let s = yaml_inline(&v);
        assert_eq!(
            s,
            "{ a: [1, 2.5, [3]], b: hello, c: \"++\", d: \"x, y\", e: null, f: true }"
        );
        assert_eq!(serde_yaml::from_str::<Value>(&s).unwrap(), v, "reads back");
        assert_eq!(yaml_inline(&Value::String("true".into())), "\"true\"");
        assert_eq!(yaml_inline(&Value::String("a\nb".into())), "\"a\\nb\"");
        assert_eq!(yaml_inline(&Value::Sequence(vec![])), "[]");
    }
}
