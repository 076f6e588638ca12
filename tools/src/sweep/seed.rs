//! Each case's seed, derived from the case.
//!
//! Replicate `r` of every grid point runs with seed `derive(base, r)`, where `base` is
//! the diagram's `sim.seed` (after the fixed `--set`s, or the case's own `sim.seed` when
//! that is swept):
//! - replicate 0 runs with `base` itself, so a sweep without `--seeds` runs each grid
//!   point exactly as `ferrolink run` would, and `--seeds N` always includes that run;
//! - replicate `r ≥ 1` runs with the `r`-th output of SplitMix64 started at `base`
//!   (Steele, Lea & Flood 2014): `mix(base + r·0x9E3779B97F4A7C15)`, a bijective
//!   avalanche of its input, so nearby replicates get unrelated seeds.
//!
//! The seed depends on the replicate, not on the grid point: every grid point (and, with
//! the same base seed, every diagram) sees the same disturbance realisations, so
//! differences between grid points are the parameters' doing, not the noise's (common
//! random numbers). Every row shows its seed; `ferrolink run FILE --set ... --set
//! sim.seed=SEED` reruns it.

/// The SplitMix64 increment (2^64 / golden ratio).
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The seed of replicate `replicate` given the base seed `base`.
pub fn derive(base: u64, replicate: u64) -> u64 {
    if replicate == 0 {
        base
    } else {
        mix(base.wrapping_add(replicate.wrapping_mul(GOLDEN_GAMMA)))
    }
}

/// SplitMix64's output function (the variant of Stafford's Mix13).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
