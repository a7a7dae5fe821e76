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
    /// Machine-dependent measurements (throughput, CPU time), which go to
    /// `meta.json` rather than `summary.json`: `<component>.<figure>` →
    /// value. Most families measure none.
    fn timing(&self) -> BTreeMap<String, Real> {
        BTreeMap::new()
    }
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

/// A metric-doc table as the families write it — one `metric | meaning` a
/// line, blank lines skipped — as `(metric, meaning)` pairs. A line without
/// the separator is a metric with no meaning (`""`), which the family suite
/// refuses.
pub fn doc_table(table: &'static str) -> Vec<(&'static str, &'static str)> {
    table
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(|l| l.split_once(" | ").unwrap_or((l, "")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::doc_table;

    #[test]
    fn a_doc_table_is_one_metric_and_meaning_a_line() {
        let docs = doc_table("\n  a.rate | share of `x` | with a bar\nb.count\n\n");
        assert_eq!(
            docs,
            vec![("a.rate", "share of `x` | with a bar"), ("b.count", "")]
        );
    }
}
