//! What the simulation thread copies at a step: the logged signals as a few contiguous
//! runs of the signal buffer. A block's ports are adjacent in the buffer, and so are
//! consecutive blocks, so the fields of a channel (and of consecutive channels logged at
//! the same rate) merge into a handful of `memcpy`s instead of one small copy per port.

use std::ops::Range;

use super::WriterLayout;

/// Signal-buffer ranges to copy, in the order the writer reads them.
pub struct Gather {
    /// (log every N steps, range of the signal buffer).
    runs: Vec<(u64, Range<usize>)>,
    /// The pose's signal indices and its rate.
    pose: Option<(u64, Vec<usize>)>,
}

/// Whether step `k` is due at rate `every` (no division for the common `every: 1`).
#[inline]
pub fn due(k: u64, every: u64) -> bool {
    every == 1 || k % every == 0
}

impl Gather {
    /// The runs of `layout`: its channels' fields in order, merged where they are
    /// adjacent in the buffer and logged at the same rate.
    pub fn new(layout: &WriterLayout) -> Self {
        let mut runs: Vec<(u64, Range<usize>)> = Vec::new();
        for (ch, _) in &layout.channels {
            for f in &ch.fields {
                match runs.last_mut() {
                    Some((e, r)) if *e == ch.every && r.end == f.signals.start => {
                        r.end = f.signals.end;
                    }
                    _ => runs.push((ch.every, f.signals.clone())),
                }
            }
        }
        let pose = layout
            .pose
            .as_ref()
            .map(|(p, _)| (p.every, p.indices().collect()));
        Gather { runs, pose }
    }

    /// Appends the values due at step `k` to `out`; whether any was.
    #[inline]
    pub fn copy_due(&self, k: u64, signals: &[f64], out: &mut Vec<f64>) -> bool {
        let mut any = false;
        for (every, r) in &self.runs {
            if due(k, *every) {
                any = true;
                out.extend_from_slice(&signals[r.clone()]);
            }
        }
        if let Some((every, idx)) = &self.pose {
            if due(k, *every) {
                any = true;
                out.extend(idx.iter().map(|&i| signals[i]));
            }
        }
        any
    }
}
