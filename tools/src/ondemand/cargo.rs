//! Runs cargo on a kernel's project, its output kept for when it fails.

use std::path::Path;
use std::process::Command;

/// Compiles the project at `dir` (release) into `target_dir`. cargo's output goes to
/// `dir/build.log`; on failure the error carries it, to be shown.
pub fn build(dir: &Path, target_dir: &Path) -> Result<(), String> {
    // `$CARGO` when set (`cargo run` of the tool sets it): the cargo that built the tool.
    let cargo = std::env::var_os("CARGO")
        .filter(|c| !c.is_empty())
        .unwrap_or_else(|| "cargo".into());
    let out = Command::new(&cargo)
        .args(["build", "--release", "--manifest-path"])
        .arg(dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(target_dir)
        .output()
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                format!(
                    "no Rust toolchain: `{}` is not on the PATH (install one from https://rustup.rs)",
                    cargo.to_string_lossy()
                )
            } else {
                format!("cannot run `{}`: {e}", cargo.to_string_lossy())
            }
        })?;
    let mut log = out.stdout;
    log.extend_from_slice(&out.stderr);
    let _ = std::fs::write(dir.join("build.log"), &log);
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "cargo failed to compile the kernel ({}); its output:\n{}",
            out.status,
            String::from_utf8_lossy(&log).trim_end()
        ))
    }
}
