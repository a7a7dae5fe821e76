//! The controllers of the animat scenarios, behind [`Controller`].

use armyant_core::{Controller, Real, Rng};
use armyant_envs::animat::{AnimatSensors, Wheels, interface};
use armyant_lcs::{ClassifierSystem, CreditParams, DiscoveryParams, Message, RuleBase};
use armyant_scenario::ControllerKind;
use rand::Rng as _;

/// A classifier system wired to the animat's input and effector interfaces.
#[derive(Debug)]
pub struct LcsAgent {
    lcs: ClassifierSystem,
    message: Message,
}

impl LcsAgent {
    /// Wraps a classifier system.
    pub fn new(lcs: ClassifierSystem) -> Self {
        Self {
            lcs,
            message: Message::zeros(interface::MESSAGE_LEN),
        }
    }

    /// The classifier system.
    pub fn lcs(&self) -> &ClassifierSystem {
        &self.lcs
    }
}

impl Controller<AnimatSensors, Wheels> for LcsAgent {
    fn act(&mut self, observation: &AnimatSensors, rng: &mut Rng) -> Wheels {
        interface::encode(observation, &mut self.message);
        let out = self.lcs.cycle(std::slice::from_ref(&self.message), rng);
        // No eligible rule means no posting: the treads stay off.
        out.first().map(interface::decode).unwrap_or_default()
    }

    fn reinforce(&mut self, payoff: Real, rng: &mut Rng) {
        self.lcs.reinforce(payoff, rng);
    }

    fn end_trial(&mut self) {
        self.lcs.end_trial();
    }
}

/// Uniformly random tread commands: the floor any learner must beat.
#[derive(Debug, Default, Clone, Copy)]
pub struct RandomWheels;

impl Controller<AnimatSensors, Wheels> for RandomWheels {
    fn act(&mut self, _observation: &AnimatSensors, rng: &mut Rng) -> Wheels {
        Wheels {
            left: rng.random(),
            right: rng.random(),
        }
    }
}

/// Any controller a scenario can name.
#[derive(Debug)]
pub enum AnimatController {
    /// A classifier system (deterministic or learning).
    Lcs(Box<LcsAgent>),
    /// Random actions.
    Random(RandomWheels),
}

/// Why a controller could not be built.
#[derive(Debug, thiserror::Error)]
#[error("cannot build controller `{name}`: {reason}")]
pub struct BuildError {
    /// The controller's name.
    pub name: String,
    /// The engine's message.
    pub reason: String,
}

impl AnimatController {
    /// Builds a controller; `init` seeds the random initial rules.
    pub fn build(name: &str, kind: &ControllerKind, init: &mut Rng) -> Result<Self, BuildError> {
        let err = |e: armyant_lcs::LcsError| BuildError {
            name: name.to_string(),
            reason: e.to_string(),
        };
        Ok(match kind {
            ControllerKind::Random => AnimatController::Random(RandomWheels),
            ControllerKind::Rules { rules, params, .. } => {
                let lcs = ClassifierSystem::from_rules(
                    params.clone(),
                    rules.clone(),
                    CreditParams::None,
                    DiscoveryParams::None,
                )
                .map_err(err)?;
                AnimatController::Lcs(Box::new(LcsAgent::new(lcs)))
            }
            ControllerKind::Lcs {
                params,
                credit,
                discovery,
                initial,
            } => {
                let lcs = match initial {
                    Some((_, rules)) => ClassifierSystem::from_rules(
                        params.clone(),
                        rules.clone(),
                        credit.clone(),
                        discovery.clone(),
                    ),
                    None => ClassifierSystem::random(
                        params.clone(),
                        credit.clone(),
                        discovery.clone(),
                        init,
                    ),
                }
                .map_err(err)?;
                AnimatController::Lcs(Box::new(LcsAgent::new(lcs)))
            }
        })
    }

    /// The rule base, for classifier systems.
    pub fn rules(&self) -> Option<RuleBase> {
        match self {
            AnimatController::Lcs(a) => Some(a.lcs.rules()),
            AnimatController::Random(_) => None,
        }
    }

    /// Number of distinct rules (same conditions and action) in the population.
    pub fn distinct_rules(&self) -> Option<usize> {
        let AnimatController::Lcs(a) = self else {
            return None;
        };
        let mut seen: Vec<String> = a
            .lcs
            .population()
            .iter()
            .map(|c| {
                let conds: Vec<String> = c.conditions.iter().map(|t| t.to_string()).collect();
                format!("{}:{}", conds.join(" "), c.action)
            })
            .collect();
        seen.sort();
        seen.dedup();
        Some(seen.len())
    }
}

impl Controller<AnimatSensors, Wheels> for AnimatController {
    fn act(&mut self, observation: &AnimatSensors, rng: &mut Rng) -> Wheels {
        match self {
            AnimatController::Lcs(a) => a.act(observation, rng),
            AnimatController::Random(r) => r.act(observation, rng),
        }
    }

    fn reinforce(&mut self, payoff: Real, rng: &mut Rng) {
        match self {
            AnimatController::Lcs(a) => a.reinforce(payoff, rng),
            AnimatController::Random(r) => r.reinforce(payoff, rng),
        }
    }

    fn end_trial(&mut self) {
        match self {
            AnimatController::Lcs(a) => a.end_trial(),
            AnimatController::Random(r) => r.end_trial(),
        }
    }
}
