//! The `subsystem` kind: documentation only; the compiler expands it.

use crate::contract::{Block, BlockSpec, Context, Inputs, Outputs, State};
use crate::params::{BuildContext, FromParams, ParamError};
use crate::registry::KindInfo;

macro_rules! doc {
    () => {
        r#"Instantiates a reusable YAML subsystem file as a group of blocks.

```yaml
- id: roll                      # inner blocks become roll.<id>
  kind: subsystem
  file: subsystems/axis.yaml    # relative to the including file
  params: { k: 50 }             # the file's declared params; the rest keep defaults
```

The file declares `inports`, `outports` and `params` (with defaults); inside it,
`in.<name>` is an inport and `out.<name>` an outport. Outside, the instance has those
ports: `traj.pos -> roll.r`, `roll.u -> quad.tau`. The compiler flattens the instance
into its blocks with hierarchical ids (`roll.smc`), so a subsystem costs nothing at run
time. Feedthrough and sample times are those of the inner blocks."#
    };
}

/// Registry entry of `subsystem` (expanded by the compiler, never built).
pub const KIND: KindInfo = KindInfo::of::<Subsystem>("subsystem", doc!());

crate::block_params! {
    /// A subsystem's parameters are those its file declares.
    pub struct SubsystemParams {}
}

#[doc = doc!()]
pub struct Subsystem {
    spec: BlockSpec,
}

impl FromParams for Subsystem {
    type Params = SubsystemParams;
    fn from_params(_: SubsystemParams, _: &BuildContext) -> Result<Self, ParamError> {
        Err(ParamError::new(
            "",
            "a subsystem is expanded by the compiler from its `file`, not built as a block",
        ))
    }
}

impl Block for Subsystem {
    fn spec(&self) -> &BlockSpec {
        &self.spec
    }
    #[inline]
    fn outputs(&self, _: &Context, _: &State, _: &Inputs, _: &mut Outputs) {}
}
