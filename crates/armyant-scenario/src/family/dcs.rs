//! The `[dcs]` family (SPEC §8): the DCS actor-critic learning reactive
//! collision avoidance with the Labmate (seed 001), trained on the
//! `training` map for `scenario.trials` trials per seed, then tested on the
//! `test` map. Every key has a default; `resolve` spells every one out.

use crate::error::{ScenarioError, Violation};
use crate::load::Ctx;
use serde::{Deserialize, Serialize};

/// The `[dcs]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcsWire {
    /// `"ideal"` (0° beam, no noise) or `"realistic"` (20° beam, 5 % noise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar: Option<String>,
    /// Trials on the test map after training (learning off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub test_trials: Option<i64>,
    /// Trials averaged per point of the curves and for the criterion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<i64>,
    /// Collision-free share of the last `window` trials that counts as
    /// learned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub criterion: Option<f64>,
    /// End training at the first trial where the trailing window reaches
    /// `criterion` (the seed ends training when avoidance is learned).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_at_criterion: Option<bool>,
    /// Reinforcement per step for forward speed (0 = the seed's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_bonus: Option<f64>,
    /// The unit cap.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units_max: Option<i64>,
    /// Distance (m, in sonar space) from the bmu beyond which a unit is
    /// inserted at the input.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub insert_distance: Option<f64>,
    /// Learning steps between error-driven insertions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub insert_every: Option<i64>,
    /// Width of the Gaussian units (m, in sonar space).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// Kohonen step of the bmu.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eps_bmu: Option<f64>,
    /// Kohonen step of the bmu's neighbours.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eps_neighbour: Option<f64>,
    /// Discount γ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// Critic step β.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub critic_rate: Option<f64>,
    /// Actor step for μ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actor_rate_mu: Option<f64>,
    /// Actor step for σ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actor_rate_sigma: Option<f64>,
    /// Lower σ clamp.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_min: Option<f64>,
    /// Upper σ clamp.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_max: Option<f64>,
    /// Eligibility-trace decay λ (0 = TD(0)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
    /// The prior rule's forward command (fraction of top speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior_speed: Option<f64>,
    /// The prior rule's σ for both action components.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior_sigma: Option<f64>,
}

/// Which sonar model the Labmate carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sonar {
    /// 0° beam, no noise.
    Ideal,
    /// 20° beam, 5 % noise.
    Realistic,
}

impl Sonar {
    /// The name as written.
    pub fn name(self) -> &'static str {
        match self {
            Sonar::Ideal => "ideal",
            Sonar::Realistic => "realistic",
        }
    }
}

/// The validated `[dcs]` settings.
#[derive(Debug, Clone, PartialEq)]
pub struct DcsConfig {
    /// Sonar model.
    pub sonar: Sonar,
    /// Test trials.
    pub test_trials: usize,
    /// Averaging window (trials).
    pub window: usize,
    /// Collision-free share that counts as learned.
    pub criterion: f64,
    /// End training once the criterion is reached.
    pub stop_at_criterion: bool,
    /// Forward-speed reinforcement weight.
    pub speed_bonus: f64,
    /// Unit cap.
    pub units_max: usize,
    /// Distance-driven insertion threshold (m).
    pub insert_distance: f64,
    /// Steps between error-driven insertions.
    pub insert_every: usize,
    /// RBF width (m).
    pub width: f64,
    /// Kohonen step, bmu.
    pub eps_bmu: f64,
    /// Kohonen step, neighbours.
    pub eps_neighbour: f64,
    /// Discount.
    pub gamma: f64,
    /// Critic step.
    pub critic_rate: f64,
    /// Actor step, μ.
    pub actor_rate_mu: f64,
    /// Actor step, σ.
    pub actor_rate_sigma: f64,
    /// σ clamp, low.
    pub sigma_min: f64,
    /// σ clamp, high.
    pub sigma_max: f64,
    /// Trace decay.
    pub lambda: f64,
    /// Prior forward command.
    pub prior_speed: f64,
    /// Prior σ.
    pub prior_sigma: f64,
}

/// Averaging window: the seed's Figure 6 averages over 100 trials.
pub const DEFAULT_WINDOW: usize = 100;
/// Test trials: as many as the training window, so the two rates compare.
pub const DEFAULT_TEST_TRIALS: usize = 100;
/// The "≥ 90 % collision-free" bar.
pub const DEFAULT_CRITERION: f64 = 0.9;
/// The "≤ ~150 units" (the seed used at most about 100).
pub const DEFAULT_UNITS_MAX: i64 = 150;
/// Distance-driven insertion: 2.5 m in the 8-D sonar space (about 0.9 m
/// per sonar). The seed gives no value. Measured on `labmate-smoke` with
/// 1,000 trials × 2 seeds: 1.0 m filled the 150-unit cap within 40 trials
/// and learned nothing (5 % collision-free); 1.5 m reached 20 %; 2.5 m
/// reached the criterion.
pub const DEFAULT_INSERT_DISTANCE: f64 = 2.5;
/// Error-driven insertion every 200 steps (one trial's length, seed §4.1).
pub const DEFAULT_INSERT_EVERY: i64 = 200;
/// Width of the RBFs (m, in sonar space): neighbours a few widths apart
/// still share the output. An assumption; the seed gives none.
pub const DEFAULT_WIDTH: f64 = 0.3;
/// Kohonen steps: the MATLAB DCS demo's (dcs-notes.md §1.4 item 8).
pub const DEFAULT_EPS: (f64, f64) = (0.05, 0.005);
/// Learning settings: γ = 0.95 and β = 0.5 from `pole.c` (notes §2.1);
/// α_μ = 0.5, α_σ = 0.05 from the notes' TD(0) row (§2.3); σ clamp
/// [0.05, 0.5] of a command range of 1.
pub const DEFAULT_LEARNING: [f64; 6] = [0.95, 0.5, 0.5, 0.05, 0.05, 0.5];
/// The prior rule (seed eq. 16): drive forward at half speed, turn 0, with
/// small σ ("small initial values").
pub const DEFAULT_PRIOR: (f64, f64) = (0.5, 0.2);

fn key(k: &str) -> String {
    format!("dcs.{k}")
}

fn prob(ctx: &Ctx<'_>, k: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
    let x = ctx.finite(&key(k), v, default)?;
    ctx.probability(&key(k), x)
}

/// Validates the `[dcs]` table.
pub(crate) fn validate(w: &DcsWire, ctx: &Ctx<'_>) -> Result<DcsConfig, ScenarioError> {
    let sonar = match w.sonar.as_deref().unwrap_or("realistic") {
        "ideal" => Sonar::Ideal,
        "realistic" => Sonar::Realistic,
        other => {
            return Err(ctx.invalid(
                &key("sonar"),
                Violation::UnknownType {
                    family: "sonar model",
                    got: other.to_string(),
                    expected: "ideal, realistic".to_string(),
                },
            ));
        }
    };
    let [g, b, am, asg, smin, smax] = DEFAULT_LEARNING;
    let sigma_min = ctx.positive(&key("sigma_min"), w.sigma_min, smin)?;
    let sigma_max = ctx.positive(&key("sigma_max"), w.sigma_max, smax)?;
    if sigma_min > sigma_max {
        return Err(ctx.invalid(
            &key("sigma_min"),
            Violation::SigmaClampReversed {
                min: sigma_min,
                max: sigma_max,
            },
        ));
    }
    let units_max = ctx.at_least_one(&key("units_max"), w.units_max, DEFAULT_UNITS_MAX as usize)?;
    if units_max < 2 {
        return Err(ctx.invalid(
            &key("units_max"),
            Violation::MustBeAtLeastOne {
                got: units_max as i64 - 1,
            },
        ));
    }
    Ok(DcsConfig {
        sonar,
        test_trials: ctx.at_least_one(&key("test_trials"), w.test_trials, DEFAULT_TEST_TRIALS)?,
        window: ctx.at_least_one(&key("window"), w.window, DEFAULT_WINDOW)?,
        criterion: prob(ctx, "criterion", w.criterion, DEFAULT_CRITERION)?,
        stop_at_criterion: w.stop_at_criterion.unwrap_or(false),
        speed_bonus: ctx.finite(&key("speed_bonus"), w.speed_bonus, 0.0)?,
        units_max,
        insert_distance: ctx.positive(
            &key("insert_distance"),
            w.insert_distance,
            DEFAULT_INSERT_DISTANCE,
        )?,
        insert_every: ctx.non_negative(
            &key("insert_every"),
            w.insert_every,
            DEFAULT_INSERT_EVERY as usize,
        )?,
        width: ctx.positive(&key("width"), w.width, DEFAULT_WIDTH)?,
        eps_bmu: prob(ctx, "eps_bmu", w.eps_bmu, DEFAULT_EPS.0)?,
        eps_neighbour: prob(ctx, "eps_neighbour", w.eps_neighbour, DEFAULT_EPS.1)?,
        gamma: prob(ctx, "gamma", w.gamma, g)?,
        critic_rate: ctx.positive(&key("critic_rate"), w.critic_rate, b)?,
        actor_rate_mu: ctx.positive(&key("actor_rate_mu"), w.actor_rate_mu, am)?,
        actor_rate_sigma: ctx.positive(&key("actor_rate_sigma"), w.actor_rate_sigma, asg)?,
        sigma_min,
        sigma_max,
        lambda: prob(ctx, "lambda", w.lambda, 0.0)?,
        prior_speed: prob(ctx, "prior_speed", w.prior_speed, DEFAULT_PRIOR.0)?,
        prior_sigma: ctx.positive(&key("prior_sigma"), w.prior_sigma, DEFAULT_PRIOR.1)?,
    })
}

/// The resolved form of the settings.
pub(crate) fn resolve(c: &DcsConfig) -> DcsWire {
    DcsWire {
        sonar: Some(c.sonar.name().to_string()),
        test_trials: Some(c.test_trials as i64),
        window: Some(c.window as i64),
        criterion: Some(c.criterion),
        stop_at_criterion: Some(c.stop_at_criterion),
        speed_bonus: Some(c.speed_bonus),
        units_max: Some(c.units_max as i64),
        insert_distance: Some(c.insert_distance),
        insert_every: Some(c.insert_every as i64),
        width: Some(c.width),
        eps_bmu: Some(c.eps_bmu),
        eps_neighbour: Some(c.eps_neighbour),
        gamma: Some(c.gamma),
        critic_rate: Some(c.critic_rate),
        actor_rate_mu: Some(c.actor_rate_mu),
        actor_rate_sigma: Some(c.actor_rate_sigma),
        sigma_min: Some(c.sigma_min),
        sigma_max: Some(c.sigma_max),
        lambda: Some(c.lambda),
        prior_speed: Some(c.prior_speed),
        prior_sigma: Some(c.prior_sigma),
    }
}
