//! The problem of `shared/baselines/bench_vdp.py` (N fully coupled van der
//! Pol oscillators, λ_ij = K/(N − 1), K = 0.5, t ∈ [0, 100]) integrated by
//! armyant's RK4 at each step size given, one thread: prints one JSON line
//! per step size with the best wall time of `REPS` runs and every x_i(T),
//! for `bench/heartbeat_accuracy.py` to compare with scipy at equal
//! accuracy.
//!
//! `cargo run --release -p armyant-heartbeat --example vdp_accuracy -- N REPS DT...`

use armyant_heartbeat::{CouplingForm, Network, NetworkParams, Topology};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: vdp_accuracy N REPS DT...";
    let n: usize = args.first().and_then(|a| a.parse().ok()).expect(usage);
    let reps: usize = args.get(1).and_then(|a| a.parse().ok()).expect(usage);
    let dts: Vec<f64> = args[2..].iter().filter_map(|a| a.parse().ok()).collect();
    let w2: Vec<f64> = (0..n)
        .map(|i| 1.2 + 0.2 * ((i as f64 * 0.618_033_988_749_894_9) % 1.0))
        .collect();
    let x0: Vec<f64> = (0..n).map(|i| 2.0 * (i as f64 + 1.0).sin()).collect();
    let v0: Vec<f64> = (0..n).map(|i| (2.0 * i as f64 + 1.0).cos()).collect();
    let params = NetworkParams::new(w2, Topology::Full { lambda: 0.5 }, CouplingForm::Normalised);
    for dt in dts {
        let steps = (100.0 / dt).round() as usize;
        let mut best = f64::INFINITY;
        let mut x_end = Vec::new();
        for _ in 0..reps.max(1) {
            let mut net = Network::new(params.clone(), &x0).expect("non-empty");
            net.set_velocities(&v0);
            let t0 = Instant::now();
            for _ in 0..steps {
                net.step(dt);
            }
            best = best.min(t0.elapsed().as_secs_f64());
            x_end = net.x().to_vec();
        }
        let xs: Vec<String> = x_end.iter().map(|x| format!("{x:e}")).collect();
        println!(
            "{{\"dt\": {dt}, \"steps\": {steps}, \"wall\": {best}, \"x\": [{}]}}",
            xs.join(", ")
        );
    }
}
