//! Learning steps of the DCS actor-critic with ~100 units and 8-D input
//! (issue 8 item 7: goal ≤ 5 µs per step).

use armyant_core::{Real, SeedStreams};
use armyant_dcs::{ActorCritic, ActorCriticParams, DcsParams, FuzzyRule};
use criterion::{Criterion, criterion_group, criterion_main};
use rand::Rng as _;
use std::hint::black_box;

fn grown(units: usize) -> (ActorCritic, Vec<Vec<Real>>) {
    let mut rng = SeedStreams::new(1).stream("bench/units");
    let rules: Vec<FuzzyRule> = (0..units)
        .map(|_| FuzzyRule {
            centre: (0..8).map(|_| 2.0 * rng.random::<Real>()).collect(),
            value: 0.0,
            action: vec![0.3, 0.0],
            sigma: vec![0.2, 0.2],
        })
        .collect();
    let mut net = DcsParams::new(8, 0);
    net.max_units = units;
    let ac = ActorCritic::new(net, ActorCriticParams::new(2), &rules).unwrap();
    let inputs = (0..1024)
        .map(|_| (0..8).map(|_| 2.0 * rng.random::<Real>()).collect())
        .collect();
    (ac, inputs)
}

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
