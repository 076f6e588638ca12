//! Finds the line and column of a value (or a mapping key) in YAML text by its path.
//!
//! serde_yaml attaches a location to every error it raises, but exposes no spans on
//! success. So, only when an error must be reported, we deserialize the text again with
//! a seed that walks the path and fails *at* the target node; the error's location is the
//! target's. This costs one parse per reported error and nothing on the happy path.

use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;

use ferrolink_blocks::params::PathSeg;

/// A 1-based line and column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Pos {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1.
    pub col: usize,
}

const HERE: &str = "\u{0}ferrolink-locate";

/// The position of the value at `path`, or of its key when `key` is set (only for a
/// path ending in a mapping key). `None` when the path does not exist in the text.
pub fn locate(text: &str, path: &[PathSeg], key: bool) -> Option<Pos> {
    let de = serde_yaml::Deserializer::from_str(text);
    match (Seek { path, key }).deserialize(de) {
        Err(e) if e.to_string().contains(HERE) => e.location().map(|l| Pos {
            line: l.line(),
            col: l.column(),
        }),
        _ => None,
    }
}

/// The position of the deepest existing prefix of `path` (the value itself if it
/// exists, else its nearest ancestor), falling back to line 1, column 1.
pub fn locate_nearest(text: &str, path: &[PathSeg], key: bool) -> Pos {
    for n in (0..=path.len()).rev() {
        if let Some(p) = locate(text, &path[..n], key && n == path.len()) {
            return p;
        }
    }
    Pos { line: 1, col: 1 }
}

struct Seek<'a> {
    path: &'a [PathSeg],
    key: bool,
}

impl<'de> DeserializeSeed<'de> for Seek<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        if self.path.is_empty() {
            return d.deserialize_any(Fail);
        }
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Seek<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any YAML value")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<(), A::Error> {
        let PathSeg::Key(want) = &self.path[0] else {
            return Ok(());
        };
        let last = self.path.len() == 1;
        loop {
            let found = if last && self.key {
                // Fail on the key itself, so the error carries the key's location.
                m.next_key_seed(KeyMatch { want, fail: true })?
            } else {
                m.next_key_seed(KeyMatch { want, fail: false })?
            };
            match found {
                None => return Ok(()),
                Some(true) => {
                    return m.next_value_seed(Seek {
                        path: &self.path[1..],
                        key: self.key,
                    })
                }
                Some(false) => {
                    m.next_value::<IgnoredAny>()?;
                }
            }
        }
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<(), A::Error> {
        let PathSeg::Index(want) = self.path[0] else {
            return Ok(());
        };
        for _ in 0..want {
            if s.next_element::<IgnoredAny>()?.is_none() {
                return Ok(());
            }
        }
        s.next_element_seed(Seek {
            path: &self.path[1..],
            key: self.key,
        })
        .map(|_| ())
    }
    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }
}

struct KeyMatch<'a> {
    want: &'a str,
    fail: bool,
}

impl<'de> DeserializeSeed<'de> for KeyMatch<'_> {
    type Value = bool;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<bool, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for KeyMatch<'_> {
    type Value = bool;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a mapping key")
    }
    fn visit_str<E: de::Error>(self, k: &str) -> Result<bool, E> {
        match (k == self.want, self.fail) {
            (true, true) => Err(E::custom(HERE)),
            (m, _) => Ok(m),
        }
    }
    fn visit_bool<E>(self, _: bool) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<bool, E> {
        self.visit_str(&v.to_string())
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<bool, E> {
        self.visit_str(&v.to_string())
    }
    fn visit_f64<E>(self, _: f64) -> Result<bool, E> {
        Ok(false)
    }
    fn visit_unit<E>(self) -> Result<bool, E> {
        Ok(false)
    }
}

struct Fail;

impl<'de> Visitor<'de> for Fail {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any YAML value")
    }
    fn visit_map<A: MapAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(de::Error::custom(HERE))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(de::Error::custom(HERE))
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        Err(E::custom(HERE))
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        Err(E::custom(HERE))
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        Err(E::custom(HERE))
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        Err(E::custom(HERE))
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        Err(E::custom(HERE))
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        Err(E::custom(HERE))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k(s: &str) -> PathSeg {
        PathSeg::Key(s.into())
    }

    const SRC: &str = "version: 1\nblocks:\n  - id: a\n    kind: gain\n    params: { k: 2, width: 3 }\n  - id: b\n    params:\n      signs: \"+-\"\nconnections:\n  - a.y -> b.u\n  - \"b.y -> a.u\"\n";

    #[test]
    fn finds_values_keys_and_elements() {
        let at = |p: &[PathSeg], key| locate(SRC, p, key).map(|p| (p.line, p.col));
        assert_eq!(
            at(
                &[k("blocks"), PathSeg::Index(1), k("params"), k("signs")],
                false
            ),
            Some((8, 14))
        );
        assert_eq!(
            at(
                &[k("blocks"), PathSeg::Index(1), k("params"), k("signs")],
                true
            ),
            Some((8, 7))
        );
        assert_eq!(
            at(
                &[k("blocks"), PathSeg::Index(0), k("params"), k("width")],
                false
            ),
            Some((5, 28))
        );
        assert_eq!(
            at(&[k("blocks"), PathSeg::Index(0), k("kind")], false),
            Some((4, 11))
        );
        assert_eq!(
            at(&[k("connections"), PathSeg::Index(1)], false),
            Some((11, 5))
        );
        assert_eq!(at(&[k("connections"), PathSeg::Index(5)], false), None);
        assert_eq!(at(&[k("nope")], false), None);
    }

    #[test]
    fn nearest_falls_back_to_the_parent() {
        let p = locate_nearest(
            SRC,
            &[k("blocks"), PathSeg::Index(0), k("params"), k("tau")],
            false,
        );
        assert_eq!((p.line, p.col), (5, 13));
    }
}
