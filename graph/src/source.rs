//! Loaded diagram files, kept for error messages, attachments and reruns.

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

/// Every file a compile read, in the order it read them. File 0 is the diagram.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sources {
    files: Vec<SourceFile>,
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

    /// The id of an already loaded file with this canonical path.
    pub fn find(&self, path: &Path) -> Option<FileId> {
        self.files.iter().position(|f| f.path == path).map(FileId)
    }
}
