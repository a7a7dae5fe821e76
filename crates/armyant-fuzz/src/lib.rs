//! A bounded random-mutation fuzzer for armyant's parsers and decoders, on
//! stable Rust (no `cargo fuzz` without a nightly toolchain).
//!
//! Seven [`Target`]s take bytes the way the program takes them from a user or
//! the network: a scenario file, a `--set` override applied to a shipped
//! scenario, a rule file, a DCS rule-set JSON (`armyant dcs rules`), an XCS
//! population JSON, a DLCS wire frame, and a DLCS frame body that is
//! mutated *before* it is framed and signed with the swarm key (so that it
//! passes authentication and reaches the body decoder and an agent). Each starts from a corpus of valid
//! inputs ([`corpus`]) that a seeded [`Mutator`] breaks in the usual ways (bit
//! flips, interesting bytes and tokens, cut, duplicated and spliced ranges).
//! A target must answer every input with `Ok` or a clean error: [`Harness`]
//! counts both and turns a panic into a [`Finding`]. Two more bounds are the
//! runner's, since a library cannot interrupt its own call: [`BoundedAlloc`]
//! refuses any single allocation above [`MAX_ALLOCATION`] and a watchdog
//! ([`Harness::watchdog`]) catches an input that runs longer than a bound;
//! both write the input to `fuzz-finding.bin` and abort.
//!
//! `tests/fuzz.rs` runs a short version in CI; `bench/fuzz.sh` runs ≥ 10⁶
//! inputs across the targets (`examples/fuzz_all.rs`).

mod alloc;
mod corpus;
mod mutate;
mod target;

pub use alloc::{BoundedAlloc, MAX_ALLOCATION};
pub use corpus::corpus;
pub use mutate::Mutator;
pub use target::{Outcome, Target};

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// A panic on an input: the target, the input and the panic's message.
#[derive(Debug, Clone)]
pub struct Finding {
    /// The target that panicked.
    pub target: Target,
    /// The input.
    pub input: Vec<u8>,
    /// The panic's message.
    pub message: String,
}

/// Inputs fed to one target, and how they were answered.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Inputs fed.
    pub inputs: u64,
    /// Inputs accepted (`Ok`).
    pub accepted: u64,
    /// Inputs refused with an error.
    pub rejected: u64,
}

/// Feeds mutated inputs to targets, counting answers and catching panics.
pub struct Harness {
    mutator: Mutator,
    ctx: target::Ctx,
    started_ms: Arc<AtomicU64>,
    epoch: Instant,
}

impl Harness {
    /// A harness whose mutations come from run seed `seed`; `repo` is the
    /// repository root (the shipped scenarios are the scenario corpus).
    pub fn new(seed: u64, repo: &Path) -> Harness {
        Harness {
            mutator: Mutator::new(seed),
            ctx: target::Ctx::new(repo),
            started_ms: Arc::new(AtomicU64::new(0)),
            epoch: Instant::now(),
        }
    }

    /// Feeds `n` mutations of `target`'s corpus (the corpus entries
    /// themselves first). Stops at the first panic.
    pub fn run(&mut self, target: Target, n: u64) -> Result<Counts, Box<Finding>> {
        let seeds = corpus(target, &self.ctx.repo);
        let mut counts = Counts::default();
        for i in 0..n {
            let input = match seeds.get(i as usize) {
                Some(s) => s.clone(),
                None => self.mutator.mutate(&seeds, target.tokens()),
            };
            alloc::set_current(&input);
            self.started_ms.store(
                self.epoch.elapsed().as_millis() as u64 + 1,
                Ordering::Relaxed,
            );
            let out = catch_unwind(AssertUnwindSafe(|| target.feed(&input, &self.ctx)));
            self.started_ms.store(0, Ordering::Relaxed);
            alloc::clear_current();
            counts.inputs += 1;
            match out {
                Ok(Outcome::Accepted) => counts.accepted += 1,
                Ok(Outcome::Rejected) => counts.rejected += 1,
                Err(p) => {
                    let message = p
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_else(|| "a panic".into());
                    return Err(Box::new(Finding {
                        target,
                        input,
                        message,
                    }));
                }
            }
        }
        Ok(counts)
    }

    /// Starts a thread that aborts the process, after writing the input to
    /// `fuzz-finding.bin`, when one input has run longer than `limit`.
    pub fn watchdog(&self, limit: Duration) {
        let (started, epoch) = (self.started_ms.clone(), self.epoch);
        std::thread::spawn(move || {
            loop {
                std::thread::sleep(Duration::from_millis(100));
                let s = started.load(Ordering::Relaxed);
                if s > 0 && epoch.elapsed().as_millis() as u64 > s - 1 + limit.as_millis() as u64 {
                    alloc::abort_with_current(b"fuzz: an input ran past the time bound\n");
                }
            }
        });
    }
}
