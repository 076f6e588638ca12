//! Data files a block reads while it is built (the samples `from_file` plays back):
//! the [`Table`] a loader hands the block, the [`TableRequest`] the block makes, and the
//! [`DataLoader`] the compiler installs in the [`BuildContext`].
//!
//! File formats (CSV, MCAP logs) are the compiler's business, not a block's: the block
//! asks for columns by name and gets checked numbers back, and the compiler records every
//! file it read so the run's log carries it and `ferrolink rerun` needs nothing else.
//! A test (or a user's tool) installs any loader it likes, a closure included:
//!
//! ```
//! use std::sync::Arc;
//! use ferrolink_blocks::data::{Table, TableRequest};
//! use ferrolink_blocks::BuildContext;
//! let table = Table::new(vec![0.0, 1.0], vec!["x".into()], vec![0.0, 2.0]).unwrap();
//! let cx = BuildContext::default().with_loader(Arc::new(
//!     move |_: &BuildContext, _: &TableRequest| Ok(table.clone()),
//! ));
//! let t = cx.load_table(&TableRequest { file: "any.csv".into(), ..Default::default() });
//! assert_eq!(t.unwrap().row(1), &[2.0]);
//! ```

use std::fmt;
use std::path::PathBuf;

use crate::params::BuildContext;

/// Samples of named signals at strictly increasing times, checked at construction: at
/// least one row, every time and value finite, times strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    times: Vec<f64>,
    names: Vec<String>,
    /// Row-major: `values[row * names.len() + column]`.
    values: Vec<f64>,
}

/// Why numbers do not make a [`Table`]: which row (0-based, in the order given) and,
/// for a bad value, which column (0-based among the value columns).
///
/// A loader turns the row into what its user can find (a CSV line, a message index).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TableError {
    /// The offending row.
    pub row: usize,
    /// The offending value column; `None` when the time is at fault.
    pub column: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl Table {
    /// A table of `times.len()` rows with one value per name in each row (`values` is
    /// row-major).
    ///
    /// # Panics
    /// If `values.len() != times.len() * names.len()`: a bug in the loader.
    pub fn new(times: Vec<f64>, names: Vec<String>, values: Vec<f64>) -> Result<Self, TableError> {
        assert_eq!(
            values.len(),
            times.len() * names.len(),
            "a table needs one value per row and column"
        );
        let err = |row, column, message: String| TableError {
            row,
            column,
            message,
        };
        if times.is_empty() {
            return Err(err(0, None, "there are no samples".into()));
        }
        for (row, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(err(row, None, format!("the time is {t}")));
            }
            if row > 0 && t <= times[row - 1] {
                return Err(err(
                    row,
                    None,
                    format!(
                        "times must increase strictly: t = {t} follows t = {}",
                        times[row - 1]
                    ),
                ));
            }
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            let n = names.len();
            return Err(err(
                i / n,
                Some(i % n),
                format!("the value is {}", values[i]),
            ));
        }
        Ok(Table {
            times,
            names,
            values,
        })
    }

    /// The sample times, strictly increasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The names of the value columns.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The number of value columns.
    pub fn width(&self) -> usize {
        self.names.len()
    }

    /// The number of rows (samples), at least one.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: a table has at least one row.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The values of row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.names.len();
        &self.values[i * n..(i + 1) * n]
    }
}

/// The columns a block wants from a data file.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct TableRequest {
    /// The file as written in the diagram, relative to [`BuildContext::dir`].
    pub file: String,
    /// For a log file: the channel's topic (`/motor` or `motor`); `None` for a table file.
    pub channel: Option<String>,
    /// The wanted columns by name, in output order; empty for every column.
    pub columns: Vec<String>,
}

/// Which part of a [`TableRequest`] a [`LoadError`] is about, so the block can point at
/// the parameter that names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadPart {
    /// The file: unreadable, empty, malformed, bad numbers.
    File,
    /// The channel: not in the log, or not a signal channel.
    Channel,
    /// Column `i` of [`TableRequest::columns`]: not in the file.
    Column(usize),
}

/// A data file that could not be loaded as asked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadError {
    /// What the error is about.
    pub part: LoadPart,
    /// What is wrong, naming the resolved path where that helps.
    pub message: String,
    /// A `help:` line (a did-you-mean, what exists), if any.
    pub help: Option<String>,
}

impl LoadError {
    /// An error about `part` with no help line.
    pub fn new(part: LoadPart, message: impl Into<String>) -> Self {
        LoadError {
            part,
            message: message.into(),
            help: None,
        }
    }

    /// The same error with a `help:` line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for LoadError {}

/// A file read through a [`DataLoader`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DataFile {
    /// The path as opened.
    pub path: PathBuf,
    /// The path as messages show it and the log's attachment names it: relative to the
    /// diagram's folder, like a subsystem file.
    pub shown: String,
    /// The content exactly as read.
    pub bytes: Vec<u8>,
}

/// Reads data files for blocks and remembers what it read. The compiler installs one in
/// every [`BuildContext`] it builds with; the files it read become attachments of the
/// run's log.
pub trait DataLoader: Send + Sync {
    /// Reads `file` (relative to `cx.dir`) as bytes, for a block with a format of its
    /// own. The error names the resolved path.
    fn read(&self, cx: &BuildContext, file: &str) -> Result<DataFile, String>;

    /// Reads the file of `request` and decodes the wanted columns.
    fn load_table(&self, cx: &BuildContext, request: &TableRequest) -> Result<Table, LoadError>;
}

/// A closure serves tables (tests; it reads no file, so `read` refuses).
impl<F> DataLoader for F
where
    F: Fn(&BuildContext, &TableRequest) -> Result<Table, LoadError> + Send + Sync,
{
    fn read(&self, _cx: &BuildContext, file: &str) -> Result<DataFile, String> {
        Err(format!(
            "cannot read `{file}`: this loader serves tables only"
        ))
    }

    fn load_table(&self, cx: &BuildContext, request: &TableRequest) -> Result<Table, LoadError> {
        self(cx, request)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_checks_its_rows() {
        let t = Table::new(
            vec![0.0, 0.5],
            vec!["a".into(), "b".into()],
            vec![1.0, 2.0, 3.0, 4.0],
        )
        .unwrap();
        assert_eq!((t.len(), t.width(), t.row(1)), (2, 2, &[3.0, 4.0][..]));
        let e = Table::new(vec![], vec!["a".into()], vec![]).unwrap_err();
        assert!(e.message.contains("no samples"), "{e:?}");
        let e = Table::new(vec![0.0, 1.0, 1.0], vec!["a".into()], vec![0.0; 3]).unwrap_err();
        assert_eq!((e.row, e.column), (2, None));
        assert!(e.message.contains("increase strictly"), "{}", e.message);
        let e = Table::new(
            vec![0.0, 1.0],
            vec!["a".into(), "b".into()],
            vec![0.0, 1.0, 2.0, f64::NAN],
        )
        .unwrap_err();
        assert_eq!((e.row, e.column), (1, Some(1)));
        assert!(e.message.contains("NaN"), "{}", e.message);
        let e = Table::new(vec![f64::INFINITY], vec![], vec![]).unwrap_err();
        assert_eq!((e.row, e.column), (0, None));
    }

    #[test]
    fn without_a_loader_a_table_cannot_be_loaded() {
        let e = BuildContext::default()
            .load_table(&TableRequest::default())
            .unwrap_err();
        assert_eq!(e.part, LoadPart::File);
        assert!(e.message.contains("no data loader"), "{}", e.message);
    }
}
