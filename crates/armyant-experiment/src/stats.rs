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

#[cfg(test)]
mod tests {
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
