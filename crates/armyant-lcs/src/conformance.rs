//! The shared suite every [`Learner`] passes: small tasks with a known right
//! answer, public so that every crate implementing a scheme (SPIE reward
//! distribution, bucket brigade, QLCS, QPRS, XCS, …) runs the same checks in
//! its own tests.
//!
//! Each check takes a factory `make(seed) -> L` building a fresh learner,
//! runs it on [`SuiteConfig::seeds`] seeds (seed `s` also drives the task's
//! and the learner's random streams, `SeedStreams::new(s).stream("task")` and
//! `.stream("learner")`), and returns `Err` with a message naming the task,
//! the failing seeds and what was wrong. A check passes when at least
//! [`SuiteConfig::min_successes`] seeds succeed.
//!
//! - [`two_armed_bandit`]: one step per episode; one arm pays 1 with
//!   probability 0.8, the other with 0.2 (which arm is good alternates with
//!   the seed). After the training episodes the greedy action must be the
//!   good arm.
//! - [`two_step_chain`]: delayed reward. In state A (all inputs 0) the
//!   *forward* action leads to state B (first input 1), the other action ends
//!   the episode with 0; in B the *right* action pays 1, the other 0, and the
//!   episode ends. A's immediate payoff is 0 either way, so preferring
//!   forward in A needs credit passed back from B. Both greedy choices must
//!   be right.
//! - [`frozen_learner_keeps_its_values`]: after `set_learning(false)`,
//!   acting and rewarding change no [`value`](Learner::value).
//! - [`same_seed_same_behaviour`]: two learners from the same seed, driven
//!   the same way, act identically.
//! - [`serde_round_trip`]: a value survives JSON serialisation unchanged.
//! - [`corridor_trials_to_learn`]: a measurement rather than a check —
//!   training episodes until the greedy policy walks an `N`-cell
//!   [`Corridor`] paid only at its end.
//!
//! ```
//! use armyant_lcs::conformance::{SuiteConfig, two_armed_bandit};
//! use armyant_lcs::{CreditParams, LcsLearner, QConvention, Selection};
//! let make = |_seed| {
//!     let credit = CreditParams::Qlcs { alpha: 0.2, gamma: 0.9, convention: QConvention::Reward };
//!     LcsLearner::table(1, 1, credit, Selection::EpsilonGreedy { epsilon: 0.2 }, 0.0).unwrap()
//! };
//! two_armed_bandit(make, &SuiteConfig::default()).unwrap();
//! ```

use crate::Real;
use crate::learner::Learner;
use armyant_core::{Rng, SeedStreams};
use rand::Rng as _;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::fmt::Debug;

/// How long and over how many seeds the checks run.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteConfig {
    /// Seeds `0..seeds` are tried.
    pub seeds: u64,
    /// A check passes when at least this many seeds succeed.
    pub min_successes: u64,
    /// Exploring training episodes per seed.
    pub episodes: usize,
}

impl Default for SuiteConfig {
    /// 10 seeds, all of which must succeed, 400 training episodes each.
    fn default() -> Self {
        Self {
            seeds: 10,
            min_successes: 10,
            episodes: 400,
        }
    }
}

fn streams(seed: u64) -> (Rng, Rng) {
    let s = SeedStreams::new(seed);
    (s.stream("task"), s.stream("learner"))
}

fn verdict(task: &str, failures: Vec<String>, cfg: &SuiteConfig) -> Result<(), String> {
    let passed = cfg.seeds - failures.len() as u64;
    if passed >= cfg.min_successes {
        Ok(())
    } else {
        Err(format!(
            "{task}: {passed} of {} seeds succeeded, {} needed; failures: {}",
            cfg.seeds,
            cfg.min_successes,
            failures.join("; ")
        ))
    }
}

fn check_shape<L: Learner>(l: &L, task: &str, min_inputs: usize) -> Result<(), String> {
    if l.actions() < 2 {
        return Err(format!(
            "{task}: learner `{}` has {} action(s), needs 2",
            l.name(),
            l.actions()
        ));
    }
    if l.input_bits() < min_inputs {
        return Err(format!(
            "{task}: learner `{}` has {} input bit(s), needs {min_inputs}",
            l.name(),
            l.input_bits()
        ));
    }
    Ok(())
}

/// Runs `check` for each of `cfg.seeds` seeds on the learner `make` builds
/// for it (its shape checked first, with `min_inputs` input bits at least),
/// with the seed's task and learner streams; collects the failures `check`
/// reports.
fn per_seed<L: Learner>(
    make: impl Fn(u64) -> L,
    cfg: &SuiteConfig,
    task: &str,
    min_inputs: usize,
    mut check: impl FnMut(u64, &mut L, &mut Rng, &mut Rng) -> Option<String>,
) -> Result<Vec<String>, String> {
    let mut failures = Vec::new();
    for seed in 0..cfg.seeds {
        let mut l = make(seed);
        check_shape(&l, task, min_inputs)?;
        let (mut task_rng, mut rng) = streams(seed);
        failures.extend(check(seed, &mut l, &mut task_rng, &mut rng));
    }
    Ok(failures)
}

/// The two-armed bandit (see the [module docs](self)): the good arm is action
/// `seed % 2`; any action other than the good arm pays like the bad arm.
pub fn two_armed_bandit<L: Learner>(
    make: impl Fn(u64) -> L,
    cfg: &SuiteConfig,
) -> Result<(), String> {
    const TASK: &str = "two-armed bandit";
    let failures = per_seed(make, cfg, TASK, 0, |seed, l, task, rng| {
        let input = vec![false; l.input_bits()];
        let good = (seed % 2) as usize;
        for _ in 0..cfg.episodes {
            let a = l.act(&input, true, rng);
            let p = if a == good { 0.8 } else { 0.2 };
            let r = if task.random::<Real>() < p { 1.0 } else { 0.0 };
            l.reward(r, rng);
            l.end_episode(rng);
        }
        l.set_learning(false);
        let greedy = l.act(&input, false, rng);
        (greedy != good).then(|| {
            format!(
                "seed {seed}: greedy arm {greedy}, good arm {good} (values {:?} vs {:?})",
                l.value(&input, greedy),
                l.value(&input, good)
            )
        })
    })?;
    verdict(TASK, failures, cfg)
}

/// One episode of the two-step chain; returns the total payoff.
fn chain_episode<L: Learner>(
    l: &mut L,
    forward: usize,
    right: usize,
    explore: bool,
    rng: &mut Rng,
) -> Real {
    let n = l.input_bits();
    let a_state = vec![false; n];
    let mut b_state = vec![false; n];
    b_state[0] = true;
    let a = l.act(&a_state, explore, rng);
    if a != forward {
        l.reward(0.0, rng);
        l.end_episode(rng);
        return 0.0;
    }
    l.reward(0.0, rng);
    let b = l.act(&b_state, explore, rng);
    let r = if b == right { 1.0 } else { 0.0 };
    l.reward(r, rng);
    l.end_episode(rng);
    r
}

/// The two-step chain (see the [module docs](self)): forward is action
/// `seed % 2`, the right action in B is `(seed / 2) % 2`. Needs at least one
/// input bit.
pub fn two_step_chain<L: Learner>(
    make: impl Fn(u64) -> L,
    cfg: &SuiteConfig,
) -> Result<(), String> {
    const TASK: &str = "two-step chain";
    let failures = per_seed(make, cfg, TASK, 1, |seed, l, _, rng| {
        let forward = (seed % 2) as usize;
        let right = ((seed / 2) % 2) as usize;
        for _ in 0..cfg.episodes {
            chain_episode(l, forward, right, true, rng);
        }
        l.set_learning(false);
        let n = l.input_bits();
        let a_state = vec![false; n];
        let mut b_state = vec![false; n];
        b_state[0] = true;
        let ga = l.act(&a_state, false, rng);
        l.end_episode(rng);
        let gb = l.act(&b_state, false, rng);
        l.end_episode(rng);
        (ga != forward || gb != right).then(|| {
            format!(
                "seed {seed}: greedy A→{ga} (forward {forward}, values {:?}/{:?}), B→{gb} (right {right})",
                l.value(&a_state, forward),
                l.value(&a_state, 1 - forward),
            )
        })
    })?;
    verdict(TASK, failures, cfg)
}

/// Trains on the bandit for `cfg.episodes` episodes, freezes the learner,
/// runs as many more (exploring and rewarded), and checks that every
/// [`value`](Learner::value) over both arms is unchanged.
pub fn frozen_learner_keeps_its_values<L: Learner>(
    make: impl Fn(u64) -> L,
    cfg: &SuiteConfig,
) -> Result<(), String> {
    const TASK: &str = "frozen learner";
    let failures = per_seed(make, cfg, TASK, 0, |seed, l, task, rng| {
        let input = vec![false; l.input_bits()];
        let mut run = |l: &mut L, rng: &mut Rng| {
            for _ in 0..cfg.episodes {
                let a = l.act(&input, true, rng);
                let r = if a == 0 { task.random::<Real>() } else { 0.5 };
                l.reward(r, rng);
                l.end_episode(rng);
            }
        };
        run(l, rng);
        let before: Vec<_> = (0..l.actions()).map(|a| l.value(&input, a)).collect();
        l.set_learning(false);
        run(l, rng);
        let after: Vec<_> = (0..l.actions()).map(|a| l.value(&input, a)).collect();
        (before != after).then(|| format!("seed {seed}: values {before:?} became {after:?}"))
    })?;
    // Every seed must keep its values: freezing is not statistical.
    verdict(
        TASK,
        failures,
        &SuiteConfig {
            min_successes: cfg.seeds,
            ..cfg.clone()
        },
    )
}

/// Two learners made from the same seed and driven on the two-step chain
/// with the same streams must choose the same actions throughout.
pub fn same_seed_same_behaviour<L: Learner>(
    make: impl Fn(u64) -> L,
    cfg: &SuiteConfig,
) -> Result<(), String> {
    for seed in 0..cfg.seeds {
        let mut a = make(seed);
        let mut b = make(seed);
        check_shape(&a, "determinism", 1)?;
        let (_, mut ra) = streams(seed);
        let (_, mut rb) = streams(seed);
        for ep in 0..cfg.episodes {
            let pa = chain_episode(&mut a, 0, 1, true, &mut ra);
            let pb = chain_episode(&mut b, 0, 1, true, &mut rb);
            if pa != pb {
                return Err(format!(
                    "determinism: seed {seed}, episode {ep}: payoffs {pa} vs {pb}"
                ));
            }
        }
        let n = a.input_bits();
        for s in [vec![false; n], {
            let mut v = vec![false; n];
            v[0] = true;
            v
        }] {
            for act in 0..a.actions() {
                if a.value(&s, act) != b.value(&s, act) {
                    return Err(format!(
                        "determinism: seed {seed}: values differ at {s:?}/{act}"
                    ));
                }
            }
        }
    }
    Ok(())
}

/// `value` serialised to JSON and back must equal itself.
pub fn serde_round_trip<T>(value: &T) -> Result<(), String>
where
    T: Serialize + DeserializeOwned + PartialEq + Debug,
{
    let text = serde_json::to_string(value).map_err(|e| format!("serialise {value:?}: {e}"))?;
    let back: T = serde_json::from_str(&text).map_err(|e| format!("deserialise `{text}`: {e}"))?;
    if &back == value {
        Ok(())
    } else {
        Err(format!(
            "round trip changed {value:?} into {back:?} (via `{text}`)"
        ))
    }
}

/// The corridor of [`corridor_trials_to_learn`]: `states` cells in a row,
/// the state's index in binary on the learner's input bits (most
/// significant first). In cell `i` the *forward* action is `i % 2`: it moves
/// to cell `i + 1`; any other action stays put. Stepping forward out of the
/// last cell pays 1 and ends the episode; every other step pays 0; an
/// episode is cut off after `4 × states` steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Corridor {
    /// Number of cells (≥ 1); the learner needs `ceil(log2(states))` input bits.
    pub states: usize,
}

impl Corridor {
    fn input(&self, cell: usize, bits: usize) -> Vec<bool> {
        (0..bits).map(|j| cell >> (bits - 1 - j) & 1 == 1).collect()
    }

    /// Runs one episode from cell 0; returns true when it reached the end.
    /// With `explore = false` and learning off this is the greedy test, and
    /// success requires `states` forward moves in a row.
    pub fn episode<L: Learner>(&self, l: &mut L, explore: bool, rng: &mut Rng) -> bool {
        let bits = l.input_bits();
        let limit = if explore {
            4 * self.states
        } else {
            self.states
        };
        let mut cell = 0;
        for _ in 0..limit {
            let a = l.act(&self.input(cell, bits), explore, rng);
            if a == cell % 2 {
                cell += 1;
                if cell == self.states {
                    l.reward(1.0, rng);
                    l.end_episode(rng);
                    return true;
                }
            }
            l.reward(0.0, rng);
        }
        l.end_episode(rng);
        false
    }
}

/// Trains a fresh learner per seed on the [`Corridor`], testing the greedy
/// policy (learning off) before training and after every `check_every`
/// training episodes; returns, per seed in `0..seeds`, the number of
/// training episodes after which the greedy policy first walked the whole
/// corridor, or `None` within `max_episodes`. This measures how fast a
/// scheme builds a chain of `states` rules when only the last one is paid
/// (SPEC §2.1's observation about the bucket brigade).
pub fn corridor_trials_to_learn<L: Learner>(
    make: impl Fn(u64) -> L,
    corridor: Corridor,
    seeds: u64,
    max_episodes: usize,
    check_every: usize,
) -> Vec<Option<usize>> {
    (0..seeds)
        .map(|seed| {
            let mut l = make(seed);
            let (_, mut rng) = streams(seed);
            let mut test_rng = SeedStreams::new(seed).stream("test");
            let mut trained = 0;
            loop {
                l.set_learning(false);
                let ok = corridor.episode(&mut l, false, &mut test_rng);
                l.set_learning(true);
                if ok {
                    return Some(trained);
                }
                if trained >= max_episodes {
                    return None;
                }
                for _ in 0..check_every.max(1) {
                    corridor.episode(&mut l, true, &mut rng);
                }
                trained += check_every.max(1);
            }
        })
        .collect()
}
