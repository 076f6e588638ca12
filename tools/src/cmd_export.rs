//! `ferrolink export run.mcap --csv DIR`: one CSV file per channel.

use std::io::Write;
use std::path::Path;

use ferrolink_graph::mcap_log::read::LogReader;

/// Writes `DIR/<topic>.csv` for every channel: a `t` column in seconds, then one
/// column per element, named `field` or `field.label`.
pub fn export(path: &Path, dir: &Path) -> u8 {
    match write_csvs(path, dir) {
        Ok(n) => {
            println!("wrote {n} CSV files to {}", dir.display());
            crate::OK
        }
        Err(e) => {
            eprintln!("error: {e}");
            crate::SIM_FAILED
        }
    }
}

fn write_csvs(path: &Path, dir: &Path) -> Result<usize, String> {
    let log = LogReader::open(path)?;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut n = 0;
    for c in log.channels() {
        if c.fields.is_empty() {
            continue;
        }
        let mut header = vec!["t".to_string()];
        for f in &c.fields {
            let labels: Vec<String> = c
                .metadata
                .get(&format!("labels.{}", f.name))
                .map(|l| l.split(',').map(str::to_string).collect())
                .unwrap_or_default();
            if f.width == 1 {
                header.push(f.name.clone());
            } else {
                for i in 0..f.width {
                    header.push(format!(
                        "{}.{}",
                        f.name,
                        labels.get(i).cloned().unwrap_or_else(|| i.to_string())
                    ));
                }
            }
        }
        let name = format!("{}.csv", c.topic.trim_start_matches('/').replace('/', "."));
        let file = dir.join(&name);
        let mut w = std::io::BufWriter::new(
            std::fs::File::create(&file)
                .map_err(|e| format!("cannot create {}: {e}", file.display()))?,
        );
        let io = |e: std::io::Error| format!("writing {}: {e}", file.display());
        writeln!(w, "{}", header.join(",")).map_err(io)?;
        for (t, values) in log.values(c.id)? {
            let row: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
            writeln!(w, "{},{}", crate::cmd_inspect::seconds(t), row.join(",")).map_err(io)?;
        }
        w.flush().map_err(io)?;
        n += 1;
    }
    Ok(n)
}
