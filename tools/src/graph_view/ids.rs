//! Node identifiers that DOT and Mermaid accept without quoting.

use std::collections::HashSet;

/// Words that cannot be bare node ids in DOT or Mermaid (compared case-insensitively).
const RESERVED: &[&str] = &[
    "graph",
    "digraph",
    "subgraph",
    "node",
    "edge",
    "strict",
    "end",
    "flowchart",
    "style",
    "class",
    "classdef",
    "click",
    "linkstyle",
    "direction",
    "call",
    "href",
    "default",
];

/// Hands out unique identifiers that are valid in DOT and Mermaid without quoting.
#[derive(Default)]
pub struct Ids {
    /// Identifiers handed out so far.
    used: HashSet<String>,
}

impl Ids {
    /// A fresh identifier for `raw`: its letters, digits and `_`, every other character
    /// replaced by `_`, prefixed with `n_` when it would start with a digit or be a
    /// keyword, and suffixed `_2`, `_3`, ... when already taken.
    pub fn fresh(&mut self, raw: &str) -> String {
        let mut id: String = raw
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let starts_badly = id.chars().next().is_none_or(|c| c.is_ascii_digit());
        if starts_badly || RESERVED.iter().any(|r| r.eq_ignore_ascii_case(&id)) {
            id.insert_str(0, "n_");
        }
        let mut candidate = id.clone();
        let mut n = 2;
        while self.used.contains(&candidate) {
            candidate = format!("{id}_{n}");
            n += 1;
        }
        self.used.insert(candidate.clone());
        candidate
    }

    /// Identifiers of every block path in `paths` (in order), allocated in turn.
    pub fn nodes<'a>(&mut self, paths: impl IntoIterator<Item = &'a str>) -> Vec<String> {
        paths.into_iter().map(|p| self.fresh(p)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_sanitised_and_unique() {
        let mut ids = Ids::default();
        assert_eq!(ids.fresh("roll.smc"), "roll_smc");
        assert_eq!(ids.fresh("roll_smc"), "roll_smc_2");
        assert_eq!(ids.fresh("1st"), "n_1st");
        assert_eq!(ids.fresh("End"), "n_End");
        assert_eq!(ids.fresh("a-b"), "a_b");
    }
}
