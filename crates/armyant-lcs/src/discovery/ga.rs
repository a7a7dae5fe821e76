//! [`GeneticAlgorithm`]: the SPIE paper's rule discovery (seed 000, SPIE 2591
//! §3; SPEC §1).

use super::{DiscoveryContext, RuleDiscovery};
use crate::Real;
use crate::classifier::Classifier;
use crate::condition::{Symbol, Ternary};
use crate::selection::{MIN_BID, spin};
use armyant_core::Rng;
use rand::Rng as _;

/// The SPIE paper's GA. Every `period` cycles:
///
/// 1. pick parent 1 by roulette on strength (strengths floored at
///    [`MIN_BID`]);
/// 2. with probability `crossover` pick parent 2 the same way and cross over
///    at a random point `p ∈ [1, L)` of the concatenated condition + action
///    string (`L = (k+1)·l`): the child takes parent 1's symbols before `p`
///    and parent 2's from `p` on; otherwise the child replicates parent 1.
///    A parent 2 equal to parent 1 counts as one parent;
/// 3. strength sharing (total conserved): the child and its parents split the
///    parents' strength equally — one parent: each gets `S1/2`; two parents:
///    each of the three gets `(S1+S2)/3`. The child's counters start at 0;
/// 4. the child replaces a victim drawn by roulette on `max_j S_j − S_i` among
///    the non-parents (so a classifier as strong as the strongest is never
///    drawn unless every non-parent is; then the draw is uniform among them).
///    The victim's strength leaves the system. With no non-parent (n ≤ the
///    number of parents), no child is made;
/// 5. three-way mutation over the whole population: each position keeps its
///    symbol with probability `1 − mutation`, else becomes one of the two
///    other symbols with equal chance.
///
/// Tag columns (the context's `protected` flags) are never changed: the
/// child's tag columns are always parent 1's (crossover copies only non-tag
/// positions from parent 2) and mutation skips them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneticAlgorithm {
    /// Run every `period` cycles.
    pub period: u64,
    /// Crossover probability `χ`.
    pub crossover: Real,
    /// Mutation rate `μ`.
    pub mutation: Real,
}

/// What one GA step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GaEvent {
    /// Parent 1.
    pub parent: usize,
    /// Parent 2, when crossover happened with a distinct second parent.
    pub second_parent: Option<usize>,
    /// The crossover point, when crossover happened.
    pub crossover_point: Option<usize>,
    /// The index the child was written to (the replaced classifier), if a child was made.
    pub child: Option<usize>,
    /// Positions changed by mutation over the whole population.
    pub mutated: usize,
}

impl GeneticAlgorithm {
    /// One GA step, regardless of `period`: reproduction, replacement, then
    /// mutation of the whole population. `protected` flags the tag columns.
    pub fn step(
        &self,
        population: &mut [Classifier],
        protected: &[bool],
        rng: &mut Rng,
    ) -> Option<GaEvent> {
        let n = population.len();
        let strength = |i: usize| {
            let s = population[i].strength;
            if s.is_nan() { MIN_BID } else { s.max(MIN_BID) }
        };
        let p1 = spin(n, strength, |_| true, rng)?;
        let mut p2 = None;
        let mut point = None;
        if rng.random::<Real>() < self.crossover {
            let q = spin(n, strength, |_| true, rng)?;
            let total_len = population[p1].conditions.len() * protected.len() + protected.len();
            if q != p1 && total_len >= 2 {
                p2 = Some(q);
                point = Some(rng.random_range(1..total_len));
            }
        }
        let max = population
            .iter()
            .map(|c| c.strength)
            .fold(Real::NEG_INFINITY, Real::max);
        let victim = spin(
            n,
            |i| max - population[i].strength,
            |i| i != p1 && Some(i) != p2,
            rng,
        );
        if let Some(v) = victim {
            let (child, parent) = pair(population, v, p1);
            child.copy_from(parent);
            child.age = 0;
            child.experience = 0;
            child.fired = 0;
            if let (Some(q), Some(p)) = (p2, point) {
                let (child, other) = pair(population, v, q);
                cross(child, other, p, protected);
            }
            match p2 {
                None => {
                    let half = population[p1].strength / 2.0;
                    population[p1].strength = half;
                    population[v].strength = half;
                }
                Some(q) => {
                    let third = (population[p1].strength + population[q].strength) / 3.0;
                    population[p1].strength = third;
                    population[q].strength = third;
                    population[v].strength = third;
                }
            }
        }
        let mut mutated = 0;
        if self.mutation > 0.0 {
            for c in population.iter_mut() {
                mutated += mutate(c, protected, self.mutation, rng);
            }
        }
        Some(GaEvent {
            parent: p1,
            second_parent: p2,
            crossover_point: point,
            child: victim,
            mutated,
        })
    }
}

impl RuleDiscovery for GeneticAlgorithm {
    fn name(&self) -> &'static str {
        "ga"
    }

    fn discover(&mut self, ctx: &mut DiscoveryContext<'_>, rng: &mut Rng) {
        if self.period == 0 || ctx.tick == 0 || !ctx.tick.is_multiple_of(self.period) {
            return;
        }
        if let Some(GaEvent { child: Some(v), .. }) = self.step(ctx.population, ctx.protected, rng)
        {
            ctx.replaced.push(v);
        }
    }
}

/// `(&mut population[a], &population[b])` for `a != b`.
fn pair(population: &mut [Classifier], a: usize, b: usize) -> (&mut Classifier, &Classifier) {
    debug_assert_ne!(a, b);
    if a < b {
        let (lo, hi) = population.split_at_mut(b);
        (&mut lo[a], &hi[0])
    } else {
        let (lo, hi) = population.split_at_mut(a);
        (&mut hi[0], &lo[b])
    }
}

/// One-point crossover: positions `>= point` of the concatenated condition +
/// action string of `child` take `other`'s symbols, except protected (tag)
/// columns. Words are `protected.len()` symbols long.
pub fn cross(child: &mut Classifier, other: &Classifier, point: usize, protected: &[bool]) {
    let l = protected.len();
    let words = child
        .conditions
        .iter_mut()
        .zip(&other.conditions)
        .chain(std::iter::once((&mut child.action, &other.action)));
    for (w, (dst, src)) in words.enumerate() {
        for (j, &tag) in protected.iter().enumerate() {
            let at = w * l + j;
            if at >= point && !tag && j < dst.len() && j < src.len() {
                dst.set(j, src.get(j));
            }
        }
    }
}

/// Three-way mutation of every unprotected position of `c` (conditions and
/// action) with rate `rate`: a position keeps its symbol with probability
/// `1 − rate`, else becomes one of the two other symbols with equal chance.
/// Returns the number of positions changed.
pub fn mutate(c: &mut Classifier, protected: &[bool], rate: Real, rng: &mut Rng) -> usize {
    let mut changed = 0;
    for word in c
        .conditions
        .iter_mut()
        .chain(std::iter::once(&mut c.action))
    {
        changed += mutate_word(word, protected, rate, rng);
    }
    changed
}

fn mutate_word(word: &mut Ternary, protected: &[bool], rate: Real, rng: &mut Rng) -> usize {
    let mut changed = 0;
    for i in 0..word.len() {
        if protected.get(i).copied().unwrap_or(false) {
            continue;
        }
        if rng.random::<Real>() < rate {
            let others = match word.get(i) {
                Symbol::Zero => [Symbol::One, Symbol::Hash],
                Symbol::One => [Symbol::Zero, Symbol::Hash],
                Symbol::Hash => [Symbol::Zero, Symbol::One],
            };
            word.set(i, others[usize::from(rng.random::<bool>())]);
            changed += 1;
        }
    }
    changed
}
