//! `ferrolink run --out` when the log cannot be written (a missing or read-only folder,
//! a full disk at the start or in the middle of the run) and when the run is stopped by
//! SIGTERM: a clear error and exit code 1, never a panic (exit 101) or a lost log.

#![cfg(target_os = "linux")]

mod common;

use common::Running;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use common::root;
use ferrolink_graph::mcap_log::read::LogReader;

const SERVO: &str = "diagrams/demo_servo.yaml";

/// The exit code of a run whose log could not be written (and of an interrupted run).
const LOG_FAILED: i32 = 1;

/// A fresh folder for one test, removed when dropped.
struct Tmp(PathBuf);

impl Tmp {
    fn new(test: &str) -> Tmp {
        let dir = std::env::temp_dir().join(format!("ferrolink-io-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Tmp(dir)
    }
}

impl Drop for Tmp {
    fn drop(&mut self) {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&self.0, std::fs::Permissions::from_mode(0o755));
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ferrolink"));
    // Standard error only: read once the child ends (these runs write a few lines).
    c.args(args)
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

/// The child is killed past this, the test failing, rather than left to run for the
/// hours of simulated time these runs ask for: a hang guard, not a timing assertion.
const HANG_GUARD: Duration = Duration::from_secs(300);

/// Waits for `child` to end, at most `limit`; returns its exit status and standard
/// error.
fn wait(mut child: Running, limit: Duration) -> (ExitStatus, String) {
    let started = Instant::now();
    loop {
        if let Some(status) = child.0.try_wait().unwrap() {
            let mut stderr = String::new();
            if let Some(mut e) = child.0.stderr.take() {
                std::io::Read::read_to_string(&mut e, &mut stderr).unwrap();
            }
            return (status, stderr);
        }
        assert!(
            started.elapsed() < limit,
            "hang guard: ferrolink did not end"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs `cmd` to its end (see [`HANG_GUARD`]).
fn finish(mut cmd: Command, limit: Duration) -> (ExitStatus, String) {
    wait(Running(cmd.spawn().unwrap()), limit)
}

/// Runs `cmd` (the servo into `out`) and checks it fails with exit code 1 and an error
/// naming `out` and one of `reasons` (the OS's words); returns its standard error.
fn run_fails(out: &Path, reasons: &[&str], cmd: Command) -> String {
    let (status, stderr) = finish(cmd, HANG_GUARD);
    assert_eq!(status.code(), Some(LOG_FAILED), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains(&out.display().to_string()), "{stderr}");
    assert!(reasons.iter().any(|r| stderr.contains(r)), "{stderr}");
    stderr
}

fn servo_into(out: &Path, stop: &str) -> Command {
    let out = out.display().to_string();
    command(&["run", SERVO, "--stop", stop, "--out", &out, "-q"])
}

#[test]
fn a_missing_folder_is_an_error_before_the_run() {
    let tmp = Tmp::new("missing");
    let out = tmp.0.join("no/such/folder/run.mcap");
    // A stop of more than a day of simulated time: were the error to come only after
    // the run, the hang guard would end the test.
    let err = run_fails(
        &out,
        &["No such file or directory"],
        servo_into(&out, "1e5"),
    );
    assert!(err.contains("cannot create the log"), "{err}");
}

#[test]
fn a_read_only_folder_is_an_error_before_the_run() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = Tmp::new("read-only");
    let ro = tmp.0.join("ro");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    // Root writes anywhere: then sysfs, where no one creates files, stands in (EACCES,
    // or EROFS where it is mounted read-only, as in a default container).
    let out = if std::fs::write(ro.join("probe"), b"").is_err() {
        ro.join("run.mcap")
    } else if std::fs::write("/sys/ferrolink-probe", b"").is_err() {
        PathBuf::from("/sys/ferrolink-run.mcap")
    } else {
        eprintln!("skipped: no read-only folder to test with");
        return;
    };
    let reasons = ["Permission denied", "Read-only file system"];
    let err = run_fails(&out, &reasons, servo_into(&out, "1e5"));
    assert!(err.contains("cannot create the log"), "{err}");
}

#[test]
fn a_full_disk_stops_the_run_before_its_first_step() {
    let out = Path::new("/dev/full");
    let err = run_fails(out, &["No space left on device"], servo_into(out, "1e5"));
    assert!(err.contains("cannot write the log /dev/full"), "{err}");
    assert!(err.contains("the run stopped at t = 0 s"), "{err}");
}

/// A disk that fills in the middle of the run, made with a file-size limit of 1 MiB on
/// the child (`RLIMIT_FSIZE`, with `SIGXFSZ` ignored so that the write past it fails with
/// EFBIG instead of killing the process): reliable on Linux and needs no hook in the
/// tool. The servo writes some 20 kB of log per simulated second, so the limit is hit
/// after the first chunks, long before the stop.
#[test]
fn a_writer_error_mid_run_stops_the_run_and_says_when() {
    use std::os::unix::process::CommandExt;
    let tmp = Tmp::new("fsize");
    let out = tmp.0.join("run.mcap");
    let mut cmd = servo_into(&out, "1e4");
    // SAFETY: between fork and exec, only two plain system calls (setrlimit, signal): no
    // allocation, no lock.
    unsafe {
        cmd.pre_exec(|| {
            let limit = libc::rlimit {
                rlim_cur: 1 << 20,
                rlim_max: 1 << 20,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            Ok(())
        });
    }
    let err = run_fails(&out, &["File too large"], cmd);
    assert!(err.contains("the log writer failed at t = "), "{err}");
    assert!(
        !err.contains("failed at t = 0 s"),
        "the first write succeeded: {err}"
    );
    assert!(err.contains("the log is incomplete"), "{err}");
    assert!(std::fs::metadata(&out).unwrap().len() <= 1 << 20);
    // No summary fits under the limit: the log reads from its start up to the failure,
    // with its `run` record and the messages of the chunks written.
    let log = LogReader::open_recovering(&out).unwrap();
    let recovered = log.recovery().expect("a log cut short by the limit");
    assert!(recovered.messages() > 0, "{}", recovered.describe());
    assert!(log.metadata_named("run").is_some());
    assert!(log.metadata_named("run_end").is_none());
}

#[test]
fn sigterm_finishes_the_log_and_says_the_run_was_interrupted() {
    let tmp = Tmp::new("sigterm");
    let out = tmp.0.join("run.mcap");
    // 1e4 s at dt 1 ms: minutes of work, far more than the test waits.
    let mut child = Running(servo_into(&out, "1e4").spawn().unwrap());
    // Started: the recorder has written the header and the `run` record (flushed
    // before step 0), and the handler was installed before the file was created.
    let started = Instant::now();
    while std::fs::metadata(&out).map_or(true, |m| m.len() == 0) {
        assert!(child.0.try_wait().unwrap().is_none(), "ferrolink ended");
        assert!(started.elapsed() < HANG_GUARD, "hang guard: no log");
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: kill(2) on the pid of our own child, not yet waited for.
    assert_eq!(unsafe { libc::kill(child.0.id() as i32, libc::SIGTERM) }, 0);
    let (status, stderr) = wait(child, HANG_GUARD);
    assert_eq!(status.code(), Some(LOG_FAILED), "{stderr}");
    assert!(stderr.contains("run cancelled at t = "), "{stderr}");
    assert!(
        stderr.contains("the log up to the interruption is in"),
        "{stderr}"
    );
    // A finished file: the summary is there, no recovery needed.
    let log = LogReader::open(&out).unwrap();
    assert!(log.recovery().is_none());
    let end = log.metadata_named("run_end").unwrap();
    assert_eq!(end["status"], "cancelled", "{end:?}");
    assert!(end["reason"].contains("SIGTERM"), "{end:?}");
    let t: f64 = end["t"].parse().unwrap();
    assert!((0.0..1e4).contains(&t), "{end:?}");
    assert!(log.metadata_named("run").is_some());
}
