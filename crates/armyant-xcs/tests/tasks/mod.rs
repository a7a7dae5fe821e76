//! The multiplexer and Woods as XCS tasks, shared by the tests, the examples
//! and the bench (which include this file by `#[path]`).

// Each includer uses some of these.
#![allow(dead_code)]

use armyant_core::Rng;
use armyant_envs::multiplexer::Multiplexer;
use armyant_envs::woods::Woods;
use armyant_xcs::protocol::{MultiStepTask, SingleStepTask};

/// The k-bit multiplexer, one problem a sample.
pub struct Mux(pub Multiplexer);

impl SingleStepTask for Mux {
    fn input_bits(&self) -> usize {
        self.0.bits()
    }
    fn sample(&mut self, rng: &mut Rng, out: &mut [u64]) {
        self.0.sample(rng, out)
    }
    fn answer(&self, input: &[u64]) -> usize {
        self.0.answer(input)
    }
}

/// A Woods map, the animat's eight neighbours on 24 bits.
pub struct W(pub Woods);

impl MultiStepTask for W {
    fn input_bits(&self) -> usize {
        24
    }
    fn reset(&mut self, rng: &mut Rng) {
        self.0.reset_position(rng)
    }
    fn observe(&self, out: &mut [u64]) {
        self.0.observe(out)
    }
    fn step(&mut self, a: usize) -> (f64, bool) {
        self.0.move_by(a)
    }
}
