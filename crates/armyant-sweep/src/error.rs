//! Why a sweep could not be planned, run or collected.

use crate::file::Origin;
use std::path::PathBuf;

/// A sweep failure. [`SweepError::is_bad_input`] tells bad input (exit 2:
/// a sweep file, override, manifest or index that does not check) from a
/// run or write that failed (exit 1).
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A file could not be read.
    #[error("{path}: cannot read: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        reason: String,
    },
    /// TOML syntax, an unknown key, a wrong type in the sweep file.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// The sweep file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A sweep-file (or design-CSV) value that breaks a rule.
    #[error("{origin} {message}")]
    Sweep {
        /// Where.
        origin: Box<Origin>,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A cell's override that the scenario rejects.
    #[error("{origin} = {value}: {message} (cell {cell}, scenario `{scenario}`)")]
    Override {
        /// Where the override was written.
        origin: Box<Origin>,
        /// The value as TOML.
        value: String,
        /// The scenario loader's message.
        message: String,
        /// The cell.
        cell: usize,
        /// The scenario.
        scenario: String,
    },
    /// A cell's scenario that does not validate, not blamed on one override.
    #[error("{file}: cell {cell} ({label}): {source}")]
    Cell {
        /// The sweep file.
        file: String,
        /// The cell.
        cell: usize,
        /// The cell's label.
        label: String,
        /// The scenario error.
        source: Box<armyant_scenario::ScenarioError>,
    },
    /// A manifest that cannot be used.
    #[error("{path}: {message}")]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// `run-one --index K` past the last cell.
    #[error("{path}: --index {index} is out of range: the sweep has {cells} cells (0–{last})", last = cells.saturating_sub(1))]
    IndexOutOfRange {
        /// The manifest.
        path: PathBuf,
        /// The index asked for.
        index: usize,
        /// How many cells there are.
        cells: usize,
    },
    /// A sweep (or a file it reads) too large to plan.
    #[error("{file}: the sweep is too large: {message}")]
    TooLarge {
        /// The sweep file.
        file: String,
        /// How large, and the bound.
        message: String,
    },
    /// A sweep folder that already holds a different plan.
    #[error(
        "{path} holds a different sweep's manifest ({reason}); pass --out DIR for a new folder, or remove it"
    )]
    DifferentPlan {
        /// The manifest found.
        path: PathBuf,
        /// What differs.
        reason: String,
    },
    /// `collect` before every cell finished.
    #[error(
        "{finished} of {cells} cells finished ({runs_done} of {runs} runs); missing: {missing}"
    )]
    Incomplete {
        /// Cells with every run finished.
        finished: usize,
        /// All cells.
        cells: usize,
        /// Finished runs.
        runs_done: usize,
        /// All runs.
        runs: usize,
        /// The missing runs, named.
        missing: String,
    },
    /// A metric asked for that no finished run has.
    #[error(
        "{context}: metric `{metric}` is in no finished run's summary.json; they have: {available}"
    )]
    UnknownMetric {
        /// Where it was asked for.
        context: String,
        /// The metric.
        metric: String,
        /// The metrics the summaries hold.
        available: String,
    },
    /// A cell's run failed.
    #[error("cell {cell} ({label}), seed {seed}: {message}")]
    Run {
        /// The cell.
        cell: usize,
        /// Its label.
        label: String,
        /// The run seed.
        seed: u64,
        /// What failed.
        message: String,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {reason}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

impl SweepError {
    /// Bad input (exit 2), as against a failure while running or writing (exit 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(
            self,
            SweepError::Run { .. } | SweepError::Write { .. } | SweepError::Incomplete { .. }
        )
    }
}
