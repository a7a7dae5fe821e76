//! `armyant replay`: a run folder's self-contained replay page.

use crate::CliError;
use crate::args::ReplayArgs;
use anyhow::anyhow;
use armyant_replay::{ReplayError, RunDir, Selection};
use std::io::Write as _;

/// Maps a replay error to its exit code: bad input 2, file system 1.
pub fn cli_error(e: ReplayError) -> CliError {
    if e.is_bad_input() {
        CliError::BadInput(anyhow!(e))
    } else {
        CliError::Failed(anyhow!(e))
    }
}

/// Writes `replay.html` (or `--out`).
pub fn replay(a: ReplayArgs) -> Result<(), CliError> {
    let run = RunDir::open(&a.run_dir).map_err(cli_error)?;
    let sel = Selection {
        rep: a.rep,
        trial: a.trial,
        controller: a.controller,
    };
    let r = armyant_replay::build_replay(&run, &sel).map_err(cli_error)?;
    let html = armyant_replay::replay_html(&r);
    let out = a.out.unwrap_or_else(|| a.run_dir.join("replay.html"));
    armyant_replay::write_atomic(&out, html.as_bytes()).map_err(cli_error)?;
    writeln!(
        std::io::stdout().lock(),
        "replay: {} ({} frames{}, {} robot(s), {} bytes)",
        out.display(),
        r.frames,
        if r.stride > 1 {
            format!(", every {}th step", r.stride)
        } else {
            String::new()
        },
        r.robots,
        html.len()
    )?;
    Ok(())
}
