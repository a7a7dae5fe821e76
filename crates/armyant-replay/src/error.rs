//! Why a page could not be made.

use std::path::PathBuf;

/// Why a replay or report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The folder lacks the files every run folder has.
    #[error("{0} is not a run folder (no meta.json and summary.json; make one with `armyant run`)")]
    NotARun(PathBuf),
    /// The run recorded no trajectories to replay.
    #[error("{path} has no trajectories to replay ({why})")]
    NoTrajectories {
        /// The run folder.
        path: PathBuf,
        /// What is missing.
        why: String,
    },
    /// `--rep`, `--trial` or `--controller` selects nothing that was recorded.
    #[error("nothing recorded for {what} in {path}; recorded: {available}")]
    NoSuchSelection {
        /// The run folder.
        path: PathBuf,
        /// What was asked for.
        what: String,
        /// What there is.
        available: String,
    },
    /// A file of the run folder does not parse.
    #[error("{path}: {why}")]
    BadFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// A folder holds no run folders (`armyant report RUNS_DIR`).
    #[error("{0} holds no run folders")]
    NoRuns(PathBuf),
    /// A file system error.
    #[error("cannot access {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

impl ReplayError {
    /// True when the input was at fault (exit 2), false for a failure to
    /// read or write (exit 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, ReplayError::Io { .. })
    }
}
