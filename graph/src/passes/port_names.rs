//! Part of pass 3, wire: port indices by name for the blocks with many ports.
//!
//! A `sum` of 10 000 inputs is wired by 10 000 connections; searching its port list for
//! each of them would make wiring it quadratic. Blocks with few ports (nearly all) are
//! searched directly, which is faster than hashing and needs no table.

use std::collections::HashMap;

use ferrolink_blocks::PortSpec;

use crate::passes::instantiate::Inst;

/// Above this many ports on one side, a block's ports are found through a table.
const WIDE: usize = 16;

/// Input and output port indices of the wide blocks, by name.
pub struct PortNames<'a> {
    /// Per wide block: inputs, outputs.
    wide: HashMap<usize, [HashMap<&'a str, usize>; 2]>,
}

impl<'a> PortNames<'a> {
    /// The tables of the blocks in `blocks` that have many ports.
    pub fn new(blocks: &'a [Inst]) -> Self {
        let table = |ports: &'a [PortSpec]| {
            let mut t = HashMap::with_capacity(ports.len());
            for (i, p) in ports.iter().enumerate() {
                // The first of equal names, as a search in order finds.
                t.entry(p.name.as_str()).or_insert(i);
            }
            t
        };
        let wide = blocks
            .iter()
            .enumerate()
            .filter_map(|(b, inst)| {
                let spec = inst.block.spec();
                (spec.inputs().len() > WIDE || spec.outputs().len() > WIDE)
                    .then(|| (b, [table(spec.inputs()), table(spec.outputs())]))
            })
            .collect();
        PortNames { wide }
    }

    /// The index of the port `name` among `ports`, the inputs (`output` false) or the
    /// outputs of block `block`.
    pub fn find(
        &self,
        block: usize,
        output: bool,
        ports: &[PortSpec],
        name: &str,
    ) -> Option<usize> {
        match self.wide.get(&block) {
            Some(t) => t[usize::from(output)].get(name).copied(),
            None => ports.iter().position(|p| p.name == name),
        }
    }
}
