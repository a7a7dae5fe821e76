//! Helpers shared by the integration tests.

use armyant_lcs::{
    ClassifierSystem, CreditParams, DiscoveryParams, LcsParams, Message, RuleBase, TagLayout,
};
use rand::SeedableRng;

pub type Rng = armyant_core::Rng;

pub fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

pub fn msg(s: &str) -> Message {
    s.parse().expect("test message")
}

/// Parameters with no tags, every posting to the output, and the given l, k, m.
pub fn plain_params(l: usize, k: usize, m: usize) -> LcsParams {
    LcsParams {
        message_len: l,
        conditions_per_rule: k,
        board_capacity: m,
        tags: TagLayout::none(),
        ..LcsParams::default()
    }
}

/// A rule base from rule lines (version and header added).
pub fn rules(l: usize, k: usize, lines: &[&str]) -> RuleBase {
    let text = format!("# armyant rules v1\n# l={l} k={k}\n{}\n", lines.join("\n"));
    RuleBase::parse(&text).expect("test rule base")
}

pub fn system(
    params: LcsParams,
    lines: &[&str],
    credit: CreditParams,
    discovery: DiscoveryParams,
) -> ClassifierSystem {
    let rb = rules(params.message_len, params.conditions_per_rule, lines);
    ClassifierSystem::from_rules(params, rb, credit, discovery).expect("test system")
}

pub fn strengths(lcs: &ClassifierSystem) -> Vec<f64> {
    lcs.population().iter().map(|c| c.strength).collect()
}

/// `|observed - expected| <= 5 sigma` for a binomial count.
pub fn assert_binomial(observed: usize, trials: usize, p: f64, what: &str) {
    let mean = trials as f64 * p;
    let sigma = (trials as f64 * p * (1.0 - p)).sqrt();
    let dev = (observed as f64 - mean).abs();
    assert!(
        dev <= 5.0 * sigma + 1e-9,
        "{what}: observed {observed} of {trials}, expected {mean:.1} ± {:.1} (5σ)",
        5.0 * sigma
    );
}
