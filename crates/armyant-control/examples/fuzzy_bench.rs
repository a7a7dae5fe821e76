//! The Mamdani system of `bench/fuzzy_ratio.sh` (2 inputs × 3 triangular
//! terms on [-1, 1], 9 rules, min–max, centroid over 101 samples) on CALLS
//! distinct inputs, for a side-by-side run with scikit-fuzzy that compares
//! every output.
//!
//! Usage: `cargo run --release -p armyant-control --example fuzzy_bench CALLS OUT`
//! — input `c` is `a = -1 + 2c/(CALLS-1)`, `b = -0.5·a`; prints
//! `calls N  ns_per_call T` (the mean over enough passes to run ≥ 0.2 s) and
//! writes the outputs, one per line, to OUT.

use armyant_control::fuzzy::Mamdani;
use std::hint::black_box;
use std::io::Write as _;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let calls: usize = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000)
        .max(2);
    let out = args.next().unwrap_or_else(|| "fuzzy_out.txt".into());
    let m = Mamdani::nine_rule_example();
    let inputs: Vec<[f64; 2]> = (0..calls)
        .map(|c| {
            let a = -1.0 + 2.0 * c as f64 / (calls - 1) as f64;
            [a, -0.5 * a]
        })
        .collect();
    let outputs: Vec<Option<f64>> = inputs.iter().map(|x| m.evaluate(x)).collect();
    let mut passes = 0usize;
    let t0 = Instant::now();
    while passes == 0 || t0.elapsed().as_secs_f64() < 0.2 {
        for x in &inputs {
            black_box(m.evaluate(black_box(x)));
        }
        passes += 1;
    }
    let ns = t0.elapsed().as_secs_f64() * 1e9 / (passes * calls) as f64;
    let mut f = std::io::BufWriter::new(std::fs::File::create(&out).expect("OUT is writable"));
    for y in &outputs {
        match y {
            Some(v) => writeln!(f, "{v:.12}"),
            None => writeln!(f, "none"),
        }
        .expect("OUT is writable");
    }
    println!("calls {calls}  ns_per_call {ns:.1}");
}
