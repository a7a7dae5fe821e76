//! The timed actor-critic, shared by the criterion bench and the
//! `dcs_steps` example (which includes this file by `#[path]`), so both
//! measure the same step.

use armyant_core::{Real, SeedStreams};
use armyant_dcs::{ActorCritic, ActorCriticParams, DcsParams, FuzzyRule};
use rand::Rng as _;

/// An actor-critic of `units` random rules on 8-D input, and 1024 random
/// inputs to step it on.
pub fn grown(units: usize) -> (ActorCritic, Vec<Vec<Real>>) {
    let mut rng = SeedStreams::new(1).stream("bench/units");
    let rules: Vec<FuzzyRule> = (0..units)
        .map(|_| FuzzyRule {
            centre: (0..8).map(|_| 2.0 * rng.random::<Real>()).collect(),
            value: 0.0,
            action: vec![0.3, 0.0],
            sigma: vec![0.2, 0.2],
        })
        .collect();
    let mut net = DcsParams::new(8, 0);
    net.max_units = units;
    let ac = ActorCritic::new(net, ActorCriticParams::new(2), &rules).expect("valid");
    let inputs = (0..1024)
        .map(|_| (0..8).map(|_| 2.0 * rng.random::<Real>()).collect())
        .collect();
    (ac, inputs)
}
