//! The k-bit multiplexer (SPEC §2.4): a single-step Boolean task.
//!
//! An input of `l = k + 2^k` bits is `k` address bits followed by `2^k` data
//! bits; the right answer is the data bit the address selects. Bit 0 of the
//! input is the most significant address bit (the leftmost character when
//! written as text), so `010100` (6-mux) has address `01` = 1 and answer
//! data bit 1, i.e. input bit 3, = `1`. Lengths 6, 11, 20, 37, 70, 135 (`k` = 2 … 7).
//!
//! Inputs are packed into `u64` words, bit `j` at bit `j % 64` of word
//! `j / 64`, the layout classifier systems match against.
//!
//! ```
//! use armyant_envs::multiplexer::Multiplexer;
//! let mux = Multiplexer::new(6).unwrap();
//! let x = Multiplexer::pack("010100");
//! assert_eq!(mux.answer(&x), 1);
//! ```

use armyant_core::{Environment, Outcome, Real, Rng};
use rand::Rng as _;
use thiserror::Error;

/// A bad multiplexer length.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MultiplexerError {
    /// `bits` is not `k + 2^k` for some `k` in 1..=10.
    #[error("{0} bits is not a multiplexer length k + 2^k (6, 11, 20, 37, 70, 135, …)")]
    BadLength(usize),
}

/// The `k + 2^k`-bit multiplexer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Multiplexer {
    bits: usize,
    k: usize,
    words: usize,
    state: Vec<u64>,
}

impl Multiplexer {
    /// The multiplexer on `bits` inputs.
    pub fn new(bits: usize) -> Result<Multiplexer, MultiplexerError> {
        let k = (1..=10)
            .find(|&k| k + (1 << k) == bits)
            .ok_or(MultiplexerError::BadLength(bits))?;
        let words = bits.div_ceil(64);
        Ok(Multiplexer {
            bits,
            k,
            words,
            state: vec![0; words],
        })
    }

    /// Input length `k + 2^k`.
    pub fn bits(&self) -> usize {
        self.bits
    }

    /// Number of address bits `k`.
    pub fn address_bits(&self) -> usize {
        self.k
    }

    /// Words an input packs into.
    pub fn words(&self) -> usize {
        self.words
    }

    /// Packs a `0`/`1` string (other characters count as `0`).
    pub fn pack(s: &str) -> Vec<u64> {
        let mut out = vec![0u64; s.len().div_ceil(64)];
        for (j, c) in s.bytes().enumerate() {
            if c == b'1' {
                out[j / 64] |= 1 << (j % 64);
            }
        }
        out
    }

    /// Draws a uniformly random input into `out` (`words()` words).
    pub fn sample(&self, rng: &mut Rng, out: &mut [u64]) {
        for (i, w) in out.iter_mut().enumerate() {
            let r: u64 = rng.random();
            let left = self.bits - 64 * i;
            *w = if left >= 64 {
                r
            } else {
                r & ((1u64 << left) - 1)
            };
        }
    }

    /// The right answer (0 or 1) for a packed input.
    pub fn answer(&self, x: &[u64]) -> usize {
        let bit = |j: usize| ((x[j / 64] >> (j % 64)) & 1) as usize;
        let addr = (0..self.k).fold(0, |a, j| (a << 1) | bit(j));
        bit(self.k + addr)
    }

    /// The optimal population `[O]`: for every address and value of the
    /// addressed bit, the rule specifying just those bits, with both actions
    /// (the right one predicts the full reward, the wrong one nothing) —
    /// `2^(k+2)` rules, written as `0/1/#` text.
    pub fn optimal_set(&self) -> Vec<(String, usize)> {
        let mut out = Vec::with_capacity(1 << (self.k + 2));
        for addr in 0..(1usize << self.k) {
            for v in 0..2 {
                let mut c = vec!['#'; self.bits];
                for (j, ch) in c.iter_mut().enumerate().take(self.k) {
                    *ch = if (addr >> (self.k - 1 - j)) & 1 == 1 {
                        '1'
                    } else {
                        '0'
                    };
                }
                c[self.k + addr] = if v == 1 { '1' } else { '0' };
                let s: String = c.into_iter().collect();
                out.push((s.clone(), 0));
                out.push((s, 1));
            }
        }
        out
    }
}

/// One problem per episode: `reset` draws an input, `step` answers it with
/// payoff 1 (right) or 0 (wrong) and ends the episode.
impl Environment for Multiplexer {
    type Observation = Vec<u64>;
    type Action = usize;

    fn reset(&mut self, rng: &mut Rng) -> Vec<u64> {
        let mut s = std::mem::take(&mut self.state);
        self.sample(rng, &mut s);
        self.state = s;
        self.state.clone()
    }

    fn step(&mut self, action: &usize, _rng: &mut Rng) -> Outcome<Vec<u64>> {
        let payoff: Real = if *action == self.answer(&self.state) {
            1.0
        } else {
            0.0
        };
        Outcome {
            observation: self.state.clone(),
            payoff,
            terminated: true,
            truncated: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn lengths_and_answers() {
        for (bits, k) in [(6, 2), (11, 3), (20, 4), (37, 5), (70, 6), (135, 7)] {
            let m = Multiplexer::new(bits).unwrap();
            assert_eq!(m.address_bits(), k);
        }
        assert_eq!(Multiplexer::new(7), Err(MultiplexerError::BadLength(7)));
        let m = Multiplexer::new(6).unwrap();
        // address 00 → bit 2; 10 → bit 4; 11 → bit 5.
        assert_eq!(m.answer(&Multiplexer::pack("001000")), 1);
        assert_eq!(m.answer(&Multiplexer::pack("000111")), 0);
        assert_eq!(m.answer(&Multiplexer::pack("100010")), 1);
        assert_eq!(m.answer(&Multiplexer::pack("111110")), 0);
        let m = Multiplexer::new(11).unwrap();
        // address 101 = 5 → data bit 5 = input bit 8.
        assert_eq!(m.answer(&Multiplexer::pack("10100000100")), 1);
        assert_eq!(m.answer(&Multiplexer::pack("10111111011")), 0);
    }

    #[test]
    fn samples_are_uniform_and_masked() {
        let m = Multiplexer::new(70).unwrap();
        let mut rng = Rng::seed_from_u64(3);
        let mut x = vec![0; 2];
        let mut ones = 0;
        for _ in 0..2000 {
            m.sample(&mut rng, &mut x);
            assert_eq!(x[1] >> 6, 0, "bits above 70 stay clear");
            ones += m.answer(&x);
        }
        assert!((800..1200).contains(&ones), "{ones}");
    }

    #[test]
    fn optimal_set_is_right() {
        let m = Multiplexer::new(6).unwrap();
        let o = m.optimal_set();
        assert_eq!(o.len(), 16);
        assert!(o.contains(&("01#1##".to_string(), 1)));
        assert!(o.contains(&("11###0".to_string(), 0)));
    }

    #[test]
    fn environment_pays_one_for_the_right_answer() {
        let mut m = Multiplexer::new(6).unwrap();
        let mut rng = Rng::seed_from_u64(1);
        let x = m.reset(&mut rng);
        let right = m.answer(&x);
        let out = m.step(&right, &mut rng);
        assert_eq!((out.payoff, out.done()), (1.0, true));
        let out = m.step(&(1 - right), &mut rng);
        assert_eq!(out.payoff, 0.0);
    }
}
