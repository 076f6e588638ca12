//! Parameter value types shared by several kinds.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};
use std::fmt;

/// A scalar or a matrix written as a list of rows (`2.5`, or `[[1, 0], [0, 1]]`).
#[derive(Debug, Clone, PartialEq)]
pub enum ScalarOrMatrix {
    /// One number, applied element-wise.
    Scalar(f64),
    /// Rows of a matrix.
    Matrix(Vec<Vec<f64>>),
}

impl Serialize for ScalarOrMatrix {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ScalarOrMatrix::Scalar(v) => s.serialize_f64(*v),
            ScalarOrMatrix::Matrix(rows) => rows.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for ScalarOrMatrix {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ScalarOrMatrix;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a matrix as a list of rows, e.g. [[1, 0], [0, 1]]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(ScalarOrMatrix::Scalar(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(ScalarOrMatrix::Scalar(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(ScalarOrMatrix::Scalar(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut rows = Vec::new();
                while let Some(row) = seq.next_element::<Vec<f64>>()? {
                    rows.push(row);
                }
                Ok(ScalarOrMatrix::Matrix(rows))
            }
        }
        d.deserialize_any(V)
    }
}

/// A scalar or a vector written as a list (`2.5`, or `[1, 0, -1]`).
#[derive(Debug, Clone, PartialEq)]
pub enum ScalarOrVector {
    /// One number.
    Scalar(f64),
    /// A list of numbers.
    Vector(Vec<f64>),
}

impl ScalarOrVector {
    /// The elements: one for a scalar, the list for a vector.
    pub fn to_vec(&self) -> Vec<f64> {
        match self {
            ScalarOrVector::Scalar(v) => vec![*v],
            ScalarOrVector::Vector(v) => v.clone(),
        }
    }
}

impl Serialize for ScalarOrVector {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ScalarOrVector::Scalar(v) => s.serialize_f64(*v),
            ScalarOrVector::Vector(v) => v.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for ScalarOrVector {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ScalarOrVector;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a list of numbers, e.g. [1, 0, -1]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(ScalarOrVector::Scalar(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(ScalarOrVector::Scalar(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(ScalarOrVector::Scalar(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(ScalarOrVector::Vector(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// A list of numbers or a list of lists of numbers (`[0, 1, 2]`, or `[[0, 1], [0, 5, 10]]`):
/// a 1-D or a 2-D table's breakpoints and values. A list mixing numbers and lists is
/// refused; `[]` is an empty [`ListOrRows::List`].
#[derive(Debug, Clone, PartialEq)]
pub enum ListOrRows {
    /// A list of numbers.
    List(Vec<f64>),
    /// A list of lists (rows, or one list per dimension).
    Rows(Vec<Vec<f64>>),
}

impl Serialize for ListOrRows {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ListOrRows::List(v) => v.serialize(s),
            ListOrRows::Rows(rows) => rows.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for ListOrRows {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        /// One element: a number or a list.
        enum Elem {
            Number(f64),
            List(Vec<f64>),
        }
        impl<'de> Deserialize<'de> for Elem {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct E;
                impl<'de> Visitor<'de> for E {
                    type Value = Elem;
                    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                        f.write_str("a number or a list of numbers")
                    }
                    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Elem, E> {
                        Ok(Elem::Number(v))
                    }
                    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Elem, E> {
                        Ok(Elem::Number(v as f64))
                    }
                    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Elem, E> {
                        Ok(Elem::Number(v as f64))
                    }
                    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Elem, A::Error> {
                        let mut v = Vec::new();
                        while let Some(x) = seq.next_element::<f64>()? {
                            v.push(x);
                        }
                        Ok(Elem::List(v))
                    }
                }
                d.deserialize_any(E)
            }
        }
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ListOrRows;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a list of numbers, or a list of lists of numbers")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let (mut numbers, mut rows) = (Vec::new(), Vec::new());
                let mut i = 0;
                while let Some(e) = seq.next_element::<Elem>()? {
                    match e {
                        Elem::Number(x) if rows.is_empty() => numbers.push(x),
                        Elem::List(r) if numbers.is_empty() => rows.push(r),
                        _ => {
                            return Err(de::Error::custom(format!(
                                "element {i} is {} but the elements before it are not; give \
                                 a list of numbers or a list of lists",
                                if numbers.is_empty() {
                                    "a number"
                                } else {
                                    "a list"
                                }
                            )))
                        }
                    }
                    i += 1;
                }
                Ok(if rows.is_empty() {
                    ListOrRows::List(numbers)
                } else {
                    ListOrRows::Rows(rows)
                })
            }
        }
        d.deserialize_seq(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn list_or_rows_parses_both_shapes_and_refuses_a_mix() {
        let p = |s: &str| serde_yaml::from_str::<ListOrRows>(s);
        assert_eq!(p("[1, 2.5]").unwrap(), ListOrRows::List(vec![1.0, 2.5]));
        assert_eq!(p("[]").unwrap(), ListOrRows::List(vec![]));
        assert_eq!(
            p("[[1], [2, 3]]").unwrap(),
            ListOrRows::Rows(vec![vec![1.0], vec![2.0, 3.0]])
        );
        let e = p("[1, [2]]").unwrap_err().to_string();
        assert!(e.contains("element 1 is a list"), "{e}");
        let e = p("[[2], 1]").unwrap_err().to_string();
        assert!(e.contains("element 1 is a number"), "{e}");
        assert!(p("3").is_err());
        let v = serde_yaml::to_value(ListOrRows::Rows(vec![vec![1.0]])).unwrap();
        assert_eq!(
            serde_yaml::from_value::<ListOrRows>(v).unwrap(),
            ListOrRows::Rows(vec![vec![1.0]])
        );
    }
}
