//! `ferrolink linearize --trim` end to end: the printed trim, its section of `--out`,
//! the exit codes of a failed trim (1) and of a bad name (2), and the Bode band of a
//! loop with a multiple pole at the origin.

mod common;

use std::path::PathBuf;
use std::process::Output;

use common::{root, text};

fn ferrolink(args: &[&str]) -> Output {
    common::ferrolink_in(&root(), args)
}

fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("ferrolink-trim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).display().to_string()
}

const LIN: &str = "tests/fixtures/linearize";

#[test]
fn trim_prints_the_equilibrium_and_writes_it_with_the_model() {
    let out = tmp("cubic.json");
    let o = ferrolink(&[
        "linearize",
        &format!("{LIN}/cubic.yaml"),
        "--trim",
        "--input",
        "f.u",
        "--output",
        "f.y",
        "--out",
        &out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("trimmed from the state at t = 0 s"), "{t}");
    assert!(t.contains("poles: -12.00"), "{t}");
    assert!(
        t.contains("outputs at the operating point: f.y = 2.000"),
        "{t}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert!(
        (v["trim"]["x"][0].as_f64().unwrap() - 2.0).abs() < 1e-12,
        "{v}"
    );
    assert!(v["trim"]["residual"].as_f64().unwrap() <= 1e-9);
    assert!((v["y0"][0].as_f64().unwrap() - 2.0).abs() < 1e-12);
}

#[test]
fn a_trim_input_is_reported_with_its_value() {
    let o = ferrolink(&[
        "linearize",
        &format!("{LIN}/pendulum.yaml"),
        "--trim",
        "--trim-fix",
        "p[0]",
        "--trim-input",
        "p.tau",
        "--input",
        "p.tau",
        "--output",
        "p.th",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // 4 sin 3 = 0.56448
    assert!(text(&o).contains("input p.tau = 0.5645"), "{}", text(&o));
}

#[test]
fn a_failed_trim_exits_1_naming_the_derivative_and_a_bad_name_exits_2() {
    let f = format!("{LIN}/no_equilibrium.yaml");
    let base = [
        "linearize",
        &f,
        "--input",
        "f.u",
        "--output",
        "f.y",
        "--trim",
    ];
    let o = ferrolink(&[&base[..], &["--trim-free", "g"]].concat());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("error: --trim ") && text(&o).contains("d/dt f = 1.000e0"));
    let o = ferrolink(&[&base[..], &["--trim-free", "gg"]].concat());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("did you mean `g`?"), "{}", text(&o));
    // The trim options need --trim.
    let o = ferrolink(&[
        "linearize",
        &f,
        "--trim-free",
        "g",
        "--input",
        "f.u",
        "--output",
        "f.y",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(!text(&o).contains("panicked"), "{}", text(&o));
}

/// The PID's roll loop at hover has a sixfold pole at the origin (plant, integrals),
/// which the QR iteration returns as six roots of size 5e-5; counted as non-zero they
/// started the band at 1e-6 rad/s (800 dB) and the phase at -180 instead of -540.
#[test]
fn the_bode_band_of_the_hover_roll_loop_starts_near_its_slowest_real_pole() {
    let dir = tmp("hover-roll");
    let o = ferrolink(&[
        "linearize",
        &format!("{LIN}/hover_pid.yaml"),
        "--trim",
        "--open",
        "mix.u[1]",
        "--bode",
        &dir,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("(6 poles within "), "{t}");
    assert!(t.contains("phase margin 75.52 deg at 39.86 rad/s"), "{t}");
    let png = std::fs::read(PathBuf::from(&dir).join("bode.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    let m: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(PathBuf::from(&dir).join("margins.json")).unwrap(),
    )
    .unwrap();
    // Every phase crossover is a real one (none at 1e-6 rad/s), the bandwidth is there.
    let pcs = m["phase_crossovers"].as_array().unwrap();
    assert!(
        !pcs.is_empty() && pcs.iter().all(|p| p["w"].as_f64().unwrap() > 1e-3),
        "{m}"
    );
    assert!(
        (m["bandwidth_w"].as_f64().unwrap() - 48.87).abs() < 0.01,
        "{m}"
    );
}
