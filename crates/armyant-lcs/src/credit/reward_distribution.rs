//! [`RewardDistribution`]: the SPIE paper's reward distribution function
//! (seed 000, SPIE 2591 §3; SPEC §1 "The animat payoff").

use super::{CreditAssignment, CreditContext};
use crate::Real;

/// With `A = { i ∈ E : a_i equals a winner's action }` (actions compared
/// after resolution against the matched message):
///
/// - `S_i ← S_i + v/|A|` for `i ∈ A`,
/// - `S_i ← S_i·(1 − W_pen)` for `i ∈ E \ A`,
///
/// and nothing else changes. No bids are paid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RewardDistribution {
    /// Penalty factor `W_pen ∈ [0, 1]`.
    pub w_pen: Real,
}

impl RewardDistribution {
    fn in_action_set(ctx: &CreditContext<'_>, j: usize) -> bool {
        ctx.winner_positions
            .iter()
            .any(|&p| ctx.actions[p] == ctx.actions[j])
    }
}

impl CreditAssignment for RewardDistribution {
    fn name(&self) -> &'static str {
        "reward_distribution"
    }

    fn reinforce(&mut self, payoff: Real, ctx: &mut CreditContext<'_>) {
        if ctx.winners.is_empty() {
            return;
        }
        let size = (0..ctx.eligible.len())
            .filter(|&j| Self::in_action_set(ctx, j))
            .count();
        let share = payoff / size as Real;
        for j in 0..ctx.eligible.len() {
            let inside = Self::in_action_set(ctx, j);
            let s = &mut ctx.population[ctx.eligible[j]].strength;
            if inside {
                *s += share;
            } else {
                *s *= 1.0 - self.w_pen;
            }
        }
    }
}
