//! Rule bases and the two inference schemes: Mamdani (min–max, centroid) and
//! Sugeno (weighted average of linear consequents).

use super::membership::Membership;
use crate::error::ControlError;
use armyant_core::Real;
use serde::{Deserialize, Serialize};

/// The most output terms a Mamdani system may have: the clipping levels live
/// in a stack array so one evaluation allocates nothing (the benchmark's
/// ≤ 1 µs goal, issue 9). Nine-rule controllers use three to seven.
pub const MAX_OUTPUT_TERMS: usize = 16;

/// Output samples for centroid defuzzification: 101 points, the same
/// resolution as the scikit-fuzzy universe in `bench/fuzzy_ratio.sh`, so the
/// two are compared on equal work.
pub const DEFAULT_SAMPLES: usize = 101;

/// A linguistic variable: a name and its terms (fuzzy sets).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// Name, for traces and files.
    pub name: String,
    /// Its terms, e.g. near / medium / far.
    pub terms: Vec<Membership>,
}

impl Variable {
    /// A variable from a name and terms.
    pub fn new(name: impl Into<String>, terms: Vec<Membership>) -> Self {
        Self {
            name: name.into(),
            terms,
        }
    }

    fn validate(&self) -> Result<(), ControlError> {
        if self.terms.is_empty() {
            return Err(ControlError::Empty("a variable's term list"));
        }
        self.terms.iter().try_for_each(Membership::validate)
    }
}

/// One rule: for each input a term index (or `None`, "don't care"), AND-ed
/// with `min`; the consequent is an output term (Mamdani) or linear
/// coefficients `c0 + Σ cᵢ xᵢ` (Sugeno).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule<C> {
    /// Per input, which term must hold (`None` = any).
    pub antecedent: Vec<Option<usize>>,
    /// What the rule concludes.
    pub consequent: C,
}

fn firing(inputs: &[Variable], antecedent: &[Option<usize>], x: &[Real]) -> Real {
    let mut w: Real = 1.0;
    for (i, t) in antecedent.iter().enumerate() {
        if let Some(t) = *t {
            w = w.min(inputs[i].terms[t].degree(x[i]));
            if w == 0.0 {
                break;
            }
        }
    }
    w
}

fn check_antecedents<C>(inputs: &[Variable], rules: &[Rule<C>]) -> Result<(), ControlError> {
    if rules.is_empty() {
        return Err(ControlError::Empty("the rule base"));
    }
    for (r, rule) in rules.iter().enumerate() {
        if rule.antecedent.len() != inputs.len() {
            return Err(ControlError::UnknownReference {
                rule: r,
                what: "input",
                index: rule.antecedent.len(),
            });
        }
        for (i, t) in rule.antecedent.iter().enumerate() {
            if let Some(t) = *t
                && t >= inputs[i].terms.len()
            {
                return Err(ControlError::UnknownReference {
                    rule: r,
                    what: "term",
                    index: t,
                });
            }
        }
    }
    Ok(())
}

/// A Mamdani controller: min for AND, max aggregation of clipped output sets,
/// centroid over a sampled output universe.
#[derive(Debug, Clone, PartialEq)]
pub struct Mamdani {
    inputs: Vec<Variable>,
    output: Variable,
    rules: Vec<Rule<usize>>,
    ys: Vec<Real>,
    /// `table[t * samples + k]` = membership of sample `k` in output term `t`.
    table: Vec<Real>,
}

impl Mamdani {
    /// The textbook two-input system — three triangular terms per input on
    /// [−1, 1], nine rules whose output term follows the sum of the input
    /// terms, centroid over [`DEFAULT_SAMPLES`] points. It is the system the
    /// benchmark (`benches/fuzzy.rs`) and its scikit-fuzzy peer
    /// (`bench/fuzzy_ratio.sh`) both run.
    pub fn nine_rule_example() -> Mamdani {
        let tri = |a, b, c| Membership::Triangle { a, b, c };
        let three = |n: &str| {
            Variable::new(
                n,
                vec![
                    tri(-1.0, -1.0, 0.0),
                    tri(-1.0, 0.0, 1.0),
                    tri(0.0, 1.0, 1.0),
                ],
            )
        };
        let rules = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| Rule {
                antecedent: vec![Some(i), Some(j)],
                consequent: (1 + (i + j).cmp(&2) as i64) as usize,
            })
            .collect();
        Mamdani::new(
            vec![three("a"), three("b")],
            three("out"),
            rules,
            (-1.0, 1.0),
            DEFAULT_SAMPLES,
        )
        .expect("the example's terms and rules are consistent")
    }

    /// Builds the controller, sampling the output universe `[lo, hi]` at
    /// `samples` points.
    pub fn new(
        inputs: Vec<Variable>,
        output: Variable,
        rules: Vec<Rule<usize>>,
        universe: (Real, Real),
        samples: usize,
    ) -> Result<Mamdani, ControlError> {
        inputs.iter().try_for_each(Variable::validate)?;
        output.validate()?;
        if output.terms.len() > MAX_OUTPUT_TERMS {
            return Err(ControlError::TooManyOutputTerms(output.terms.len()));
        }
        check_antecedents(&inputs, &rules)?;
        for (r, rule) in rules.iter().enumerate() {
            if rule.consequent >= output.terms.len() {
                return Err(ControlError::UnknownReference {
                    rule: r,
                    what: "output term",
                    index: rule.consequent,
                });
            }
        }
        let (lo, hi) = universe;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) || samples < 2 {
            return Err(ControlError::BadUniverse(lo, hi));
        }
        let ys: Vec<Real> = (0..samples)
            .map(|k| lo + (hi - lo) * k as Real / (samples - 1) as Real)
            .collect();
        let table = output
            .terms
            .iter()
            .flat_map(|m| ys.iter().map(|&y| m.degree(y)))
            .collect();
        Ok(Mamdani {
            inputs,
            output,
            rules,
            ys,
            table,
        })
    }

    /// The inputs.
    pub fn inputs(&self) -> &[Variable] {
        &self.inputs
    }

    /// Mutable inputs, for tuning (the output table does not depend on them).
    pub fn inputs_mut(&mut self) -> &mut [Variable] {
        &mut self.inputs
    }

    /// The output variable.
    pub fn output(&self) -> &Variable {
        &self.output
    }

    /// The rules.
    pub fn rules(&self) -> &[Rule<usize>] {
        &self.rules
    }

    /// The crisp output for inputs `x` (one per input), or `None` when no
    /// rule fires. Allocates nothing.
    pub fn evaluate(&self, x: &[Real]) -> Option<Real> {
        debug_assert_eq!(x.len(), self.inputs.len());
        let mut level = [0.0 as Real; MAX_OUTPUT_TERMS];
        let mut any = false;
        for rule in &self.rules {
            let w = firing(&self.inputs, &rule.antecedent, x);
            if w > level[rule.consequent] {
                level[rule.consequent] = w;
                any = true;
            }
        }
        if !any {
            return None;
        }
        let n = self.ys.len();
        let (mut num, mut den) = (0.0, 0.0);
        for (k, &y) in self.ys.iter().enumerate() {
            let mut agg: Real = 0.0;
            for (t, &l) in level[..self.output.terms.len()].iter().enumerate() {
                if l > 0.0 {
                    agg = agg.max(l.min(self.table[t * n + k]));
                }
            }
            num += agg * y;
            den += agg;
        }
        if den > 0.0 { Some(num / den) } else { None }
    }
}

/// A Sugeno controller: the output is `Σ wᵣ fᵣ(x) / Σ wᵣ` with `fᵣ` linear.
#[derive(Debug, Clone, PartialEq)]
pub struct Sugeno {
    inputs: Vec<Variable>,
    rules: Vec<Rule<Vec<Real>>>,
}

impl Sugeno {
    /// Builds the controller; each consequent holds `1 + inputs` coefficients
    /// (`c0` first) or just one (a constant, "zero-order" Sugeno).
    pub fn new(inputs: Vec<Variable>, rules: Vec<Rule<Vec<Real>>>) -> Result<Sugeno, ControlError> {
        inputs.iter().try_for_each(Variable::validate)?;
        check_antecedents(&inputs, &rules)?;
        for (r, rule) in rules.iter().enumerate() {
            let n = rule.consequent.len();
            if n != 1 && n != inputs.len() + 1 {
                return Err(ControlError::UnknownReference {
                    rule: r,
                    what: "output term",
                    index: n,
                });
            }
        }
        Ok(Sugeno { inputs, rules })
    }

    /// The inputs.
    pub fn inputs(&self) -> &[Variable] {
        &self.inputs
    }

    /// Mutable inputs, for tuning.
    pub fn inputs_mut(&mut self) -> &mut [Variable] {
        &mut self.inputs
    }

    /// The crisp output for `x`, or `None` when no rule fires.
    pub fn evaluate(&self, x: &[Real]) -> Option<Real> {
        let (mut num, mut den) = (0.0, 0.0);
        for rule in &self.rules {
            let w = firing(&self.inputs, &rule.antecedent, x);
            if w > 0.0 {
                let c = &rule.consequent;
                let f = c[0] + c.iter().skip(1).zip(x).map(|(a, b)| a * b).sum::<Real>();
                num += w * f;
                den += w;
            }
        }
        if den > 0.0 { Some(num / den) } else { None }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: Real, b: Real, c: Real) -> Membership {
        Membership::Triangle { a, b, c }
    }

    #[test]
    fn a_symmetric_mamdani_system_answers_zero_at_the_centre() {
        let m = Mamdani::nine_rule_example();
        assert!(m.evaluate(&[0.0, 0.0]).unwrap().abs() < 1e-9);
    }

    #[test]
    fn mamdani_output_grows_with_both_inputs() {
        let m = Mamdani::nine_rule_example();
        let lo = m.evaluate(&[-0.8, -0.8]).unwrap();
        let mid = m.evaluate(&[0.1, 0.0]).unwrap();
        let hi = m.evaluate(&[0.8, 0.8]).unwrap();
        assert!(lo < mid && mid < hi, "{lo} {mid} {hi}");
    }

    #[test]
    fn a_rule_naming_a_missing_term_is_rejected() {
        let v = Variable::new("a", vec![tri(0.0, 0.5, 1.0)]);
        let err = Mamdani::new(
            vec![v.clone()],
            v,
            vec![Rule {
                antecedent: vec![Some(3)],
                consequent: 0,
            }],
            (0.0, 1.0),
            11,
        );
        assert!(matches!(
            err,
            Err(ControlError::UnknownReference { what: "term", .. })
        ));
    }

    #[test]
    fn no_firing_rule_gives_no_output() {
        let v = Variable::new("a", vec![tri(0.0, 0.5, 1.0)]);
        let m = Mamdani::new(
            vec![v.clone()],
            v,
            vec![Rule {
                antecedent: vec![Some(0)],
                consequent: 0,
            }],
            (0.0, 1.0),
            11,
        )
        .unwrap();
        assert_eq!(m.evaluate(&[5.0]), None);
    }

    #[test]
    fn sugeno_with_one_fully_firing_rule_returns_its_linear_consequent() {
        let v = Variable::new(
            "x",
            vec![Membership::Trapezoid {
                a: -10.0,
                b: -10.0,
                c: 10.0,
                d: 10.0,
            }],
        );
        let s = Sugeno::new(
            vec![v],
            vec![Rule {
                antecedent: vec![Some(0)],
                consequent: vec![1.0, 2.0],
            }],
        )
        .unwrap();
        assert!((s.evaluate(&[3.0]).unwrap() - 7.0).abs() < 1e-12);
    }

    #[test]
    fn sugeno_blends_two_constant_rules_by_their_firing_strengths() {
        let v = Variable::new("x", vec![tri(-1.0, 0.0, 1.0), tri(0.0, 1.0, 2.0)]);
        let s = Sugeno::new(
            vec![v],
            vec![
                Rule {
                    antecedent: vec![Some(0)],
                    consequent: vec![0.0],
                },
                Rule {
                    antecedent: vec![Some(1)],
                    consequent: vec![10.0],
                },
            ],
        )
        .unwrap();
        // At 0.25: w0 = 0.75, w1 = 0.25 → 2.5.
        assert!((s.evaluate(&[0.25]).unwrap() - 2.5).abs() < 1e-12);
    }
}
