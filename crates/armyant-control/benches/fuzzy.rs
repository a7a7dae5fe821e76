//! Fuzzy controller calls per second: 2 inputs, 3 terms each, 9 rules,
//! Mamdani min–max with centroid over 101 samples — the system
//! `bench/fuzzy_ratio.sh` runs in scikit-fuzzy. Goal (issue 9): ≤ 1 µs a call.

use armyant_control::fuzzy::{DEFAULT_SAMPLES, Mamdani, Membership, Rule, Variable};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn nine_rules() -> Mamdani {
    let tri = |a, b, c| Membership::Triangle { a, b, c };
    let three = |n: &str| {
        Variable::new(
            n,
            vec![
                tri(-1.0, -1.0, 0.0),
                tri(-1.0, 0.0, 1.0),
                tri(0.0, 1.0, 1.0),
            ],
        )
    };
    let mut rules = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            rules.push(Rule {
                antecedent: vec![Some(i), Some(j)],
                consequent: (1 + (i + j).cmp(&2) as i64) as usize,
            });
        }
    }
    Mamdani::new(
        vec![three("a"), three("b")],
        three("out"),
        rules,
        (-1.0, 1.0),
        DEFAULT_SAMPLES,
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let m = nine_rules();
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
