//! Fuzzy controller calls per second: 2 inputs, 3 terms each, 9 rules,
//! Mamdani min–max with centroid over 101 samples — the system
//! `bench/fuzzy_ratio.sh` runs in scikit-fuzzy. Goal (issue 9): ≤ 1 µs a call.

use armyant_control::fuzzy::Mamdani;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let m = Mamdani::nine_rule_example();
    let mut k = 0u32;
    c.bench_function("mamdani_2x9_call", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let x = (k % 200) as f64 / 100.0 - 1.0;
            black_box(m.evaluate(black_box(&[x, -0.5 * x])))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
