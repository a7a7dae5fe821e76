//! The `[navigation]` family (placeholder: settings arrive with its issue).

use crate::error::ScenarioError;
use crate::load::Ctx;
use serde::{Deserialize, Serialize};

/// The `[navigation]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationWire {}

/// The validated `[navigation]` settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NavigationConfig {}

/// Validates the `[navigation]` table.
pub(crate) fn validate(
    _wire: &NavigationWire,
    _ctx: &Ctx<'_>,
) -> Result<NavigationConfig, ScenarioError> {
    Ok(NavigationConfig {})
}

/// The resolved form of the settings.
pub(crate) fn resolve(_config: &NavigationConfig) -> NavigationWire {
    NavigationWire {}
}
