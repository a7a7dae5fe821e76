//! Repetitions × controllers, in parallel, deterministic.

use crate::controllers::{AnimatController, BuildError};
use crate::record::{FinalRules, RunRecord, TrajectoryRecord, TrialRow};
use crate::result::RunResult;
use armyant_core::{Controller, Environment, SeedStreams};
use armyant_envs::animat::{Animat, AnimatError};
use armyant_scenario::{EnvironmentConfig, Family, Scenario, TrialsConfig};
use rayon::prelude::*;

/// How to run (not what: that is the scenario).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Replaces the scenario's run seed.
    pub seed: Option<u64>,
    /// Worker threads; `None` uses every core. The result does not depend on it.
    pub threads: Option<usize>,
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The environment could not be built from the scenario.
    #[error("cannot build the environment: {0}")]
    Environment(#[from] AnimatError),
    /// A controller could not be built.
    #[error(transparent)]
    Controller(#[from] BuildError),
    /// XCS or its task refused the settings, or XCS was driven out of
    /// order (a bug: the scenario loader checks the settings with the same
    /// engine and tasks).
    #[error("xcs: {0}")]
    Xcs(String),
    /// A distributed module composition lost its transport.
    #[error("module composition failed: {0}")]
    Composition(String),
    /// The worker pool could not start.
    #[error("cannot start {threads} worker threads: {reason}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The reason.
        reason: String,
    },
}

/// One job's output.
struct JobOutput {
    rows: Vec<TrialRow>,
    paths: Vec<TrajectoryRecord>,
    rules: Option<FinalRules>,
}

/// The run seed in force.
pub fn run_seed(scenario: &Scenario, opts: &RunOptions) -> u64 {
    opts.seed.unwrap_or(scenario.seed)
}

/// Runs a scenario of any family.
pub fn run(
    scenario: &Scenario,
    opts: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunResult, ExperimentError> {
    Ok(match &scenario.family {
        Family::Trials(t) => RunResult::Trials(run_trials(scenario, t, opts, progress)?),
        Family::Heartbeat(h) => {
            RunResult::Heartbeat(crate::family::heartbeat::run(scenario, h, opts, progress)?)
        }
        Family::Tracking(t) => {
            RunResult::Tracking(crate::family::tracking::run(scenario, t, opts, progress)?)
        }
        Family::Dcs(d) => RunResult::Dcs(crate::family::dcs::run(scenario, d, opts, progress)?),
        Family::Navigation(n) => {
            RunResult::Navigation(crate::family::navigation::run(scenario, n, opts, progress)?)
        }
        Family::Xcs(f) => RunResult::Xcs(crate::family::xcs::run(scenario, f, opts, progress)?),
        Family::Qprs(f) => RunResult::Qprs(crate::family::qprs::run(scenario, f, opts, progress)?),
        Family::Dlcs(f) => RunResult::Dlcs(crate::family::dlcs::run(scenario, f, opts, progress)?),
        Family::Docking(f) => {
            RunResult::Docking(crate::family::docking::run(scenario, f, opts, progress)?)
        }
    })
}

/// How many progress steps [`run`] reports for a scenario.
pub fn jobs(scenario: &Scenario) -> usize {
    match &scenario.family {
        Family::Trials(t) => t.controllers.len() * scenario.seeds,
        _ => scenario.seeds,
    }
}

/// Runs `work` on a pool of `threads` workers when given, else on rayon's
/// global pool.
pub fn in_pool<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> Result<T, ExperimentError> + Send,
) -> Result<T, ExperimentError> {
    match threads {
        Some(threads) => rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| ExperimentError::Threads {
                threads,
                reason: e.to_string(),
            })?
            .install(work),
        None => work(),
    }
}

/// Maps `f` over `items` in parallel — on `threads` workers when given, else
/// on rayon's global pool — keeping the input order, so the result does not
/// depend on the thread count. `progress(done, items.len())` is called after
/// each item, from worker threads. The first error wins.
pub fn par_map<T: Sync, R: Send>(
    threads: Option<usize>,
    items: &[T],
    progress: &(dyn Fn(usize, usize) + Sync),
    f: impl Fn(&T) -> Result<R, ExperimentError> + Sync + Send,
) -> Result<Vec<R>, ExperimentError> {
    let total = items.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    in_pool(threads, || {
        items
            .par_iter()
            .map(|item| {
                let out = f(item);
                progress(
                    done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                    total,
                );
                out
            })
            .collect()
    })
}

/// Runs every controller for every repetition of a trial-based scenario. `progress(done, total)` is
/// called after each finished job, from worker threads.
///
/// Repetition `r` draws from `SeedStreams::new(seed).child("rep-r")`:
/// stream `env` (start poses: the same for every controller, so they face
/// the same trials), `init/<controller>` (random initial rules) and
/// `controller/<controller>` (stochastic choices).
pub fn run_trials(
    scenario: &Scenario,
    trials: &TrialsConfig,
    opts: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunRecord, ExperimentError> {
    let seed = run_seed(scenario, opts);
    let jobs: Vec<(usize, usize)> = (0..trials.controllers.len())
        .flat_map(|c| (0..scenario.seeds).map(move |r| (c, r)))
        .collect();
    let outputs = par_map(opts.threads, &jobs, progress, |&(c, r)| {
        run_job(scenario, trials, seed, c, r)
    })?;
    let mut record = RunRecord {
        controllers: trials.controllers.iter().map(|c| c.name.clone()).collect(),
        trials: scenario.trials,
        ..Default::default()
    };
    for o in outputs {
        record.rows.extend(o.rows);
        record.trajectories.extend(o.paths);
        record.rules.extend(o.rules);
    }
    Ok(record)
}

fn run_job(
    scenario: &Scenario,
    trials: &TrialsConfig,
    seed: u64,
    c: usize,
    rep: usize,
) -> Result<JobOutput, ExperimentError> {
    let cfg = &trials.controllers[c];
    let streams = SeedStreams::new(seed).child(&format!("rep-{rep}"));
    let mut env_rng = streams.stream("env");
    let mut init_rng = streams.stream(&format!("init/{}", cfg.name));
    let mut rng = streams.stream(&format!("controller/{}", cfg.name));
    let EnvironmentConfig::Animat { map, params } = &trials.environment;
    let mut env = Animat::new(params.clone(), map.clone())?;
    let mut controller = AnimatController::build(&cfg.name, &cfg.kind, &mut init_rng)?;
    let record_paths = rep < scenario.trajectory_reps;
    let mut rows = Vec::with_capacity(scenario.trials);
    let mut paths = Vec::new();
    for trial in 0..scenario.trials {
        let mut obs = env.reset(&mut env_rng);
        let keep = record_paths && (trial == 0 || trial + 1 == scenario.trials);
        let mut points = Vec::new();
        if keep {
            points.push((env.pose().x, env.pose().y));
        }
        let mut payoff = 0.0;
        loop {
            let action = controller.act(&obs, &mut rng);
            let out = env.step(&action, &mut env_rng);
            controller.reinforce(out.payoff, &mut rng);
            payoff += out.payoff;
            if keep {
                points.push((env.pose().x, env.pose().y));
            }
            obs = out.observation;
            if out.done() {
                break;
            }
        }
        controller.end_trial();
        rows.push(TrialRow {
            controller: cfg.name.clone(),
            rep,
            trial,
            steps: env.steps(),
            reached_goal: env.reached_goal(),
            crashes: env.crashes(),
            payoff,
        });
        if keep {
            paths.push(TrajectoryRecord {
                controller: cfg.name.clone(),
                rep,
                trial,
                reached_goal: env.reached_goal(),
                points,
            });
        }
    }
    let rules = controller.rules().map(|rules| FinalRules {
        controller: cfg.name.clone(),
        rep,
        distinct: controller.distinct_rules().unwrap_or(0),
        rules,
    });
    Ok(JobOutput { rows, paths, rules })
}
