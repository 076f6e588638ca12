//! `ferrolink report RUN.mcap [--vs OTHER.mcap] --out DIR`: the metrics of a logged run
//! as `DIR/report.md` and `DIR/report.json`, the paper's figures as PNGs, and all of it
//! on one self-contained page, `DIR/index.html`.

use std::path::Path;

use crate::report::data::RunData;
use crate::report::metrics::Metrics;
use crate::report::{figures, html, json, markdown};

/// Reads the run (and the `--vs` run), computes their metrics, writes the report.
pub fn report(file: &Path, vs: Option<&Path>, out: &Path) -> u8 {
    match write_report(file, vs, out) {
        Ok(()) => {
            println!(
                "wrote {}, {}, {} and the figures in {}",
                out.join("index.html").display(),
                out.join("report.md").display(),
                out.join("report.json").display(),
                out.display()
            );
            crate::OK
        }
        Err(e) => {
            eprintln!("error: {e}");
            crate::DIAGRAM_ERROR
        }
    }
}

fn write_report(file: &Path, vs: Option<&Path>, out: &Path) -> Result<(), String> {
    let run = RunData::from_mcap(file)?;
    let other = vs.map(RunData::from_mcap).transpose()?;
    let m = Metrics::compute(&run);
    let vs_m = other.as_ref().map(Metrics::compute);
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let figures = figures::write_all(&run, other.as_ref(), &m, vs_m.as_ref(), out)?;
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
    };
    write("report.md", &markdown::render(&m, vs_m.as_ref(), &figures))?;
    write("report.json", &json::render(&m, vs_m.as_ref())?)?;
    html::write_index(out, &m, vs_m.as_ref(), &figures)?;
    Ok(())
}
