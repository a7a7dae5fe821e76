//! The `[navigation]` family's run (placeholder: arrives with its issue).

use crate::result::Recorded;
use crate::run::{ExperimentError, RunOptions};
use armyant_core::Real;
use armyant_plot::PlotError;
use armyant_scenario::Scenario;
use armyant_scenario::family::navigation::NavigationConfig;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a `[navigation]` run recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NavigationRecord {}

/// Runs a `[navigation]` scenario.
pub fn run(
    _scenario: &Scenario,
    _config: &NavigationConfig,
    _opts: &RunOptions,
    _progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<NavigationRecord, ExperimentError> {
    Ok(NavigationRecord {})
}

impl Recorded for NavigationRecord {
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
