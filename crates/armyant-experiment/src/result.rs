//! What any run produced, whatever its family, behind one trait.

use crate::family::{
    dcs::DcsRecord, dlcs::DlcsRecord, docking::DockingRecord, heartbeat::HeartbeatRecord,
    navigation::NavigationRecord, qprs::QprsRecord, tracking::TrackingRecord, xcs::XcsRecord,
};
use crate::output;
use crate::record::{METRIC_DOCS, RunRecord};
use armyant_core::Real;
use armyant_plot::PlotError;
use armyant_scenario::{Family, Scenario};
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

impl Recorded for RunRecord {
    fn summary(&self) -> BTreeMap<String, Real> {
        RunRecord::summary(self)
    }

    fn metric_docs(&self) -> Vec<(&'static str, &'static str)> {
        METRIC_DOCS.to_vec()
    }

    fn info(&self) -> serde_json::Value {
        serde_json::json!({
            "controllers": self.controllers,
            "trials_per_rep": self.trials,
            "reps": self.rows.iter().map(|r| r.rep + 1).max().unwrap_or(0),
        })
    }

    fn files(&self) -> Vec<(String, Vec<u8>)> {
        let mut files = vec![
            (
                "metrics.csv".to_string(),
                output::metrics_csv(self).into_bytes(),
            ),
            (
                "trajectories.csv".to_string(),
                output::trajectories_csv(self).into_bytes(),
            ),
            // Replay (issue 17): per-step poses, sensors, commands, acting rules.
            (
                "steps.csv".to_string(),
                crate::trace::trials_steps_csv(&self.steps).into_bytes(),
            ),
        ];
        for f in &self.rules {
            files.push((
                format!("rules/{}/rep-{:03}.rules", f.controller, f.rep),
                f.rules.to_text().into_bytes(),
            ));
        }
        files
    }

    fn render(&self, scenario: &Scenario, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
        match &scenario.family {
            Family::Trials(t) => crate::figures::render(self, scenario, t, dir),
            _ => Ok(Vec::new()),
        }
    }
}

/// The record of a run of any family.
#[derive(Debug, Clone)]
pub enum RunResult {
    /// Controllers over trials.
    Trials(RunRecord),
    /// An oscillator network.
    Heartbeat(HeartbeatRecord),
    /// A DCS actor-critic experiment.
    Dcs(DcsRecord),
    /// A behaviour-based navigation experiment.
    Navigation(NavigationRecord),
    /// A tracking timing model / intercept experiment.
    Tracking(TrackingRecord),
    /// XCS on the multiplexer and Woods (SPEC §2.4).
    Xcs(XcsRecord),
    /// Interpolated Q against quantised Q on cart-pole (SPEC §2.3).
    Qprs(QprsRecord),
    /// The distributed LCS (SPEC §3).
    Dlcs(DlcsRecord),
    /// Task decomposition on the docking task (SPEC §4).
    Docking(DockingRecord),
}

impl RunResult {
    /// The family's record behind the common trait.
    pub fn recorded(&self) -> &dyn Recorded {
        match self {
            RunResult::Trials(r) => r,
            RunResult::Heartbeat(r) => r,
            RunResult::Dcs(r) => r,
            RunResult::Navigation(r) => r,
            RunResult::Tracking(r) => r,
            RunResult::Xcs(r) => r,
            RunResult::Qprs(r) => r,
            RunResult::Dlcs(r) => r,
            RunResult::Docking(r) => r,
        }
    }

    /// The trial record, when this was a trial-based run.
    pub fn trials(&self) -> Option<&RunRecord> {
        match self {
            RunResult::Trials(r) => Some(r),
            _ => None,
        }
    }

    /// Summary metrics.
    pub fn summary(&self) -> BTreeMap<String, Real> {
        self.recorded().summary()
    }
}
