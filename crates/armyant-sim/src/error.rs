//! The one error type of the simulator: every rule checked at the boundary is
//! one variant, so a caller (or a test) can tell exactly which rule failed.

use armyant_core::Real;
use thiserror::Error;

/// Why a shape, world, sensor or swarm description was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A coordinate, size or angle was NaN or infinite.
    #[error("`{field}` must be a finite number, got {value}")]
    NotFinite {
        /// The offending field.
        field: &'static str,
        /// The value that was given.
        value: Real,
    },
    /// A size (radius, half extent, range, track) was zero or negative.
    #[error("`{field}` must be positive, got {value}")]
    NotPositive {
        /// The offending field.
        field: &'static str,
        /// The value that was given.
        value: Real,
    },
    /// A quantity that may be zero (noise, minimum range, beam half angle) was negative.
    #[error("`{field}` must not be negative, got {value}")]
    Negative {
        /// The offending field.
        field: &'static str,
        /// The value that was given.
        value: Real,
    },
    /// A wall's two end points coincide, so it has no direction.
    #[error("wall from ({x1}, {y1}) to ({x2}, {y2}) has zero length")]
    ZeroLengthWall {
        /// First end point, x.
        x1: Real,
        /// First end point, y.
        y1: Real,
        /// Second end point, x.
        x2: Real,
        /// Second end point, y.
        y2: Real,
    },
    /// An arena's minimum corner is not strictly below and left of its maximum corner.
    #[error("bounds need min < max on both axes, got ({min_x}, {min_y})..({max_x}, {max_y})")]
    EmptyBounds {
        /// Given minimum x.
        min_x: Real,
        /// Given minimum y.
        min_y: Real,
        /// Given maximum x.
        max_x: Real,
        /// Given maximum y.
        max_y: Real,
    },
    /// A sonar's minimum range is above its maximum range.
    #[error("sonar min_range {min_range} exceeds max_range {max_range}")]
    RangeOrder {
        /// Given minimum range.
        min_range: Real,
        /// Given maximum range.
        max_range: Real,
    },
    /// A sensor that must cast at least one ray was given zero.
    #[error("`{field}` must be at least 1")]
    NoRays {
        /// The offending field.
        field: &'static str,
    },
    /// One obstacle of a world was invalid.
    #[error("obstacle {index}: {source}")]
    Obstacle {
        /// Position of the obstacle in the list given to [`crate::World::new`].
        index: usize,
        /// What was wrong with it.
        #[source]
        source: Box<SimError>,
    },
    /// One robot of a swarm was invalid.
    #[error("robot {index}: {source}")]
    Robot {
        /// Position of the robot in the swarm.
        index: usize,
        /// What was wrong with it.
        #[source]
        source: Box<SimError>,
    },
}

/// `Ok` when `value` is finite.
pub(crate) fn finite(field: &'static str, value: Real) -> Result<(), SimError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SimError::NotFinite { field, value })
    }
}

/// `Ok` when `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: Real) -> Result<(), SimError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(SimError::NotPositive { field, value })
    }
}

/// `Ok` when `value` is finite and not negative.
pub(crate) fn non_negative(field: &'static str, value: Real) -> Result<(), SimError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(SimError::Negative { field, value })
    }
}
