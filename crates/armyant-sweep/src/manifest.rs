//! The manifest: a sweep's cells, written once by [`crate::plan()`] as
//! `manifest.json` in the sweep folder and read by every runner
//! (`--local`, a job array's `run-one`, `collect`).

use crate::error::SweepError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The manifest's format tag.
pub const FORMAT: &str = "armyant-sweep-manifest v1";

/// The manifest's file name in a sweep folder.
pub const MANIFEST: &str = "manifest.json";

/// Which scenario the cells run.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScenarioRef {
    /// A shipped scenario, by name (embedded in the binary).
    Shipped(String),
    /// A scenario file, by absolute path.
    File(PathBuf),
}

/// One run of a cell: a run seed and its run folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CellRun {
    /// The run seed (`armyant run --seed`).
    pub seed: u64,
    /// The run folder, relative to the sweep folder.
    pub dir: PathBuf,
}

/// One cell: a set of overrides, run once per seed.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Cell {
    /// Its index (`run-one --index`, the job array's task id).
    pub index: usize,
    /// `base`, `key=value`, `k1=v1, k2=v2` or `row N`.
    pub label: String,
    /// The swept keys this cell sets (one-at-a-time: one key, or none for the base).
    pub varied: Vec<String>,
    /// The value of every swept key in this cell, as collected into
    /// `sweep.csv` (from the resolved scenario; strings unquoted).
    pub values: BTreeMap<String, String>,
    /// Every override, as `armyant run --set` takes them: `[set]` first, then the cell's own.
    pub overrides: Vec<String>,
    /// SHA-256 of the cell's resolved scenario: `run-one` refuses to run a
    /// cell whose scenario has changed since it was planned.
    pub config_sha256: String,
    /// The earlier cell with exactly the same resolved scenario, whose runs
    /// this cell shares (e.g. a one-at-a-time alternative equal to the
    /// scenario's own value is the base cell).
    pub same_as: Option<usize>,
    /// The runs, one per seed (a `same_as` cell lists its twin's folders).
    pub runs: Vec<CellRun>,
}

/// A planned sweep.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// The sweep's name.
    pub name: String,
    /// The sweep file it was planned from (absolute).
    pub sweep_file: PathBuf,
    /// The scenario.
    pub scenario: ScenarioRef,
    /// The scenario's `[scenario] name`.
    pub scenario_name: String,
    /// `one-at-a-time`, `grid` or `csv`.
    pub design: String,
    /// The run seeds.
    pub seeds: Vec<u64>,
    /// The swept keys, in file order (the key columns of `sweep.csv`).
    pub keys: Vec<String>,
    /// The metrics to collect (`None`: all).
    pub metrics: Option<Vec<String>>,
    /// The cells, in order.
    pub cells: Vec<Cell>,
}

impl Manifest {
    /// Reads a manifest file.
    pub fn read(path: &Path) -> Result<Manifest, SweepError> {
        let text = armyant_core::input::read_text(path, armyant_core::input::MAX_INPUT_BYTES)
            .map_err(|e| SweepError::Read {
                path: path.to_path_buf(),
                reason: e.to_string(),
            })?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| SweepError::Manifest {
            path: path.to_path_buf(),
            message: format!("not a sweep manifest: {e}"),
        })?;
        if m.format != FORMAT {
            return Err(SweepError::Manifest {
                path: path.to_path_buf(),
                message: format!("format `{}`, expected `{FORMAT}`", m.format),
            });
        }
        for (i, c) in m.cells.iter().enumerate() {
            if c.index != i || c.same_as.is_some_and(|j| j >= i) {
                return Err(SweepError::Manifest {
                    path: path.to_path_buf(),
                    message: format!("cell {i} is out of order"),
                });
            }
        }
        Ok(m)
    }

    /// The manifest as JSON text (deterministic).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }

    /// The first field that differs from `other`, for a clear refusal.
    pub fn first_difference(&self, other: &Manifest) -> Option<String> {
        let fields: [(&str, bool); 8] = [
            ("format", self.format == other.format),
            ("name", self.name == other.name),
            ("scenario", self.scenario == other.scenario),
            ("design", self.design == other.design),
            ("seeds", self.seeds == other.seeds),
            ("swept keys", self.keys == other.keys),
            ("metrics", self.metrics == other.metrics),
            ("sweep file", self.sweep_file == other.sweep_file),
        ];
        if let Some((f, _)) = fields.iter().find(|(_, same)| !same) {
            return Some(format!("its {f} differ"));
        }
        if self.cells.len() != other.cells.len() {
            return Some(format!(
                "it has {} cells, this sweep {}",
                other.cells.len(),
                self.cells.len()
            ));
        }
        self.cells
            .iter()
            .zip(&other.cells)
            .find(|(a, b)| a != b)
            .map(|(a, _)| {
                format!(
                    "cell {} ({}) differs: different overrides, or the scenario changed",
                    a.index, a.label
                )
            })
    }

    /// How many runs the cells need (runs shared by `same_as` cells counted once).
    pub fn run_count(&self) -> usize {
        self.cells
            .iter()
            .filter(|c| c.same_as.is_none())
            .map(|c| c.runs.len())
            .sum()
    }
}

/// Writes `contents` to `path` atomically ([`armyant_core::input::write_atomic`]),
/// so a reader sees the old file or the new one, never half.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), SweepError> {
    armyant_core::input::write_atomic(path, contents).map_err(|e| SweepError::Write {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}
