//! [`NoCredit`]: the deterministic classifier system's credit scheme.

use super::{CreditAssignment, CreditContext};
use crate::Real;

/// Leaves every strength unchanged (SPEC §1 "Deterministic classifier system").
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NoCredit;

impl CreditAssignment for NoCredit {
    fn name(&self) -> &'static str {
        "none"
    }

    fn reinforce(&mut self, _payoff: Real, _ctx: &mut CreditContext<'_>) {}
}
