//! The ferrolink source a tool is built from, and its hash: what an on-demand kernel is
//! compiled against. The build script (`tools/build.rs`, which includes this file) hashes
//! the source when the tool is built; before compiling a kernel, the tool hashes it again
//! and refuses to compile against a source that changed since, so a cached kernel always
//! runs the block code of the tool that asked for it.

use std::path::{Path, PathBuf};

/// What the build of the tool reads, relative to the workspace root: the three crates'
/// manifests and sources, the build script, the workspace manifest (profiles) and the
/// lock file (dependency versions). Tests, benches and docs do not change the tool.
pub const INPUTS: [&str; 9] = [
    "Cargo.toml",
    "Cargo.lock",
    "blocks/Cargo.toml",
    "blocks/src",
    "graph/Cargo.toml",
    "graph/src",
    "tools/Cargo.toml",
    "tools/build.rs",
    "tools/src",
];

/// The hash of [`INPUTS`] under `root`: each file's path relative to `root` and its
/// bytes, files in a fixed order (sorted paths), missing inputs hashed as missing.
pub fn hash(root: &Path) -> u64 {
    let mut h = Fnv::default();
    for input in INPUTS {
        let mut files = Vec::new();
        collect(&root.join(input), &mut files);
        files.sort();
        h.bytes(input.as_bytes());
        h.word(files.len() as u64);
        for f in files {
            let rel = f.strip_prefix(root).unwrap_or(&f);
            h.bytes(rel.to_string_lossy().replace('\\', "/").as_bytes());
            h.bytes(&std::fs::read(&f).unwrap_or_default());
        }
    }
    h.0
}

/// Every file at or under `path` (nothing when it does not exist).
fn collect(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_file() {
        out.push(path.to_path_buf());
    } else if let Ok(entries) = std::fs::read_dir(path) {
        for e in entries.flatten() {
            collect(&e.path(), out);
        }
    }
}

/// FNV-1a, 64 bits: stable across runs, platforms and compiler versions, and the same
/// in the build script and the tool (the standard library's hashers promise neither).
#[derive(Debug)]
pub struct Fnv(pub u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    /// Hashes `b`, then its length (so that concatenations differ).
    pub fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 = (self.0 ^ u64::from(x)).wrapping_mul(0x0100_0000_01b3);
        }
        self.word(b.len() as u64);
    }

    /// Hashes `w` as eight little-endian bytes.
    pub fn word(&mut self, w: u64) {
        for x in w.to_le_bytes() {
            self.0 = (self.0 ^ u64::from(x)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}
