//! The catch experiment (SPEC §9, seed 002 §III-A): an object dragged at a
//! roughly constant velocity on a line, a robot following it 300 mm above
//! and then lunging with a bowl.
//!
//! One [`catch_run`] is one of the seed's ten runs: the timing model (with
//! processing jitter) decides when each image is sensed and when its result
//! is available; the tracking line runs every `q`, feeds new results into
//! the Kalman filter at the time they are *believed* sensed (availability
//! minus the model's mean lag: the seed has no time stamps), predicts the
//! current position, and moves the robot's commanded goal above it; after
//! the follow period the intercept planner plans the lunge from the latest
//! estimate; the bowl lands `a·c + f` later with `f` drawn from the
//! controller's measured completion distribution. A catch is the bowl's
//! centre within `(bowl − object)/2` of the object's (10 mm for the seed's
//! 90 mm bowl over a 70 mm object).
//!
//! Units: millimetres and milliseconds (speeds in mm/ms).

use crate::intercept::{self, Controller};
use crate::kalman::ConstantVelocity;
use crate::timing::{TimingParams, simulate, uniform_u};
use nalgebra::{Vector2, Vector3};
use rand::Rng;

/// Motion completion `f` after the last command: median with a range. The
/// seed measured 120–150 ms with a commonly occurring median of 130 ms; it
/// gives no shape, so half the draws are uniform below the median and half
/// above (the median is then exactly the stated one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Completion {
    /// Shortest completion.
    pub min: f64,
    /// Median completion (what the planner assumes).
    pub median: f64,
    /// Longest completion.
    pub max: f64,
}

impl Completion {
    /// Draws one completion time.
    pub fn draw<R: Rng>(&self, rng: &mut R) -> f64 {
        let (lo, hi) = if rng.random::<bool>() {
            (self.min, self.median)
        } else {
            (self.median, self.max)
        };
        if hi > lo {
            rng.random_range(lo..hi)
        } else {
            lo
        }
    }

    /// The mean of the distribution.
    pub fn mean(&self) -> f64 {
        0.25 * (self.min + self.max) + 0.5 * self.median
    }
}

/// Everything one catch run needs.
#[derive(Debug, Clone, PartialEq)]
pub struct CatchParams {
    /// The vision timing model (jitter included).
    pub timing: TimingParams,
    /// Lag the tracking line assumes between reality and a result (the
    /// jitter-free model's steady-state mean: 151 ms for the seed).
    pub assumed_lag: f64,
    /// Delay added to every result that the tracking line does not know of:
    /// the lag's unknown bias, true minus assumed (0 in the seed's model;
    /// either sign; a sweep axis).
    pub extra_lag: f64,
    /// Standard deviation of a per-image lag variation the tracking line
    /// does not know of (normal, drawn per image; 0 in the seed's model,
    /// which takes its lag terms as constants).
    pub lag_sd: f64,
    /// Tracking period `q`.
    pub q: f64,
    /// Robot controller limits (`c`, `d`, median `f`).
    pub controller: Controller,
    /// Completion distribution of `f`.
    pub completion: Completion,
    /// Conveyor speed (mm/ms).
    pub speed: f64,
    /// Standard deviation of the object's velocity about `speed`, redrawn
    /// every sensing interval (mm/ms).
    pub velocity_sd: f64,
    /// Image centroid noise per axis (mm, standard deviation).
    pub measurement_sd: f64,
    /// Height of the bowl above the object while following (mm).
    pub height: f64,
    /// Bowl diameter (mm).
    pub bowl: f64,
    /// Object diameter (mm).
    pub object: f64,
    /// Time spent following before the lunge (ms).
    pub follow: f64,
    /// Kalman white-noise acceleration density (mm²/ms³).
    pub kalman_q: f64,
    /// Kalman measurement variance (mm²): centroid noise plus the position
    /// error of not knowing each image's true lag (the seed has no time
    /// stamps: a ±11 ms lag cycle at 200 mm/s is ±2 mm).
    pub kalman_r: f64,
}

/// What one run gave.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CatchOutcome {
    /// The bowl covered the object.
    pub caught: bool,
    /// Bowl − object at impact along the conveyor (mm); NaN if no lunge.
    pub error_x: f64,
    /// Bowl − object across the conveyor (mm); NaN if no lunge.
    pub error_y: f64,
    /// Sub-motions of the lunge (0 if none was possible).
    pub a: usize,
    /// Planned time from the lunge decision to impact (ms).
    pub time_to_impact: f64,
    /// The actual completion `f` of the last command (ms).
    pub f: f64,
    /// Motion lag of the lunge: decision → completion, `a·c + f` with the
    /// actual `f` (ms).
    pub motion_lag: f64,
    /// Object velocity estimated at the lunge (mm/ms, along the conveyor).
    pub v_estimated: f64,
    /// The object's mean velocity over the run (mm/ms).
    pub v_mean: f64,
    /// Standard deviation of the object's velocity over the run (mm/ms).
    pub v_sd: f64,
    /// Mean true lag of the images used (ms).
    pub lag: f64,
    /// Why no lunge was made, if none.
    pub failure: Option<String>,
}

/// A standard normal draw (Box–Muller; no extra dependency).
pub fn normal<R: Rng>(rng: &mut R) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The object's path: velocity redrawn every sensing interval.
struct Object {
    s: f64,
    v: Vec<f64>,
    x: Vec<f64>,
}

impl Object {
    fn new<R: Rng>(p: &CatchParams, horizon: f64, rng: &mut R) -> Self {
        let n = (horizon / p.timing.s).ceil() as usize + 2;
        let v: Vec<f64> = (0..n)
            .map(|_| p.speed + p.velocity_sd * normal(rng))
            .collect();
        let mut x = Vec::with_capacity(n + 1);
        x.push(0.0);
        for k in 0..n {
            x.push(x[k] + v[k] * p.timing.s);
        }
        Object {
            s: p.timing.s,
            v,
            x,
        }
    }

    fn at(&self, t: f64) -> f64 {
        let k = ((t / self.s).floor().max(0.0) as usize).min(self.v.len() - 1);
        self.x[k] + self.v[k] * (t - k as f64 * self.s)
    }
}

/// Runs one catch. `rng` supplies every random draw (jitter, noise, phase).
pub fn catch_run<R: Rng>(p: &CatchParams, rng: &mut R) -> CatchOutcome {
    let s = p.timing.s;
    let horizon = p.follow + 4.0 * p.q + 2000.0;
    let frames = (horizon / s).ceil() as usize;
    let timeline = {
        let mut draw = uniform_u(&p.timing, rng);
        simulate(&p.timing, frames, &mut draw)
    };
    let object = Object::new(p, horizon + 2000.0, rng);
    let phase = rng.random_range(0.0..p.q);
    // The lag's unknown per-image variation (drawn only when asked for, so
    // runs without it keep their random sequence).
    let lag_noise: Vec<f64> = if p.lag_sd > 0.0 {
        (0..timeline.images.len())
            .map(|_| p.lag_sd * normal(rng))
            .collect()
    } else {
        vec![0.0; timeline.images.len()]
    };
    let r = p.kalman_r.max(1e-9);
    let mut kf: Option<ConstantVelocity> = None;
    let mut t_img = 0.0;
    let mut used = 0usize;
    let mut lag_sum = 0.0;
    let mut goal = Vector2::new(0.0, 0.0);
    let max_follow_step = (p.q / p.controller.c).floor().max(1.0) * p.controller.d;
    let mut tick = phase;
    let miss = |failure: &str, lag: f64| CatchOutcome {
        caught: false,
        error_x: f64::NAN,
        error_y: f64::NAN,
        a: 0,
        time_to_impact: f64::NAN,
        f: f64::NAN,
        motion_lag: f64::NAN,
        v_estimated: f64::NAN,
        v_mean: p.speed,
        v_sd: 0.0,
        lag,
        failure: Some(failure.to_string()),
    };
    loop {
        // New results available by this tick.
        while let Some(im) = timeline.images.get(used) {
            // A result is never available before its image was sensed.
            let available = (im.available + p.extra_lag + lag_noise[used]).max(im.sensed);
            if available > tick {
                break;
            }
            let z = Vector2::new(
                object.at(im.sensed) + p.measurement_sd * normal(rng),
                p.measurement_sd * normal(rng),
            );
            let believed = available - p.assumed_lag;
            match kf.as_mut() {
                None => kf = Some(ConstantVelocity::from_measurement(z, 1.0, p.kalman_q, r)),
                Some(f) => {
                    f.predict((believed - t_img).max(0.0));
                    f.update(z);
                }
            }
            t_img = believed;
            lag_sum += available - im.sensed;
            used += 1;
        }
        let lag = if used > 0 {
            lag_sum / used as f64
        } else {
            f64::NAN
        };
        let Some(f) = kf.as_ref() else {
            if tick > horizon {
                return miss("no image result before the end of the run", lag);
            }
            tick += p.q;
            continue;
        };
        // x_t = x_{t−λ−κ} + v·(λ+κ).
        let x_t = f.position_ahead(tick - t_img);
        let v_t = f.velocity();
        if tick >= p.follow + phase {
            let x_now = Vector3::new(x_t.x, x_t.y, 0.0);
            let v_now = Vector3::new(v_t.x, v_t.y, 0.0);
            let x_r = Vector3::new(goal.x, goal.y, p.height);
            let plan = match intercept::plan(&x_now, &v_now, &x_r, &p.controller) {
                Ok(plan) => plan,
                Err(e) => return miss(&e.to_string(), lag),
            };
            let f_actual = p.completion.draw(rng);
            let t_impact = tick + plan.a as f64 * p.controller.c + f_actual;
            let landed = x_r + plan.step * plan.a as f64;
            let (ex, ey) = (landed.x - object.at(t_impact), landed.y);
            let k_end = ((t_impact / s).floor() as usize).min(object.v.len() - 1);
            let vs = &object.v[..=k_end];
            let v_mean = vs.iter().sum::<f64>() / vs.len() as f64;
            let v_sd = (vs.iter().map(|v| (v - v_mean).powi(2)).sum::<f64>()
                / vs.len().max(2).saturating_sub(1) as f64)
                .sqrt();
            let tolerance = 0.5 * (p.bowl - p.object);
            return CatchOutcome {
                caught: (ex * ex + ey * ey).sqrt() <= tolerance,
                error_x: ex,
                error_y: ey,
                a: plan.a,
                time_to_impact: plan.time_to_impact,
                f: f_actual,
                motion_lag: t_impact - tick,
                v_estimated: v_t.x,
                v_mean,
                v_sd,
                lag,
                failure: None,
            };
        }
        // Follow: move the commanded goal above the estimate, at most d per
        // sub-motion over the q/c sub-motions of one tracking period.
        let step = x_t - goal;
        goal += step.map(|d| d.clamp(-max_follow_step, max_follow_step));
        tick += p.q;
    }
}

/// The seed's catch set-up at conveyor speed `speed` (mm/ms) and tracking
/// period `q` (ms), with `assumed_lag` from the timing model.
pub fn seed_catch(speed: f64, q: f64, assumed_lag: f64) -> CatchParams {
    CatchParams {
        timing: TimingParams::seed_workcell(),
        assumed_lag,
        extra_lag: 0.0,
        lag_sd: 0.0,
        q,
        controller: Controller {
            c: 4.0,
            d: 5.0,
            f: 130.0,
        },
        completion: Completion {
            min: 120.0,
            median: 130.0,
            max: 150.0,
        },
        speed,
        velocity_sd: 0.0,
        measurement_sd: 0.0,
        height: 300.0,
        bowl: 90.0,
        object: 70.0,
        follow: 2000.0,
        kalman_q: 1e-6,
        kalman_r: 9.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn exact(speed: f64) -> CatchParams {
        CatchParams {
            completion: Completion {
                min: 130.0,
                median: 130.0,
                max: 130.0,
            },
            ..seed_catch(speed, 40.0, 151.0)
        }
    }

    #[test]
    fn noise_free_constant_velocity_is_intercepted_exactly() {
        // Release-after-processing keeps a 5/16/27 cycle in the true lag;
        // a single-buffered pipeline without waiting has a constant lag, so
        // the believed sensing times are exact.
        let mut p = exact(0.2);
        p.timing.u = 10.0;
        p.timing.display = 4.0;
        p.assumed_lag = 33.0 + 19.0 + 10.0 + 4.0;
        let mut rng = armyant_core::Rng::seed_from_u64(3);
        let out = catch_run(&p, &mut rng);
        assert!(out.caught);
        assert!(out.error_x.abs() < 1e-3, "{}", out.error_x);
        assert!(out.error_y.abs() < 1e-9);
    }

    #[test]
    fn the_seed_workcell_catches_at_conveyor_speeds() {
        let mut rng = armyant_core::Rng::seed_from_u64(5);
        for speed in [0.05, 0.1, 0.2] {
            let out = catch_run(&exact(speed), &mut rng);
            assert!(out.caught, "{speed}: {out:?}");
        }
    }

    #[test]
    fn a_lag_the_tracking_line_does_not_know_of_makes_the_bowl_land_behind() {
        let mut p = exact(0.2);
        p.extra_lag = 100.0;
        let mut rng = armyant_core::Rng::seed_from_u64(5);
        let out = catch_run(&p, &mut rng);
        assert!(!out.caught);
        // 100 ms unseen at 0.2 mm/ms: about 20 mm short.
        assert!((out.error_x + 20.0).abs() < 3.0, "{}", out.error_x);
    }

    #[test]
    fn a_lag_bias_beyond_the_boundary_fails_either_way_and_a_small_one_does_not() {
        // The tracking line assumes 151 ms; the true lag is 151 + bias.
        let catches = |bias: f64, sd: f64| {
            let mut p = exact(0.2);
            p.extra_lag = bias;
            p.lag_sd = sd;
            let mut rng = armyant_core::Rng::seed_from_u64(11);
            (0..10).filter(|_| catch_run(&p, &mut rng).caught).count()
        };
        assert_eq!(catches(5.0, 0.0), 10);
        assert_eq!(catches(-5.0, 0.0), 10);
        // 80 ms at 0.2 mm/ms is 16 mm, beyond the 10 mm tolerance.
        assert_eq!(catches(80.0, 0.0), 0);
        assert_eq!(catches(-80.0, 0.0), 0);
        // A per-image variation alone, at a size the filter averages out.
        assert_eq!(catches(0.0, 10.0), 10);
    }

    #[test]
    fn an_object_faster_than_the_robot_is_not_caught() {
        let mut rng = armyant_core::Rng::seed_from_u64(5);
        let out = catch_run(&exact(1.5), &mut rng);
        assert!(!out.caught);
        assert!(out.failure.is_some());
    }

    #[test]
    fn completion_draws_stay_in_range_with_the_stated_median() {
        let c = Completion {
            min: 120.0,
            median: 130.0,
            max: 150.0,
        };
        let mut rng = armyant_core::Rng::seed_from_u64(1);
        let mut xs: Vec<f64> = (0..2001).map(|_| c.draw(&mut rng)).collect();
        assert!(xs.iter().all(|x| (120.0..=150.0).contains(x)));
        xs.sort_by(f64::total_cmp);
        assert!((xs[1000] - 130.0).abs() < 1.5, "{}", xs[1000]);
    }
}
