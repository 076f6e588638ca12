//! Loaded files, kept for error messages, attachments and reruns: the diagram files
//! (text, located errors point into them) and the data files blocks read (bytes: an
//! MCAP log is binary).

use std::path::{Path, PathBuf};

/// Index of a file in a [`Sources`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub usize);

/// One loaded file.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceFile {
    /// The path as opened (relative paths resolved against the including file).
    pub path: PathBuf,
    /// The path as shown in messages: as the user wrote it on the command line, or
    /// relative to the including file's directory for subsystems.
    pub display: String,
    /// The text exactly as read.
    pub text: String,
}

/// One data file a block read while it was built (`from_file`'s samples).
#[derive(Debug, Clone, PartialEq)]
pub struct DataSource {
    /// The path as opened (canonical when it could be made so).
    pub path: PathBuf,
    /// The path as shown in messages and named in the log's attachments: relative to
    /// the including diagram file's directory, as subsystem files are shown.
    pub display: String,
    /// The media type of the attachment (`text/csv`, `application/x-mcap`, ...).
    pub media_type: String,
    /// The bytes exactly as read.
    pub bytes: Vec<u8>,
}

/// Every file a compile read, in the order it read them. File 0 is the diagram; data
/// files are a list of their own, since nothing parses them as YAML.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sources {
    files: Vec<SourceFile>,
    data: Vec<DataSource>,
}

impl Sources {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file and returns its id.
    pub fn add(&mut self, path: &Path, display: String, text: String) -> FileId {
        self.files.push(SourceFile {
            path: path.to_path_buf(),
            display,
            text,
        });
        FileId(self.files.len() - 1)
    }

    /// The file with id `id`.
    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.0]
    }

    /// All files, diagram first.
    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// Adds a data file unless one with the same path is there already.
    pub fn add_data(&mut self, file: DataSource) {
        if !self.data.iter().any(|d| d.path == file.path) {
            self.data.push(file);
        }
    }

    /// The data files, in the order blocks read them.
    pub fn data_files(&self) -> &[DataSource] {
        &self.data
    }

    /// The id of an already loaded file with this canonical path.
    pub fn find(&self, path: &Path) -> Option<FileId> {
        self.files.iter().position(|f| f.path == path).map(FileId)
    }
}
