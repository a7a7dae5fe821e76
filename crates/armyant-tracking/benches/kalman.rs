//! Kalman predict + update per second (the tracking line's inner step), and
//! one timing-model time line. The Python side-by-side is
//! `bench/kalman_ratio.sh`.

use armyant_tracking::{ConstantVelocity, TimingParams, simulate};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix4, Vector2, Vector4};
use std::hint::black_box;

fn kalman(c: &mut Criterion) {
    let mut g = c.benchmark_group("kalman");
    g.throughput(Throughput::Elements(1000));
    g.bench_function("predict_update_x1000", |b| {
        let zs: Vec<Vector2<f64>> = (1..=1000)
            .map(|k| {
                let t = k as f64 * 0.04;
                Vector2::new(0.5 + 0.3 * t, 0.2 - 0.1 * t)
            })
            .collect();
        b.iter(|| {
            let mut kf = ConstantVelocity::new(
                Vector4::zeros(),
                Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, 10.0, 10.0)),
                1.0,
                1e-4,
            );
            for z in &zs {
                kf.predict(black_box(0.04));
                kf.update(black_box(*z));
            }
            kf.x
        })
    });
    g.finish();
}

fn timeline(c: &mut Criterion) {
    let p = TimingParams::seed_workcell();
    c.bench_function("timing/seed_workcell_600_frames", |b| {
        b.iter(|| simulate(black_box(&p), 600, || p.u).images.len())
    });
}

criterion_group!(benches, kalman, timeline);
criterion_main!(benches);
