//! Learning steps per second of the DCS actor-critic with 100 units and
//! 8-D input, for `bench/dcs_ratio.sh` (the criterion bench in
//! `benches/dcs.rs` measures the same step).
//!
//! Usage: `cargo run --release -p armyant-dcs --example dcs_steps [STEPS]`

use armyant_core::SeedStreams;
use std::time::Instant;

#[path = "../benches/grown/mod.rs"]
mod grown;
use grown::grown;

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200_000);
    let (mut ac, inputs) = grown(100);
    let mut act = SeedStreams::new(2).stream("bench/actions");
    let t = Instant::now();
    let mut sum = 0.0;
    for k in 0..steps {
        let (u, _) = ac
            .step(&inputs[k % inputs.len()], 0.01, true, &mut act)
            .expect("8 inputs");
        sum += u[0];
    }
    let s = t.elapsed().as_secs_f64();
    println!(
        "units {} steps {steps} seconds {s:.3} (checksum {sum:.3})",
        ac.net().len()
    );
    println!("us per step {:.3}", 1e6 * s / steps as f64);
}
