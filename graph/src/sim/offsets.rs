//! The port offsets of the resolved schedule's calls, each distinct list stored once.
//!
//! Every call hands its block the offsets of its ports ([`ferrolink_blocks::Inputs`],
//! [`ferrolink_blocks::Outputs`]). Read from the block's spec they are two small heap
//! allocations per block, scattered over memory and used by nothing else: at 100 000
//! blocks no cache holds them, and they cost two misses per call. Almost every block
//! has one of a few layouts (`[0, 1]`: one scalar port), so the distinct lists are few,
//! sit side by side and stay in cache. The values are the same, so nothing a block
//! computes changes.

use std::collections::HashMap;

use super::exec::Span;

/// Offset lists, interned.
#[derive(Default)]
pub(crate) struct Offsets<'p> {
    /// Every distinct list, concatenated.
    pool: Vec<usize>,
    /// Where each distinct list is in `pool` (while the schedule is resolved).
    index: HashMap<&'p [usize], Span>,
    /// The list interned last: neighbouring blocks mostly share one, and comparing two
    /// short lists is cheaper than hashing one.
    last: Option<(&'p [usize], Span)>,
}

impl<'p> Offsets<'p> {
    /// Where `offsets` is in the pool, adding it when it is new.
    pub fn intern(&mut self, offsets: &'p [usize]) -> Span {
        if let Some((l, s)) = self.last {
            if l == offsets {
                return s;
            }
        }
        let pool = &mut self.pool;
        let s = *self.index.entry(offsets).or_insert_with(|| {
            let start = pool.len();
            pool.extend_from_slice(offsets);
            Span::of(&(start..pool.len()))
        });
        self.last = Some((offsets, s));
        s
    }

    /// The pool, once every list is in it.
    pub fn into_pool(self) -> Vec<usize> {
        self.pool
    }
}
