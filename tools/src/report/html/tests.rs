//! The page from synthetic runs: embedded figures, numbers, nothing external.

use std::fs;

use super::{base64, write_index};
use crate::report::figures::synthetic::{metrics, run, temp_dir, without_estimates};
use crate::report::figures::{write_all, Figure};

#[test]
fn the_page_embeds_every_figure_and_shows_both_runs_numbers() {
    let dir = temp_dir("html-full");
    let a = run("proposed", 20.0, 50.0, 0.05);
    let b = without_estimates(run("baseline", 20.0, 50.0, 0.3));
    let (ma, mb) = (metrics("proposed", 1.0), metrics("baseline", 2.5));
    let figs = write_all(&a, Some(&b), &ma, Some(&mb), &dir).unwrap();
    assert!(figs.len() >= 10, "{} figures", figs.len());
    let page = write_index(&dir, &ma, Some(&mb), &figs).unwrap();
    assert_eq!(page, dir.join("index.html"));
    let html = fs::read_to_string(&page).unwrap();

    assert_eq!(html.matches("<img ").count(), figs.len());
    for f in &figs {
        let png = fs::read(dir.join(&f.file)).unwrap();
        let uri = format!("src=\"data:image/png;base64,{}\"", base64::encode(&png));
        assert!(html.contains(&uri), "{} not embedded", f.file);
        assert!(
            html.contains(&super::escape(&f.caption)),
            "caption of {} missing",
            f.file
        );
    }
    // Hand-computed from the synthetic metrics (baseline = 2.5 x proposed).
    for number in [
        "0.2514",  // proposed position x, whole run
        "0.04310", // proposed position x, after ascent
        "0.4000",  // ratio proposed / baseline
        "440.0",   // proposed peak rotor speed
        "1100",    // baseline peak rotor speed
        "50000",   // proposed energy
        "1.250e5", // baseline energy
        "31.25",   // baseline time saturated
    ] {
        assert!(
            html.contains(&format!("<td>{number}</td>")),
            "{number} not in a table cell"
        );
    }
    assert!(html.contains("proposed vs baseline"));
    assert!(html.contains("<th rowspan=\"3\">position (m)</th>"));
    assert!(html.contains("<th rowspan=\"6\">disturbance estimate (rad/s², m/s²)</th>"));

    // Self-contained: every src is a data URI, nothing is fetched from anywhere.
    assert_eq!(
        html.matches("src=\"").count(),
        html.matches("src=\"data:image/png;base64,").count()
    );
    let text = without_data_uris(&html);
    assert!(
        text.len() < 20_000,
        "payloads not stripped: {} bytes",
        text.len()
    );
    for external in [
        "http:", "https:", "//", "<link", "<script", "url(", "@import",
    ] {
        assert!(!text.contains(external), "page contains {external:?}");
    }
    fs::remove_dir_all(dir).unwrap();
}

/// The page with every `data:` payload cut out (base64 text may contain `//`).
fn without_data_uris(html: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    while let Some(at) = rest.find("base64,") {
        out.push_str(&rest[..at]);
        rest = &rest[at..];
        rest = &rest[rest.find('"').unwrap_or(rest.len())..];
    }
    out.push_str(rest);
    out
}

#[test]
fn a_single_run_page_has_no_comparison_columns() {
    let dir = temp_dir("html-single");
    let m = metrics("solo", 1.0);
    let page = write_index(&dir, &m, None, &[]).unwrap();
    let html = fs::read_to_string(page).unwrap();
    assert!(!html.contains("ratio"), "ratio column without a comparison");
    assert!(!html.contains(" vs "));
    assert!(html.contains("<td>0.04310</td>"));
    assert!(html.contains("No figures"));
    assert_eq!(html.matches("<img ").count(), 0);
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn names_are_escaped_and_a_missing_figure_is_an_error() {
    let dir = temp_dir("html-escape");
    let mut m = metrics("<run & \"co\">", 1.0);
    m.position = None;
    let page = write_index(&dir, &m, None, &[]).unwrap();
    let html = fs::read_to_string(page).unwrap();
    assert!(html.contains("&lt;run &amp; &quot;co&quot;&gt;"));
    assert!(!html.contains("<run"));

    let missing = Figure {
        file: "fig99.png".into(),
        title: "t".into(),
        caption: "c".into(),
    };
    let err = write_index(&dir, &m, None, &[missing]).unwrap_err();
    assert!(
        err.contains("fig99.png") && err.contains("cannot read figure"),
        "{err}"
    );
    fs::remove_dir_all(dir).unwrap();
}
