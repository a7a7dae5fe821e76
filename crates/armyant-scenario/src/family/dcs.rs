//! The `[dcs]` family (placeholder: settings arrive with its issue).

use crate::error::ScenarioError;
use crate::load::Ctx;
use serde::{Deserialize, Serialize};

/// The `[dcs]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcsWire {}

/// The validated `[dcs]` settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DcsConfig {}

/// Validates the `[dcs]` table.
pub(crate) fn validate(_wire: &DcsWire, _ctx: &Ctx<'_>) -> Result<DcsConfig, ScenarioError> {
    Ok(DcsConfig {})
}

/// The resolved form of the settings.
pub(crate) fn resolve(_config: &DcsConfig) -> DcsWire {
    DcsWire {}
}
