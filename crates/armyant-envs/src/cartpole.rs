//! Cart-pole with Gymnasium `CartPole-v1` dynamics.
//!
//! A pole hinged on a cart that moves along a frictionless track; the
//! controller pushes the cart left or right and must keep the pole up and the
//! cart on the track. The equations are those of Barto, Sutton & Anderson
//! (1983) as Gymnasium's `CartPole-v1` integrates them (explicit Euler, τ =
//! 0.02 s, cart 1 kg, pole 0.1 kg, pole half-length 0.5 m, g = 9.8 m/s²):
//!
//! ```text
//! temp   = (F + m_p·l·θ̇²·sin θ) / (m_c + m_p)
//! θ̈      = (g·sin θ − cos θ·temp) / (l·(4/3 − m_p·cos²θ / (m_c + m_p)))
//! ẍ      = temp − m_p·l·θ̈·cos θ / (m_c + m_p)
//! x ← x + τ·ẋ,  ẋ ← ẋ + τ·ẍ,  θ ← θ + τ·θ̇,  θ̇ ← θ̇ + τ·θ̈
//! ```
//!
//! The trial *terminates* (fails) when `|x| > 2.4` m or `|θ| > 12°`, and is
//! *truncated* after `max_steps` steps (500 in `CartPole-v1`). Every state
//! variable starts uniform in `[−0.05, 0.05]`.
//!
//! Two action spaces share the dynamics:
//! - [`CartPole`]: Gymnasium's discrete actions, [`Push::Left`] (−10 N) or
//!   [`Push::Right`] (+10 N).
//! - [`ContinuousCartPole`]: any force in newtons, clipped to `±force_mag`,
//!   for continuous actors.
//!
//! The payoff follows [`CartPoleReward`]: Gymnasium's +1 for every step
//! (including the one on which the pole falls), or `pole.c`'s 0 per step and
//! −1 on failure.
//!
//! ```
//! use armyant_core::{Environment, SeedStreams};
//! use armyant_envs::cartpole::{CartPole, CartPoleParams, Push};
//! let mut env = CartPole::new(CartPoleParams::default()).unwrap();
//! let mut rng = SeedStreams::new(1).stream("env");
//! let first = env.reset(&mut rng);
//! assert!(first.x.abs() <= 0.05);
//! let out = env.step(&Push::Right, &mut rng);
//! assert_eq!(out.payoff, 1.0);
//! assert!(out.observation.x_dot > first.x_dot);
//! ```

use armyant_core::{Environment, Outcome, Real, Rng};
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// The four state variables of the cart-pole, in Gymnasium's order.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CartPoleState {
    /// Cart position along the track, metres (0 = centre).
    pub x: Real,
    /// Cart velocity, m/s.
    pub x_dot: Real,
    /// Pole angle from upright, radians (positive leans right).
    pub theta: Real,
    /// Pole angular velocity, rad/s.
    pub theta_dot: Real,
}

impl CartPoleState {
    /// The state as `[x, ẋ, θ, θ̇]`, Gymnasium's observation vector.
    pub fn to_array(&self) -> [Real; 4] {
        [self.x, self.x_dot, self.theta, self.theta_dot]
    }

    /// The state from `[x, ẋ, θ, θ̇]`.
    pub fn from_array(v: [Real; 4]) -> Self {
        Self {
            x: v[0],
            x_dot: v[1],
            theta: v[2],
            theta_dot: v[3],
        }
    }
}

/// A discrete cart-pole command (Gymnasium action 0 = left, 1 = right).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Push {
    /// Push the cart towards −x with `force_mag` newtons (Gymnasium action 0).
    Left,
    /// Push the cart towards +x with `force_mag` newtons (Gymnasium action 1).
    Right,
}

impl Push {
    /// Gymnasium's action index: 0 for left, 1 for right.
    pub fn index(self) -> usize {
        match self {
            Push::Left => 0,
            Push::Right => 1,
        }
    }

    /// The push for Gymnasium's action index (0 = left, anything else = right).
    pub fn from_index(i: usize) -> Self {
        if i == 0 { Push::Left } else { Push::Right }
    }

    /// The signed force (N) of this push with `force_mag` newtons.
    pub fn force(self, force_mag: Real) -> Real {
        match self {
            Push::Left => -force_mag,
            Push::Right => force_mag,
        }
    }
}

/// What the cart-pole pays after each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CartPoleReward {
    /// Gymnasium `CartPole-v1`: +1 for every step, including the step on
    /// which the trial terminates.
    #[default]
    Gymnasium,
    /// Barto, Sutton & Anderson's `pole.c`: 0 on every step and −1 on the
    /// step that fails; truncation pays 0.
    FailureOnly,
}

/// Settings of the cart-pole. [`Default`] is Gymnasium `CartPole-v1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartPoleParams {
    /// Gravitational acceleration, m/s² (9.8).
    pub gravity: Real,
    /// Cart mass, kg (1.0).
    pub mass_cart: Real,
    /// Pole mass, kg (0.1).
    pub mass_pole: Real,
    /// Half the pole's length, m (0.5).
    pub half_length: Real,
    /// Magnitude of a discrete push and the clip of a continuous force, N (10).
    pub force_mag: Real,
    /// Euler integration step, s (0.02).
    pub tau: Real,
    /// The trial fails when `|x|` exceeds this, m (2.4).
    pub x_threshold: Real,
    /// The trial fails when `|θ|` exceeds this, degrees (12).
    pub theta_threshold_deg: Real,
    /// Each state variable starts uniform in `[−reset_bound, reset_bound]`
    /// (0.05); 0 starts exactly upright and at rest, as `pole.c` does.
    pub reset_bound: Real,
    /// Steps after which a trial is truncated (500 in `CartPole-v1`);
    /// `None` never truncates.
    pub max_steps: Option<u32>,
    /// The payoff convention.
    pub reward: CartPoleReward,
}

impl Default for CartPoleParams {
    /// Gymnasium `CartPole-v1`.
    fn default() -> Self {
        Self {
            gravity: 9.8,
            mass_cart: 1.0,
            mass_pole: 0.1,
            half_length: 0.5,
            force_mag: 10.0,
            tau: 0.02,
            x_threshold: 2.4,
            theta_threshold_deg: 12.0,
            reset_bound: 0.05,
            max_steps: Some(500),
            reward: CartPoleReward::Gymnasium,
        }
    }
}

/// Why cart-pole settings were refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CartPoleError {
    /// A setting that must be a finite number above zero was not.
    #[error("cart-pole setting `{key}` must be finite and > 0, got {value}")]
    NotPositive {
        /// The setting's name.
        key: &'static str,
        /// The value given.
        value: Real,
    },
    /// `reset_bound` was negative or not finite.
    #[error("cart-pole setting `reset_bound` must be finite and >= 0, got {0}")]
    BadResetBound(Real),
    /// `max_steps` was `Some(0)`.
    #[error("cart-pole setting `max_steps` must be at least 1 (or absent for no truncation)")]
    ZeroMaxSteps,
}

impl CartPoleParams {
    /// Checks every setting; [`CartPole::new`] calls this.
    pub fn check(&self) -> Result<(), CartPoleError> {
        for (key, value) in [
            ("gravity", self.gravity),
            ("mass_cart", self.mass_cart),
            ("mass_pole", self.mass_pole),
            ("half_length", self.half_length),
            ("force_mag", self.force_mag),
            ("tau", self.tau),
            ("x_threshold", self.x_threshold),
            ("theta_threshold_deg", self.theta_threshold_deg),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(CartPoleError::NotPositive { key, value });
            }
        }
        if !(self.reset_bound.is_finite() && self.reset_bound >= 0.0) {
            return Err(CartPoleError::BadResetBound(self.reset_bound));
        }
        if self.max_steps == Some(0) {
            return Err(CartPoleError::ZeroMaxSteps);
        }
        Ok(())
    }

    /// The failure angle in radians.
    pub fn theta_threshold(&self) -> Real {
        self.theta_threshold_deg.to_radians()
    }

    /// One Euler step of the dynamics from `s` under `force` newtons (no
    /// clipping, no failure test).
    pub fn integrate(&self, s: &CartPoleState, force: Real) -> CartPoleState {
        let total = self.mass_cart + self.mass_pole;
        let pml = self.mass_pole * self.half_length;
        let (sin, cos) = s.theta.sin_cos();
        let temp = (force + pml * s.theta_dot * s.theta_dot * sin) / total;
        let theta_acc = (self.gravity * sin - cos * temp)
            / (self.half_length * (4.0 / 3.0 - self.mass_pole * cos * cos / total));
        let x_acc = temp - pml * theta_acc * cos / total;
        CartPoleState {
            x: s.x + self.tau * s.x_dot,
            x_dot: s.x_dot + self.tau * x_acc,
            theta: s.theta + self.tau * s.theta_dot,
            theta_dot: s.theta_dot + self.tau * theta_acc,
        }
    }

    /// True when `s` is outside the track or the pole is past the failure angle.
    pub fn failed(&self, s: &CartPoleState) -> bool {
        s.x.abs() > self.x_threshold || s.theta.abs() > self.theta_threshold()
    }
}

/// The shared simulation behind both action spaces.
#[derive(Debug, Clone)]
struct Sim {
    params: CartPoleParams,
    state: CartPoleState,
    steps: u32,
    terminated: bool,
    truncated: bool,
}

impl Sim {
    fn new(params: CartPoleParams) -> Result<Self, CartPoleError> {
        params.check()?;
        Ok(Self {
            params,
            state: CartPoleState::default(),
            steps: 0,
            terminated: false,
            truncated: false,
        })
    }

    fn reset(&mut self, rng: &mut Rng) -> CartPoleState {
        let b = self.params.reset_bound;
        let mut draw = || {
            if b > 0.0 {
                rng.random_range(-b..=b)
            } else {
                0.0
            }
        };
        self.state = CartPoleState {
            x: draw(),
            x_dot: draw(),
            theta: draw(),
            theta_dot: draw(),
        };
        self.steps = 0;
        self.terminated = false;
        self.truncated = false;
        self.state
    }

    fn step(&mut self, force: Real) -> Outcome<CartPoleState> {
        self.state = self.params.integrate(&self.state, force);
        self.steps = self.steps.saturating_add(1);
        self.terminated = self.params.failed(&self.state);
        self.truncated = !self.terminated && self.params.max_steps.is_some_and(|m| self.steps >= m);
        let payoff = match self.params.reward {
            CartPoleReward::Gymnasium => 1.0,
            CartPoleReward::FailureOnly => {
                if self.terminated {
                    -1.0
                } else {
                    0.0
                }
            }
        };
        Outcome {
            observation: self.state,
            payoff,
            terminated: self.terminated,
            truncated: self.truncated,
        }
    }
}

macro_rules! accessors {
    () => {
        /// The settings.
        pub fn params(&self) -> &CartPoleParams {
            &self.sim.params
        }

        /// The current state.
        pub fn state(&self) -> CartPoleState {
            self.sim.state
        }

        /// Places the cart-pole in `state` and restarts the step count (for
        /// tests and for experiments that start from a chosen state).
        pub fn set_state(&mut self, state: CartPoleState) {
            self.sim.state = state;
            self.sim.steps = 0;
            self.sim.terminated = self.sim.params.failed(&state);
            self.sim.truncated = false;
        }

        /// Steps taken since the last reset.
        pub fn steps(&self) -> u32 {
            self.sim.steps
        }

        /// True when the last step failed (cart off the track or pole down).
        pub fn terminated(&self) -> bool {
            self.sim.terminated
        }

        /// True when the last step reached `max_steps` without failing.
        pub fn truncated(&self) -> bool {
            self.sim.truncated
        }
    };
}

/// Cart-pole with Gymnasium's two discrete pushes.
///
/// Stepping after `done` continues the dynamics; callers reset instead.
#[derive(Debug, Clone)]
pub struct CartPole {
    sim: Sim,
}

impl CartPole {
    /// A cart-pole with these settings, at rest until [`Environment::reset`].
    pub fn new(params: CartPoleParams) -> Result<Self, CartPoleError> {
        Ok(Self {
            sim: Sim::new(params)?,
        })
    }

    accessors!();
}

impl Environment for CartPole {
    type Observation = CartPoleState;
    type Action = Push;

    fn reset(&mut self, rng: &mut Rng) -> CartPoleState {
        self.sim.reset(rng)
    }

    fn step(&mut self, action: &Push, _rng: &mut Rng) -> Outcome<CartPoleState> {
        self.sim.step(action.force(self.sim.params.force_mag))
    }
}

/// Cart-pole driven by a continuous force in newtons, clipped to
/// `±force_mag` (a non-finite force is treated as 0).
#[derive(Debug, Clone)]
pub struct ContinuousCartPole {
    sim: Sim,
}

impl ContinuousCartPole {
    /// A continuous-force cart-pole with these settings.
    pub fn new(params: CartPoleParams) -> Result<Self, CartPoleError> {
        Ok(Self {
            sim: Sim::new(params)?,
        })
    }

    accessors!();
}

impl Environment for ContinuousCartPole {
    type Observation = CartPoleState;
    type Action = Real;

    fn reset(&mut self, rng: &mut Rng) -> CartPoleState {
        self.sim.reset(rng)
    }

    fn step(&mut self, force: &Real, _rng: &mut Rng) -> Outcome<CartPoleState> {
        let f = self.sim.params.force_mag;
        let force = if force.is_finite() {
            force.clamp(-f, f)
        } else {
            0.0
        };
        self.sim.step(force)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use armyant_core::SeedStreams;

    fn rng() -> Rng {
        SeedStreams::new(7).stream("env")
    }

    fn close(a: Real, b: Real) {
        assert!((a - b).abs() < 1e-12, "{a} != {b}");
    }

    #[test]
    fn first_push_from_rest_matches_the_exact_fractions() {
        // From rest with F = +10: temp = 100/11, θ̈ = −(100/11)/(0.5·41/33)
        // = −600/41, ẍ = 100/11 + 0.05·(600/41)/1.1 = 400/41.
        let mut env = CartPole::new(CartPoleParams::default()).unwrap();
        env.set_state(CartPoleState::default());
        let out = env.step(&Push::Right, &mut rng());
        let s = out.observation;
        close(s.x, 0.0);
        close(s.theta, 0.0);
        close(s.x_dot, 0.02 * 400.0 / 41.0);
        close(s.theta_dot, -0.02 * 600.0 / 41.0);
        assert_eq!(out.payoff, 1.0);
        assert!(!out.done());
    }

    #[test]
    fn three_steps_match_an_independent_computation() {
        // Values from a separate Python transcription of Gymnasium's
        // CartPole-v1 `step` (pushes right, left, right).
        let mut env = CartPole::new(CartPoleParams::default()).unwrap();
        env.set_state(CartPoleState::from_array([0.01, -0.02, 0.03, 0.04]));
        let mut r = rng();
        let want = [
            [
                0.0096,
                0.174_679_195_747_555_25,
                0.0308,
                -0.243_068_717_960_008_15,
            ],
            [
                0.013_093_583_914_951_107,
                -0.020_868_848_948_191_993,
                0.025_938_625_640_799_833,
                0.059_167_999_939_416_54,
            ],
            [
                0.012_676_206_935_987_267,
                0.173_871_774_873_481_3,
                0.027_121_985_639_588_165,
                -0.225_219_572_559_673_31,
            ],
        ];
        for (i, w) in want.iter().enumerate() {
            let push = if i % 2 == 0 { Push::Right } else { Push::Left };
            let got = env.step(&push, &mut r).observation.to_array();
            for k in 0..4 {
                close(got[k], w[k]);
            }
        }
    }

    #[test]
    fn always_pushing_right_fails_on_step_nine() {
        // The same Python transcription: from rest, the pole passes 12° on step 9.
        let mut env = CartPole::new(CartPoleParams::default()).unwrap();
        env.set_state(CartPoleState::default());
        let mut r = rng();
        for step in 1..=9 {
            let out = env.step(&Push::Right, &mut r);
            assert_eq!(out.done(), step == 9, "step {step}");
            assert_eq!(out.payoff, 1.0);
        }
        assert!(env.terminated() && !env.truncated());
        close(env.state().theta, -0.215_186_049_885_009_67);
    }

    #[test]
    fn failure_only_reward_pays_minus_one_on_failure() {
        let params = CartPoleParams {
            reward: CartPoleReward::FailureOnly,
            ..CartPoleParams::default()
        };
        let mut env = CartPole::new(params).unwrap();
        env.set_state(CartPoleState::default());
        let mut r = rng();
        let pays: Vec<Real> = (0..9)
            .map(|_| env.step(&Push::Left, &mut r).payoff)
            .collect();
        assert_eq!(&pays[..8], &[0.0; 8]);
        assert_eq!(pays[8], -1.0);
    }

    #[test]
    fn cart_leaving_the_track_fails() {
        let mut env = CartPole::new(CartPoleParams::default()).unwrap();
        env.set_state(CartPoleState::from_array([2.39, 1.0, 0.0, 0.0]));
        assert!(env.step(&Push::Right, &mut rng()).done());
        assert!(env.terminated());
    }

    #[test]
    fn trials_truncate_at_max_steps() {
        let params = CartPoleParams {
            max_steps: Some(3),
            ..CartPoleParams::default()
        };
        let mut env = CartPole::new(params).unwrap();
        let mut r = rng();
        env.reset(&mut r);
        let done: Vec<bool> = [Push::Left, Push::Right, Push::Left]
            .iter()
            .map(|p| env.step(p, &mut r).done())
            .collect();
        assert_eq!(done, [false, false, true]);
        assert!(env.truncated() && !env.terminated());
    }

    #[test]
    fn reset_draws_within_bound_and_is_seeded() {
        let mut env = CartPole::new(CartPoleParams::default()).unwrap();
        let a = env.reset(&mut SeedStreams::new(3).stream("env"));
        let b = env.reset(&mut SeedStreams::new(3).stream("env"));
        assert_eq!(a, b);
        assert!(a.to_array().iter().all(|v| v.abs() <= 0.05));
        assert_ne!(a, env.reset(&mut SeedStreams::new(4).stream("env")));
        let mut still = CartPole::new(CartPoleParams {
            reset_bound: 0.0,
            ..CartPoleParams::default()
        })
        .unwrap();
        assert_eq!(still.reset(&mut rng()), CartPoleState::default());
    }

    #[test]
    fn continuous_force_is_clipped_and_matches_discrete_at_the_limit() {
        let mut d = CartPole::new(CartPoleParams::default()).unwrap();
        let mut c = ContinuousCartPole::new(CartPoleParams::default()).unwrap();
        let start = CartPoleState::from_array([0.01, -0.02, 0.03, 0.04]);
        d.set_state(start);
        c.set_state(start);
        let mut r = rng();
        assert_eq!(
            d.step(&Push::Left, &mut r).observation,
            c.step(&-55.0, &mut r).observation
        );
        c.set_state(start);
        let half = c.step(&5.0, &mut r).observation;
        assert_eq!(half, CartPoleParams::default().integrate(&start, 5.0));
        c.set_state(start);
        let nan = c.step(&Real::NAN, &mut r).observation;
        assert_eq!(nan, CartPoleParams::default().integrate(&start, 0.0));
    }

    #[test]
    fn bad_settings_are_refused() {
        let bad = CartPoleParams {
            tau: 0.0,
            ..CartPoleParams::default()
        };
        assert_eq!(
            CartPole::new(bad).unwrap_err(),
            CartPoleError::NotPositive {
                key: "tau",
                value: 0.0
            }
        );
        let bad = CartPoleParams {
            max_steps: Some(0),
            ..CartPoleParams::default()
        };
        assert_eq!(
            ContinuousCartPole::new(bad).unwrap_err(),
            CartPoleError::ZeroMaxSteps
        );
    }
}
