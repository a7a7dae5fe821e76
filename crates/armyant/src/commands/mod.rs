//! One module per subcommand.

pub mod dcs;
pub mod list;
pub mod replay;
pub mod report;
pub mod robot;
pub mod robot_cave;
pub mod robot_labmate;
pub mod ros;
pub mod rules;
pub mod run;
pub mod sim_robot;
pub mod sweep;
pub mod validate;

use crate::{CliError, builtin};
use anyhow::anyhow;
use armyant_scenario::{LoadedScenario, Override};
use std::path::Path;

/// Loads a scenario from a file, or a shipped scenario by name.
pub fn load(scenario: &str, sets: &[String]) -> Result<LoadedScenario, CliError> {
    let overrides = sets
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::BadInput(e.into()))?;
    let path = Path::new(scenario);
    if path.exists() {
        return armyant_scenario::load_file(path, &overrides)
            .map_err(|e| CliError::BadInput(e.into()));
    }
    let name = scenario
        .trim_end_matches(".toml")
        .rsplit('/')
        .next()
        .unwrap_or(scenario);
    match builtin::find(name) {
        Some(text) => armyant_scenario::load_str(
            text,
            &format!("<shipped>/{name}.toml"),
            Path::new("."),
            &overrides,
        )
        .map_err(|e| CliError::BadInput(e.into())),
        None => Err(CliError::BadInput(anyhow!(
            "{scenario}: no such file, and not a shipped scenario (see `armyant list`)"
        ))),
    }
}

/// A progress bar over `total` runs on a terminal's stderr (hidden
/// otherwise), as `run` and `sweep` show it.
pub fn progress_bar(total: usize, name: &str) -> Result<indicatif::ProgressBar, CliError> {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal as _;
    let bar = ProgressBar::with_draw_target(
        Some(total as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} runs ({elapsed}, eta {eta})")
            .map_err(|e| CliError::Failed(e.into()))?
            .progress_chars("=> "),
    );
    bar.set_message(name.to_string());
    Ok(bar)
}
