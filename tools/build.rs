//! Build script: records what the on-demand kernels of `run --compile` must be built
//! like (`src/ondemand/`): the hash of the ferrolink source the tool is built from, the
//! rustc that builds it, and the target.

use std::path::Path;
use std::process::Command;

#[path = "src/ondemand/source.rs"]
#[allow(dead_code)]
mod source;

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let root = Path::new(&manifest)
        .parent()
        .expect("tools/ is inside the workspace");
    // Only existing paths: cargo reruns a build script at every build for a missing one.
    for input in source::INPUTS {
        let p = root.join(input);
        if p.exists() {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    }
    println!(
        "cargo:rustc-env=FERROLINK_SOURCE_HASH={:016x}",
        source::hash(root)
    );
    // `rustc -vV`'s version line; cargo rebuilds everything when rustc changes, so this
    // is rerun then.
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = Command::new(rustc)
        .arg("-V")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    println!("cargo:rustc-env=FERROLINK_BUILD_RUSTC={version}");
    println!(
        "cargo:rustc-env=FERROLINK_BUILD_TARGET={}",
        std::env::var("TARGET").unwrap_or_default()
    );
}
