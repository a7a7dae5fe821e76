//! The intercept (lunge) planner, vector form (SPEC §9, seed 002 §III,
//! equations 1–6).
//!
//! With the object's current position `x_t` and velocity `v_t`, the robot
//! last commanded to `x_r`, sub-motions every `c` of at most `d` each and
//! motion completion `f` after the last one, the impact position is
//! `x_imp = x_t + v_t·(a·c + f)` and the robot covers `x_imp − x_r = a·D`
//! with `|D_i| ≤ d`. Per component,
//! `a_i = (x_t,i + v_t,i·f − x_r,i) / (d − v_t,i·c)`, which needs
//! `v_t,i·c < d`; `a = ⌈max_i a_i⌉` and `D = (x_imp − x_r)/a`.
//!
//! The seed writes the formula for an object moving away from the robot in
//! every component; [`plan`] applies it to `|·|` per component (the sign of
//! the gap taken as the direction), which is the same formula when all
//! components are positive and stays correct for a gap of either sign.

use nalgebra::SVector;

/// Why no intercept exists.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InterceptError {
    /// The object moves `v·c ≥ d` per sub-motion: the robot cannot close in
    /// (the seed's constraint, equation 5).
    #[error(
        "component {axis}: the object moves {per_command} per sub-motion (v·c) but a sub-motion covers at most d = {d}; need v·c < d"
    )]
    TooFast {
        /// The component.
        axis: usize,
        /// `|v_i|·c`.
        per_command: f64,
        /// `d`.
        d: f64,
    },
    /// Settings that are not finite or not positive.
    #[error("c, d and f must be finite, c and d positive and f non-negative")]
    BadSettings,
}

/// The robot controller's limits (the seed's Adept MV-19 with `Alter`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    /// Interval between sub-motion commands `c`.
    pub c: f64,
    /// The largest distance of one sub-motion `d` (per component).
    pub d: f64,
    /// Motion completion after the last command `f` (the planner uses the
    /// median: the seed's 130 ms).
    pub f: f64,
}

/// A lunge: `a` commands of `step` each, one every `c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan<const N: usize> {
    /// Number of sub-motions.
    pub a: usize,
    /// The constant displacement per command `D`.
    pub step: SVector<f64, N>,
    /// Where the object is expected at impact.
    pub impact: SVector<f64, N>,
    /// Time from now to impact, `a·c + f`.
    pub time_to_impact: f64,
}

/// Plans the lunge (SPEC §9 vector form).
pub fn plan<const N: usize>(
    x_t: &SVector<f64, N>,
    v_t: &SVector<f64, N>,
    x_r: &SVector<f64, N>,
    ctl: &Controller,
) -> Result<Plan<N>, InterceptError> {
    let Controller { c, d, f } = *ctl;
    if !(c.is_finite() && d.is_finite() && f.is_finite() && c > 0.0 && d > 0.0 && f >= 0.0) {
        return Err(InterceptError::BadSettings);
    }
    let mut a_max: f64 = 0.0;
    for i in 0..N {
        let gap = x_t[i] + v_t[i] * f - x_r[i];
        // Direction of travel along this component: the sign of the gap.
        let sign = if gap < 0.0 { -1.0 } else { 1.0 };
        let closing = d - sign * v_t[i] * c;
        if v_t[i].abs() * c >= d || closing <= 0.0 {
            return Err(InterceptError::TooFast {
                axis: i,
                per_command: v_t[i].abs() * c,
                d,
            });
        }
        a_max = a_max.max(sign * gap / closing);
    }
    let a = (a_max.ceil() as usize).max(1);
    let time_to_impact = a as f64 * c + f;
    let impact = x_t + v_t * time_to_impact;
    let step = (impact - x_r) / a as f64;
    Ok(Plan {
        a,
        step,
        impact,
        time_to_impact,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    const ADEPT: Controller = Controller {
        c: 4.0,
        d: 5.0,
        f: 130.0,
    };

    #[test]
    fn every_sub_motion_stays_within_d_and_the_robot_lands_on_the_impact_point() {
        let x_t = Vector3::new(100.0, 20.0, 0.0);
        let v = Vector3::new(0.3, -0.05, 0.0);
        let x_r = Vector3::new(60.0, 25.0, 300.0);
        let p = plan(&x_t, &v, &x_r, &ADEPT).unwrap();
        assert!(
            p.step.iter().all(|s| s.abs() <= ADEPT.d + 1e-12),
            "{}",
            p.step
        );
        let landed = x_r + p.step * p.a as f64;
        assert!((landed - p.impact).norm() < 1e-9);
        // The object, at constant velocity, is there at impact time.
        let obj = x_t + v * p.time_to_impact;
        assert!((obj - landed).norm() < 1e-9);
    }

    #[test]
    fn a_is_the_ceiling_of_the_seeds_per_component_formula() {
        let x_t = Vector3::new(50.0, 0.0, 0.0);
        let v = Vector3::new(0.2, 0.0, 0.0);
        let x_r = Vector3::new(0.0, 0.0, 300.0);
        let p = plan(&x_t, &v, &x_r, &ADEPT).unwrap();
        let ax: f64 = (50.0 + 0.2 * 130.0 - 0.0) / (5.0 - 0.2 * 4.0);
        let az = 300.0 / 5.0;
        assert_eq!(p.a, ax.max(az).ceil() as usize);
    }

    #[test]
    fn an_object_faster_than_d_per_command_has_no_intercept() {
        let e = plan(
            &Vector3::new(0.0, 0.0, 0.0),
            &Vector3::new(1.5, 0.0, 0.0),
            &Vector3::new(0.0, 0.0, 300.0),
            &ADEPT,
        )
        .unwrap_err();
        assert!(matches!(e, InterceptError::TooFast { axis: 0, .. }));
        assert!(e.to_string().contains("v·c < d"));
    }
}
