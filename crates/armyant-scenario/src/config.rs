//! The validated, typed scenario the experiment runs.

use armyant_envs::animat::{AnimatMap, AnimatParams};
use armyant_lcs::{CreditParams, DiscoveryParams, LcsParams, RuleBase};

/// A scenario that passed validation.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Scenario name (an identifier).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Run seed.
    pub seed: u64,
    /// Number of independent repetitions.
    pub seeds: usize,
    /// Trials per repetition.
    pub trials: usize,
    /// Repetitions whose trajectories are recorded.
    pub trajectory_reps: usize,
    /// The task.
    pub environment: EnvironmentConfig,
    /// The controllers compared, in file order.
    pub controllers: Vec<ControllerConfig>,
}

/// The task of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum EnvironmentConfig {
    /// The SPIE animat (SPEC §5.1).
    Animat {
        /// The map.
        map: AnimatMap,
        /// Task settings.
        params: AnimatParams,
    },
}

/// One named controller.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerConfig {
    /// Name, used as metric prefix (`lcs.success_rate`) and in file names.
    pub name: String,
    /// What it is.
    pub kind: ControllerKind,
}

/// The kinds of controller.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerKind {
    /// A deterministic classifier system: fixed rules, no credit, no discovery.
    Rules {
        /// Where the rules came from.
        source: String,
        /// The rule base.
        rules: RuleBase,
        /// Engine settings fitted to the environment's interface.
        params: LcsParams,
    },
    /// Uniformly random actions.
    Random,
    /// A learning classifier system.
    Lcs {
        /// Engine settings fitted to the environment's interface.
        params: LcsParams,
        /// Credit assignment.
        credit: CreditParams,
        /// Rule discovery.
        discovery: DiscoveryParams,
        /// Initial rules (`None`: random).
        initial: Option<(String, RuleBase)>,
    },
}
