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
