//! What any run produced, whatever its family, behind one trait.

use armyant_core::Real;
use armyant_plot::PlotError;
use armyant_scenario::Scenario;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A family's record of a run: what goes into the run folder.
///
/// The run folder writer ([`crate::output::stage`]) and the CLI only see this
/// trait; a new experiment family implements it for its record type.
pub trait Recorded {
    /// Summary metrics, `<component>.<metric>` → value (finite values only).
    fn summary(&self) -> BTreeMap<String, Real>;
    /// What each metric means: `(metric or suffix, meaning)`.
    fn metric_docs(&self) -> Vec<(&'static str, &'static str)>;
    /// Extra top-level fields of `summary.json` (an object).
    fn info(&self) -> serde_json::Value {
        serde_json::json!({})
    }
    /// Data files of the run folder: `(relative path, contents)`, e.g.
    /// `metrics.csv`. Deterministic for a given seed.
    fn files(&self) -> Vec<(String, Vec<u8>)>;
    /// Draws the run's figures into `dir`, returning the files written.
    fn render(&self, scenario: &Scenario, dir: &Path) -> Result<Vec<PathBuf>, PlotError>;
}
