//! Statistics over the rows of a [`Table`]: per grid point over its seeds (Monte Carlo),
//! or over all cases when there is one seed per point.
//!
//! Each metric is summarised as mean / min / max over the runs that did not diverge
//! (a diverged run's RMSE says only that it diverged); the runs that did are counted.

use super::summary::{markdown_table, md_cell, sig4, Table, DIVERGED, STATUS};

/// One group of rows and its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The parameter cells shared by the group (empty for "all cases").
    pub params: Vec<String>,
    /// Rows in the group.
    pub runs: usize,
    /// Rows with `diverged = yes`.
    pub diverged: usize,
    /// Rows whose case did not compile.
    pub errors: usize,
    /// Per metric column: (mean, min, max) over the rows that did not diverge, `None`
    /// when no such row has a number there.
    pub stats: Vec<Option<(f64, f64, f64)>>,
}

impl Table {
    /// True when the statistics go per grid point (more than one seed and some swept
    /// parameter), false when they go over all cases.
    pub fn per_point(&self) -> bool {
        self.seeds > 1 && self.n_params > 0
    }

    /// The groups, in the order of their first row.
    pub fn groups(&self) -> Vec<Group> {
        let col = |name: &str| self.header.iter().position(|h| h == name);
        let (div, status) = (col(DIVERGED), col(STATUS));
        let metrics = self.first_metric()..div.unwrap_or(self.header.len());
        let mut keys: Vec<Vec<String>> = Vec::new();
        let mut members: Vec<Vec<&Vec<String>>> = Vec::new();
        for r in &self.rows {
            let key = if self.per_point() {
                r[2..self.first_metric()].to_vec()
            } else {
                Vec::new()
            };
            match keys.iter().position(|k| *k == key) {
                Some(i) => members[i].push(r),
                None => {
                    keys.push(key);
                    members.push(vec![r]);
                }
            }
        }
        keys.into_iter()
            .zip(members)
            .map(|(params, rows)| {
                let cell = |r: &Vec<String>, c: Option<usize>| {
                    c.and_then(|c| r.get(c)).cloned().unwrap_or_default()
                };
                let kept: Vec<&&Vec<String>> =
                    rows.iter().filter(|r| cell(r, div) == "no").collect();
                Group {
                    params,
                    runs: rows.len(),
                    diverged: rows.iter().filter(|r| cell(r, div) == "yes").count(),
                    errors: rows
                        .iter()
                        .filter(|r| cell(r, status).starts_with("error"))
                        .count(),
                    stats: metrics
                        .clone()
                        .map(|c| {
                            stats(
                                kept.iter()
                                    .filter_map(|r| r.get(c).and_then(|v| v.parse::<f64>().ok())),
                            )
                        })
                        .collect(),
                }
            })
            .collect()
    }

    /// The statistics as a Markdown section.
    pub fn aggregate_markdown(&self) -> String {
        let groups = self.groups();
        let end = self
            .header
            .iter()
            .position(|h| h == DIVERGED)
            .unwrap_or(self.header.len());
        let any_errors = groups.iter().any(|g| g.errors > 0);
        let mut header: Vec<String> = Vec::new();
        if self.per_point() {
            header.extend(self.header[2..self.first_metric()].iter().cloned());
        }
        header.push("runs".into());
        header.push("diverged".into());
        if any_errors {
            header.push("errors".into());
        }
        header.extend(self.header[self.first_metric()..end].iter().cloned());
        let rows = groups.iter().map(|g| {
            let mut cells: Vec<String> = g.params.iter().map(|p| md_cell(p)).collect();
            cells.push(g.runs.to_string());
            cells.push(g.diverged.to_string());
            if any_errors {
                cells.push(g.errors.to_string());
            }
            cells.extend(g.stats.iter().map(|s| match s {
                Some((mean, min, max)) => {
                    format!("{} / {} / {}", sig4(*mean), sig4(*min), sig4(*max))
                }
                None => "-".into(),
            }));
            cells
        });
        let title = if self.per_point() {
            format!("## Per grid point, over its {} seeds", self.seeds)
        } else {
            "## Over all cases".to_string()
        };
        format!(
            "{title}\n\nEach metric: mean / min / max over the runs that did not diverge.\n\n{}",
            markdown_table(&header, rows)
        )
    }
}

/// (mean, min, max) of the finite values; `None` for none.
fn stats(values: impl Iterator<Item = f64>) -> Option<(f64, f64, f64)> {
    let (mut n, mut sum, mut min, mut max) = (0usize, 0.0, f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        n += 1;
        sum += v;
        min = min.min(v);
        max = max.max(v);
    }
    (n > 0).then(|| (sum / n as f64, min, max))
}
