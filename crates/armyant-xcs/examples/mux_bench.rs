//! XCS on the k-bit multiplexer, Wilson's protocol, timed in thread CPU
//! seconds, one JSON line per seed (the armyant side of
//! `bench/xcsf_ratio.sh`).
//!
//! ```text
//! cargo run --release -p armyant-xcs --example mux_bench -- \
//!     --bits 11 --n 800 --phash 0.33 --problems 100000 --seeds 1 2 3 \
//!     [--select roulette|tournament] [--tau 0.4] [--stop-after 0] [--err-reduction 1]
//!     [--crossover two-point|uniform] [--prediction-first] [--mu 0.04]
//! ```
//!
//! One pair = one explore + one exploit problem. `pairs_per_cpu_s` counts
//! all pairs run over the CPU time of the run; `first_100_w1000` is the
//! explore count at which the last 1000 exploit problems were all right.
//!
//! What is timed matches the xcsf side (`bench_xcsf_mux.py`, which draws each
//! block's problems with numpy before starting its clock): every problem is
//! drawn from the `"env"` stream before the clock starts, in the order the
//! run takes them, and the timed run replays them ([`Replay`]), so the clock
//! covers action selection, reward, learning, the GA and the accuracy
//! windows, not problem generation. The results are those of drawing the
//! problems as the run goes.

use armyant_core::SeedStreams;
use armyant_envs::multiplexer::Multiplexer;
use armyant_xcs::cpu::thread_cpu_seconds;
use armyant_xcs::protocol::{SingleStepOptions, SingleStepTask, run_single_step};
use armyant_xcs::{Crossover, GaSelection, Xcs, XcsParams};
use std::collections::HashSet;
use std::process::ExitCode;

#[path = "../tests/tasks/mod.rs"]
mod tasks;
use tasks::Mux;

/// Problems drawn before the clock starts, handed out in order.
struct Replay {
    bits: usize,
    words: usize,
    inputs: Vec<u64>,
    next: usize,
    mux: Multiplexer,
}

impl Replay {
    /// `count` problems of `task`, drawn from `env` as the run would draw them.
    fn draw(mut task: Mux, env: &mut armyant_core::Rng, count: usize) -> Replay {
        let bits = task.input_bits();
        let words = bits.div_ceil(64);
        let mut inputs = vec![0u64; words * count];
        for chunk in inputs.chunks_exact_mut(words) {
            task.sample(env, chunk);
        }
        Replay {
            bits,
            words,
            inputs,
            next: 0,
            mux: task.0,
        }
    }
}

impl SingleStepTask for Replay {
    fn input_bits(&self) -> usize {
        self.bits
    }
    fn sample(&mut self, _: &mut armyant_core::Rng, out: &mut [u64]) {
        let at = self.next * self.words;
        out.copy_from_slice(&self.inputs[at..at + self.words]);
        self.next += 1;
    }
    fn answer(&self, input: &[u64]) -> usize {
        self.mux.answer(input)
    }
}

struct Args {
    bits: usize,
    n: usize,
    phash: f64,
    problems: usize,
    seeds: Vec<u64>,
    select: String,
    tau: f64,
    stop_after: Option<usize>,
    err_reduction: f64,
    uniform: bool,
    error_first: bool,
    mu: f64,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        bits: 6,
        n: 400,
        phash: 0.33,
        problems: 10_000,
        seeds: vec![1],
        select: "roulette".into(),
        tau: 0.4,
        stop_after: None,
        err_reduction: 1.0,
        uniform: false,
        error_first: true,
        mu: 0.04,
    };
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    let val = |i: usize| {
        argv.get(i + 1)
            .cloned()
            .ok_or(format!("{} needs a value", argv[i]))
    };
    while i < argv.len() {
        let flag = argv[i].clone();
        let bad = |e: String| format!("{flag}: {e}");
        match argv[i].as_str() {
            "--bits" => a.bits = val(i)?.parse().map_err(|e| bad(format!("{e}")))?,
            "--n" => a.n = val(i)?.parse().map_err(|e| bad(format!("{e}")))?,
            "--phash" => a.phash = val(i)?.parse().map_err(|e| bad(format!("{e}")))?,
            "--problems" => a.problems = val(i)?.parse().map_err(|e| bad(format!("{e}")))?,
            "--select" => a.select = val(i)?,
            "--tau" => a.tau = val(i)?.parse().map_err(|e| bad(format!("{e}")))?,
            "--err-reduction" => {
                a.err_reduction = val(i)?.parse().map_err(|e| bad(format!("{e}")))?
            }
            "--stop-after" => {
                a.stop_after = Some(val(i)?.parse().map_err(|e| bad(format!("{e}")))?)
            }
            "--crossover" => {
                a.uniform = match val(i)?.as_str() {
                    "uniform" => true,
                    "two-point" => false,
                    other => return Err(bad(format!("{other}: expected uniform or two-point"))),
                }
            }
            "--prediction-first" => {
                a.error_first = false;
                i -= 1;
            }
            "--mu" => a.mu = val(i)?.parse().map_err(|e| bad(format!("{e}")))?,
            "--seeds" => {
                a.seeds.clear();
                while let Some(s) = argv.get(i + 1).filter(|s| !s.starts_with("--")) {
                    a.seeds.push(s.parse().map_err(|e| bad(format!("{e}")))?);
                    i += 1;
                }
                i -= 1;
            }
            other => return Err(format!("unknown argument {other}")),
        }
        i += 2;
    }
    Ok(a)
}

fn main() -> ExitCode {
    let a = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("mux_bench: {e}");
            return ExitCode::from(2);
        }
    };
    let selection = match a.select.as_str() {
        "roulette" => GaSelection::Roulette,
        "tournament" => GaSelection::Tournament { tau: a.tau },
        other => {
            eprintln!("mux_bench: --select {other}: expected roulette or tournament");
            return ExitCode::from(2);
        }
    };
    let params = XcsParams {
        n: a.n,
        p_hash: a.phash,
        selection,
        error_reduction: a.err_reduction,
        error_before_prediction: a.error_first,
        mu: a.mu,
        crossover: if a.uniform {
            Crossover::Uniform
        } else {
            Crossover::TwoPoint
        },
        ..XcsParams::default()
    };
    for &seed in &a.seeds {
        let mux = match Multiplexer::new(a.bits) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("mux_bench: {e}");
                return ExitCode::from(2);
            }
        };
        let optimal = mux.optimal_set();
        let mut xcs = match Xcs::new(params.clone(), a.bits, 2) {
            Ok(x) => x,
            Err(e) => {
                eprintln!("mux_bench: {e}");
                return ExitCode::from(2);
            }
        };
        let streams = SeedStreams::new(seed);
        let (mut env, mut rng) = (streams.stream("env"), streams.stream("xcs"));
        let opts = SingleStepOptions {
            problems: a.problems,
            reward_correct: 1.0,
            reward_wrong: 0.0,
            sample_every: 1000,
            stop_after_100: a.stop_after,
        };
        // Two problems (explore, exploit) per pair, drawn before the clock.
        let mut task = Replay::draw(Mux(mux), &mut env, 2 * a.problems);
        let c0 = thread_cpu_seconds().unwrap_or(f64::NAN);
        let run = match run_single_step(&mut xcs, &mut task, &opts, &mut env, &mut rng) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("mux_bench: {e}");
                return ExitCode::from(1);
            }
        };
        let cpu = thread_cpu_seconds().unwrap_or(f64::NAN) - c0;
        let rules: HashSet<(String, usize)> = xcs
            .classifiers()
            .map(|(c, s)| (c, s.action as usize))
            .collect();
        let pct_o =
            optimal.iter().filter(|o| rules.contains(*o)).count() as f64 / optimal.len() as f64;
        let first = run
            .first_100_w1000
            .map_or("null".to_string(), |t| t.to_string());
        println!(
            "{{\"impl\": \"armyant\", \"n_bits\": {}, \"N\": {}, \"seed\": {seed}, \"select\": \"{}\", \
             \"explore_trials_run\": {}, \"first_explore_w1000_eq100\": {first}, \
             \"final_acc_last1000\": {:.4}, \"final_macro\": {}, \"final_micro\": {}, \
             \"final_distinct_rules\": {}, \"pct_optimal_O\": {pct_o:.3}, \"cpu_s\": {cpu:.3}, \
             \"pairs_per_cpu_s\": {:.0}}}",
            a.bits,
            a.n,
            a.select,
            run.problems_run,
            run.final_accuracy,
            xcs.macro_size(),
            xcs.micro_size(),
            xcs.distinct_rules(),
            run.problems_run as f64 / cpu
        );
    }
    ExitCode::SUCCESS
}
