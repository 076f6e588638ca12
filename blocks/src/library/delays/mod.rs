//! Time delays of a signal: `transport_delay` and `variable_delay`.
//!
//! Both keep the input's past samples in a ring buffer in the discrete state and read
//! the output from it by linear interpolation, through [`History`].

use crate::params::ParamError;
use crate::registry::KindInfo;

pub mod transport_delay;
pub mod variable_delay;

/// The kinds of this group.
pub(crate) const KINDS: &[KindInfo] = &[transport_delay::KIND, variable_delay::KIND];

/// The most samples (slots × width) a delay may keep.
pub const MAX_SAMPLES: usize = 10_000_000;

/// The layout of a delay's ring buffer of past input samples in the discrete state.
///
/// ```text
/// xd = [ w, c, s_0 (width elements), s_1, …, s_{N−1} ]
/// ```
///
/// `w` is the slot the next sample is written to, `c` the number of samples stored so
/// far (saturating at the `N` slots). The sample stored `j` hits ago (1 ≤ j ≤ c) is in
/// slot `(w − j) mod N`. Both counters are small integers, exact in an `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct History {
    width: usize,
    slots: usize,
}

impl History {
    /// A buffer of `slots` samples of `width` elements. `field` names the parameter the
    /// size comes from, for the error when it exceeds [`MAX_SAMPLES`].
    pub fn new(field: &str, width: usize, slots: usize, period: f64) -> Result<Self, ParamError> {
        if slots.saturating_mul(width) > MAX_SAMPLES {
            return Err(ParamError::new(
                field,
                format!(
                    "needs a buffer of {slots} samples of {width} element(s) at the sample \
                     period {period} s, more than the {MAX_SAMPLES} elements allowed; \
                     shorten the delay or give the block a longer sample_time"
                ),
            ));
        }
        Ok(History { width, slots })
    }

    /// Number of discrete states.
    pub fn len(&self) -> usize {
        2 + self.width * self.slots
    }

    /// Always false: the buffer has its two counters at least.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of slots N.
    pub fn slots(&self) -> usize {
        self.slots
    }

    /// Number of samples stored so far (at most N).
    #[inline]
    pub fn stored(&self, xd: &[f64]) -> usize {
        xd[1] as usize
    }

    /// The sample stored `j` hits ago, `1 ≤ j ≤` [`History::stored`].
    #[inline]
    pub fn back<'a>(&self, xd: &'a [f64], j: usize) -> &'a [f64] {
        debug_assert!(j >= 1 && j <= self.stored(xd));
        let slot = (xd[0] as usize + self.slots - j) % self.slots;
        let start = 2 + slot * self.width;
        &xd[start..start + self.width]
    }

    /// Appends sample `u`; `xd_next` holds a copy of the current state.
    #[inline]
    pub fn push(&self, xd_next: &mut [f64], u: &[f64]) {
        let w = xd_next[0] as usize % self.slots;
        let start = 2 + w * self.width;
        xd_next[start..start + self.width].copy_from_slice(u);
        xd_next[0] = ((w + 1) % self.slots) as f64;
        xd_next[1] = (xd_next[1] + 1.0).min(self.slots as f64);
    }

    /// The input `n + f` samples ago into `y`, linear between the samples `n` and
    /// `n + 1` ago (`0 ≤ f < 1`; sample 0 is the current input `u`, read only when
    /// `n = 0`). Needs `n + 1` stored samples when `f > 0`, `n` when `f = 0`.
    #[inline]
    pub fn interpolate(&self, xd: &[f64], u: &[f64], n: usize, f: f64, y: &mut [f64]) {
        let a = if n == 0 { u } else { self.back(xd, n) };
        if f == 0.0 {
            y.copy_from_slice(a);
        } else {
            let b = self.back(xd, n + 1);
            for ((y, a), b) in y.iter_mut().zip(a).zip(b) {
                *y = (1.0 - f) * a + f * b;
            }
        }
    }
}

/// `v` (a delay in sample periods, ≥ 0) snapped to the nearest integer when within a
/// relative 1e-9 of it: `0.003 / 0.001` is 2.9999999999999996 in binary, and should be
/// an exact three-sample delay, not an interpolation.
#[inline]
pub(crate) fn snap(v: f64) -> f64 {
    let r = v.round();
    if (v - r).abs() <= 1e-9 * v.max(1.0) {
        r
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ring_buffer_wraps_and_counts() {
        let h = History::new("delay", 2, 3, 0.1).unwrap();
        assert_eq!(h.len(), 8);
        let mut xd = vec![0.0; h.len()];
        for k in 0..5 {
            let mut next = xd.clone();
            h.push(&mut next, &[k as f64, -(k as f64)]);
            xd = next;
        }
        assert_eq!(h.stored(&xd), 3);
        assert_eq!(h.back(&xd, 1), &[4.0, -4.0]);
        assert_eq!(h.back(&xd, 3), &[2.0, -2.0]);
        let mut y = [0.0; 2];
        h.interpolate(&xd, &[5.0, -5.0], 0, 0.25, &mut y);
        assert_eq!(y, [4.75, -4.75]);
        h.interpolate(&xd, &[f64::NAN; 2], 2, 0.0, &mut y);
        assert_eq!(y, [3.0, -3.0]);
        assert_eq!(snap(2.9999999999999996), 3.0);
        assert_eq!(snap(2.5), 2.5);
        let e = History::new("delay", 3, MAX_SAMPLES / 2, 1e-6).unwrap_err();
        assert_eq!(e.field, vec![crate::params::PathSeg::Key("delay".into())]);
    }
}
