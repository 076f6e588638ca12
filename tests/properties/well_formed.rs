//! Random well-formed diagrams compile, run to their stop time, and give the same bits
//! when compiled and run again (the run is a function of the file and its seed).

use proptest::prelude::*;

use ferrolink::graph::{compile_str, Plan, Status};

use super::config;
use super::generate::diagrams;
use crate::common::{root, run};

/// Compiles diagram text; the diagnostics as the failure.
pub fn compile(text: &str) -> Result<Plan, TestCaseError> {
    compile_str(text, "random.yaml", &root().join("tests/fixtures"), &[])
        .map_err(|e| TestCaseError::fail(format!("does not compile:\n{e}")))
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn random_well_formed_diagrams_compile_and_run_deterministically(
        d in diagrams(14, 20..=200)
    ) {
        let text = d.to_yaml();
        let (p1, p2) = (compile(&text)?, compile(&text)?);
        prop_assert_eq!(p1.blocks.len(), d.blocks.len());
        let (o1, r1) = run(&p1);
        let (o2, r2) = run(&p2);
        prop_assert_eq!(&o1.status, &Status::Completed);
        prop_assert_eq!(o1.step, d.sim.steps);
        prop_assert_eq!(&o1, &o2);
        prop_assert!(!r1.data.is_empty());
        prop_assert_eq!(r1.data.len(), r2.data.len());
        let differs = r1.data.iter().zip(&r2.data).position(|(a, b)| a.to_bits() != b.to_bits());
        prop_assert!(differs.is_none(), "the second run differs at sample {:?}", differs);
    }
}
