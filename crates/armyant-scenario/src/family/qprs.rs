//! The `[qprs]` family (SPEC §2.3): interpolated Q (QPRS) against plain
//! quantised Q at the same grid on cart-pole (Gymnasium `CartPole-v1`
//! dynamics). Each of `scenario.seeds` seeds trains both learners for
//! `scenario.trials` episodes and records the episode at which each first
//! met the criterion: `criterion_streak` consecutive training episodes that
//! each lasted the full `max_steps`. Every key has a default; `resolve`
//! spells every one out.
//!
//! ```toml
//! [qprs]
//! nodes = [5, 5, 7, 7]            # grid nodes on x, ẋ, θ, θ̇
//! bounds = [2.4, 3.0, 0.21, 3.5]  # each axis spans [−bound, bound]
//! alpha = 0.2
//! gamma = 0.99
//! exploration = "epsilon_greedy"  # or "boltzmann" (with `temperature`)
//! epsilon = 0.01
//! payoff = "failure"              # "failure", "gymnasium" or "quadratic"
//! ```

use crate::checks::Ctx;
use crate::error::{ScenarioError, Violation};
use crate::family::FamilySpec;
use crate::wire::ScenarioWire;
use serde::{Deserialize, Serialize};

/// The `[qprs]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QprsWire {
    /// The task: only `"cartpole"` (the default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<String>,
    /// Grid nodes per state variable `[x, ẋ, θ, θ̇]`, each ≥ 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<Vec<i64>>,
    /// Half-range per state variable: axis `i` spans `[−bounds[i], bounds[i]]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<Vec<f64>>,
    /// Learning rate α ∈ (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Discount γ ∈ [0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// `"epsilon_greedy"` or `"boltzmann"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exploration: Option<String>,
    /// ε of ε-greedy exploration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsilon: Option<f64>,
    /// Temperature of Boltzmann exploration (units of Q).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature: Option<f64>,
    /// Q of a newly discovered rule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_q: Option<f64>,
    /// `"failure"` (cost 1 on the failing step, else 0: `pole.c`'s
    /// reinforcement), `"gymnasium"` (+1 per step) or `"quadratic"`
    /// (cost `Σ w_i·s_i² + r·F²` per step plus `failure_cost` on failure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payoff: Option<String>,
    /// Quadratic cost: diagonal state weights `[w_x, w_ẋ, w_θ, w_θ̇]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub state_weights: Option<Vec<f64>>,
    /// Quadratic cost: the weight `r` of the squared force (N⁻²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_weight: Option<f64>,
    /// Quadratic cost: the extra cost of the failing step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure_cost: Option<f64>,
    /// Steps after which an episode is truncated (`CartPole-v1`: 500).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<i64>,
    /// Consecutive full-length training episodes that meet the criterion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub criterion_streak: Option<i64>,
    /// Greedy test episodes (learning off) after training.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub test_episodes: Option<i64>,
}

/// How exploration chooses among actions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QprsExploration {
    /// ε-greedy with this ε.
    EpsilonGreedy(f64),
    /// Boltzmann with this temperature.
    Boltzmann(f64),
}

/// What the cart-pole pays the learners.
#[derive(Debug, Clone, PartialEq)]
pub enum QprsPayoff {
    /// Cost 1 on the failing step, 0 otherwise (Barto, Sutton & Anderson).
    Failure,
    /// Gymnasium's +1 per step.
    Gymnasium,
    /// Optimal-control cost `sᵀ·diag(w)·s + r·F²` per step, plus
    /// `failure_cost` on the failing step.
    Quadratic {
        /// Diagonal state weights `[x, ẋ, θ, θ̇]`.
        state_weights: [f64; 4],
        /// Weight of the squared force.
        force_weight: f64,
        /// Extra cost of failing.
        failure_cost: f64,
    },
}

impl QprsPayoff {
    /// The name as written.
    pub fn name(&self) -> &'static str {
        match self {
            QprsPayoff::Failure => "failure",
            QprsPayoff::Gymnasium => "gymnasium",
            QprsPayoff::Quadratic { .. } => "quadratic",
        }
    }
}

/// The validated `[qprs]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct QprsConfig {
    /// Grid nodes per state variable.
    pub nodes: [usize; 4],
    /// Half-range per state variable.
    pub bounds: [f64; 4],
    /// Learning rate.
    pub alpha: f64,
    /// Discount.
    pub gamma: f64,
    /// Exploration policy.
    pub exploration: QprsExploration,
    /// Q of a new rule.
    pub initial_q: f64,
    /// Payoff.
    pub payoff: QprsPayoff,
    /// Truncation length.
    pub max_steps: usize,
    /// Consecutive full-length episodes of the criterion.
    pub criterion_streak: usize,
    /// Greedy test episodes.
    pub test_episodes: usize,
}

/// Default grid: 5 nodes on x and ẋ, 7 on θ and θ̇ (1,225 nodes, 2,450
/// node–action pairs). Measured with `scenarios/cartpole-qprs.toml` (10
/// seeds, ε = 0.01, `failure` payoff): QPRS met the criterion after a
/// median of 78.5 episodes, quantised Q after 1,114 (all seeds met it).
pub const DEFAULT_NODES: [i64; 4] = [5, 5, 7, 7];
/// Default half-ranges: the failure bounds on x (2.4 m) and θ (0.21 rad ≈
/// 12°), and speeds rarely exceeded before failure (3 m/s, 3.5 rad/s).
pub const DEFAULT_BOUNDS: [f64; 4] = [2.4, 3.0, 0.21, 3.5];
/// Default α, γ, ε.
pub const DEFAULT_LEARNING: [f64; 3] = [0.2, 0.99, 0.01];
/// Default quadratic state weights (penalise angle most, then position).
pub const DEFAULT_STATE_WEIGHTS: [f64; 4] = [0.1, 0.0, 10.0, 0.0];
/// Default quadratic failure cost.
pub const DEFAULT_FAILURE_COST: f64 = 10.0;
/// `CartPole-v1`'s truncation.
pub const DEFAULT_MAX_STEPS: i64 = 500;
/// Ten consecutive full-length episodes.
pub const DEFAULT_STREAK: i64 = 10;
/// Greedy test episodes after training.
pub const DEFAULT_TEST_EPISODES: i64 = 10;
/// The largest grid accepted (nodes × 2 actions), as the learner's.
pub const MAX_PAIRS: usize = 1 << 22;

fn key(k: &str) -> String {
    format!("qprs.{k}")
}

fn four<T: Copy>(
    ctx: &Ctx<'_>,
    k: &str,
    v: &Option<Vec<T>>,
    default: [T; 4],
) -> Result<[T; 4], ScenarioError> {
    match v {
        None => Ok(default),
        Some(v) if v.len() == 4 => Ok([v[0], v[1], v[2], v[3]]),
        Some(v) => Err(ctx.invalid(
            &key(k),
            Violation::MustFit {
                expected: "4 values, one per state variable [x, ẋ, θ, θ̇]".into(),
                got: format!("{} value(s)", v.len()),
            },
        )),
    }
}

/// Rejects the first key of `keys` that is written although `kind` ignores it.
fn not_for(ctx: &Ctx<'_>, kind: &str, keys: &[(&str, bool)]) -> Result<(), ScenarioError> {
    ctx.reject_given("qprs", keys, "qprs", kind)
}

impl FamilySpec for QprsConfig {
    type Wire = QprsWire;

    /// Validates the `[qprs]` table.
    fn validate(
        w: &QprsWire,
        _scenario: &ScenarioWire,
        ctx: &Ctx<'_>,
    ) -> Result<QprsConfig, ScenarioError> {
        match w.task.as_deref().unwrap_or("cartpole") {
            "cartpole" => {}
            other => {
                return Err(ctx.unknown_type(
                    &key("task"),
                    "qprs task",
                    other.to_string(),
                    "cartpole".to_string(),
                ));
            }
        }
        let raw_nodes = four(ctx, "nodes", &w.nodes, DEFAULT_NODES)?;
        let mut nodes = [0usize; 4];
        for (i, &n) in raw_nodes.iter().enumerate() {
            if n < 2 {
                return Err(ctx.invalid(
                    &key("nodes"),
                    Violation::MustFit {
                        expected: "at least 2 nodes on every axis".into(),
                        got: format!("{n} on axis {i}"),
                    },
                ));
            }
            nodes[i] = n as usize;
        }
        let pairs = nodes
            .iter()
            .try_fold(2usize, |p, &n| p.checked_mul(n))
            .unwrap_or(usize::MAX);
        if pairs > MAX_PAIRS {
            return Err(ctx.invalid(
                &key("nodes"),
                Violation::MustFit {
                    expected: format!("at most {MAX_PAIRS} node-action pairs"),
                    got: format!("{pairs}"),
                },
            ));
        }
        let bounds = four(ctx, "bounds", &w.bounds, DEFAULT_BOUNDS)?;
        for b in bounds {
            ctx.positive(&key("bounds"), Some(b), 1.0)?;
        }
        let [a0, g0, e0] = DEFAULT_LEARNING;
        let alpha = ctx.positive(&key("alpha"), w.alpha, a0)?;
        ctx.probability(&key("alpha"), alpha)?;
        let gamma = ctx.finite(&key("gamma"), w.gamma, g0)?;
        ctx.probability(&key("gamma"), gamma)?;
        let exploration = match w.exploration.as_deref().unwrap_or("epsilon_greedy") {
            "epsilon_greedy" => {
                not_for(
                    ctx,
                    "epsilon_greedy exploration",
                    &[("temperature", w.temperature.is_some())],
                )?;
                let e = ctx.finite(&key("epsilon"), w.epsilon, e0)?;
                QprsExploration::EpsilonGreedy(ctx.probability(&key("epsilon"), e)?)
            }
            "boltzmann" => {
                not_for(
                    ctx,
                    "boltzmann exploration",
                    &[("epsilon", w.epsilon.is_some())],
                )?;
                QprsExploration::Boltzmann(ctx.positive(
                    &key("temperature"),
                    w.temperature,
                    0.05,
                )?)
            }
            other => {
                return Err(ctx.unknown_type(
                    &key("exploration"),
                    "qprs exploration",
                    other.to_string(),
                    "epsilon_greedy, boltzmann".to_string(),
                ));
            }
        };
        let quadratic_keys = [
            ("state_weights", w.state_weights.is_some()),
            ("force_weight", w.force_weight.is_some()),
            ("failure_cost", w.failure_cost.is_some()),
        ];
        let payoff = match w.payoff.as_deref().unwrap_or("failure") {
            "failure" => {
                not_for(ctx, "failure payoff", &quadratic_keys)?;
                QprsPayoff::Failure
            }
            "gymnasium" => {
                not_for(ctx, "gymnasium payoff", &quadratic_keys)?;
                QprsPayoff::Gymnasium
            }
            "quadratic" => {
                let state_weights = four(
                    ctx,
                    "state_weights",
                    &w.state_weights,
                    DEFAULT_STATE_WEIGHTS,
                )?;
                for x in state_weights {
                    ctx.non_negative_real(&key("state_weights"), Some(x), 0.0)?;
                }
                QprsPayoff::Quadratic {
                    state_weights,
                    force_weight: ctx.non_negative_real(
                        &key("force_weight"),
                        w.force_weight,
                        0.0,
                    )?,
                    failure_cost: ctx.non_negative_real(
                        &key("failure_cost"),
                        w.failure_cost,
                        DEFAULT_FAILURE_COST,
                    )?,
                }
            }
            other => {
                return Err(ctx.unknown_type(
                    &key("payoff"),
                    "qprs payoff",
                    other.to_string(),
                    "failure, gymnasium, quadratic".to_string(),
                ));
            }
        };
        Ok(QprsConfig {
            nodes,
            bounds,
            alpha,
            gamma,
            exploration,
            initial_q: ctx.finite(&key("initial_q"), w.initial_q, 0.0)?,
            payoff,
            max_steps: ctx.at_least_one(
                &key("max_steps"),
                w.max_steps,
                DEFAULT_MAX_STEPS as usize,
            )?,
            criterion_streak: ctx.at_least_one(
                &key("criterion_streak"),
                w.criterion_streak,
                DEFAULT_STREAK as usize,
            )?,
            test_episodes: ctx.non_negative(
                &key("test_episodes"),
                w.test_episodes,
                DEFAULT_TEST_EPISODES as usize,
            )?,
        })
    }

    /// The table with every default spelled out.
    fn resolve(&self) -> QprsWire {
        let c = self;
        let (exploration, epsilon, temperature) = match c.exploration {
            QprsExploration::EpsilonGreedy(e) => ("epsilon_greedy", Some(e), None),
            QprsExploration::Boltzmann(t) => ("boltzmann", None, Some(t)),
        };
        let (state_weights, force_weight, failure_cost) = match &c.payoff {
            QprsPayoff::Quadratic {
                state_weights,
                force_weight,
                failure_cost,
            } => (
                Some(state_weights.to_vec()),
                Some(*force_weight),
                Some(*failure_cost),
            ),
            _ => (None, None, None),
        };
        QprsWire {
            task: Some("cartpole".into()),
            nodes: Some(c.nodes.iter().map(|&n| n as i64).collect()),
            bounds: Some(c.bounds.to_vec()),
            alpha: Some(c.alpha),
            gamma: Some(c.gamma),
            exploration: Some(exploration.into()),
            epsilon,
            temperature,
            initial_q: Some(c.initial_q),
            payoff: Some(c.payoff.name().into()),
            state_weights,
            force_weight,
            failure_cost,
            max_steps: Some(c.max_steps as i64),
            criterion_streak: Some(c.criterion_streak as i64),
            test_episodes: Some(c.test_episodes as i64),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Family, ScenarioError, Violation, load_str};
    use std::path::Path;

    const HEAD: &str = "[scenario]\nname = \"q\"\nseeds = 1\ntrials = 5\n\n[qprs]\n";

    fn load(body: &str) -> Result<crate::LoadedScenario, ScenarioError> {
        load_str(&format!("{HEAD}{body}"), "q.toml", Path::new("."), &[])
    }

    fn violation(body: &str) -> (String, Violation) {
        match load(body).unwrap_err() {
            ScenarioError::Invalid { key, violation, .. } => (key, *violation),
            other => panic!("{other}"),
        }
    }

    #[test]
    fn defaults_load_and_resolve_back_to_the_same_config() {
        let l = load("").unwrap();
        let Family::Qprs(c) = &l.scenario.family else {
            panic!()
        };
        assert_eq!(c.nodes, [5, 5, 7, 7]);
        assert_eq!(c.payoff, super::QprsPayoff::Failure);
        let again = load_str(&l.resolved_toml, "r.toml", Path::new("."), &[]).unwrap();
        assert_eq!(again.scenario.family, l.scenario.family);
        let q = load("payoff = \"quadratic\"\nforce_weight = 0.01\nexploration = \"boltzmann\"\ntemperature = 0.1\n").unwrap();
        let again = load_str(&q.resolved_toml, "r.toml", Path::new("."), &[]).unwrap();
        assert_eq!(again.scenario.family, q.scenario.family);
    }

    #[test]
    fn bad_grids_and_keys_name_the_key() {
        let (k, v) = violation("nodes = [5, 5, 7]\n");
        assert_eq!(k, "qprs.nodes");
        assert!(matches!(v, Violation::MustFit { .. }), "{v}");
        let (k, v) = violation("nodes = [5, 1, 7, 7]\n");
        assert_eq!(k, "qprs.nodes");
        assert!(v.to_string().contains("at least 2 nodes"), "{v}");
        let (k, _) = violation("bounds = [2.4, 0.0, 0.2, 3.0]\n");
        assert_eq!(k, "qprs.bounds");
        let (k, v) = violation("payoff = \"failure\"\nfailure_cost = 3.0\n");
        assert_eq!(k, "qprs.failure_cost");
        assert!(matches!(v, Violation::KeyDoesNotApply { .. }));
        let (k, _) = violation("payoff = \"shaped\"\n");
        assert_eq!(k, "qprs.payoff");
        let (k, _) = violation("epsilon = 1.5\n");
        assert_eq!(k, "qprs.epsilon");
        let (k, _) = violation("exploration = \"boltzmann\"\nepsilon = 0.1\n");
        assert_eq!(k, "qprs.epsilon");
        let (k, _) = violation("alpha = 0.0\n");
        assert_eq!(k, "qprs.alpha");
        let (k, _) = violation("nodes = [100, 100, 100, 100]\n");
        assert_eq!(k, "qprs.nodes");
        assert!(matches!(
            load("nodez = [5, 5, 7, 7]\n").unwrap_err(),
            ScenarioError::Syntax { .. }
        ));
    }
}
