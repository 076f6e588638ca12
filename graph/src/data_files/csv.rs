//! CSV tables: a header line `t,a,b,...`, then one sample per line, as
//! `ferrolink export --csv` writes them.
//!
//! Deliberately small: comma-separated, cells trimmed, a header name may be quoted;
//! blank lines and `#` comment lines are skipped. Errors name the line (1-based, as an
//! editor shows it) and the column.

/// A parsed table: the value columns' names, the times, the values (row-major) and the
/// line each row came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Csv {
    /// Names of the value columns (the header after `t`).
    pub names: Vec<String>,
    /// The `t` column.
    pub times: Vec<f64>,
    /// Row-major: `values[row * names.len() + column]`.
    pub values: Vec<f64>,
    /// The 1-based line of each row.
    pub lines: Vec<usize>,
}

/// Parses `text`; the error is a sentence that names the line and column.
pub fn parse(text: &str) -> Result<Csv, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = rows.next() else {
        return Err("the file is empty: want a header line `t,<name>,...` and samples".into());
    };
    let header: Vec<String> = header
        .split(',')
        .map(|c| c.trim().trim_matches('"').to_string())
        .collect();
    if header[0] != "t" {
        return Err(format!(
            "line {header_line}: the first column must be the time `t`, found `{}` \
             (the first line is the header: `t,<name>,...`)",
            header[0]
        ));
    }
    let names = header[1..].to_vec();
    for (i, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err(format!(
                "line {header_line}: column {} of the header has no name",
                i + 2
            ));
        }
        if names[..i].contains(n) || n == "t" {
            return Err(format!(
                "line {header_line}: the header names column `{n}` twice"
            ));
        }
    }
    let mut csv = Csv {
        names,
        times: Vec::new(),
        values: Vec::new(),
        lines: Vec::new(),
    };
    for (line, row) in rows {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != header.len() {
            return Err(format!(
                "line {line} has {} cells, the header has {}",
                cells.len(),
                header.len()
            ));
        }
        for (i, (cell, name)) in cells.iter().zip(&header).enumerate() {
            let v: f64 = cell
                .parse()
                .map_err(|_| format!("line {line}, column `{name}`: `{cell}` is not a number"))?;
            if i == 0 {
                csv.times.push(v);
            } else {
                csv.values.push(v);
            }
        }
        csv.lines.push(line);
    }
    if csv.times.is_empty() {
        return Err(format!(
            "the file has a header (line {header_line}) but no samples"
        ));
    }
    Ok(csv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_export_writes() {
        let c = parse("t,y,pos.x\n0.000000000,1.0,2\n# note\n\n0.010000000,-1.5e-3,4\r\n").unwrap();
        assert_eq!(c.names, ["y", "pos.x"]);
        assert_eq!(c.times, [0.0, 0.01]);
        assert_eq!(c.values, [1.0, 2.0, -1.5e-3, 4.0]);
        assert_eq!(c.lines, [2, 5]);
        let c = parse("\u{feff}\"t\",\"a\"\n1,2\n").unwrap();
        assert_eq!((c.names, c.times), (vec!["a".to_string()], vec![1.0]));
    }

    #[test]
    fn errors_name_the_line_and_column() {
        for (text, want) in [
            ("", "the file is empty"),
            ("# only a comment\n\n", "the file is empty"),
            ("t,a\n", "header (line 1) but no samples"),
            (
                "time,a\n0,1\n",
                "line 1: the first column must be the time `t`, found `time`",
            ),
            (
                "t,a,a\n0,1,2\n",
                "line 1: the header names column `a` twice",
            ),
            ("t,,b\n", "column 2 of the header has no name"),
            (
                "t,a,b\n0,1,2\n1,2\n",
                "line 3 has 2 cells, the header has 3",
            ),
            (
                "t,a,b\n0,1,2\n1,2,x1\n",
                "line 3, column `b`: `x1` is not a number",
            ),
            (
                "t,a\n\n0,1\nzero,2\n",
                "line 4, column `t`: `zero` is not a number",
            ),
            ("t,a\n0,\n", "line 2, column `a`: `` is not a number"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains(want), "{text:?}: {e}");
        }
    }
}
