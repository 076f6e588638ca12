//! Sharding: `--shard I/N` runs the cases with `index % N == I` (I from 0 to N-1, the
//! numbering of a Slurm job array `--array=0-(N-1)`), and `--collect DIR` merges the
//! shards' files back into the summary the whole sweep would have written.
//!
//! A shard file `summary.shard-I-of-N.csv` is the shard's rows as CSV after two comment
//! lines:
//!
//! ```text
//! # ferrolink sweep shard 1/3 fingerprint=3f2a9c0d1e4b5a67 cases=12 params=1 seeds=4
//! # ferrolink sweep diagrams/paper_lissajous.yaml --set quad.mass=1.4:2.8:3 --seeds 4
//! case,seed,quad.mass,pos_rmse_x,...
//! ```
//!
//! The fingerprint hashes the diagram's sources, the sweep's `--set`s, `--seeds` and the
//! tool version; shards of different sweeps are not merged.

use std::collections::BTreeMap;
use std::path::Path;

use super::csv;
use super::summary::Table;

/// `I/N`: this process runs shard I of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, 0 ≤ index < count.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

impl Shard {
    /// Parses `I/N` with 0 ≤ I < N.
    pub fn parse(spec: &str) -> Result<Shard, String> {
        let bad = |why: &str| {
            format!(
                "`--shard {spec}`: {why}; expected I/N with I from 0 to N-1, e.g. `--shard 0/4` \
                 (Slurm: `--array=0-3` and `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`)"
            )
        };
        let (i, n) = spec.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let index: u64 = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a whole number"))?;
        let count: u64 = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if count == 0 {
            return Err(bad("N must be at least 1"));
        }
        if index >= count {
            return Err(bad(&format!(
                "I = {index} is not below N = {count} (shards count from 0)"
            )));
        }
        Ok(Shard { index, count })
    }

    /// True when case `index` belongs to this shard.
    pub fn selects(&self, index: usize) -> bool {
        index as u64 % self.count == self.index
    }

    /// The shard's file name in the output folder.
    pub fn file_name(&self) -> String {
        format!("summary.shard-{}-of-{}.csv", self.index, self.count)
    }
}

/// What a shard file's first line says.
#[derive(Debug, Clone, PartialEq)]
struct Header {
    shard: Shard,
    fingerprint: String,
    cases: usize,
    params: usize,
    seeds: u64,
}

const MAGIC: &str = "# ferrolink sweep shard ";

/// The text of a shard file holding `table` (the shard's rows) of a sweep of `cases`.
pub fn shard_file(table: &Table, shard: Shard, fingerprint: &str, cases: usize) -> String {
    format!(
        "{MAGIC}{}/{} fingerprint={fingerprint} cases={cases} params={} seeds={}\n# {}\n{}",
        shard.index,
        shard.count,
        table.n_params,
        table.seeds,
        table.description.replace('\n', " "),
        table.to_csv()
    )
}

fn parse_header(line: &str) -> Result<Header, String> {
    let rest = line
        .strip_prefix(MAGIC)
        .ok_or("the first line is not `# ferrolink sweep shard I/N ...`")?;
    let mut words = rest.split_whitespace();
    let shard = Shard::parse(words.next().unwrap_or(""))?;
    let fields: BTreeMap<&str, &str> = words.filter_map(|w| w.split_once('=')).collect();
    let get = |k: &str| {
        fields
            .get(k)
            .copied()
            .ok_or_else(|| format!("the first line has no `{k}=`"))
    };
    let number = |k: &str| -> Result<u64, String> {
        get(k)?
            .parse()
            .map_err(|_| format!("`{k}=` is not a whole number"))
    };
    Ok(Header {
        shard,
        fingerprint: get("fingerprint")?.to_string(),
        cases: number("cases")? as usize,
        params: number("params")? as usize,
        seeds: number("seeds")?,
    })
}

/// One parsed shard file.
struct ShardFile {
    name: String,
    header: Header,
    table: Table,
}

fn parse_shard(name: &str, text: &str) -> Result<ShardFile, String> {
    let fail = |e: String| format!("{name}: {e}");
    let (first, rest) = text
        .split_once('\n')
        .ok_or_else(|| fail("empty or truncated".into()))?;
    let header = parse_header(first.trim_end()).map_err(|e| fail(format!("line 1: {e}")))?;
    if header.shard.file_name() != file_name(name) {
        return Err(fail(format!(
            "its first line says shard {}/{}: it should be named {}",
            header.shard.index,
            header.shard.count,
            header.shard.file_name()
        )));
    }
    let (second, body) = rest
        .split_once('\n')
        .ok_or_else(|| fail("line 2: the sweep's description is missing".into()))?;
    let description = second
        .strip_prefix("# ")
        .ok_or_else(|| fail("line 2: expected `# ` and the sweep's description".into()))?
        .to_string();
    let mut records = csv::parse(body).map_err(|e| fail(format!("after line 2, {e}")))?;
    if records.is_empty() {
        return Err(fail("line 3: the CSV header is missing".into()));
    }
    let (_, header_cells) = records.remove(0);
    let mut rows = Vec::new();
    for (line, r) in records {
        let line = line + 2;
        if r.len() != header_cells.len() {
            return Err(fail(format!(
                "line {line}: {} fields where the header has {}",
                r.len(),
                header_cells.len()
            )));
        }
        let index: usize = r[0].parse().map_err(|_| {
            fail(format!(
                "line {line}: the case index `{}` is not a number",
                r[0]
            ))
        })?;
        if !header.shard.selects(index) {
            return Err(fail(format!(
                "line {line}: case {index} does not belong to shard {}/{}",
                header.shard.index, header.shard.count
            )));
        }
        rows.push(r);
    }
    Ok(ShardFile {
        name: name.to_string(),
        table: Table {
            description,
            n_params: header.params,
            seeds: header.seeds,
            header: header_cells,
            rows,
        },
        header,
    })
}

fn file_name(name: &str) -> String {
    Path::new(name)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// True for a file name of the shape `summary.shard-I-of-N.csv`.
pub fn is_shard_file(name: &str) -> bool {
    name.strip_prefix("summary.shard-")
        .and_then(|r| r.strip_suffix(".csv"))
        .and_then(|r| r.split_once("-of-"))
        .is_some_and(|(i, n)| {
            !i.is_empty()
                && !n.is_empty()
                && i.bytes().all(|b| b.is_ascii_digit())
                && n.bytes().all(|b| b.is_ascii_digit())
        })
}

/// Merges shard files given as (name, text): every shard of one sweep exactly once,
/// every case exactly once; the rows in case order.
pub fn merge(files: &[(String, String)]) -> Result<Table, String> {
    if files.is_empty() {
        return Err("no shard files (summary.shard-I-of-N.csv) to merge".into());
    }
    let shards = files
        .iter()
        .map(|(n, t)| parse_shard(n, t))
        .collect::<Result<Vec<_>, _>>()?;
    let first = &shards[0];
    for s in &shards[1..] {
        if s.header.fingerprint != first.header.fingerprint
            || s.header.shard.count != first.header.shard.count
            || s.header.cases != first.header.cases
        {
            return Err(format!(
                "{} and {} come from different sweeps (fingerprint {} of {} shards vs {} of {}): \
                 {} is `{}`, {} is `{}`",
                first.name,
                s.name,
                first.header.fingerprint,
                first.header.shard.count,
                s.header.fingerprint,
                s.header.shard.count,
                first.name,
                first.table.description,
                s.name,
                s.table.description
            ));
        }
        if s.table.header != first.table.header {
            return Err(format!(
                "{} and {} have different columns",
                first.name, s.name
            ));
        }
    }
    let count = first.header.shard.count;
    let mut by_index: BTreeMap<u64, &ShardFile> = BTreeMap::new();
    for s in &shards {
        if let Some(other) = by_index.insert(s.header.shard.index, s) {
            return Err(format!(
                "shard {}/{count} is given twice: {} and {}",
                s.header.shard.index, other.name, s.name
            ));
        }
    }
    let missing: Vec<String> = (0..count)
        .filter(|i| !by_index.contains_key(i))
        .map(|i| Shard { index: i, count }.file_name())
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "{} of {count} shards are missing: {}",
            missing.len(),
            missing.join(", ")
        ));
    }
    let mut rows: BTreeMap<usize, (&str, Vec<String>)> = BTreeMap::new();
    for s in by_index.values() {
        for r in &s.table.rows {
            let index: usize = r[0].parse().unwrap_or(usize::MAX);
            if let Some((other, _)) = rows.insert(index, (&s.name, r.clone())) {
                return Err(if other == s.name {
                    format!("case {index} appears twice in {other}")
                } else {
                    format!("case {index} is in {other} and in {}", s.name)
                });
            }
        }
    }
    let cases = first.header.cases;
    if let Some(i) = (0..cases).find(|i| !rows.contains_key(i)) {
        let shard = Shard {
            index: i as u64 % count,
            count,
        };
        return Err(format!(
            "case {i} is missing from {} (an unfinished shard?); {} of {cases} cases found",
            shard.file_name(),
            rows.len()
        ));
    }
    if rows.len() != cases {
        return Err(format!(
            "the shards hold {} cases, their header says {cases}",
            rows.len()
        ));
    }
    let lead = by_index[&0];
    Ok(Table {
        description: lead.table.description.clone(),
        n_params: lead.table.n_params,
        seeds: lead.table.seeds,
        header: lead.table.header.clone(),
        rows: rows.into_values().map(|(_, r)| r).collect(),
    })
}

/// Reads every shard file in `dir` and merges them.
pub fn collect(dir: &Path) -> Result<Table, String> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: cannot read the folder: {e}", dir.display()))?;
    let mut files = Vec::new();
    for e in entries {
        let e = e.map_err(|e| format!("{}: {e}", dir.display()))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if is_shard_file(&name) {
            let path = e.path();
            let text = std::fs::read_to_string(&path)
                .map_err(|err| format!("{}: cannot read: {err}", path.display()))?;
            files.push((path.display().to_string(), text));
        }
    }
    files.sort();
    if files.is_empty() {
        return Err(format!(
            "{}: no shard files (summary.shard-I-of-N.csv) here; run `ferrolink sweep ... --shard I/N --out {}` first",
            dir.display(),
            dir.display()
        ));
    }
    merge(&files)
}
