//! Vision tracking (SPEC §9, seed 002 "A New Generic Model for Vision Based
//! Tracking in Robotics Systems"): the asynchronous timing model, the
//! Kalman tracking line, the intercept planner and the catch experiment.
//!
//! # Main types and data flow
//!
//! * [`timing`]: [`TimingParams`] (sensing `s`, transfer, processing `u` and
//!   its jitter, display, [`Buffering`], [`Release`]) → [`simulate`] → a
//!   [`Timeline`] of [`ImageTiming`]s (sensed, grabbed, transfer, processing,
//!   available) → [`steady_state`]: warm-up, repeating pattern, mean waits
//!   and the lag λ. With the seed's numbers it gives 39 ms, 5 / 16 / 27 ms and
//!   λ = 151 ms.
//! * [`kalman`]: [`ConstantVelocity`], the tracking line's filter (nalgebra
//!   static matrices, Joseph-form update), which predicts the latest result
//!   forward over the extra delay and bridges missed frames.
//! * [`intercept`]: [`plan`] — the seed's vector-form lunge: `a` sub-motions
//!   of constant `D`, with the constraint `v·c < d` as an error.
//! * [`catch`]: [`catch_run`] — one run of the seed's catch experiment built
//!   from the three above, with seeded randomness passed in.
//!
//! # Example
//!
//! ```
//! use armyant_tracking::{TimingParams, simulate, steady_state};
//!
//! let p = TimingParams::seed_workcell();
//! let timeline = simulate(&p, 60, || p.u);
//! let ss = steady_state(&timeline, 4).unwrap();
//! assert_eq!(ss.warmup, 4);
//! assert_eq!(ss.grabber_cycle, vec![5.0, 16.0, 27.0]);
//! assert!((ss.wait_main - 39.0).abs() < 1e-9);
//! assert!((ss.lag - 151.0).abs() < 1e-9);
//! ```
#![warn(missing_docs)]

pub mod catch;
pub mod intercept;
pub mod kalman;
pub mod timing;

pub use catch::{CatchOutcome, CatchParams, Completion, catch_run, seed_catch};
pub use intercept::{Controller, InterceptError, Plan, plan};
pub use kalman::ConstantVelocity;
pub use timing::{
    Buffering, ImageTiming, Release, SteadyState, Timeline, TimingParams, simulate, steady_state,
    uniform_u,
};
