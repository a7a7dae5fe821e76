//! Agent-steps (random wheel speeds → kinematics → collision rejection → 8
//! noisy sonar rays) on the anchors scene, for N = 100 and N = 10,000.
//! Throughput is in robots per env-step, so criterion reports agent-steps/s.

use armyant_sim::scenes::AnchorsRun;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn anchors(c: &mut Criterion) {
    let mut group = c.benchmark_group("anchors_scene");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(300));
    group.measurement_time(Duration::from_secs(1));
    for n in [100usize, 10_000] {
        let mut run = AnchorsRun::new(n, 0);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(format!("agent_steps/N={n}"), |b| {
            b.iter(|| black_box(run.step()))
        });
    }
    group.finish();
}

criterion_group!(benches, anchors);
criterion_main!(benches);
