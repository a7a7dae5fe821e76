//! Runs of the `[qprs]` family (SPEC §2.3): interpolated Q (QPRS) against
//! plain quantised Q at the same grid on cart-pole with Gymnasium
//! `CartPole-v1` dynamics ([`armyant_envs::cartpole`]).
//!
//! Per seed, each learner ([`GridQ`] with [`Representation::Interpolated`]
//! or [`Representation::Quantised`], otherwise identical settings) trains
//! for `scenario.trials` episodes, exploring. An episode ends when the cart
//! leaves the track or the pole passes 12° (a terminal update) or after
//! `max_steps` steps (a truncation: the last update bootstraps). The
//! *criterion* is met at the first episode that completes a run of
//! `criterion_streak` consecutive training episodes each lasting
//! `max_steps`; `episodes_to_criterion` is that episode's 1-based number.
//! After training, `test_episodes` greedy episodes run with learning off.
//!
//! Randomness: `SeedStreams::new(seed).child("rep-<r>")`, stream `env`
//! (start states: both learners of a seed face the same sequence of starts)
//! and `<learner>/learner` (exploration and discovery), with `<learner>` =
//! `qprs` or `quantized_q`. Seeds run in parallel; the record
//! does not depend on the thread count.

use crate::recorded::{Recorded, doc_table};
use crate::run::{ExperimentError, RunCtx, run_seed};
use crate::stats::{mean, median};
use armyant_core::{Environment, Real, SeedStreams};
use armyant_envs::cartpole::{CartPole, CartPoleParams, CartPoleReward, Push};
use armyant_lcs::qprs::{GridAxis, GridQ, QprsParams, Representation};
use armyant_lcs::{QConvention, Selection};
use armyant_plot::{LearningCurve, PlotError, Series};
use armyant_scenario::Scenario;
use armyant_scenario::family::qprs::{QprsConfig, QprsExploration, QprsPayoff};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

family_run!(QprsConfig => QprsRecord);

/// The two learners, in record order, with their metric prefixes.
pub const LEARNERS: [(&str, Representation); 2] = [
    ("qprs", Representation::Interpolated),
    ("quantized_q", Representation::Quantised),
];

/// Episodes averaged per point of the learning curve.
const CURVE_WINDOW: usize = 20;

/// One learner's run on one seed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LearnerRun {
    /// Steps of each training episode, in order.
    pub episode_steps: Vec<u32>,
    /// The 1-based episode at which the criterion was met, if it was.
    pub episodes_to_criterion: Option<usize>,
    /// Steps of each greedy test episode after training.
    pub test_steps: Vec<u32>,
    /// (node, action) rules discovered by the end.
    pub rules: usize,
    /// All (node, action) pairs of the grid.
    pub pairs: usize,
}

/// One seed's two runs.
#[derive(Debug, Clone, PartialEq)]
pub struct QprsRep {
    /// Interpolated, then quantised (the order of [`LEARNERS`]).
    pub runs: [LearnerRun; 2],
}

/// What a `[qprs]` run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct QprsRecord {
    /// Per seed, in order.
    pub reps: Vec<QprsRep>,
    /// Training episodes per learner per seed.
    pub episodes: usize,
    /// Truncation length.
    pub max_steps: usize,
    /// Consecutive full-length episodes of the criterion.
    pub criterion_streak: usize,
}

fn params(config: &QprsConfig, representation: Representation) -> QprsParams {
    let convention = match config.payoff {
        QprsPayoff::Gymnasium => QConvention::Reward,
        _ => QConvention::Cost,
    };
    QprsParams {
        alpha: config.alpha,
        gamma: config.gamma,
        convention,
        selection: match config.exploration {
            QprsExploration::EpsilonGreedy(epsilon) => Selection::EpsilonGreedy { epsilon },
            QprsExploration::Boltzmann(temperature) => Selection::Boltzmann { temperature },
        },
        initial_q: config.initial_q,
        representation,
    }
}

/// The learner's payoff after a step to `s` (reward convention; the cost
/// payoffs are negated costs).
fn payoff(config: &QprsConfig, s: [Real; 4], force: Real, failed: bool) -> Real {
    match &config.payoff {
        QprsPayoff::Failure => {
            if failed {
                -1.0
            } else {
                0.0
            }
        }
        QprsPayoff::Gymnasium => 1.0,
        QprsPayoff::Quadratic {
            state_weights,
            force_weight,
            failure_cost,
        } => {
            let quad: Real = s.iter().zip(state_weights).map(|(x, w)| w * x * x).sum();
            let fail = if failed { *failure_cost } else { 0.0 };
            -(quad + force_weight * force * force + fail)
        }
    }
}

/// Runs one episode; returns its length.
fn episode(
    config: &QprsConfig,
    env: &mut CartPole,
    q: &mut GridQ,
    explore: bool,
    env_rng: &mut armyant_core::Rng,
    rng: &mut armyant_core::Rng,
) -> u32 {
    let mut s = env.reset(env_rng).to_array();
    loop {
        let a = q.act(&s, explore, rng);
        let push = Push::from_index(a);
        let out = env.step(&push, env_rng);
        s = out.observation.to_array();
        let force = push.force(env.params().force_mag);
        q.reward(payoff(config, s, force, env.terminated()), rng);
        if env.terminated() {
            q.end_episode(rng);
            break;
        }
        if out.done() {
            q.truncate(&s);
            break;
        }
    }
    env.steps()
}

/// Trains and tests one learner on one seed.
pub(crate) fn run_learner(
    config: &QprsConfig,
    representation: Representation,
    episodes: usize,
    streams: &SeedStreams,
    name: &str,
) -> Result<LearnerRun, ExperimentError> {
    let axes = config
        .nodes
        .iter()
        .zip(config.bounds)
        .map(|(&nodes, b)| GridAxis {
            min: -b,
            max: b,
            nodes,
        })
        .collect();
    let mut q = GridQ::new(axes, 2, params(config, representation))?;
    let mut env = CartPole::new(CartPoleParams {
        // Saturates rather than wraps (a wrapped 2^32 would be refused as 0).
        max_steps: Some(u32::try_from(config.max_steps).unwrap_or(u32::MAX)),
        reward: CartPoleReward::Gymnasium,
        ..CartPoleParams::default()
    })
    .expect("default cart-pole settings with max_steps >= 1 are valid");
    let mut env_rng = streams.stream("env");
    let mut rng = streams.stream(&format!("{name}/learner"));
    let mut episode_steps = Vec::with_capacity(episodes);
    let (mut streak, mut reached) = (0, None);
    for e in 0..episodes {
        let steps = episode(config, &mut env, &mut q, true, &mut env_rng, &mut rng);
        episode_steps.push(steps);
        streak = if steps as usize >= config.max_steps {
            streak + 1
        } else {
            0
        };
        if streak >= config.criterion_streak && reached.is_none() {
            reached = Some(e + 1);
        }
    }
    q.set_learning(false);
    let test_steps = (0..config.test_episodes)
        .map(|_| episode(config, &mut env, &mut q, false, &mut env_rng, &mut rng))
        .collect();
    Ok(LearnerRun {
        episode_steps,
        episodes_to_criterion: reached,
        test_steps,
        rules: q.rules(),
        pairs: q.nodes() * q.action_count(),
    })
}

/// Runs a `[qprs]` scenario.
pub fn run(ctx: &RunCtx<'_>, config: &QprsConfig) -> Result<QprsRecord, ExperimentError> {
    let (scenario, opts) = (ctx.scenario, ctx.opts);
    let streams = SeedStreams::new(run_seed(scenario, opts));
    let jobs: Vec<(usize, usize)> = (0..scenario.seeds)
        .flat_map(|r| (0..LEARNERS.len()).map(move |l| (r, l)))
        .collect();
    let runs = ctx.par_map(&jobs, |&(r, l)| {
        let (name, rep) = LEARNERS[l];
        run_learner(
            config,
            rep,
            scenario.trials,
            &streams.child(&format!("rep-{r}")),
            name,
        )
    })?;
    let mut it = runs.into_iter();
    let mut reps = Vec::with_capacity(scenario.seeds);
    while let (Some(a), Some(b)) = (it.next(), it.next()) {
        reps.push(QprsRep { runs: [a, b] });
    }
    Ok(QprsRecord {
        reps,
        episodes: scenario.trials,
        max_steps: config.max_steps,
        criterion_streak: config.criterion_streak,
    })
}

impl QprsRecord {
    /// Episodes to criterion of learner `l` per seed, a seed that never met
    /// it counted as `episodes + 1` (a lower bound on its true value).
    pub fn censored_episodes(&self, l: usize) -> Vec<Real> {
        self.reps
            .iter()
            .map(|r| r.runs[l].episodes_to_criterion.unwrap_or(self.episodes + 1) as Real)
            .collect()
    }

    fn curve(&self, l: usize) -> Series {
        let (mut x, mut m, mut sd) = (Vec::new(), Vec::new(), Vec::new());
        let mut start = 0;
        while start < self.episodes {
            let end = (start + CURVE_WINDOW).min(self.episodes);
            let per: Vec<Real> = self
                .reps
                .iter()
                .map(|r| {
                    mean(
                        r.runs[l].episode_steps[start..end]
                            .iter()
                            .map(|&s| Real::from(s)),
                    )
                })
                .collect();
            let mu = mean(per.iter().copied());
            x.push(end as Real);
            m.push(mu);
            sd.push(mean(per.iter().map(|v| (v - mu).powi(2))).sqrt());
            start = end;
        }
        Series {
            name: format!(
                "{} (mean ± sd over {} seeds)",
                LEARNERS[l].0,
                self.reps.len()
            ),
            x,
            mean: m,
            sd: Some(sd),
        }
    }

    fn reached_curve(&self, l: usize) -> Series {
        let n = self.reps.len().max(1) as Real;
        let x: Vec<Real> = (1..=self.episodes).map(|e| e as Real).collect();
        let mean = x
            .iter()
            .map(|&e| {
                self.reps
                    .iter()
                    .filter(|r| {
                        r.runs[l]
                            .episodes_to_criterion
                            .is_some_and(|c| c as Real <= e)
                    })
                    .count() as Real
                    / n
            })
            .collect();
        Series {
            name: LEARNERS[l].0.to_string(),
            x,
            mean,
            sd: None,
        }
    }
}

/// What each metric of a [`QprsRecord`] means: `metric | meaning`, one a line.
const QPRS_RECORD_DOCS: &str = r#"
episodes_to_criterion_median | median over seeds of the 1-based training episode completing the first run of criterion_streak consecutive episodes of max_steps steps; a seed that never met it counts as trials + 1
seeds_reaching_criterion | seeds that met the criterion within the training episodes
final_mean_steps | mean over seeds of the mean length of the last 100 training (exploring) episodes
test_mean_steps | mean length of the greedy test episodes after training, learning off
rules_discovered_fraction | mean share of the grid's (node, action) pairs that rule discovery created
"#;

impl Recorded for QprsRecord {
    fn summary(&self) -> BTreeMap<String, Real> {
        let mut s = BTreeMap::new();
        let seeds = self.reps.len().max(1) as Real;
        for (l, (name, _)) in LEARNERS.iter().enumerate() {
            let runs = || self.reps.iter().map(move |r| &r.runs[l]);
            let put = |s: &mut BTreeMap<String, Real>, k: &str, v: Real| {
                if v.is_finite() {
                    s.insert(format!("{name}.{k}"), v);
                }
            };
            put(
                &mut s,
                "episodes_to_criterion_median",
                median(self.censored_episodes(l)),
            );
            put(
                &mut s,
                "seeds_reaching_criterion",
                runs().filter(|r| r.episodes_to_criterion.is_some()).count() as Real,
            );
            put(
                &mut s,
                "final_mean_steps",
                mean(runs().map(|r| {
                    let k = r.episode_steps.len().min(100);
                    mean(
                        r.episode_steps[r.episode_steps.len() - k..]
                            .iter()
                            .map(|&x| Real::from(x)),
                    )
                })),
            );
            put(
                &mut s,
                "test_mean_steps",
                mean(runs().flat_map(|r| r.test_steps.iter().map(|&x| Real::from(x)))),
            );
            put(
                &mut s,
                "rules_discovered_fraction",
                runs()
                    .map(|r| r.rules as Real / r.pairs.max(1) as Real)
                    .sum::<Real>()
                    / seeds,
            );
        }
        s
    }

    fn metric_docs(&self) -> Vec<(&'static str, &'static str)> {
        doc_table(QPRS_RECORD_DOCS)
    }

    fn info(&self) -> serde_json::Value {
        serde_json::json!({
            "task": "cartpole",
            "learners": LEARNERS.iter().map(|l| l.0).collect::<Vec<_>>(),
            "episodes_per_learner": self.episodes,
            "max_steps": self.max_steps,
            "criterion": format!("{} consecutive training episodes of {} steps", self.criterion_streak, self.max_steps),
            "episodes_to_criterion": LEARNERS.iter().enumerate().map(|(l, (name, _))| {
                (name.to_string(), self.reps.iter().map(|r| r.runs[l].episodes_to_criterion).collect::<Vec<_>>())
            }).collect::<BTreeMap<_, _>>(),
        })
    }

    fn files(&self) -> Vec<(String, Vec<u8>)> {
        let mut csv = String::from("rep,learner,episode,steps\n");
        let mut crit =
            String::from("rep,learner,episodes_to_criterion,rules,pairs,test_mean_steps\n");
        for (r, rep) in self.reps.iter().enumerate() {
            for (l, run) in rep.runs.iter().enumerate() {
                let name = LEARNERS[l].0;
                for (e, s) in run.episode_steps.iter().enumerate() {
                    let _ = writeln!(csv, "{r},{name},{},{s}", e + 1);
                }
                let _ = writeln!(
                    crit,
                    "{r},{name},{},{},{},{}",
                    run.episodes_to_criterion
                        .map_or(String::new(), |e| e.to_string()),
                    run.rules,
                    run.pairs,
                    mean(run.test_steps.iter().map(|&x| Real::from(x)))
                );
            }
        }
        vec![
            ("episodes.csv".into(), csv.into_bytes()),
            ("criterion.csv".into(), crit.into_bytes()),
        ]
    }

    fn render(&self, _scenario: &Scenario, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let mut out = armyant_plot::learning_curve(
            &LearningCurve {
                title: format!(
                    "Cart-pole: seeds that met the criterion ({} × {} steps)",
                    self.criterion_streak, self.max_steps
                ),
                x_label: "training episode".into(),
                y_label: "share of seeds".into(),
                series: (0..LEARNERS.len()).map(|l| self.reached_curve(l)).collect(),
            },
            dir,
            "episodes_to_criterion",
        )?;
        out.extend(armyant_plot::learning_curve(
            &LearningCurve {
                title: format!("Cart-pole episode length ({CURVE_WINDOW}-episode means)"),
                x_label: "training episode".into(),
                y_label: "steps per episode".into(),
                series: (0..LEARNERS.len()).map(|l| self.curve(l)).collect(),
            },
            dir,
            "episode_steps",
        )?);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMOKE: &str = "[scenario]\nname = \"q\"\nseeds = 2\ntrials = 30\n\n[qprs]\nmax_steps = 60\ncriterion_streak = 2\ntest_episodes = 2\n";

    fn record(threads: usize) -> QprsRecord {
        crate::family::test_support::run_of!(SMOKE, Qprs, threads, run)
    }

    #[test]
    fn a_smoke_run_trains_both_learners_and_is_thread_independent() {
        let r = record(1);
        assert_eq!(r.reps.len(), 2);
        for rep in &r.reps {
            for run in &rep.runs {
                assert_eq!(run.episode_steps.len(), 30);
                assert!(run.episode_steps.iter().all(|&s| (1..=60).contains(&s)));
                assert_eq!(run.test_steps.len(), 2);
                assert!(run.rules > 0 && run.rules <= run.pairs);
                assert_eq!(run.pairs, 5 * 5 * 7 * 7 * 2);
                if let Some(e) = run.episodes_to_criterion {
                    assert!(run.episode_steps[e - 2..e].iter().all(|&s| s == 60));
                }
            }
            // The two representations learn differently.
            assert_ne!(rep.runs[0].episode_steps, rep.runs[1].episode_steps);
        }
        let s = r.summary();
        assert!(s.contains_key("qprs.episodes_to_criterion_median"), "{s:?}");
        assert!(
            s.contains_key("quantized_q.episodes_to_criterion_median"),
            "{s:?}"
        );
        assert_eq!(r.files(), record(2).files());
        let dir = tempfile::tempdir().unwrap();
        let sc = crate::family::test_support::scenario(SMOKE);
        assert_eq!(r.render(&sc, dir.path()).unwrap().len(), 4);
    }

    #[test]
    fn a_seed_that_never_meets_the_criterion_counts_as_trials_plus_one() {
        let mut r = record(1);
        for rep in &mut r.reps {
            rep.runs[1].episodes_to_criterion = None;
        }
        assert_eq!(r.censored_episodes(1), vec![31.0, 31.0]);
        assert_eq!(r.summary()["quantized_q.seeds_reaching_criterion"], 0.0);
    }
}
