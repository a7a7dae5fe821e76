//! # armyant-sweep
//!
//! Parameter sweeps: a scenario run over a design of `--set` overrides
//! (cells) and a list of run seeds, on this machine or as a job array.
//!
//! Data flows one way:
//!
//! ```text
//! SWEEP.toml ─► file::read ─► SweepFile ─► plan() ─► Manifest ─► manifest.json
//!   (scenario, seeds,          (checked,     (every cell's overrides
//!    [set], [vary] or          spans)        loaded against the scenario
//!    design_csv)                             as `armyant run --set` does)
//!
//! manifest.json ─► execute::run_one(K) / run_all ─► cells/cell-K/seed-S/  (run folders, atomic)
//!               ─► collect() ─► sweep.csv, plots/<metric>-vs-<key>.{svg,png}, sensitivity.md
//!               ─► slurm::script ─► sweep.sbatch (#SBATCH --array=0-(N-1), task K = run-one K)
//! ```
//!
//! - [`file`]: the sweep file and its checks (file, line, column, key).
//! - [`plan()`]: the cells — one-at-a-time (a base cell, then one cell per
//!   key and alternative with every other key at the base), grid (full
//!   factorial, last key fastest) or a CSV design — in file order; cells whose
//!   resolved scenarios are equal share runs (`same_as`).
//! - [`manifest`]: the plan on disk, read by every runner.
//! - [`execute`]: a cell's runs, each `armyant run SCENARIO --seed S --set …`
//!   into its own run folder; a finished run (its folder is there) is never
//!   run again.
//! - [`collect()`]: `sweep.csv` (a row per cell × seed), figures, the
//!   sensitivity table.
//! - [`slurm`]: the `sbatch` job-array script.
//!
//! The crate never prints: runners report [`execute::Event`]s to a callback.
//!
//! ```
//! let text = r#"
//! scenario = "tiny.toml"
//! seeds = [1, 2]
//! design = "grid"
//! [vary]
//! "environment.max_steps" = [20, 40]
//! "#;
//! let dir = tempfile::tempdir()?;
//! std::fs::write(dir.path().join("tiny.toml"), r#"
//! [scenario]
//! name = "tiny"
//! seeds = 1
//! trials = 1
//! [environment]
//! type = "animat"
//! [controllers.baseline]
//! type = "rules"
//! rules = "builtin:animat-boolean"
//! "#)?;
//! let sweep = armyant_sweep::file::parse(text, "s.toml", "s", dir.path())?;
//! let manifest = armyant_sweep::plan(&sweep, &|_| None)?;
//! assert_eq!(manifest.cells.len(), 2);
//! assert_eq!(manifest.cells[1].overrides, ["environment.max_steps=40"]);
//! assert_eq!(manifest.run_count(), 4);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod collect;
mod error;
pub mod execute;
pub mod file;
pub mod manifest;
pub mod plan;
pub mod slurm;

pub use collect::{Collected, collect};
pub use error::SweepError;
pub use execute::{Event, RunEnv};
pub use file::{Design, SweepFile};
pub use manifest::{Cell, Manifest, ScenarioRef};
pub use plan::{MAX_CELLS, MAX_RUNS, Shipped, plan, plan_sized, write_manifest};
