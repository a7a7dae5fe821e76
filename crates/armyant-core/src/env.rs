//! The agent ↔ world boundary.

use crate::{Real, Rng};

/// What an environment returns after applying an action.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome<O> {
    /// The observation after the action.
    pub observation: O,
    /// The immediate payoff (reward convention: larger is better).
    pub payoff: Real,
    /// True when the episode reached a terminal state of the task (the goal,
    /// a failure such as a fallen pole): nothing follows it, so a learner
    /// bootstraps no value past it.
    pub terminated: bool,
    /// True when the episode was cut off by a limit outside the task (a step
    /// cap) in a state that is not terminal. At most one of `terminated` and
    /// `truncated` is set; Gymnasium's `terminated` / `truncated` are these.
    pub truncated: bool,
}

impl<O> Outcome<O> {
    /// True when the episode (trial) has ended, for either reason.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// A world a controller acts in: simulated, remote, or a real robot.
pub trait Environment {
    /// What the controller sees.
    type Observation;
    /// What the controller commands.
    type Action;

    /// Starts a new trial and returns the first observation.
    fn reset(&mut self, rng: &mut Rng) -> Self::Observation;

    /// Applies one action for one time step.
    fn step(&mut self, action: &Self::Action, rng: &mut Rng) -> Outcome<Self::Observation>;
}

/// Anything that maps observations to actions, optionally learning from payoff.
pub trait Controller<O, A> {
    /// Chooses the action for this step.
    fn act(&mut self, observation: &O, rng: &mut Rng) -> A;

    /// Receives the payoff that followed the last action. Non-learning
    /// controllers ignore it (the default).
    fn reinforce(&mut self, _payoff: Real, _rng: &mut Rng) {}

    /// Called when a trial ends; learning state persists across trials.
    fn end_trial(&mut self) {}
}
