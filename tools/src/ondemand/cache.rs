//! Where on-demand kernels live and what names them: one folder per key under the cache
//! root, and the key of a structure's kernel.
//!
//! ```text
//! $FERROLINK_CACHE/                 (else $XDG_CACHE_HOME/ferrolink, ~/.cache/ferrolink)
//!   target/                         cargo's target folder, shared by every kernel, so
//!                                   ferrolink and its dependencies compile once
//!                                   ($CARGO_TARGET_DIR instead when it is set)
//!   kernels/KEY.lock                held while KEY is being compiled
//!   kernels/KEY/                    the generated cargo project, cargo's output
//!   kernels/KEY/ferrolink-kernel    the tool with the kernel, renamed into place when
//!                                   complete: its presence means a finished build
//! ```

use std::path::{Path, PathBuf};

use super::source::Fnv;

/// The cache root (see the module's doc).
pub fn root() -> PathBuf {
    let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
    if let Some(dir) = var("FERROLINK_CACHE") {
        return PathBuf::from(dir);
    }
    if let Some(dir) = var("XDG_CACHE_HOME") {
        return PathBuf::from(dir).join("ferrolink");
    }
    if let Some(home) = var("HOME") {
        return PathBuf::from(home).join(".cache").join("ferrolink");
    }
    if let Some(dir) = var("LOCALAPPDATA") {
        return PathBuf::from(dir).join("ferrolink");
    }
    std::env::temp_dir().join("ferrolink-cache")
}

/// cargo's target folder for the kernels: `$CARGO_TARGET_DIR` when set (a user who shares
/// one across projects shares it with the kernels too), else `target/` in the cache.
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .filter(|v| !v.is_empty())
        .map_or_else(|| root.join("target"), PathBuf::from)
}

/// The key of the kernel of a structure: its layout fingerprint and everything the
/// kernel's binary is built from (the tool's version, the hash of its source, the rustc
/// and target that built it). A tool built from other source, or by another compiler,
/// computes other keys, so it never runs a kernel built for another.
pub fn key(layout: u64) -> u64 {
    let mut h = Fnv::default();
    for part in [
        "ferrolink on-demand kernel 1",
        env!("CARGO_PKG_VERSION"),
        env!("FERROLINK_SOURCE_HASH"),
        env!("FERROLINK_BUILD_RUSTC"),
        env!("FERROLINK_BUILD_TARGET"),
    ] {
        h.bytes(part.as_bytes());
    }
    h.word(layout);
    h.0
}

/// One kernel's place in the cache.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Its key.
    pub key: u64,
    /// `kernels/` in the cache root.
    pub kernels: PathBuf,
}

impl Entry {
    /// The entry of `key` in the cache at `root`.
    pub fn new(root: &Path, key: u64) -> Entry {
        Entry {
            key,
            kernels: root.join("kernels"),
        }
    }

    /// The key as the folder, binary and type names spell it.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.key)
    }

    /// The generated project's folder.
    pub fn dir(&self) -> PathBuf {
        self.kernels.join(self.hex())
    }

    /// The lock file held while the kernel is compiled.
    pub fn lock_file(&self) -> PathBuf {
        self.kernels.join(format!("{}.lock", self.hex()))
    }

    /// The finished binary (present only once complete).
    pub fn binary(&self) -> PathBuf {
        self.dir()
            .join(format!("ferrolink-kernel{}", std::env::consts::EXE_SUFFIX))
    }

    /// The binary's name in cargo's target folder: one per key, because the target
    /// folder is shared and two kernels may be compiled one after the other.
    pub fn bin_name(&self) -> String {
        format!("fk-{}", self.hex())
    }

    /// The kernel's type name, which `run` prints ("compiled kernel OnDemand...").
    pub fn type_name(&self) -> String {
        format!("OnDemand{}", self.hex())
    }

    /// The binary when a finished build is there.
    pub fn built(&self) -> Option<PathBuf> {
        let b = self.binary();
        b.is_file().then_some(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_differ_by_layout_and_name_everything_after_the_key() {
        assert_ne!(key(1), key(2));
        assert_eq!(key(7), key(7));
        let e = Entry::new(Path::new("/c"), 0xab);
        assert_eq!(e.dir(), Path::new("/c/kernels/00000000000000ab"));
        assert_eq!(e.lock_file(), Path::new("/c/kernels/00000000000000ab.lock"));
        assert_eq!(e.type_name(), "OnDemand00000000000000ab");
        assert!(ferrolink_graph::sim::codegen::is_type_name(&e.type_name()));
        assert_eq!(e.bin_name(), "fk-00000000000000ab");
    }
}
