//! Choices read from a list of random words, Hypothesis-style: proptest generates and
//! shrinks plain `Vec<u32>`s, and every choice of the generator is a function of them.
//! A word shrinks toward 0 and a missing word reads as 0, so a shrunk case makes the
//! first (simplest) choice everywhere.

/// A cursor over one gene's words.
pub struct Draw<'a> {
    words: &'a [u32],
    next: usize,
}

impl<'a> Draw<'a> {
    /// Reads `words` from the first.
    pub fn new(words: &'a [u32]) -> Self {
        Draw { words, next: 0 }
    }

    /// One of `0..n`.
    pub fn pick(&mut self, n: usize) -> usize {
        let w = self.words.get(self.next).copied().unwrap_or(0);
        self.next += 1;
        w as usize % n.max(1)
    }

    /// One of `lo, lo + step, …, lo + (n-1)·step`: multiples of a power of two stay
    /// exact in binary and short in decimal.
    pub fn grid(&mut self, lo: f64, step: f64, n: usize) -> f64 {
        lo + step * self.pick(n) as f64
    }

    /// True once in `n` draws; false for a shrunk (zero) word.
    pub fn one_in(&mut self, n: usize) -> bool {
        self.pick(n) == n - 1
    }
}
