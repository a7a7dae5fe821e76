//! XCS in Woods1 / Woods2 (Wilson's protocol, as `scenarios/woods*.toml`),
//! one JSON line per seed: mean steps to food over the last 500 exploit
//! problems, the optimum, and problem pairs per thread-CPU second.
//!
//! ```text
//! cargo run --release -p armyant-xcs --example woods_bench -- woods2 4000 1 2 3
//! ```
//!
//! Environment: `XCS_NO_SUBSUMPTION=1` switches both subsumptions off,
//! `XCS_UNIFORM=1` uses uniform crossover (experiments on the settings).

use armyant_core::SeedStreams;
use armyant_envs::woods::Woods;
use armyant_xcs::cpu::thread_cpu_seconds;
use armyant_xcs::protocol::{MultiStepOptions, run_multi_step};
use armyant_xcs::{Xcs, XcsParams};
use std::process::ExitCode;

#[path = "../tests/tasks/mod.rs"]
mod tasks;
use tasks::W;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let map = args.first().cloned().unwrap_or_else(|| "woods2".into());
    let Some(pairs) = args.get(1).map_or(Some(4000), |s| s.parse::<usize>().ok()) else {
        eprintln!("usage: woods_bench [woods1|woods2] [PAIRS] [SEED ...]");
        return ExitCode::from(2);
    };
    let seeds: Vec<u64> = if args.len() > 2 {
        match args[2..].iter().map(|s| s.parse()).collect() {
            Ok(v) => v,
            Err(_) => {
                eprintln!("usage: woods_bench [woods1|woods2] [PAIRS] [SEED ...]");
                return ExitCode::from(2);
            }
        }
    } else {
        vec![1]
    };
    for seed in seeds {
        let woods = match Woods::builtin(&map) {
            Ok(w) => w,
            Err(e) => {
                eprintln!("woods_bench: {e}");
                return ExitCode::from(2);
            }
        };
        let optimum = woods.optimal_mean_steps();
        let params = XcsParams {
            n: 800,
            p_hash: 0.5,
            gamma: 0.71,
            do_ga_subsumption: std::env::var_os("XCS_NO_SUBSUMPTION").is_none(),
            do_action_set_subsumption: std::env::var_os("XCS_NO_SUBSUMPTION").is_none(),
            crossover: if std::env::var_os("XCS_UNIFORM").is_some() {
                armyant_xcs::Crossover::Uniform
            } else {
                armyant_xcs::Crossover::TwoPoint
            },
            ..XcsParams::default()
        };
        let mut xcs = Xcs::new(params, 24, 8).expect("valid parameters");
        let s = SeedStreams::new(seed);
        let (mut env, mut rng) = (s.stream("env"), s.stream("xcs"));
        let opts = MultiStepOptions {
            problems: pairs,
            max_steps: 50,
            window: 500,
            sample_every: 500,
            stop_within: None,
        };
        let c0 = thread_cpu_seconds().unwrap_or(f64::NAN);
        let run = run_multi_step(&mut xcs, &mut W(woods), &opts, &mut env, &mut rng)
            .expect("the protocol calls XCS in order");
        let cpu = thread_cpu_seconds().unwrap_or(f64::NAN) - c0;
        println!(
            "{{\"map\": \"{map}\", \"seed\": {seed}, \"pairs\": {}, \"mean_steps_last500\": {:.4}, \
             \"optimum\": {optimum:.4}, \"macro\": {}, \"pairs_per_cpu_s\": {:.0}}}",
            run.problems_run,
            run.mean_steps_last_window,
            xcs.macro_size(),
            run.problems_run as f64 / cpu
        );
    }
    ExitCode::SUCCESS
}
