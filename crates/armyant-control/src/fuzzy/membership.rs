//! Membership functions and their gradients.

use crate::error::ControlError;
use armyant_core::Real;
use serde::{Deserialize, Serialize};

/// A fuzzy set on one real input: how much `x` belongs to it, in `[0, 1]`.
///
/// Every shape knows its derivative with respect to `x` and to its own
/// parameters, which is what the self-tuner ([`crate::fuzzy::SelfTuner`]) and
/// any gradient-based tuning need.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase", deny_unknown_fields)]
pub enum Membership {
    /// Triangle with feet `a`, `c` and peak `b` (`a ≤ b ≤ c`).
    Triangle {
        /// Left foot.
        a: Real,
        /// Peak.
        b: Real,
        /// Right foot.
        c: Real,
    },
    /// Trapezoid: rises on `[a, b]`, 1 on `[b, c]`, falls on `[c, d]`.
    /// Use `a = b = -inf` style shoulders by giving `a == b` (a vertical edge).
    Trapezoid {
        /// Left foot.
        a: Real,
        /// Left shoulder.
        b: Real,
        /// Right shoulder.
        c: Real,
        /// Right foot.
        d: Real,
    },
    /// Gaussian `exp(-(x - centre)² / (2 σ²))`.
    Gaussian {
        /// Centre.
        centre: Real,
        /// Width σ (> 0).
        sigma: Real,
    },
}

fn rise(x: Real, lo: Real, hi: Real) -> Real {
    if x >= hi {
        1.0
    } else if x <= lo {
        0.0
    } else {
        (x - lo) / (hi - lo)
    }
}

impl Membership {
    /// Checks the breakpoints are ordered and widths positive.
    pub fn validate(&self) -> Result<(), ControlError> {
        let ok = match *self {
            Membership::Triangle { a, b, c } => a <= b && b <= c && a < c,
            Membership::Trapezoid { a, b, c, d } => a <= b && b <= c && c <= d && a < d,
            Membership::Gaussian { centre, sigma } => centre.is_finite() && sigma > 0.0,
        };
        if ok && self.params().iter().all(|p| !p.is_nan()) {
            Ok(())
        } else {
            Err(ControlError::BadMembership(format!("{self:?}")))
        }
    }

    /// The degree of membership of `x`, in `[0, 1]`.
    #[inline]
    pub fn degree(&self, x: Real) -> Real {
        match *self {
            Membership::Triangle { a, b, c } => {
                if x <= a || x >= c {
                    // A vertical edge (a == b or b == c) still gives 1 at the peak.
                    if x == b { 1.0 } else { 0.0 }
                } else if x <= b {
                    (x - a) / (b - a)
                } else {
                    (c - x) / (c - b)
                }
            }
            Membership::Trapezoid { a, b, c, d } => {
                if x < b {
                    rise(x, a, b)
                } else if x <= c {
                    1.0
                } else {
                    1.0 - rise(x, c, d)
                }
            }
            Membership::Gaussian { centre, sigma } => {
                let z = (x - centre) / sigma;
                (-0.5 * z * z).exp()
            }
        }
    }

    /// `d degree / d x` (0 on flat parts and at kinks, by convention).
    pub fn gradient_x(&self, x: Real) -> Real {
        match *self {
            Membership::Triangle { a, b, c } => {
                if x > a && x < b {
                    1.0 / (b - a)
                } else if x > b && x < c {
                    -1.0 / (c - b)
                } else {
                    0.0
                }
            }
            Membership::Trapezoid { a, b, c, d } => {
                if x > a && x < b {
                    1.0 / (b - a)
                } else if x > c && x < d {
                    -1.0 / (d - c)
                } else {
                    0.0
                }
            }
            Membership::Gaussian { centre, sigma } => {
                -self.degree(x) * (x - centre) / (sigma * sigma)
            }
        }
    }

    /// The parameters in declaration order (`[a, b, c]`, `[a, b, c, d]` or `[centre, sigma]`).
    pub fn params(&self) -> Vec<Real> {
        match *self {
            Membership::Triangle { a, b, c } => vec![a, b, c],
            Membership::Trapezoid { a, b, c, d } => vec![a, b, c, d],
            Membership::Gaussian { centre, sigma } => vec![centre, sigma],
        }
    }

    /// `d degree / d param` for each parameter, in [`Membership::params`] order.
    pub fn gradient_params(&self, x: Real) -> Vec<Real> {
        match *self {
            Membership::Triangle { a, b, c } => {
                if x > a && x < b {
                    let w = b - a;
                    // μ = (x-a)/w
                    vec![(x - b) / (w * w), -(x - a) / (w * w), 0.0]
                } else if x > b && x < c {
                    let w = c - b;
                    // μ = (c-x)/w
                    vec![0.0, (c - x) / (w * w), (x - b) / (w * w)]
                } else {
                    vec![0.0, 0.0, 0.0]
                }
            }
            Membership::Trapezoid { a, b, c, d } => {
                if x > a && x < b {
                    let w = b - a;
                    vec![(x - b) / (w * w), -(x - a) / (w * w), 0.0, 0.0]
                } else if x > c && x < d {
                    let w = d - c;
                    vec![0.0, 0.0, (d - x) / (w * w), (x - c) / (w * w)]
                } else {
                    vec![0.0; 4]
                }
            }
            Membership::Gaussian { centre, sigma } => {
                let m = self.degree(x);
                let dx = x - centre;
                vec![
                    m * dx / (sigma * sigma),
                    m * dx * dx / (sigma * sigma * sigma),
                ]
            }
        }
    }

    /// The point of full membership (the peak, the shoulder midpoint, or the centre).
    pub fn centre(&self) -> Real {
        match *self {
            Membership::Triangle { b, .. } => b,
            Membership::Trapezoid { b, c, .. } => 0.5 * (b + c),
            Membership::Gaussian { centre, .. } => centre,
        }
    }

    /// The same shape moved so its centre is at `centre` (widths kept).
    pub fn shifted_to(&self, centre: Real) -> Membership {
        let d = centre - self.centre();
        match *self {
            Membership::Triangle { a, b, c } => Membership::Triangle {
                a: a + d,
                b: b + d,
                c: c + d,
            },
            Membership::Trapezoid { a, b, c, d: e } => Membership::Trapezoid {
                a: a + d,
                b: b + d,
                c: c + d,
                d: e + d,
            },
            Membership::Gaussian { sigma, .. } => Membership::Gaussian { centre, sigma },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn shapes() -> Vec<Membership> {
        vec![
            Membership::Triangle {
                a: -1.0,
                b: 0.5,
                c: 2.0,
            },
            Membership::Trapezoid {
                a: -2.0,
                b: -1.0,
                c: 1.0,
                d: 3.0,
            },
            Membership::Gaussian {
                centre: 0.3,
                sigma: 0.7,
            },
        ]
    }

    #[test]
    fn a_triangle_is_one_at_its_peak_and_zero_at_its_feet() {
        let t = Membership::Triangle {
            a: 0.0,
            b: 1.0,
            c: 3.0,
        };
        assert_eq!(t.degree(1.0), 1.0);
        assert_eq!(t.degree(0.0), 0.0);
        assert_eq!(t.degree(3.0), 0.0);
        assert!((t.degree(2.0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn out_of_order_breakpoints_are_rejected() {
        assert!(
            Membership::Triangle {
                a: 1.0,
                b: 0.0,
                c: 2.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Membership::Gaussian {
                centre: 0.0,
                sigma: 0.0
            }
            .validate()
            .is_err()
        );
    }

    proptest! {
        #[test]
        fn every_degree_lies_between_zero_and_one(x in -10.0..10.0f64) {
            for m in shapes() {
                let d = m.degree(x);
                prop_assert!((0.0..=1.0).contains(&d));
            }
        }

        #[test]
        fn analytic_gradients_match_finite_differences(x in -3.0..3.5f64) {
            let h = 1e-6;
            for m in shapes() {
                // Skip points within h of a kink, where the derivative is one-sided.
                if m.params().iter().any(|p| (x - p).abs() < 1e-3) { continue; }
                let num = (m.degree(x + h) - m.degree(x - h)) / (2.0 * h);
                prop_assert!((num - m.gradient_x(x)).abs() < 1e-5, "{m:?} dx");
                let p = m.params();
                let g = m.gradient_params(x);
                for i in 0..p.len() {
                    let mut up = p.clone(); up[i] += h;
                    let mut dn = p.clone(); dn[i] -= h;
                    let num = (from(&m, &up).degree(x) - from(&m, &dn).degree(x)) / (2.0 * h);
                    prop_assert!((num - g[i]).abs() < 1e-4, "{m:?} param {i}: {num} vs {}", g[i]);
                }
            }
        }
    }

    fn from(m: &Membership, p: &[Real]) -> Membership {
        match m {
            Membership::Triangle { .. } => Membership::Triangle {
                a: p[0],
                b: p[1],
                c: p[2],
            },
            Membership::Trapezoid { .. } => Membership::Trapezoid {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            Membership::Gaussian { .. } => Membership::Gaussian {
                centre: p[0],
                sigma: p[1],
            },
        }
    }
}
