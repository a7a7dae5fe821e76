//! Integration tests of armyant-sim, one module per part of the crate.

mod kinematics;
mod scenes;
mod sensors;
mod swarm;
mod validation;
mod world;

/// Tolerance for hand-computed distances.
pub const EPS: f64 = 1e-9;
