//! Robustness variants of the paper's loop (diagrams/paper_rigid_body.yaml,
//! paper_perturbed.yaml, paper_sensor_dropout.yaml): each flies a shortened Lissajous
//! with all six disturbances and stays finite, level enough, inside the rotor limits
//! and on track. The bounds are the measured values (seed 0, in the comments) with a
//! margin; `measure_full_flights` (ignored) prints the 180 s numbers quoted in the
//! diagrams' headers.

use std::f64::consts::FRAC_PI_2;

use ferrolink::graph::Status;

use crate::common::{plan_file, root};
use crate::flight::{fly, Flight};

/// Flies `diagram` with `set` overrides, measuring after 20 s with rotor speeds from
/// `omega`, and checks what every variant must satisfy: completed, |roll|, |pitch|
/// < π/2, every rotor speed within [0, 1000] rad/s.
fn fly_checked(diagram: &str, set: &[&str], omega: &str) -> Flight {
    let p = plan_file(&root().join(diagram), set);
    let (out, f) = fly(&p, 20.0, omega);
    eprintln!("{diagram} {set:?}: {f:?}");
    assert_eq!(out.status, Status::Completed, "{diagram}: {:?}", out.status);
    assert_eq!(f.steps, p.stop_steps + 1, "{diagram}: every step measured");
    assert!(f.max_tilt < FRAC_PI_2, "{diagram}: tilt {} rad", f.max_tilt);
    let (lo, hi) = f.omega_range;
    assert!(
        (0.0..=1000.0).contains(&lo) && (0.0..=1000.0).contains(&hi),
        "{diagram}: rotor speeds in [{lo}, {hi}] rad/s"
    );
    f
}

#[test]
fn the_rigid_body_plant_with_motors_flies_the_lissajous() {
    let d = "diagrams/paper_rigid_body.yaml";
    let f = fly_checked(d, &["sim.stop=40"], "quad.omega_actual");
    assert_eq!(f.saturated_steps, 0, "first at {:?}", f.first_saturation);
    // Measured (seed 0, 20..40 s): 0.0167 / 0.0046 / 0.0279 m (eq. 6 plant, the same
    // window: 0.0162 / 0.0045 / 0.0379 m); peak rotor speed 842 rad/s.
    f.assert_rmse_below([0.025, 0.008, 0.045], d);
}

#[test]
fn heavier_and_less_agile_than_the_controller_assumes_still_tracks() {
    let d = "diagrams/paper_perturbed.yaml";
    let f = fly_checked(d, &["sim.stop=40"], "mix.omega");
    assert_eq!(f.saturated_steps, 0, "first at {:?}", f.first_saturation);
    // Measured (seed 0, 20..40 s): 0.0062 / 0.0052 / 0.0579 m; z sags 5-6 cm below the
    // trajectory (the mass error the observers see as a disturbance, not fully
    // rejected); peak rotor speed 970 rad/s, 30 rad/s below the limit.
    f.assert_rmse_below([0.012, 0.008, 0.08], d);
    assert!(f.omega_range.1 < 1000.0, "{:?}", f.omega_range);
}

#[test]
fn short_position_and_attitude_dropouts_are_ridden_out() {
    let d = "diagrams/paper_sensor_dropout.yaml";
    let f = fly_checked(d, &["sim.stop=40"], "mix.omega");
    // Measured (seed 0, 20..40 s): 0.0074 / 0.0041 / 0.0368 m.
    f.assert_rmse_below([0.012, 0.008, 0.05], d);
    // The attitude dropout's end is visible: when the reading jumps back at 35.3 s the
    // rotors clamp for a few steps (measured: 7 steps from 35.302 s), and only then.
    let first = f
        .first_saturation
        .expect("the rotors clamp after the dropout");
    assert!((35.3..35.35).contains(&first), "first clamp at {first} s");
    assert!(
        (1..=30).contains(&f.saturated_steps),
        "{} steps",
        f.saturated_steps
    );
}

#[test]
fn a_100_ms_position_dropout_loses_the_track() {
    // The header's finding, kept true: holding the position for 0.1 s (attitude fault
    // off) drives the loop into rotor saturation and metres of error.
    let d = "diagrams/paper_sensor_dropout.yaml";
    let set = [
        "sim.stop=34",
        "pos_sensor.dropout=[30, 30.1]",
        "att_sensor.dropout=~",
    ];
    let p = plan_file(&root().join(d), &set);
    let (out, f) = fly(&p, 20.0, "mix.omega");
    eprintln!("{d} {set:?}: {f:?}");
    assert_eq!(out.status, Status::Completed);
    // Measured (seed 0, to 34 s): 3385 clamped steps from 30.105 s, largest errors
    // 4.3 / 2.9 / 6.9 m, tilt 1.45 rad.
    assert!(f.saturated_steps > 1000, "{} steps", f.saturated_steps);
    assert!(f.max_err.iter().any(|&e| e > 1.0), "{:?}", f.max_err);
}

/// The 180 s flights quoted in the diagrams' headers, and the dropout sweep of
/// paper_sensor_dropout.yaml. Run with
/// `cargo test --release --test integration measure_full_flights -- --ignored --nocapture`.
#[test]
#[ignore = "180 s flights: run in release to reproduce the headers' numbers"]
fn measure_full_flights() {
    let mut cases: Vec<(&str, Vec<String>, &str)> = vec![
        ("diagrams/paper_lissajous.yaml", vec![], "mix.omega"),
        (
            "diagrams/paper_rigid_body.yaml",
            vec![],
            "quad.omega_actual",
        ),
        ("diagrams/paper_perturbed.yaml", vec![], "mix.omega"),
        ("diagrams/paper_sensor_dropout.yaml", vec![], "mix.omega"),
    ];
    // (position window, attitude window); `~`: no dropout.
    let sweep = [
        ("~", "~"),
        ("[30, 30.03]", "~"),
        ("[60, 60.03]", "~"),
        ("[90, 90.03]", "~"),
        ("[30, 30.05]", "~"),
        ("[60, 60.05]", "~"),
        ("[90, 90.05]", "~"),
        ("[30, 30.06]", "~"),
        ("[30, 30.1]", "~"),
        ("[30, 32]", "~"),
        ("~", "[65, 65.3]"),
        ("~", "[35, 35.4]"),
        ("~", "[35, 35.5]"),
        ("~", "[35, 36]"),
        ("~", "[35, 37]"),
    ];
    for (pos, att) in sweep {
        let set = vec![
            format!("pos_sensor.dropout={pos}"),
            format!("att_sensor.dropout={att}"),
        ];
        cases.push(("diagrams/paper_sensor_dropout.yaml", set, "mix.omega"));
    }
    for (d, set, omega) in cases {
        let set: Vec<&str> = set.iter().map(String::as_str).collect();
        let p = plan_file(&root().join(d), &set);
        let (out, f) = fly(&p, 20.0, omega);
        println!(
            "{d} {set:?}: {:?}\n  RMSE x/y/z {:.4} / {:.4} / {:.4} m, max err {:.3} / {:.3} / {:.3} m, \
             tilt {:.3} rad, omega [{:.0}, {:.0}] rad/s, saturated {} steps (first {:?}), limited {} steps",
            out.status,
            f.rmse[0],
            f.rmse[1],
            f.rmse[2],
            f.max_err[0],
            f.max_err[1],
            f.max_err[2],
            f.max_tilt,
            f.omega_range.0,
            f.omega_range.1,
            f.saturated_steps,
            f.first_saturation,
            f.limited_steps
        );
    }
}
