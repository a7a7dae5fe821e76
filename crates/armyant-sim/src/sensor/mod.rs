//! Robot sensors. Each reads the [`World`](crate::World) from a body
//! [`Pose`](crate::Pose); angles are radians relative to the heading
//! (positive = to the left, counter-clockwise).
//!
//! - [`SectorDetector`]: binary "obstacle/goal in this sector" detectors (SPEC §5.1).
//! - [`SonarRing`]: ring of range sensors with beam cones, range limits and noise (§5.4).
//! - [`Bumper`]: tactile contact on an arc of the body (§5.4).

pub mod bumper;
pub mod camera;
pub mod detector;
pub mod line;
pub mod sonar;

pub use bumper::Bumper;
pub use camera::{BinaryImage, Glare, GroundCamera};
pub use detector::SectorDetector;
pub use line::LineDetector;
pub use sonar::SonarRing;
