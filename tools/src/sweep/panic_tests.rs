//! A sweep case whose block panics is a failed row and the sweep goes on: a panic in a
//! step (caught by the simulator: the case ran and failed) and one while the block is
//! built (caught around the case by `run_one`: an error row). The panicking kind is
//! this test's own, registered as a user's crate registers its kinds.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use ferrolink_blocks::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use ferrolink_blocks::params::{BuildContext, FromParams, ParamError};
use ferrolink_blocks::{KindInfo, Registry};

use super::run::{run_all, CaseOutcome, Job, Options};
use super::summary::row;

/// `y = u`, or a panic where its parameters ask for one.
struct TestPanic {
    spec: BlockSpec,
    at: f64,
}

ferrolink_blocks::block_params! {
    /// Parameters of [`TestPanic`].
    struct TestPanicParams {
        /// Simulated time from which `outputs` panics; negative: never.
        at: f64 = -1.0; "s",
        /// Panic while being built (a bug in a kind's `from_params`).
        in_build: bool = false; "",
    }
}

impl FromParams for TestPanic {
    type Params = TestPanicParams;

    fn from_params(p: TestPanicParams, _: &BuildContext) -> Result<Self, ParamError> {
        assert!(!p.in_build, "test_panic: asked to panic while being built");
        let spec = BlockSpec::new()
            .input("u", 1)
            .output("y", 1)
            .feedthrough("u", "y");
        Ok(TestPanic { spec, at: p.at })
    }
}

impl Block for TestPanic {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }

    fn outputs(&self, cx: &Context, _: &State, u: &Inputs, y: &mut Outputs) {
        if self.at >= 0.0 && cx.t >= self.at {
            panic!("test_panic: asked to panic from t = {} s", self.at);
        }
        y.port(0)[0] = u.port(0)[0];
    }
}

const KIND: KindInfo = KindInfo::of::<TestPanic>(
    "test_panic",
    "Passes its input through, or panics (a test's kind).",
);

/// A servo-like loop through `boom`, with the `report:` section a sweep needs.
const DIAGRAM: &str = r#"
version: 1
sim: { dt: 0.01, stop: 1, solver: rk4 }
blocks:
  - { id: reference, kind: step, params: { time: 0.1, after: 1.0 } }
  - { id: boom, kind: test_panic }
  - { id: plant, kind: integrator }
connections:
  - reference.y -> boom.u
  - boom.y -> plant.u
report:
  position: plant.y
  reference: reference.y
"#;

/// The diagram in a folder of this test's own.
fn diagram() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ferrolink-sweep-panic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("boom.yaml");
    std::fs::write(&file, DIAGRAM).unwrap();
    file
}

/// The status cell of `r`'s summary row.
fn status(r: &super::run::CaseResult) -> String {
    row(r.index, 0, &[], &[], r).pop().unwrap()
}

#[test]
fn a_case_whose_block_panics_is_a_failed_row_and_the_others_run() {
    let registry = Registry::library().clone().with(&[KIND]).unwrap();
    let file = diagram();
    let cancel = AtomicBool::new(false);
    // One worker: the cases after each panic ran on the thread that caught it.
    let opts = Options {
        file: &file,
        registry: &registry,
        jobs: 1,
        mcap_dir: None,
        cancel: &cancel,
        interpreted: true,
    };
    let sets = [
        "boom.at=-1",
        "boom.at=0.5",
        "boom.in_build=true",
        "boom.at=-1",
    ];
    let jobs: Vec<Job> = sets
        .iter()
        .enumerate()
        .map(|(index, s)| Job {
            index,
            sets: vec![s.to_string()],
        })
        .collect();
    let results = run_all(&jobs, &opts, |_| {});
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
    assert_eq!(results.len(), 4);
    let ran = |i: usize| match &results[i].outcome {
        CaseOutcome::Ran(m) => m.clone(),
        CaseOutcome::Error(e) => panic!("case {i} did not run: {e}"),
    };
    for i in [0, 3] {
        assert_eq!(ran(i).status, "completed", "case {i}");
        assert!(!ran(i).diverged, "case {i}");
    }
    // The step's panic: the case ran up to it and failed, with the block and the message.
    assert!(ran(1).diverged);
    let failed = status(&results[1]);
    assert!(
        failed.starts_with("failed: block `boom` panicked at t = "),
        "{failed}"
    );
    assert!(
        failed.ends_with("test_panic: asked to panic from t = 0.5 s"),
        "{failed}"
    );
    // The build's panic: no run, an error row with the message.
    assert!(matches!(results[2].outcome, CaseOutcome::Error(_)));
    assert_eq!(
        status(&results[2]),
        "error: panic: test_panic: asked to panic while being built"
    );
}
