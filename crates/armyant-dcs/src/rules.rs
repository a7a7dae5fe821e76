//! DCS units as fuzzy rules: prior knowledge in ([`FuzzyRule`]) and every
//! unit out as a zero-order Sugeno rule with a certainty ([`SugenoRule`],
//! [`RuleSet`]). The normalised RBF output is exactly weighted-average
//! defuzzification (seed §2.3), so the export is the controller itself.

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
}

impl RuleSet {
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
        };
        let t = set.to_text();
        assert!(
            t.contains("R1: IF front ≈ 5.00 THEN u1 = 0.300 (σ 0.100, certainty 10.0)"),
            "{t}"
        );
    }
}
