//! Conflict resolution: choosing the auction's winners among the eligible
//! classifiers' bids (SPEC §1 step 4).

use crate::{Classifier, Real};
use armyant_core::Rng;
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// The floor applied to roulette bids, so that zero or negative bids keep a
/// well-defined (vanishing) probability and an all-zero auction is uniform.
pub const MIN_BID: Real = Real::MIN_POSITIVE;

/// How winners are drawn from the eligible set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Selection {
    /// Roulette wheel: `P_i = B_i / Σ_j B_j`, bids floored at [`MIN_BID`].
    Roulette,
    /// Boltzmann: `P_i = exp(B_i/T) / Σ_j exp(B_j/T)`, computed with the
    /// largest bid subtracted first so large bids cannot overflow.
    Boltzmann {
        /// Temperature `T > 0`; low values approach the greedy choice.
        temperature: Real,
    },
    /// ε-greedy: with probability `ε` a uniformly random index, otherwise the
    /// largest bid (ties broken uniformly at random). `ε = 0` is the greedy
    /// (exploit) choice.
    EpsilonGreedy {
        /// Exploration probability `ε ∈ [0, 1]`.
        epsilon: Real,
    },
}

/// Draws up to `count` distinct indices into `bids`, without replacement,
/// each draw over the indices not yet drawn with the probabilities of
/// `selection`. `out` is cleared first and receives the indices in draw
/// order (which is posting order, so the first drawn wins a scarce board
/// slot). Never allocates when `out` has capacity `count`.
///
/// ```
/// use armyant_lcs::{Selection, select_winners};
/// use rand::SeedableRng;
/// let mut rng = armyant_core::Rng::seed_from_u64(1);
/// let mut out = Vec::new();
/// select_winners(&[1.0, 0.0, 3.0], 2, &Selection::Roulette, &mut rng, &mut out);
/// assert_eq!(out.len(), 2);
/// assert_ne!(out[0], out[1]);
/// ```
pub fn select_winners(
    bids: &[Real],
    count: usize,
    selection: &Selection,
    rng: &mut Rng,
    out: &mut Vec<usize>,
) {
    out.clear();
    let count = count.min(bids.len());
    match selection {
        Selection::Roulette => {
            let weight = |i: usize| {
                let b = bids[i];
                if b.is_nan() { MIN_BID } else { b.max(MIN_BID) }
            };
            for _ in 0..count {
                let pick = spin(bids.len(), weight, |i| !out.contains(&i), rng);
                out.extend(pick);
            }
        }
        Selection::Boltzmann { temperature } => {
            let t = *temperature;
            let max = bids
                .iter()
                .copied()
                .filter(|b| b.is_finite())
                .fold(Real::NEG_INFINITY, Real::max);
            let weight = |i: usize| {
                let b = bids[i];
                if b.is_finite() && max.is_finite() {
                    ((b - max) / t).exp()
                } else if b == Real::INFINITY {
                    1.0
                } else {
                    0.0
                }
            };
            for _ in 0..count {
                let pick = spin(bids.len(), weight, |i| !out.contains(&i), rng);
                out.extend(pick);
            }
        }
        Selection::EpsilonGreedy { epsilon } => {
            for _ in 0..count {
                let pick = if rng.random::<Real>() < *epsilon {
                    spin(bids.len(), |_| 1.0, |i| !out.contains(&i), rng)
                } else {
                    greedy(bids, |i| !out.contains(&i), rng)
                };
                out.extend(pick);
            }
        }
    }
}

/// The allowed index with the largest bid (NaN counts as −∞), ties broken
/// uniformly at random; `None` when no index is allowed.
fn greedy(bids: &[Real], allowed: impl Fn(usize) -> bool, rng: &mut Rng) -> Option<usize> {
    let key = |b: Real| if b.is_nan() { Real::NEG_INFINITY } else { b };
    let best = (0..bids.len())
        .filter(|&i| allowed(i))
        .map(|i| key(bids[i]))
        .fold(None, |m: Option<Real>, b| Some(m.map_or(b, |m| m.max(b))))?;
    let ties = (0..bids.len())
        .filter(|&i| allowed(i) && key(bids[i]) == best)
        .count();
    let r = rng.random_range(0..ties);
    (0..bids.len())
        .filter(|&i| allowed(i) && key(bids[i]) == best)
        .nth(r)
}

/// One roulette draw over the indices `0..n` with `allowed(i)`, with
/// probability proportional to `weight(i)` (negative or non-finite weights
/// count as 0; an index of weight 0 is never drawn unless every allowed
/// weight is 0, in which case the draw is uniform over the allowed indices).
/// `None` when no index is allowed.
pub(crate) fn spin(
    n: usize,
    weight: impl Fn(usize) -> Real,
    allowed: impl Fn(usize) -> bool,
    rng: &mut Rng,
) -> Option<usize> {
    let w = |i: usize| {
        let x = weight(i);
        if x.is_finite() && x > 0.0 { x } else { 0.0 }
    };
    let mut total = 0.0;
    let mut allowed_count = 0usize;
    for i in (0..n).filter(|&i| allowed(i)) {
        total += w(i);
        allowed_count += 1;
    }
    if allowed_count == 0 {
        return None;
    }
    if !(total.is_finite() && total > 0.0) {
        let r = rng.random_range(0..allowed_count);
        return (0..n).filter(|&i| allowed(i)).nth(r);
    }
    let u = rng.random::<Real>() * total;
    let mut acc = 0.0;
    let mut last_positive = None;
    for i in (0..n).filter(|&i| allowed(i)) {
        let wi = w(i);
        if wi > 0.0 {
            acc += wi;
            last_positive = Some(i);
            if u < acc {
                return Some(i);
            }
        }
    }
    // Rounding left `u` at or beyond the accumulated total.
    last_positive
}

/// A weak rule to replace, drawn by roulette on `max_j S_j − S_i`: uniform
/// when all are equal; the weakest when rounding leaves a sliver; `None` for
/// an empty population. Covering and the DLCS's received rules use it.
pub fn weak_rule(population: &[Classifier], rng: &mut Rng) -> Option<usize> {
    if population.is_empty() {
        return None;
    }
    let max = population
        .iter()
        .map(|c| c.strength)
        .fold(Real::NEG_INFINITY, Real::max);
    let total: Real = population.iter().map(|c| max - c.strength).sum();
    if !(total > 0.0 && total.is_finite()) {
        return Some(rng.random_range(0..population.len()));
    }
    let mut spin = rng.random::<Real>() * total;
    for (i, c) in population.iter().enumerate() {
        spin -= max - c.strength;
        if spin < 0.0 {
            return Some(i);
        }
    }
    population
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.strength.total_cmp(&b.1.strength))
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn asking_for_more_winners_than_bids_returns_every_index_once() {
        let mut rng = Rng::seed_from_u64(3);
        let mut out = Vec::new();
        select_winners(
            &[1.0, 2.0, 3.0],
            10,
            &Selection::Roulette,
            &mut rng,
            &mut out,
        );
        let mut sorted = out.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, vec![0, 1, 2]);
    }

    #[test]
    fn a_zero_weight_index_is_never_spun_while_others_weigh_something() {
        let mut rng = Rng::seed_from_u64(4);
        for _ in 0..1000 {
            let i = spin(3, |i| [0.0, 1.0, 0.0][i], |_| true, &mut rng);
            assert_eq!(i, Some(1));
        }
    }

    #[test]
    fn greedy_picks_the_largest_bid_and_breaks_ties_at_random() {
        let mut rng = Rng::seed_from_u64(6);
        let mut out = Vec::new();
        let sel = Selection::EpsilonGreedy { epsilon: 0.0 };
        let mut seen = [0usize; 3];
        for _ in 0..400 {
            select_winners(&[2.0, -1.0, 2.0], 1, &sel, &mut rng, &mut out);
            seen[out[0]] += 1;
        }
        assert_eq!(seen[1], 0);
        assert!(seen[0] > 150 && seen[2] > 150, "{seen:?}");
        select_winners(&[2.0, -1.0, 3.0], 3, &sel, &mut rng, &mut out);
        assert_eq!(out, vec![2, 0, 1]);
    }

    #[test]
    fn huge_boltzmann_bids_do_not_overflow() {
        let mut rng = Rng::seed_from_u64(5);
        let mut out = Vec::new();
        let sel = Selection::Boltzmann { temperature: 1.0 };
        select_winners(&[1e6, 1e6 - 1000.0], 1, &sel, &mut rng, &mut out);
        assert_eq!(out, vec![0]);
    }
}
