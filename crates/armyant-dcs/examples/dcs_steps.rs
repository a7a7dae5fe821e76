//! Learning steps per second of the DCS actor-critic with 100 units and
//! 8-D input, for `bench/dcs_ratio.sh` (the criterion bench in
//! `benches/dcs.rs` measures the same step).
//!
//! Usage: `cargo run --release -p armyant-dcs --example dcs_steps [STEPS] [DUMP]`
//!
//! With `DUMP`, writes the starting centres, the 1024 inputs and each
//! input's bmu and second on the starting net to that file (one
//! whitespace-separated line each) before the timed run, so the numpy side
//! can step the same net on the same inputs and check it finds the same
//! units. After the run it prints the mean neighbourhood size (bmu plus
//! its linked units) over the 1024 inputs: the work per step.

use armyant_core::SeedStreams;
use std::fmt::Write as _;
use std::time::Instant;

#[path = "../benches/grown/mod.rs"]
mod grown;
use grown::grown;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let steps: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(200_000);
    let (mut ac, inputs) = grown(100);
    if let Some(path) = args.get(2) {
        let net = ac.net();
        let mut text = String::new();
        for i in 0..net.len() {
            let row: Vec<String> = net.centre(i).iter().map(|c| format!("{c:e}")).collect();
            writeln!(text, "c {}", row.join(" ")).expect("string");
        }
        for x in &inputs {
            let a = net.activate(x).expect("8 inputs");
            let row: Vec<String> = x.iter().map(|c| format!("{c:e}")).collect();
            writeln!(text, "x {} {} {}", a.bmu, a.second, row.join(" ")).expect("string");
        }
        std::fs::write(path, text).expect("write the dump file");
    }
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
    let net = ac.net();
    let hood: usize = inputs
        .iter()
        .map(|x| net.activate(x).expect("8 inputs").weights.len())
        .sum();
    println!(
        "units {} steps {steps} seconds {s:.3} (checksum {sum:.3})",
        net.len()
    );
    println!(
        "mean neighbourhood {:.3}",
        hood as f64 / inputs.len() as f64
    );
    println!("us per step {:.3}", 1e6 * s / steps as f64);
}
