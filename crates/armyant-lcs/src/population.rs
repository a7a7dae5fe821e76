//! Building populations: random classifiers with fixed tag columns.

use crate::Real;
use crate::classifier::Classifier;
use crate::condition::{Symbol, Ternary};
use crate::system::LcsParams;
use armyant_core::Rng;
use rand::Rng as _;

/// A random word of `len` symbols: `#` with probability `p_hash`, otherwise
/// `0` or `1` with equal chance.
pub fn random_word(len: usize, p_hash: Real, rng: &mut Rng) -> Ternary {
    let mut t = Ternary::all_hash(len);
    for i in 0..len {
        let s = if rng.random::<f64>() < p_hash {
            Symbol::Hash
        } else {
            Symbol::from_bit(rng.random::<bool>())
        };
        t.set(i, s);
    }
    t
}

/// A random classifier for `params`: conditions and action random from
/// {0, 1, #} (`P(#) = dont_care_probability`), except the tag columns, which
/// get the sensor tag in every condition and the effector tag in the action
/// (when the layout is not empty). Strength is `initial_strength`.
pub fn random_classifier(params: &LcsParams, rng: &mut Rng) -> Classifier {
    let l = params.message_len;
    let p = params.dont_care_probability;
    let conditions = (0..params.conditions_per_rule)
        .map(|_| {
            let mut c = random_word(l, p, rng);
            params.tags.stamp(&mut c, &params.tags.sensor);
            c
        })
        .collect();
    let mut action = random_word(l, p, rng);
    params.tags.stamp(&mut action, &params.tags.effector);
    Classifier::new(conditions, action, params.initial_strength)
}

/// `n = params.population` random classifiers.
pub fn random_population(params: &LcsParams, rng: &mut Rng) -> Vec<Classifier> {
    (0..params.population)
        .map(|_| random_classifier(params, rng))
        .collect()
}
