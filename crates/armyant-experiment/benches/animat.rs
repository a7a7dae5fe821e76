//! The whole animat loop: sense → classifier-system cycle → act → payoff,
//! in execution cycles per second (one cycle = one robot step).

use armyant_core::{Controller, Environment, SeedStreams};
use armyant_envs::animat::Animat;
use armyant_experiment::controllers::AnimatController;
use armyant_scenario::{EnvironmentConfig, load_str};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

const STEPS: u64 = 10_000;

fn animat_loop(c: &mut Criterion) {
    let text = include_str!("../../../scenarios/animat.toml");
    let scenario = load_str(text, "animat.toml", std::path::Path::new("."), &[])
        .expect("the shipped scenario loads")
        .scenario;
    let trials = scenario.trials_config().expect("a trial scenario");
    let EnvironmentConfig::Animat { map, params } = &trials.environment;
    let mut group = c.benchmark_group("animat_cycles");
    group.sample_size(20);
    group.measurement_time(std::time::Duration::from_secs(3));
    group.throughput(Throughput::Elements(STEPS));
    for cfg in &trials.controllers {
        group.bench_function(cfg.name.as_str(), |b| {
            b.iter(|| {
                let streams = SeedStreams::new(1);
                let mut env_rng = streams.stream("env");
                let mut rng = streams.stream("controller");
                let mut init = streams.stream("init");
                let mut env = Animat::new(params.clone(), map.clone()).expect("map builds");
                let mut ctl =
                    AnimatController::build(&cfg.name, &cfg.kind, &mut init).expect("builds");
                let mut obs = env.reset(&mut env_rng);
                for _ in 0..STEPS {
                    let a = ctl.act(&obs, &mut rng);
                    let out = env.step(&a, &mut env_rng);
                    ctl.reinforce(out.payoff, &mut rng);
                    obs = if out.done() {
                        ctl.end_trial();
                        env.reset(&mut env_rng)
                    } else {
                        out.observation
                    };
                }
                black_box(env.steps())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, animat_loop);
criterion_main!(benches);
