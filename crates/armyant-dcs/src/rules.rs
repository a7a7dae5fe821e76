//! DCS units as fuzzy rules: prior knowledge in ([`FuzzyRule`]) and every
//! unit out as a zero-order Sugeno rule with a certainty ([`SugenoRule`],
//! [`RuleSet`]). The normalised RBF output is exactly weighted-average
//! defuzzification (seed §2.3), so the export is the controller itself.

use crate::error::DcsError;
use armyant_core::Real;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// A prior rule: "IF s is about `centre` THEN value `value`, action `action`
/// with spread `sigma`" (seed eq. 16).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyRule {
    /// The premise: the input the rule is about.
    pub centre: Vec<Real>,
    /// Initial value estimate `V`.
    pub value: Real,
    /// The conclusion: prototype action `μ`.
    pub action: Vec<Real>,
    /// The spread `σ` of each action component (small = certain).
    pub sigma: Vec<Real>,
}

/// One unit read as a Sugeno rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SugenoRule {
    /// Premise centre (Gaussian membership of the rule set's width).
    pub centre: Vec<Real>,
    /// The critic's value `V_i`.
    pub value: Real,
    /// Conclusion `μ_i`.
    pub action: Vec<Real>,
    /// Spread `σ_i` per action component.
    pub sigma: Vec<Real>,
    /// Certainty `1/σ_i` per action component (notes §1.4).
    pub certainty: Vec<Real>,
}

impl SugenoRule {
    /// A rule from a unit's parameters; certainty is `1/σ`.
    pub fn new(centre: Vec<Real>, value: Real, action: Vec<Real>, sigma: Vec<Real>) -> Self {
        let certainty = sigma.iter().map(|s| 1.0 / s).collect();
        SugenoRule {
            centre,
            value,
            action,
            sigma,
            certainty,
        }
    }
}

/// All rules of a network, with names for printing. This is the JSON file
/// `armyant dcs rules FILE` reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleSet {
    /// Width of the Gaussian memberships.
    pub width: Real,
    /// Input names (`s1` … when empty).
    #[serde(default)]
    pub inputs: Vec<String>,
    /// Action names (`u1` … when empty).
    #[serde(default)]
    pub actions: Vec<String>,
    /// One rule per unit.
    pub rules: Vec<SugenoRule>,
    /// Per rule, the rules its unit is laterally linked to, in the
    /// network's order: the output at an input is the normalised RBF over
    /// the best-matching rule and these neighbours, as in the network.
    /// Empty (older files): every rule takes part.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub links: Vec<Vec<usize>>,
}

impl RuleSet {
    /// `(V, μ, σ)` at input `s`, as the network computes it: the rule whose
    /// centre is nearest (first on ties) and its linked rules, weighted by
    /// Gaussians of `width` relative to the nearest one and normalised.
    /// Without `links` every rule takes part (weighted-average
    /// defuzzification over the whole rule base). A link to a rule that
    /// does not exist is ignored; a wrong input length or a rule of other
    /// lengths is an error, never a panic.
    pub fn evaluate(&self, s: &[Real]) -> Result<(Real, Vec<Real>, Vec<Real>), DcsError> {
        let first = self.rules.first().ok_or(DcsError::Empty)?;
        let k = first.action.len();
        for r in &self.rules {
            if r.centre.len() != s.len() {
                return Err(DcsError::Dimension {
                    what: "input",
                    expected: r.centre.len(),
                    got: s.len(),
                });
            }
            if r.action.len() != k || r.sigma.len() != k {
                return Err(DcsError::Dimension {
                    what: "rule action",
                    expected: k,
                    got: r.action.len().min(r.sigma.len()),
                });
            }
        }
        let sq = |r: &SugenoRule| -> Real {
            r.centre.iter().zip(s).map(|(c, v)| (c - v) * (c - v)).sum()
        };
        let (mut b, mut db) = (0, Real::INFINITY);
        for (i, r) in self.rules.iter().enumerate() {
            let d = sq(r);
            if d < db {
                (b, db) = (i, d);
            }
        }
        let inv = 1.0 / (2.0 * self.width * self.width);
        let mut weights = vec![(b, 1.0)];
        let mut sum = 1.0;
        let mut add = |j: usize, weights: &mut Vec<(usize, Real)>| {
            let h = (-(sq(&self.rules[j]) - db) * inv).exp();
            weights.push((j, h));
            sum += h;
        };
        if self.links.is_empty() {
            (0..self.rules.len())
                .filter(|&j| j != b)
                .for_each(|j| add(j, &mut weights));
        } else if let Some(row) = self.links.get(b) {
            row.iter()
                .filter(|&&j| j < self.rules.len())
                .for_each(|&j| add(j, &mut weights));
        }
        let (mut v, mut mu, mut sigma) = (0.0, vec![0.0; k], vec![0.0; k]);
        for (i, a) in weights {
            let a = a / sum;
            let r = &self.rules[i];
            v += a * r.value;
            mu.iter_mut().zip(&r.action).for_each(|(m, x)| *m += a * x);
            sigma
                .iter_mut()
                .zip(&r.sigma)
                .for_each(|(m, x)| *m += a * x);
        }
        Ok((v, mu, sigma))
    }

    /// Checks that the set is whole: every rule has centres of one input
    /// length and `sigma` and `certainty` of its action's length, the same
    /// for all rules, and the width is positive and finite. A file read
    /// from disk is checked before it is printed or evaluated.
    pub fn check(&self) -> Result<(), DcsError> {
        if !(self.width.is_finite() && self.width > 0.0) {
            return Err(DcsError::Invalid("width must be positive and finite"));
        }
        let Some(first) = self.rules.first() else {
            return Ok(());
        };
        let (n, k) = (first.centre.len(), first.action.len());
        for r in &self.rules {
            for (what, expected, got) in [
                ("rule centre", n, r.centre.len()),
                ("rule action", k, r.action.len()),
                ("rule sigma", k, r.sigma.len()),
                ("rule certainty", k, r.certainty.len()),
            ] {
                if got != expected {
                    return Err(DcsError::Dimension {
                        what,
                        expected,
                        got,
                    });
                }
            }
        }
        Ok(())
    }

    /// The rules as text, one per line:
    /// `R3: IF s1 ≈ 1.20 ∧ … THEN v = 0.31 (σ 0.05, certainty 20.0) ∧ … [V = 0.12]`.
    pub fn to_text(&self) -> String {
        let name = |names: &[String], p: &str, i: usize| {
            names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("{p}{}", i + 1))
        };
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# {} zero-order Sugeno rules, Gaussian memberships of width {:.3}",
            self.rules.len(),
            self.width
        );
        for (k, r) in self.rules.iter().enumerate() {
            let premise: Vec<String> = r
                .centre
                .iter()
                .enumerate()
                .map(|(i, c)| format!("{} ≈ {c:.2}", name(&self.inputs, "s", i)))
                .collect();
            let conclusion: Vec<String> = (0..r.action.len())
                .map(|i| {
                    format!(
                        "{} = {:.3} (σ {:.3}, certainty {:.1})",
                        name(&self.actions, "u", i),
                        r.action[i],
                        r.sigma[i],
                        r.certainty[i]
                    )
                })
                .collect();
            let _ = writeln!(
                s,
                "R{}: IF {} THEN {} [V = {:.3}]",
                k + 1,
                premise.join(" ∧ "),
                conclusion.join(" ∧ "),
                r.value
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rule_prints_its_premise_conclusion_and_certainty() {
        let set = RuleSet {
            width: 0.5,
            inputs: vec!["front".into()],
            actions: vec![],
            rules: vec![SugenoRule::new(vec![5.0], 0.0, vec![0.3], vec![0.1])],
            links: Vec::new(),
        };
        let t = set.to_text();
        assert!(
            t.contains("R1: IF front ≈ 5.00 THEN u1 = 0.300 (σ 0.100, certainty 10.0)"),
            "{t}"
        );
    }
}
