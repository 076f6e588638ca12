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
