//! The `[tracking]` family (placeholder: settings arrive with its issue).

use crate::error::ScenarioError;
use crate::load::Ctx;
use serde::{Deserialize, Serialize};

/// The `[tracking]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingWire {}

/// The validated `[tracking]` settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrackingConfig {}

/// Validates the `[tracking]` table.
pub(crate) fn validate(
    _wire: &TrackingWire,
    _ctx: &Ctx<'_>,
) -> Result<TrackingConfig, ScenarioError> {
    Ok(TrackingConfig {})
}

/// The resolved form of the settings.
pub(crate) fn resolve(_config: &TrackingConfig) -> TrackingWire {
    TrackingWire {}
}
