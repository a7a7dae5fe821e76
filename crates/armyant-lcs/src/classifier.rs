//! [`Classifier`]: one rule `C_i = (c_i1, …, c_ik, a_i)` with its strength and
//! bookkeeping.

use crate::Real;
use crate::condition::Ternary;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A classifier: `k ≥ 1` conjunctive condition words, one action word, a
/// strength and bookkeeping counters.
///
/// Its [`Display`](fmt::Display) form is one line of a rule file:
/// `01#1#0 : 1000#1  S=12.3 age=40 exp=3 fired=2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Classifier {
    /// The condition words; every one must be matched by some board message.
    pub conditions: Vec<Ternary>,
    /// The action word; `#` passes the bit of the message that matched the
    /// first condition through.
    pub action: Ternary,
    /// Strength `S_i`, the rule's figure of merit (its bids are `b·S_i`).
    pub strength: Real,
    /// Cycles lived since the rule was created (or loaded).
    pub age: u64,
    /// Cycles in which the rule was eligible (all conditions matched).
    pub experience: u64,
    /// Cycles in which the rule won the auction and posted.
    pub fired: u64,
}

impl Classifier {
    /// A fresh classifier with zeroed counters.
    pub fn new(conditions: Vec<Ternary>, action: Ternary, strength: Real) -> Classifier {
        Classifier {
            conditions,
            action,
            strength,
            age: 0,
            experience: 0,
            fired: 0,
        }
    }

    /// Mean specificity of the condition words (0 when there are none).
    pub fn specificity(&self) -> Real {
        if self.conditions.is_empty() {
            0.0
        } else {
            self.conditions
                .iter()
                .map(Ternary::specificity)
                .sum::<Real>()
                / self.conditions.len() as Real
        }
    }

    /// Makes `self` a copy of `other`, reusing word storage.
    pub fn copy_from(&mut self, other: &Classifier) {
        self.conditions.truncate(other.conditions.len());
        for (d, s) in self.conditions.iter_mut().zip(&other.conditions) {
            d.copy_from(s);
        }
        let have = self.conditions.len();
        self.conditions
            .extend(other.conditions[have..].iter().cloned());
        self.action.copy_from(&other.action);
        self.strength = other.strength;
        self.age = other.age;
        self.experience = other.experience;
        self.fired = other.fired;
    }
}

impl fmt::Display for Classifier {
    /// One rule-file line. The strength uses Rust's shortest round-trip
    /// formatting, so parsing the line gives back exactly this strength.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, c) in self.conditions.iter().enumerate() {
            if i > 0 {
                f.write_str(" ")?;
            }
            write!(f, "{c}")?;
        }
        write!(
            f,
            " : {}  S={} age={} exp={} fired={}",
            self.action, self.strength, self.age, self.experience, self.fired
        )
    }
}
