//! The `[heartbeat]` family's run (placeholder: arrives with its issue).

use crate::result::Recorded;
use crate::run::{ExperimentError, RunOptions};
use armyant_core::Real;
use armyant_plot::PlotError;
use armyant_scenario::Scenario;
use armyant_scenario::family::heartbeat::HeartbeatConfig;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a `[heartbeat]` run recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HeartbeatRecord {}

/// Runs a `[heartbeat]` scenario.
pub fn run(
    _scenario: &Scenario,
    _config: &HeartbeatConfig,
    _opts: &RunOptions,
    _progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<HeartbeatRecord, ExperimentError> {
    Ok(HeartbeatRecord {})
}

impl Recorded for HeartbeatRecord {
    fn summary(&self) -> BTreeMap<String, Real> {
        BTreeMap::new()
    }

    fn metric_docs(&self) -> Vec<(&'static str, &'static str)> {
        Vec::new()
    }

    fn files(&self) -> Vec<(String, Vec<u8>)> {
        Vec::new()
    }

    fn render(&self, _scenario: &Scenario, _dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
        Ok(Vec::new())
    }
}
