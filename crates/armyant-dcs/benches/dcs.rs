//! Learning steps of the DCS actor-critic with ~100 units and 8-D input
//! (issue 8 item 7: goal ≤ 5 µs per step).

use armyant_core::SeedStreams;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

#[path = "grown/mod.rs"]
mod grown;
use grown::grown;

fn bench(c: &mut Criterion) {
    let (mut ac, inputs) = grown(100);
    let mut rng = SeedStreams::new(2).stream("bench/actions");
    let mut k = 0;
    c.bench_function("actor_critic_step_100_units_8d", |b| {
        b.iter(|| {
            k = (k + 1) % inputs.len();
            black_box(ac.step(&inputs[k], 0.01, true, &mut rng).unwrap());
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
