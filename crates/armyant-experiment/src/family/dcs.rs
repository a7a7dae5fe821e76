//! The `[dcs]` family's run (placeholder: arrives with its issue).

use crate::result::Recorded;
use crate::run::{ExperimentError, RunOptions};
use armyant_core::Real;
use armyant_plot::PlotError;
use armyant_scenario::Scenario;
use armyant_scenario::family::dcs::DcsConfig;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a `[dcs]` run recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DcsRecord {}

/// Runs a `[dcs]` scenario.
pub fn run(
    _scenario: &Scenario,
    _config: &DcsConfig,
    _opts: &RunOptions,
    _progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<DcsRecord, ExperimentError> {
    Ok(DcsRecord {})
}

impl Recorded for DcsRecord {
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
