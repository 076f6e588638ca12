//! Static (stateless) arithmetic blocks.

pub mod gain;
