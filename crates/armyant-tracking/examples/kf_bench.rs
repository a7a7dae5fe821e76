//! The Kalman predict + update loop of `shared/baselines/bench_kf.py`
//! (filterpy), same model and measurements, for `bench/kalman_ratio.sh`.
//!
//! Usage: `cargo run --release -p armyant-tracking --example kf_bench [STEPS] [REPEATS]`

use armyant_tracking::ConstantVelocity;
use nalgebra::{Matrix4, Vector2, Vector4};
use std::hint::black_box;
use std::time::Instant;

/// The baseline's tracking period (40 ms, in seconds).
const DT: f64 = 0.04;

fn meas(k: usize) -> Vector2<f64> {
    let t = k as f64 * DT;
    let kf = k as f64;
    Vector2::new(
        0.5 + 0.3 * t + 0.01 * (7.0 * kf + 0.3).sin(),
        0.2 - 0.1 * t + 0.01 * (5.0 * kf).cos(),
    )
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    // Best of REPEATS (default 3); the bench script asks for 1 per pair.
    let repeats: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
        .max(1);
    let zs: Vec<Vector2<f64>> = (0..steps).map(|k| meas(k + 1)).collect();
    let mut best = f64::INFINITY;
    let mut x = Vector4::zeros();
    for _ in 0..repeats {
        let mut kf = ConstantVelocity::new(
            Vector4::zeros(),
            Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, 10.0, 10.0)),
            1.0,
            1e-4,
        );
        let t0 = Instant::now();
        for z in &zs {
            kf.predict(black_box(DT));
            kf.update(black_box(*z));
        }
        let wall = t0.elapsed().as_secs_f64();
        if wall < best {
            best = wall;
            x = kf.x;
        }
    }
    println!(
        "armyant_ConstantVelocity {steps} steps  {best:.3}s  {:.4e} steps/s  {:.3} us/step  x=[{:.10} {:.10} {:.10} {:.10}]",
        steps as f64 / best,
        1e6 * best / steps as f64,
        x[0],
        x[1],
        x[2],
        x[3]
    );
}
