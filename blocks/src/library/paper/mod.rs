//! The elements of the paper's controller (section 3), one block each, generic over the axis they serve.
//!
//! Ahmed & Alrasheedi, *Commanded Filter-Based Robust Model Reference Adaptive Control
//! for Quadrotor UAV with State Estimation Subject to Disturbances*, Drones 2025, 9, 181.
//! Every block implements the working reading of `ERRATA.md` (E1-E18, S5, P1-P4 and the
//! gain table of its section 7), not the printed equations where they differ; each block's
//! doc lists its deviations. Defaults are the roll-axis values of that table.

use crate::registry::KindInfo;

pub mod commanded_filter;
mod common;
pub mod disturbance_observer;
pub mod error_compensator;
pub mod high_gain_observer;
pub mod mrac_adaptation;
pub mod mrac_law;
pub mod position_to_attitude;
pub mod realised_acceleration;
pub mod reference_model;
pub mod sliding_mode;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    reference_model::KIND,
    commanded_filter::KIND,
    error_compensator::KIND,
    disturbance_observer::KIND,
    high_gain_observer::KIND,
    sliding_mode::KIND,
    mrac_adaptation::KIND,
    mrac_law::KIND,
    position_to_attitude::KIND,
    realised_acceleration::KIND,
];

#[cfg(test)]
mod closed_loop;
