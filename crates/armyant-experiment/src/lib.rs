//! # armyant-experiment
//!
//! The run loop. A validated [`armyant_scenario::Scenario`] goes in; a
//! [`RunRecord`] (a row per trial, recorded paths, learned rule bases, the
//! summary metrics) comes out; [`output::stage`] writes it to a run folder
//! that only appears, whole, when [`output::StagedRun::commit`] renames it
//! into place.
//!
//! - [`controllers`]: the controllers a scenario can name (hand-coded
//!   rules, random, learning classifier system) behind
//!   [`armyant_core::Controller`].
//! - [`run`]: repetitions × controllers, in parallel on rayon, each job
//!   seeded from its own named streams so the result is byte-identical
//!   whatever the thread count.
//! - [`record`]: what a run produced, and the summary metrics
//!   (`controller.metric` names, documented in [`record::METRIC_DOCS`]).
//! - [`figures`]: the plots of a run (learning curve, trajectories), drawn
//!   from the record, never from live state.
//! - [`output`]: the run folder (`scenario.resolved.toml`, `meta.json`,
//!   `metrics.csv`, `trajectories.csv`, `summary.json`, `rules/`).
//!
//! The library never prints: progress is reported through a callback.
#![warn(missing_docs)]

pub mod controllers;
pub mod figures;
pub mod output;
pub mod record;
pub mod run;

pub use output::{Meta, StagedRun, stage};
pub use record::{RunRecord, TrajectoryRecord, TrialRow};
pub use run::{ExperimentError, RunOptions, run};
