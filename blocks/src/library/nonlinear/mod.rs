//! Static and hysteretic nonlinearities of signals: switches, limits, quantisers, relays.

use crate::registry::KindInfo;

pub mod quantizer;
pub mod rate_limiter;
pub mod relay;
pub mod switch;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[
    switch::KIND,
    rate_limiter::KIND,
    quantizer::KIND,
    relay::KIND,
];
