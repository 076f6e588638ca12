//! Small helpers shared by the paper's blocks.

use crate::contract::{fixed, Outputs};

/// Roll-axis input effectiveness c_φ = 1/I_x with I_x = 0.0035 kg m² (Table 1, ERRATA E2).
pub(crate) const C_ROLL: f64 = 1.0 / 0.0035;

/// The unit saturation `sat(x) = clamp(x, −1, 1)` (boundary layers of ERRATA E13, E14).
#[inline]
pub(crate) fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// Writes the outputs `[x1, x2, ẋ1, ẋ2]` of a block with two continuous states `xc` whose
/// outputs are those states and their rates `rates(x)`, and returns the rates (the
/// derivative, in `outputs_and_derivatives`). Used by `commanded_filter` and
/// `error_compensator`, whose outputs have this layout.
#[inline]
pub(crate) fn states_and_rates(
    xc: &[f64],
    y: &mut Outputs,
    rates: impl FnOnce(&[f64; 2]) -> [f64; 2],
) -> [f64; 2] {
    let x = fixed::<2>(xc);
    let d = rates(x);
    *y.array() = [x[0], x[1], d[0], d[1]];
    d
}

#[cfg(test)]
pub(crate) mod testing {
    use crate::harness::Harness;
    use crate::params::PathSeg;

    /// The field path of the error that building `kind` with `params` gives.
    pub(crate) fn field_of(kind: &str, params: &str) -> Vec<PathSeg> {
        match Harness::of_kind(kind, params) {
            Ok(_) => panic!("{kind} accepted {params}"),
            Err(e) => e.field,
        }
    }

    /// The path of the top-level field `k`.
    pub(crate) fn key(k: &str) -> Vec<PathSeg> {
        vec![PathSeg::Key(k.into())]
    }

    /// Every (input, output) pair with declared feedthrough, by port name.
    pub(crate) fn feedthrough_pairs(h: &Harness) -> Vec<(String, String)> {
        let spec = h.spec();
        let mut v = Vec::new();
        for (i, ip) in spec.inputs().iter().enumerate() {
            for (o, op) in spec.outputs().iter().enumerate() {
                if spec.has_feedthrough(i, o) {
                    v.push((ip.name.clone(), op.name.clone()));
                }
            }
        }
        v
    }

    /// Owned (input, output) pairs from string slices.
    pub(crate) fn pairs(p: &[(&str, &str)]) -> Vec<(String, String)> {
        p.iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    }

    /// Port names in declaration order: (inputs, outputs).
    pub(crate) fn port_names(h: &Harness) -> (Vec<String>, Vec<String>) {
        let spec = h.spec();
        (
            spec.inputs().iter().map(|p| p.name.clone()).collect(),
            spec.outputs().iter().map(|p| p.name.clone()).collect(),
        )
    }
}
