//! `armyant dcs rules FILE`: a learned DCS read as Sugeno fuzzy rules.

use crate::CliError;
use crate::args::DcsRulesArgs;
use anyhow::anyhow;
use armyant_dcs::RuleSet;
use std::io::Write as _;

/// Prints every unit of a saved rule set as a zero-order Sugeno rule with
/// its certainty (`1/σ`), in the file's order.
pub fn rules(a: DcsRulesArgs) -> Result<(), CliError> {
    let text = armyant_core::input::read_text(&a.file, armyant_core::input::MAX_INPUT_BYTES)
        .map_err(|e| CliError::BadInput(anyhow!("{}: cannot read: {e}", a.file.display())))?;
    let set: RuleSet = serde_json::from_str(&text).map_err(|e| {
        CliError::BadInput(anyhow!("{}: not a DCS rule set: {e}", a.file.display()))
    })?;
    set.check().map_err(|e| {
        CliError::BadInput(anyhow!(
            "{}: not a whole DCS rule set: {e}",
            a.file.display()
        ))
    })?;
    let mut out = std::io::stdout().lock();
    write!(out, "{}", set.to_text()).map_err(|e| CliError::Failed(e.into()))?;
    Ok(())
}
