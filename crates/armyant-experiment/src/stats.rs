//! The summary statistics every family uses, one definition each.
//!
//! Conventions: every function returns NaN for no values (a metric that
//! is NaN is left out of `summary.json`); [`mean_sd`] says which standard
//! deviation it gives with a [`Spread`].

use armyant_core::Real;

/// Which standard deviation [`mean_sd`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spread {
    /// The sample standard deviation (divisor n − 1; 0 for one value): the
    /// spread of the repetitions as an estimate of the population's.
    Sample,
    /// The population standard deviation (divisor n): the spread of exactly
    /// these values.
    Population,
}

/// The mean of `xs`, summed in order (NaN when empty).
pub fn mean(xs: impl IntoIterator<Item = Real>) -> Real {
    let (s, n) = xs
        .into_iter()
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { Real::NAN } else { s / n as Real }
}

/// The mean and standard deviation of `values` (both NaN when empty).
pub fn mean_sd(values: &[Real], spread: Spread) -> (Real, Real) {
    if values.is_empty() {
        return (Real::NAN, Real::NAN);
    }
    let n = values.len() as Real;
    let m = values.iter().sum::<Real>() / n;
    let divisor = match spread {
        Spread::Sample if values.len() < 2 => return (m, 0.0),
        Spread::Sample => n - 1.0,
        Spread::Population => n,
    };
    let var = values.iter().map(|v| (v - m).powi(2)).sum::<Real>() / divisor;
    (m, var.sqrt())
}

/// The median of `xs`, the mean of the middle two for an even count (NaN
/// when empty).
pub fn median(mut xs: Vec<Real>) -> Real {
    if xs.is_empty() {
        return Real::NAN;
    }
    xs.sort_by(|a, b| a.total_cmp(b));
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

/// The complementary error function, `erfc(x) = 1 − erf(x)`, by the
/// Chebyshev fit of Numerical Recipes (2nd ed., §6.2, `erfcc`): fractional
/// error below 1.2·10⁻⁷ everywhere.
pub fn erfc(x: Real) -> Real {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// Two-sided p-value of the pooled two-proportion z-test of `k1` of `n1`
/// against `k2` of `n2`: `z = (p̂₁ − p̂₂) / √(p̂(1 − p̂)(1/n₁ + 1/n₂))` with
/// the pooled `p̂ = (k₁ + k₂)/(n₁ + n₂)`, `p = erfc(|z|/√2)`. 1 when both
/// proportions are 0 or both 1 (no evidence of a difference); NaN when a
/// sample is empty. The normal approximation wants `n·p̂` and `n·(1 − p̂)`
/// of at least about 5 in each sample.
pub fn two_proportion_p_value(k1: usize, n1: usize, k2: usize, n2: usize) -> Real {
    if n1 == 0 || n2 == 0 {
        return Real::NAN;
    }
    let (n1f, n2f) = (n1 as Real, n2 as Real);
    let pooled = (k1 + k2) as Real / (n1f + n2f);
    let var = pooled * (1.0 - pooled) * (1.0 / n1f + 1.0 / n2f);
    if var <= 0.0 {
        return 1.0;
    }
    let z = (k1 as Real / n1f - k2 as Real / n2f) / var.sqrt();
    erfc(z.abs() / std::f64::consts::SQRT_2).min(1.0)
}

/// Two-sided exact sign test: the probability, under a fair coin, of a
/// split of `wins + losses` untied pairs at least as uneven as the one
/// seen (`min(1, 2·P(X ≤ min(wins, losses)))`, `X ~ Binomial(n, ½)`). 1
/// when there are no untied pairs.
pub fn sign_test_p_value(wins: usize, losses: usize) -> Real {
    let n = wins + losses;
    if n == 0 {
        return 1.0;
    }
    let k = wins.min(losses);
    // Sum C(n, i)·2⁻ⁿ for i ≤ k in log space (n may be large).
    let ln_half_n = -(n as Real) * std::f64::consts::LN_2;
    let mut ln_c = 0.0; // ln C(n, 0)
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_c += ((n - i + 1) as Real).ln() - (i as Real).ln();
        }
        tail += (ln_c + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_two_proportion_test_matches_hand_computed_values() {
        use super::two_proportion_p_value as p;
        // 30/100 vs 10/100: p̂ = 0.2, se = √(0.2·0.8·0.02) = 0.05657, z = 3.536,
        // two-sided p = 4.07e-4.
        assert!(
            (p(30, 100, 10, 100) - 4.07e-4).abs() < 1e-5,
            "{}",
            p(30, 100, 10, 100)
        );
        assert_eq!(p(0, 100, 0, 100), 1.0);
        assert!((p(10, 100, 10, 100) - 1.0).abs() < 1e-6);
        assert!(p(0, 0, 1, 2).is_nan());
        // Symmetric in the two samples.
        assert!((p(12, 50, 20, 60) - p(20, 60, 12, 50)).abs() < 1e-15);
    }

    #[test]
    fn erfc_matches_known_values() {
        assert!((super::erfc(0.0) - 1.0).abs() < 1e-7);
        assert!((super::erfc(1.0) - 0.157_299_207).abs() < 1e-7);
        assert!((super::erfc(-1.0) - 1.842_700_793).abs() < 1e-7);
    }

    #[test]
    fn the_sign_test_matches_the_binomial_tail() {
        use super::sign_test_p_value as p;
        // 9 of 10: 2·(1 + 10)/1024 = 0.021484375.
        assert!((p(9, 1) - 0.021_484_375).abs() < 1e-12);
        assert!((p(1, 9) - p(9, 1)).abs() < 1e-15);
        assert_eq!(p(5, 5), 1.0);
        assert_eq!(p(0, 0), 1.0);
    }

    use super::*;

    #[test]
    fn mean_sd_matches_hand_numbers_in_both_conventions() {
        let xs = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        let (m, s) = mean_sd(&xs, Spread::Sample);
        assert_eq!(m, 5.0);
        assert!((s - 2.138_089_935).abs() < 1e-6);
        assert_eq!(mean_sd(&xs, Spread::Population), (5.0, 2.0));
        assert_eq!(mean_sd(&[3.0], Spread::Sample), (3.0, 0.0));
        assert!(mean_sd(&[], Spread::Population).0.is_nan());
    }

    #[test]
    fn mean_and_median_of_nothing_are_nan() {
        assert!(mean(std::iter::empty()).is_nan());
        assert!(median(Vec::new()).is_nan());
        assert_eq!(mean([1.0, 2.0, 6.0]), 3.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
    }
}
