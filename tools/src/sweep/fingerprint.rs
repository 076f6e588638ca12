//! A sweep's fingerprint: what makes two shard files parts of the same sweep.

use ferrolink_graph::Plan;

/// FNV-1a 64 over the tool version, the text of every source file of the diagram and the
/// bytes of every data file it reads (not their paths, so hosts that keep the diagram in
/// different folders agree), the sweep's `--set` arguments in order, and the number of
/// seeds; as 16 hex digits.
pub fn fingerprint(plan: &Plan, sets: &[String], seeds: u64) -> String {
    let mut h = Fnv::new();
    h.write(env!("CARGO_PKG_VERSION").as_bytes());
    for f in plan.sources.files() {
        h.write(f.text.as_bytes());
    }
    for f in plan.sources.data_files() {
        h.write(&f.bytes);
    }
    for s in sets {
        h.write(s.as_bytes());
    }
    h.write(seeds.to_string().as_bytes());
    format!("{:016x}", h.0)
}

struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    /// Hashes `bytes` then a 0 separator, so `ab`+`c` differs from `a`+`bc`.
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes.iter().chain([0u8].iter()) {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}
