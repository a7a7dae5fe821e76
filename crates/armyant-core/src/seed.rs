//! Named, seeded random streams.

use rand::SeedableRng;

/// The random generator handed to every component: ChaCha8, portable and
/// reproducible across platforms and crate versions of the same major.
pub type Rng = rand_chacha::ChaCha8Rng;

/// Derives independent named streams from one run seed.
///
/// The stream for a name depends only on `(run_seed, name)`: it is a 64-bit
/// FNV-1a hash of the name, mixed with the seed by SplitMix64, expanded to a
/// ChaCha8 key. Two names give statistically independent streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeedStreams {
    run_seed: u64,
}

impl SeedStreams {
    /// Streams for one run.
    pub fn new(run_seed: u64) -> Self {
        Self { run_seed }
    }

    /// The run seed these streams derive from.
    pub fn run_seed(&self) -> u64 {
        self.run_seed
    }

    /// A fresh generator for the named component.
    pub fn stream(&self, name: &str) -> Rng {
        Rng::seed_from_u64(derive_seed(self.run_seed, name))
    }

    /// Streams for a sub-run (a repetition, a sweep point), themselves
    /// independent of the parent's named streams.
    pub fn child(&self, name: &str) -> SeedStreams {
        SeedStreams::new(derive_seed(self.run_seed, name))
    }
}

/// The 64-bit seed of the stream `name` under `run_seed`.
pub fn derive_seed(run_seed: u64, name: &str) -> u64 {
    const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;
    let mut h = FNV_OFFSET;
    for b in name.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(FNV_PRIME);
    }
    splitmix64(splitmix64(run_seed) ^ h)
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng as _;

    const GOLDEN_LCS_1: u64 = 0x082fab56e1214041;

    #[test]
    fn same_name_and_seed_give_the_same_stream() {
        let s = SeedStreams::new(42);
        let a: Vec<u32> = (0..8).map(|_| s.stream("x").random()).collect();
        let b: Vec<u32> = (0..8).map(|_| s.stream("x").random()).collect();
        assert_eq!(a, b);
    }

    #[test]
    fn different_names_give_different_streams() {
        let s = SeedStreams::new(42);
        let a: u64 = s.stream("lcs/agent-0").random();
        let b: u64 = s.stream("lcs/agent-1").random();
        assert_ne!(a, b);
    }

    #[test]
    fn different_seeds_give_different_streams() {
        let a: u64 = SeedStreams::new(1).stream("x").random();
        let b: u64 = SeedStreams::new(2).stream("x").random();
        assert_ne!(a, b);
    }

    #[test]
    fn derived_seeds_are_stable_across_releases() {
        // A golden value: changing the derivation silently changes every
        // published result, so it must be a deliberate, visible change.
        assert_eq!(derive_seed(1, "lcs"), GOLDEN_LCS_1);
    }
}
