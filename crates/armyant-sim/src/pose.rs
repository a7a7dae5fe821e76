//! Where a body is: position and heading in the world frame.

use armyant_core::Real;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// A planar pose: position in metres, heading `theta` in radians,
/// counter-clockwise from the world's +x axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position, x (m).
    pub x: Real,
    /// Position, y (m).
    pub y: Real,
    /// Heading (rad), counter-clockwise from +x.
    pub theta: Real,
}

impl Pose {
    /// A pose from its three parts.
    pub const fn new(x: Real, y: Real, theta: Real) -> Self {
        Self { x, y, theta }
    }

    /// Euclidean distance between the two positions (headings ignored).
    pub fn distance_to(&self, other: &Pose) -> Real {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

/// `angle` wrapped into `[-π, π)`.
///
/// ```
/// # use armyant_sim::wrap_angle;
/// assert!((wrap_angle(3.0 * std::f64::consts::PI) + std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn wrap_angle(angle: Real) -> Real {
    let a = angle - TAU * ((angle + PI) / TAU).floor();
    // Rounding can land exactly on +π; fold it back so the range stays half-open.
    if a >= PI { a - TAU } else { a }
}
