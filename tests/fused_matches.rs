//! The hand-fused paper loop (`tests/fused_paper.rs`, the bench's arithmetic limit) and
//! the framework's run of `diagrams/paper_lissajous.yaml` give the same trajectory, bit
//! for bit, at every step: the same formulas in the same order, the same RK4, the same
//! sample-and-hold of the discrete disturbances, the same random numbers.

use ferrolink::graph::Status;

use crate::common::{plan_file, root, run, series};
use crate::fused_paper::{Fused, AXES, AXIS, AXIS_NAMES, AXIS_STATES, HARMONIC, N, PLANT};

#[test]
fn the_fused_loop_reproduces_the_framework_bit_for_bit() {
    let stop = 10.0;
    let p = plan_file(
        &root().join("diagrams/paper_lissajous.yaml"),
        &["sim.stop=10"],
    );
    let (out, rec) = run(&p);
    assert_eq!(out.status, Status::Completed, "{:?}", out.status);

    // (signal name, value of the fused loop at step k) for everything compared.
    type Probe = Box<dyn Fn(&[f64; N], &crate::fused_paper::Observed) -> f64>;
    let mut probes: Vec<(String, Probe)> = Vec::new();
    for i in 0..PLANT {
        probes.push((format!("quad.x[{i}]"), Box::new(move |x, _| x[i])));
    }
    probes.push(("d_x.d".into(), Box::new(|x, _| x[HARMONIC + 1])));
    for i in 0..4 {
        probes.push((format!("mix.omega[{i}]"), Box::new(move |_, o| o.omega[i])));
    }
    for (i, name) in ["p2a.U_p", "p2a.phi_des", "p2a.theta_des"]
        .iter()
        .enumerate()
    {
        probes.push((name.to_string(), Box::new(move |_, o| o.p2a[i])));
    }
    for (a, axis) in AXIS_NAMES.iter().enumerate() {
        probes.push((format!("{axis}.law.U"), Box::new(move |_, o| o.axis_u[a])));
        probes.push((format!("{axis}.smc.S"), Box::new(move |_, o| o.axis_s[a])));
        for (port, off) in AXIS_STATES {
            let i = AXES + a * AXIS + off;
            probes.push((format!("{axis}.{port}"), Box::new(move |x, _| x[i])));
        }
    }
    let framework: Vec<Vec<(f64, f64)>> = probes
        .iter()
        .map(|(name, _)| series(&p, &rec, name))
        .collect();

    let mut fused = Fused::new(stop, p.sim.seed);
    assert_eq!(fused.stop_steps(), p.stop_steps);
    let mut steps = 0u64;
    let mut first_mismatch: Option<String> = None;
    fused.run(|k, x, obs| {
        steps += 1;
        for ((name, probe), fw) in probes.iter().zip(&framework) {
            let (t, want) = fw[k as usize];
            assert_eq!(t, k as f64 * p.sim.dt);
            let got = probe(x, obs);
            if got.to_bits() != want.to_bits() && first_mismatch.is_none() {
                first_mismatch = Some(format!(
                    "{name} at step {k} (t = {t} s): fused {got:e}, framework {want:e}, difference {:e}",
                    got - want
                ));
            }
        }
    });
    assert_eq!(steps, p.stop_steps + 1);
    assert_eq!(
        first_mismatch,
        None,
        "first mismatch of {} probes",
        probes.len()
    );
    // The comparison is not vacuous: the vehicle left the ground and the
    // disturbances acted.
    assert!(fused.x[10] > 1.0, "z = {}", fused.x[10]);
    assert!(fused.x[0] != 0.0 && fused.x[2] != 0.0);
}
