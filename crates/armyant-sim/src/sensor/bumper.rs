//! Tactile bumpers: contact on an arc of the body's rim (SPEC §5.4, the
//! Labmate's two bumpers).

use crate::error::{SimError, finite, non_negative};
use crate::pose::{Pose, wrap_angle};
use crate::world::World;
use armyant_core::Real;
use serde::{Deserialize, Serialize};

/// The arc `[center − half_width, center + half_width]` (rad, relative to
/// the heading) of a round body's rim.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bumper {
    /// Arc centre relative to the heading (rad, CCW positive; 0 = front).
    pub center: Real,
    /// Half the arc's opening (rad).
    pub half_width: Real,
}

impl Bumper {
    /// Checks finite `center` and non-negative `half_width`.
    pub fn validate(&self) -> Result<(), SimError> {
        finite("center", self.center)?;
        non_negative("half_width", self.half_width)
    }

    /// Whether a body disc of `radius` at `pose` touches or overlaps an
    /// obstacle or wall at a point of this arc (the direction from the centre
    /// to the nearest point of each touching obstacle decides the arc).
    /// A centre inside an obstacle presses every bumper.
    ///
    /// With collision rejection a body never rests in contact, so call it on
    /// the *attempted* pose of a crashed move to learn which bumper hit.
    pub fn pressed(&self, world: &World, pose: Pose, radius: Real) -> bool {
        let mut pressed = false;
        world.for_each_contact(pose.x, pose.y, radius, |cx, cy, inside| {
            if pressed {
                return;
            }
            if inside {
                pressed = true;
                return;
            }
            let rel = wrap_angle((cy - pose.y).atan2(cx - pose.x) - pose.theta - self.center);
            pressed = rel.abs() <= self.half_width;
        });
        pressed
    }
}
