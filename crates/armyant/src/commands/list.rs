//! `armyant list`.

use crate::{CliError, builtin};
use std::path::Path;

/// Prints the shipped scenarios with their one-line descriptions.
pub fn list() -> Result<(), CliError> {
    for (name, text) in builtin::SCENARIOS {
        let desc = armyant_scenario::load_str(text, name, Path::new("."), &[])
            .map(|l| l.scenario.description)
            .unwrap_or_else(|e| format!("(invalid: {e})"));
        println!("{name:<14} scenarios/{name}.toml  {desc}");
    }
    Ok(())
}
