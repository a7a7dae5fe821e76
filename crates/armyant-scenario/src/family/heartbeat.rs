//! The `[heartbeat]` family (placeholder: settings arrive with its issue).

use crate::error::ScenarioError;
use crate::load::Ctx;
use serde::{Deserialize, Serialize};

/// The `[heartbeat]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeartbeatWire {}

/// The validated `[heartbeat]` settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeartbeatConfig {}

/// Validates the `[heartbeat]` table.
pub(crate) fn validate(
    _wire: &HeartbeatWire,
    _ctx: &Ctx<'_>,
) -> Result<HeartbeatConfig, ScenarioError> {
    Ok(HeartbeatConfig {})
}

/// The resolved form of the settings.
pub(crate) fn resolve(_config: &HeartbeatConfig) -> HeartbeatWire {
    HeartbeatWire {}
}
