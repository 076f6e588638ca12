//! Drawings of a compiled diagram: the shared [`model::View`] and one renderer per
//! format of `ferrolink graph`.

pub mod dot;
mod ids;
pub mod mermaid;
pub mod model;
mod outline;
pub mod svg;

#[cfg(test)]
pub mod fixtures;
