//! The mutator: seeded, so a run of the fuzzer is reproducible.

use armyant_core::{Rng, SeedStreams};
use rand::Rng as _;

/// Largest input the mutator makes (bytes): well above every corpus entry.
const MAX_LEN: usize = 1 << 16;

/// Breaks valid inputs in the usual ways.
pub struct Mutator {
    rng: Rng,
}

impl Mutator {
    /// A mutator on the `"fuzz/mutate"` stream of run seed `seed`.
    pub fn new(seed: u64) -> Mutator {
        Mutator {
            rng: SeedStreams::new(seed).stream("fuzz/mutate"),
        }
    }

    /// A mutation of one of `seeds`: one to eight edits of flipped bits,
    /// interesting bytes, `tokens`, cut or duplicated ranges, or a splice
    /// with another seed.
    pub fn mutate(&mut self, seeds: &[Vec<u8>], tokens: &[&[u8]]) -> Vec<u8> {
        let r = &mut self.rng;
        let mut x = seeds[r.random_range(0..seeds.len())].clone();
        for _ in 0..r.random_range(1..=8) {
            let at = |r: &mut Rng, len: usize| r.random_range(0..=len);
            match r.random_range(0..8) {
                0 if !x.is_empty() => {
                    let i = r.random_range(0..x.len());
                    x[i] ^= 1 << r.random_range(0..8);
                }
                1 if !x.is_empty() => {
                    let i = r.random_range(0..x.len());
                    x[i] = [0u8, 0xff, 0x7f, 0x80, b'\n', b'"', b'#', b'='][r.random_range(0..8)];
                }
                2 | 3 => {
                    let t = tokens[r.random_range(0..tokens.len())];
                    let i = at(r, x.len());
                    x.splice(i..i, t.iter().copied());
                }
                4 if !x.is_empty() => {
                    let i = r.random_range(0..x.len());
                    let j = (i + r.random_range(1..=64)).min(x.len());
                    x.drain(i..j);
                }
                5 if !x.is_empty() => {
                    let i = r.random_range(0..x.len());
                    let j = (i + r.random_range(1..=256)).min(x.len());
                    let chunk = x[i..j].to_vec();
                    let k = at(r, x.len());
                    x.splice(k..k, chunk);
                }
                6 => {
                    let other = &seeds[r.random_range(0..seeds.len())];
                    let (i, j) = (at(r, x.len()), at(r, other.len()));
                    x.truncate(i);
                    x.extend_from_slice(&other[j..]);
                }
                _ if !x.is_empty() => {
                    // A number-like run replaced by a token (digits are
                    // where counts and sizes live).
                    let i = r.random_range(0..x.len());
                    let mut j = i;
                    while j < x.len() && (x[j].is_ascii_digit() || x[j] == b'.') {
                        j += 1;
                    }
                    let t = tokens[r.random_range(0..tokens.len())];
                    x.splice(i..j, t.iter().copied());
                }
                _ => x.push(r.random()),
            }
        }
        x.truncate(MAX_LEN);
        x
    }
}
