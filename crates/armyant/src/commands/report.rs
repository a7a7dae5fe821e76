//! `armyant report`: a run's report page, or the index of a folder of runs.

use super::replay::cli_error;
use crate::CliError;
use crate::args::ReportArgs;
use anyhow::anyhow;
use armyant_replay::{ReplayError, RunDir, Selection};
use std::io::Write as _;
use std::path::Path;

/// Writes `report.html` for a run folder or `index.html` for a folder of runs.
pub fn report(a: ReportArgs) -> Result<(), CliError> {
    if !a.dir.is_dir() {
        return Err(CliError::BadInput(anyhow!(
            "{} is not a folder",
            a.dir.display()
        )));
    }
    let (out, html) = if RunDir::is_run(&a.dir) {
        let run = RunDir::open(&a.dir).map_err(cli_error)?;
        let html = armyant_replay::report_html(&run).map_err(cli_error)?;
        (a.out.unwrap_or_else(|| a.dir.join("report.html")), html)
    } else {
        let html = armyant_replay::index_html(&a.dir).map_err(cli_error)?;
        (a.out.unwrap_or_else(|| a.dir.join("index.html")), html)
    };
    armyant_replay::write_atomic(&out, html.as_bytes()).map_err(cli_error)?;
    writeln!(std::io::stdout().lock(), "report: {}", out.display())?;
    Ok(())
}

/// `armyant run --report`: `replay.html` (when the run has trajectories)
/// and `report.html` in the run folder `dir` (still being written, under
/// its staging name), titled with the run's id `id` (its final name).
pub fn write_run_pages(dir: &Path, id: &str) -> Result<(), ReplayError> {
    let mut run = RunDir::open(dir)?;
    run.id = Some(id.to_string());
    match armyant_replay::build_replay(&run, &Selection::default()) {
        Ok(r) => armyant_replay::write_atomic(
            &dir.join("replay.html"),
            armyant_replay::replay_html(&r).as_bytes(),
        )?,
        Err(e) if e.is_bad_input() => {}
        Err(e) => return Err(e),
    }
    let html = armyant_replay::report_html(&run)?;
    armyant_replay::write_atomic(&dir.join("report.html"), html.as_bytes())
}
