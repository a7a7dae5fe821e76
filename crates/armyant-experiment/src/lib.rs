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
//!
//! ```
//! use armyant_experiment::{RunOptions, run};
//! let text = r#"
//! [scenario]
//! name = "doc"
//! seeds = 2
//! trials = 2
//! [environment]
//! type = "animat"
//! max_steps = 50
//! [controllers.baseline]
//! type = "rules"
//! rules = "builtin:animat-boolean"
//! "#;
//! let s = armyant_scenario::load_str(text, "doc.toml", std::path::Path::new("."), &[])
//!     .unwrap()
//!     .scenario;
//! let record = run(&s, &RunOptions::default(), &|_done, _total| {}).unwrap();
//! let trials = record.trials().unwrap();
//! assert_eq!(trials.rows.len(), 4);
//! assert!(record.summary().contains_key("baseline.success_rate"));
//! ```
#![warn(missing_docs)]

pub mod controllers;
pub mod family;
pub mod figures;
pub mod output;
pub mod record;
pub mod result;
pub mod run;
pub mod trace;
pub mod world;

pub use output::{Meta, StagedRun, stage};
pub use record::{RunRecord, TrajectoryRecord, TrialRow};
pub use result::{Recorded, RunResult};
pub use run::{ExperimentError, RunOptions, jobs, run, run_trials};
