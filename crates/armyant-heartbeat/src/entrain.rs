//! Entrainment detection: upward zero crossings (linearly interpolated),
//! frequencies, a lock criterion, time to lock, amplitude.
//!
//! The definitions are those of `reference/heartbeat.md`: over a window
//! `[t0, t1]`, `ω_i = 2π · cycles / (t_last − t_first)` from agent `i`'s
//! upward crossings; the network is entrained when every ω agrees to a
//! relative tolerance.

use armyant_core::Real;

/// Records zero crossings and peak amplitudes of every agent while a network
/// runs. Feed it each step with [`Crossings::observe`].
#[derive(Debug, Clone, Default)]
pub struct Crossings {
    /// Upward crossing times per agent.
    pub times: Vec<Vec<Real>>,
    /// Largest |x| per agent seen inside the window.
    pub peak: Vec<Real>,
    window: (Real, Real),
}

impl Crossings {
    /// Records `n` agents, keeping crossings and peaks within `[t0, t1]`.
    pub fn new(n: usize, window: (Real, Real)) -> Self {
        Self {
            times: vec![Vec::new(); n],
            peak: vec![0.0; n],
            window,
        }
    }

    /// One step from `(t, before)` to `(t + dt, after)`.
    pub fn observe(&mut self, t: Real, dt: Real, before: &[Real], after: &[Real]) {
        let (t0, t1) = self.window;
        for i in 0..before.len() {
            let (a, b) = (before[i], after[i]);
            if a < 0.0 && b >= 0.0 {
                let tc = t + dt * (-a) / (b - a);
                if tc >= t0 && tc <= t1 {
                    self.times[i].push(tc);
                }
            }
            let tn = t + dt;
            if tn >= t0 && tn <= t1 && b.abs() > self.peak[i] {
                self.peak[i] = b.abs();
            }
        }
    }

    /// `ω_i` over the window; NaN for an agent with fewer than two crossings.
    pub fn omegas(&self) -> Vec<Real> {
        self.times.iter().map(|c| omega(c)).collect()
    }

    /// Mean over agents of the peak |x| in the window.
    pub fn amplitude(&self) -> Real {
        self.peak.iter().sum::<Real>() / self.peak.len().max(1) as Real
    }
}

/// `2π (k − 1) / (t_k − t_1)` from `k` crossing times; NaN if `k < 2`.
pub fn omega(crossings: &[Real]) -> Real {
    match (crossings.first(), crossings.last()) {
        (Some(a), Some(b)) if crossings.len() >= 2 && b > a => {
            std::f64::consts::TAU * (crossings.len() - 1) as Real / (b - a)
        }
        _ => Real::NAN,
    }
}

/// Whether all frequencies are finite and agree to `rel_tol` of their mean.
pub fn locked(omegas: &[Real], rel_tol: Real) -> bool {
    let finite: Vec<Real> = omegas.iter().copied().filter(|w| w.is_finite()).collect();
    if finite.len() != omegas.len() || finite.is_empty() {
        return false;
    }
    let (lo, hi) = finite
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), &w| {
            (l.min(w), h.max(w))
        });
    let mean = finite.iter().sum::<Real>() / finite.len() as Real;
    (hi - lo) <= rel_tol * mean.abs()
}

/// The time from which every agent's cycle period stays within `rel_tol`
/// of the others' until the last recorded crossing (`None`: never).
///
/// Each agent's current period at time `t` is the length of its latest
/// completed cycle; the candidate times are the crossing times.
pub fn time_to_lock(times: &[Vec<Real>], rel_tol: Real) -> Option<Real> {
    let mut events: Vec<Real> = times.iter().flatten().copied().collect();
    events.sort_by(Real::total_cmp);
    let period_at = |c: &Vec<Real>, t: Real| -> Option<Real> {
        let k = c.partition_point(|&x| x <= t);
        (k >= 2).then(|| c[k - 1] - c[k - 2])
    };
    let mut lock_from: Option<Real> = None;
    for &t in &events {
        let periods: Option<Vec<Real>> = times.iter().map(|c| period_at(c, t)).collect();
        let ok = periods.is_some_and(|p| {
            let (lo, hi) = p
                .iter()
                .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), &w| {
                    (l.min(w), h.max(w))
                });
            hi - lo <= rel_tol * hi
        });
        match (ok, lock_from) {
            (true, None) => lock_from = Some(t),
            (false, _) => lock_from = None,
            _ => {}
        }
    }
    lock_from
}

/// Phase of agent `j` relative to agent `i`, in cycles in `[0, 1)`: how far
/// `j`'s last crossing before `i`'s last one lags it, over `i`'s last period.
pub fn phase_difference(ci: &[Real], cj: &[Real]) -> Option<Real> {
    let (&ti, &tp) = (ci.last()?, ci.get(ci.len().checked_sub(2)?)?);
    let period = ti - tp;
    let k = cj.partition_point(|&x| x <= ti);
    let tj = *cj.get(k.checked_sub(1)?)?;
    Some(((ti - tj) / period).rem_euclid(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn omega_of_crossings_one_period_apart_is_two_pi_over_the_period() {
        let c: Vec<Real> = (0..5).map(|k| 2.0 * k as Real).collect();
        assert!((omega(&c) - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn equal_frequencies_lock_and_different_ones_do_not() {
        assert!(locked(&[1.0, 1.0 + 1e-8, 1.0], 1e-6));
        assert!(!locked(&[1.0, 1.1], 1e-6));
        assert!(!locked(&[1.0, Real::NAN], 1e-6));
    }

    #[test]
    fn time_to_lock_is_where_the_periods_start_to_agree() {
        let a: Vec<Real> = (0..20).map(|k| k as Real).collect();
        let mut b: Vec<Real> = (0..10).map(|k| 1.5 * k as Real).collect();
        let last = *b.last().unwrap();
        b.extend((1..10).map(|k| last + k as Real));
        let t = time_to_lock(&[a, b], 1e-9).unwrap();
        assert!((t - (last + 1.0)).abs() < 1e-12, "{t}");
    }
}
