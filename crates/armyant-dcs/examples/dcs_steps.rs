//! Learning steps per second of the DCS actor-critic with 100 units and
//! 8-D input, for `bench/dcs_ratio.sh` (the criterion bench in
//! `benches/dcs.rs` measures the same step).
//!
//! Usage: `cargo run --release -p armyant-dcs --example dcs_steps [STEPS]`

use armyant_core::{Real, SeedStreams};
use armyant_dcs::{ActorCritic, ActorCriticParams, DcsParams, FuzzyRule};
use rand::Rng as _;
use std::time::Instant;

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200_000);
    let mut rng = SeedStreams::new(1).stream("bench/units");
    let rules: Vec<FuzzyRule> = (0..100)
        .map(|_| FuzzyRule {
            centre: (0..8).map(|_| 2.0 * rng.random::<Real>()).collect(),
            value: 0.0,
            action: vec![0.3, 0.0],
            sigma: vec![0.2, 0.2],
        })
        .collect();
    let mut net = DcsParams::new(8, 0);
    net.max_units = 100;
    let mut ac = ActorCritic::new(net, ActorCriticParams::new(2), &rules).expect("valid");
    let inputs: Vec<Vec<Real>> = (0..1024)
        .map(|_| (0..8).map(|_| 2.0 * rng.random::<Real>()).collect())
        .collect();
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
