//! Continuous-time dynamic blocks (with continuous state).

use crate::registry::KindInfo;

pub mod first_order_lag;
pub mod integrator;
pub mod pid;
pub mod state_space;
pub mod transfer_function;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    integrator::KIND,
    state_space::KIND,
    transfer_function::KIND,
    first_order_lag::KIND,
    pid::KIND,
];

// Shared with other groups; defined in `library::shared`.
pub(crate) use crate::library::shared::{broadcast, continuous_only};
