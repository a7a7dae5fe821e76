//! The problem of `shared/baselines/bench_vdp.py`, timed: N fully coupled
//! van der Pol oscillators, λ_ij = K/(N − 1), K = 0.5, RK4 dt = 0.01 over
//! t ∈ [0, 100]. Prints `N=… osc-steps/s=… x0(T)=…` per N (single thread).
//!
//! `cargo run --release -p armyant-heartbeat --example vdp_bench -- 3 1000 10000 100000`

use armyant_heartbeat::{CouplingForm, Network, NetworkParams, Topology};
use std::time::Instant;

fn main() {
    let ns: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let ns = if ns.is_empty() {
        vec![3, 1_000, 10_000, 100_000]
    } else {
        ns
    };
    for n in ns {
        let w2: Vec<f64> = (0..n)
            .map(|i| 1.2 + 0.2 * ((i as f64 * 0.618_033_988_749_894_9) % 1.0))
            .collect();
        let x0: Vec<f64> = (0..n).map(|i| 2.0 * (i as f64 + 1.0).sin()).collect();
        let v0: Vec<f64> = (0..n).map(|i| (2.0 * i as f64 + 1.0).cos()).collect();
        let params =
            NetworkParams::new(w2, Topology::Full { lambda: 0.5 }, CouplingForm::Normalised);
        let steps = 10_000usize;
        let mut best = f64::INFINITY;
        let mut x_end = 0.0;
        for _ in 0..3 {
            let mut net = Network::new(params.clone(), &x0).expect("non-empty");
            net.set_velocities(&v0);
            let t0 = Instant::now();
            for _ in 0..steps {
                net.step(0.01);
            }
            best = best.min(t0.elapsed().as_secs_f64());
            x_end = net.x()[0];
        }
        println!(
            "armyant_RK4     N={n:6} wall={best:8.3}s steps={steps:6} osc-steps/s={:.3e} x0(T)={x_end:+.6}",
            (n * steps) as f64 / best
        );
    }
}
