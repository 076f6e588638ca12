//! Hands the command over to a kernel's binary: the same arguments, the same working
//! folder, standard streams and exit code. On Unix the binary replaces this process
//! (`exec`), under this process's `argv[0]`, so the command line it records in a log is
//! the one typed, and `rerun` of that log compares it against the interpreter.

use std::path::Path;
use std::process::Command;

/// Set in the binary's environment to the kernel's key: a binary that finds no kernel of
/// its own for the diagram then runs the interpreter instead of compiling one again.
pub const CHILD_ENV: &str = "FERROLINK_ONDEMAND_KERNEL";

/// Runs `binary` with this process's arguments. Returns only if it could not be started
/// (the error), or, where there is no `exec`, with its exit code when it has finished.
pub fn hand_over(binary: &Path, key: &str) -> Result<u8, String> {
    let mut args = std::env::args_os();
    let argv0 = args.next().unwrap_or_default();
    let mut cmd = Command::new(binary);
    cmd.args(args).env(CHILD_ENV, key);
    // A binary that cannot be started is removed, so that the next run compiles it again.
    let fail = |e: std::io::Error| {
        let _ = std::fs::remove_file(binary);
        format!("cannot run {}: {e}", binary.display())
    };
    #[cfg(unix)]
    {
        use std::io::Write as _;
        use std::os::unix::process::CommandExt;
        // exec discards what is buffered.
        let _ = std::io::stdout().flush();
        Err(fail(cmd.arg0(argv0).exec()))
    }
    #[cfg(not(unix))]
    {
        let _ = argv0;
        let status = cmd.status().map_err(fail)?;
        Ok(status
            .code()
            .and_then(|c| u8::try_from(c).ok())
            .unwrap_or(crate::SIM_FAILED))
    }
}
