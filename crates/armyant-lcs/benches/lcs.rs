//! Benchmarks: condition matching throughput and full execution cycles.

use armyant_core::Rng;
use armyant_lcs::population::random_word;
use armyant_lcs::{ClassifierSystem, CreditParams, DiscoveryParams, LcsParams, Message, Ternary};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng as _, SeedableRng};
use std::hint::black_box;
use std::time::Duration;

fn random_message(len: usize, rng: &mut Rng) -> Message {
    let bits: Vec<bool> = (0..len).map(|_| rng.random()).collect();
    Message::from_bits(&bits)
}

/// Rules matched per second: one random message against `n` random
/// conditions of `l` bits (P(#) = 1/3).
fn matching(c: &mut Criterion) {
    let mut group = c.benchmark_group("match");
    group.sample_size(20);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    for &l in &[6usize, 64, 256] {
        for &n in &[32usize, 1024, 10_000] {
            let mut rng = Rng::seed_from_u64(1);
            let conditions: Vec<Ternary> = (0..n)
                .map(|_| random_word(l, 1.0 / 3.0, &mut rng))
                .collect();
            let message = random_message(l, &mut rng);
            group.throughput(Throughput::Elements(n as u64));
            group.bench_with_input(BenchmarkId::new(format!("l={l}"), n), &n, |b, _| {
                b.iter(|| {
                    black_box(&conditions)
                        .iter()
                        .filter(|c| c.matches(black_box(&message)))
                        .count()
                })
            });
        }
    }
    group.finish();
}

/// Full execution cycles (cycle + reinforce) of an animat-like system:
/// l = 6, k = 1, m = 1, n = 32, reward distribution, GA every 50 cycles.
fn animat_cycles(c: &mut Criterion) {
    let mut group = c.benchmark_group("cycle");
    group.sample_size(20);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    group.throughput(Throughput::Elements(1));
    let mut rng = Rng::seed_from_u64(2);
    let mut lcs = ClassifierSystem::random(
        LcsParams::default(),
        CreditParams::RewardDistribution { w_pen: 0.0 },
        DiscoveryParams::Ga {
            period: 50,
            crossover: 0.5,
            mutation: 0.1,
        },
        &mut rng,
    )
    .expect("valid animat parameters");
    let sensors: Vec<Message> = (0..16u8)
        .map(|i| Message::from_bits(&[false, true, i & 8 != 0, i & 4 != 0, i & 2 != 0, i & 1 != 0]))
        .collect();
    group.bench_function("animat_l6_n32_reward_distribution_ga50", |b| {
        b.iter(|| {
            let s = &sensors[rng.random_range(0..16)];
            let moved = lcs.cycle(std::slice::from_ref(s), &mut rng).len();
            lcs.reinforce(black_box(moved as f64 - 0.5), &mut rng);
        })
    });
    group.finish();
}

criterion_group!(benches, matching, animat_cycles);
criterion_main!(benches);
