//! `armyant list`.

use crate::{CliError, builtin};
use std::io::Write as _;
use std::path::Path;

/// Prints the shipped scenarios with their one-line descriptions.
pub fn list() -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    for (name, text) in builtin::SCENARIOS {
        let desc = armyant_scenario::load_str(text, name, Path::new("."), &[])
            .map(|l| l.scenario.description)
            .unwrap_or_else(|e| format!("(invalid: {e})"));
        writeln!(out, "{name:<14} scenarios/{name}.toml  {desc}")?;
    }
    Ok(())
}
