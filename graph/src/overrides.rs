//! `--set` overrides: `param=value`, `sim.field=value`, `block.param=value`.
//!
//! Overrides are applied before validation, so an overridden value is checked exactly
//! like one written in the file, and an error in it points at the `--set` argument.

use serde_yaml::Value;

use crate::diag::Diagnostic;
use crate::passes::parse::is_ident;

/// What an override sets.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A top-level diagram parameter (`--set m=2.5`).
    Param(String),
    /// A field of `sim` (`--set sim.stop=10`).
    Sim(String),
    /// A parameter of the block (or subsystem instance) at a hierarchical path
    /// (`--set quad.mass=2.5`, `--set roll.smc.c=100`).
    Block {
        /// Block path, e.g. `roll.smc`.
        path: String,
        /// Parameter name.
        param: String,
    },
}

/// One parsed `--set` argument.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The argument as given (for error messages and the run record).
    pub arg: String,
    /// What it sets.
    pub target: Target,
    /// The value, parsed as YAML (`2.5`, `[1, 2]`, `rk4`).
    pub value: Value,
}

impl Override {
    /// Parses `NAME=VALUE`.
    pub fn parse(arg: &str) -> Result<Override, Diagnostic> {
        let Some((lhs, rhs)) = arg.split_once('=') else {
            return Err(Diagnostic::on_command_line(
                arg,
                "expected NAME=VALUE, e.g. `--set quad.mass=2.5`",
            ));
        };
        let lhs = lhs.trim();
        let value: Value = serde_yaml::from_str(rhs).map_err(|e| {
            Diagnostic::on_command_line(arg, format!("the value is not valid YAML: {e}"))
        })?;
        let parts: Vec<&str> = lhs.split('.').collect();
        if parts.iter().any(|p| !is_ident(p)) {
            return Err(Diagnostic::on_command_line(
                arg,
                format!("`{lhs}` is not `param`, `sim.field` or `block.param` (identifiers joined by dots)"),
            ));
        }
        let target = match parts.as_slice() {
            [p] => Target::Param(p.to_string()),
            ["sim", f] => Target::Sim(f.to_string()),
            [path @ .., param] => Target::Block {
                path: path.join("."),
                param: param.to_string(),
            },
            [] => unreachable!("split yields at least one part"),
        };
        Ok(Override {
            arg: arg.to_string(),
            target,
            value,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_by_shape() {
        let o = Override::parse("m=2.5").unwrap();
        assert_eq!(o.target, Target::Param("m".into()));
        assert_eq!(o.value, Value::from(2.5));
        let o = Override::parse("sim.stop=10").unwrap();
        assert_eq!(o.target, Target::Sim("stop".into()));
        let o = Override::parse("roll.smc.c=[1, 2]").unwrap();
        assert_eq!(
            o.target,
            Target::Block {
                path: "roll.smc".into(),
                param: "c".into()
            }
        );
        assert!(o.value.is_sequence());
        assert!(Override::parse("nothing").is_err());
        assert!(Override::parse("a..b=1").is_err());
    }
}
