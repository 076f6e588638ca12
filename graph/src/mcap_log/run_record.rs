//! What makes a log explain itself: the diagram sources and the resolved parameters as
//! attachments, and the `run` metadata record.

use std::collections::BTreeMap;

use serde_yaml::{Mapping, Value};

use crate::passes::plan::Plan;

/// Facts about the run that only the caller knows.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RunInfo {
    /// The command line, as the user typed it (quoted words joined by spaces).
    pub command_line: String,
    /// The `--set` arguments, in order (a rerun applies them again).
    pub overrides: Vec<String>,
    /// `ferrolink <version>`.
    pub tool: String,
}

/// Attachment name of the resolved parameters.
pub const RESOLVED_PARAMS: &str = "resolved_params.yaml";
/// Prefix of the attachment names of source files.
pub const SOURCE_PREFIX: &str = "source/";

/// FNV-1a 64 over every source file's name and text, then every data file's name and
/// bytes: the diagram hash (a changed data file is a changed run).
pub fn diagram_hash(plan: &Plan) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let files = plan
        .sources
        .files()
        .iter()
        .map(|f| (f.display.as_str(), f.text.as_bytes()));
    let data = plan
        .sources
        .data_files()
        .iter()
        .map(|f| (f.display.as_str(), f.bytes.as_slice()));
    for (name, content) in files.chain(data) {
        for &b in name
            .as_bytes()
            .iter()
            .chain(&[0u8])
            .chain(content)
            .chain(&[0u8])
        {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// The `run` metadata record.
pub fn run_metadata(plan: &Plan, info: &RunInfo) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("seed".into(), plan.sim.seed.to_string());
    m.insert("dt".into(), plan.sim.dt.to_string());
    m.insert("stop".into(), plan.sim.stop.to_string());
    m.insert("solver".into(), plan.sim.solver.to_string());
    m.insert("rtol".into(), plan.sim.rtol.to_string());
    m.insert("atol".into(), plan.sim.atol.to_string());
    m.insert("tool".into(), info.tool.clone());
    m.insert("diagram".into(), plan.sources.files()[0].display.clone());
    m.insert("diagram_hash".into(), diagram_hash(plan));
    m.insert("command_line".into(), info.command_line.clone());
    m.insert(
        "overrides".into(),
        serde_yaml::to_string(&info.overrides)
            .unwrap_or_default()
            .trim_end()
            .to_string(),
    );
    m
}

/// The resolved parameters: `sim`, the diagram `params` after `--set`, and every block's
/// parameters with every default filled in, keyed by block path.
pub fn resolved_params(plan: &Plan) -> String {
    let mut blocks = Mapping::new();
    for b in &plan.blocks {
        let params = (b.resolve)(&b.params).unwrap_or_else(|_| b.params.clone());
        let mut entry = Mapping::new();
        entry.insert("kind".into(), b.kind.into());
        entry.insert("params".into(), params);
        blocks.insert(b.path.clone().into(), Value::Mapping(entry));
    }
    let mut top = Mapping::new();
    top.insert(
        "sim".into(),
        serde_yaml::to_value(&plan.sim).unwrap_or(Value::Null),
    );
    let params: Mapping = plan
        .params
        .iter()
        .map(|(k, v)| (Value::from(k.clone()), v.clone()))
        .collect();
    top.insert("params".into(), Value::Mapping(params));
    top.insert("blocks".into(), Value::Mapping(blocks));
    serde_yaml::to_string(&Value::Mapping(top)).unwrap_or_default()
}
