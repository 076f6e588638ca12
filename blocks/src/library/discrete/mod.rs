//! Discrete-time blocks (with discrete state or a sample time).

use crate::registry::KindInfo;

pub mod discrete_state_space;
pub mod discrete_transfer_function;
pub mod unit_delay;
pub mod zero_order_hold;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    unit_delay::KIND,
    zero_order_hold::KIND,
    discrete_state_space::KIND,
    discrete_transfer_function::KIND,
];

// Shared with other groups; defined in `library::shared`.
pub(crate) use crate::library::shared::discrete_only;
