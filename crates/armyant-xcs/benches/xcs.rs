//! Criterion benches of XCS's hot paths: a 6- and 20-multiplexer explore +
//! exploit pair on a trained population (matching dominates).

use armyant_core::SeedStreams;
use armyant_envs::multiplexer::Multiplexer;
use armyant_xcs::protocol::{SingleStepOptions, run_single_step};
use armyant_xcs::{Xcs, XcsParams};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

#[path = "../tests/tasks/mod.rs"]
mod tasks;
use tasks::Mux;

fn pairs(c: &mut Criterion) {
    for (bits, n, phash, warm) in [(6, 400, 0.33, 5_000), (20, 2000, 0.6, 40_000)] {
        let params = XcsParams {
            n,
            p_hash: phash,
            ..XcsParams::default()
        };
        let mut xcs = Xcs::new(params, bits, 2).expect("valid parameters");
        let mut task = Mux(Multiplexer::new(bits).expect("a multiplexer length"));
        let s = SeedStreams::new(1);
        let (mut env, mut rng) = (s.stream("env"), s.stream("xcs"));
        let mut opts = SingleStepOptions {
            problems: warm,
            reward_correct: 1.0,
            reward_wrong: 0.0,
            sample_every: warm,
            stop_after_100: None,
        };
        run_single_step(&mut xcs, &mut task, &opts, &mut env, &mut rng).expect("runs");
        opts.problems = 100;
        opts.sample_every = 100;
        c.bench_function(&format!("xcs/{bits}-mux/100 pairs (trained, N={n})"), |b| {
            b.iter(|| {
                black_box(
                    run_single_step(&mut xcs, &mut task, &opts, &mut env, &mut rng).expect("runs"),
                )
            })
        });
    }
}

criterion_group!(benches, pairs);
criterion_main!(benches);
