//! Static obstacle shapes as a scenario describes them, and their parry2d
//! counterparts used for the geometry.

use crate::error::{SimError, finite, positive};
use armyant_core::Real;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::{Pose2, Vector};
use parry2d_f64::query::{PointQuery, Ray, RayCast};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Segment};
use serde::{Deserialize, Serialize};

/// Number of vertices of the convex polygon that stands in for an ellipse.
///
/// parry has no ellipse primitive. The polygon's vertices lie on the ellipse,
/// so it is inscribed: the largest gap is `r·(1 − cos(π/32)) ≈ 0.48 %` of the
/// local radius, below a typical sonar's noise.
pub const ELLIPSE_VERTICES: usize = 32;

/// A static obstacle. All lengths in metres, angles in radians (CCW).
///
/// Serialised with a `type` tag, e.g. `{ type = "circle", x = 1, y = 2, radius = 0.5 }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// A rectangle given by its centre, half extents and rotation.
    Rect {
        /// Centre, x.
        x: Real,
        /// Centre, y.
        y: Real,
        /// Half the extent along the rectangle's own x axis.
        half_width: Real,
        /// Half the extent along the rectangle's own y axis.
        half_height: Real,
        /// Rotation about the centre (rad); 0 = axis aligned.
        #[serde(default)]
        angle: Real,
    },
    /// A disc.
    Circle {
        /// Centre, x.
        x: Real,
        /// Centre, y.
        y: Real,
        /// Radius.
        radius: Real,
    },
    /// An ellipse, simulated as an inscribed convex polygon of
    /// [`ELLIPSE_VERTICES`] vertices.
    Ellipse {
        /// Centre, x.
        x: Real,
        /// Centre, y.
        y: Real,
        /// Semi-axis along the ellipse's own x axis.
        rx: Real,
        /// Semi-axis along the ellipse's own y axis.
        ry: Real,
        /// Rotation about the centre (rad).
        #[serde(default)]
        angle: Real,
    },
    /// A wall of zero thickness: the segment between two end points.
    Wall {
        /// First end, x.
        x1: Real,
        /// First end, y.
        y1: Real,
        /// Second end, x.
        x2: Real,
        /// Second end, y.
        y2: Real,
    },
}

impl Shape {
    /// An axis-aligned rectangle from its corners (any order).
    pub fn rect_from_corners(x1: Real, y1: Real, x2: Real, y2: Real) -> Shape {
        Shape::Rect {
            x: 0.5 * (x1 + x2),
            y: 0.5 * (y1 + y2),
            half_width: 0.5 * (x2 - x1).abs(),
            half_height: 0.5 * (y2 - y1).abs(),
            angle: 0.0,
        }
    }

    /// Checks that every number is finite, sizes are positive and a wall has
    /// length. Each rule is its own [`SimError`] variant.
    pub fn validate(&self) -> Result<(), SimError> {
        match *self {
            Shape::Rect {
                x,
                y,
                half_width,
                half_height,
                angle,
            } => {
                finite("x", x)?;
                finite("y", y)?;
                finite("angle", angle)?;
                positive("half_width", half_width)?;
                positive("half_height", half_height)
            }
            Shape::Circle { x, y, radius } => {
                finite("x", x)?;
                finite("y", y)?;
                positive("radius", radius)
            }
            Shape::Ellipse {
                x,
                y,
                rx,
                ry,
                angle,
            } => {
                finite("x", x)?;
                finite("y", y)?;
                finite("angle", angle)?;
                positive("rx", rx)?;
                positive("ry", ry)
            }
            Shape::Wall { x1, y1, x2, y2 } => {
                finite("x1", x1)?;
                finite("y1", y1)?;
                finite("x2", x2)?;
                finite("y2", y2)?;
                if x1 == x2 && y1 == y2 {
                    Err(SimError::ZeroLengthWall { x1, y1, x2, y2 })
                } else {
                    Ok(())
                }
            }
        }
    }
}

/// The parry shape behind an obstacle, in the obstacle's local frame.
#[derive(Debug, Clone)]
pub(crate) enum Collider {
    Ball(Ball),
    Cuboid(Cuboid),
    Polygon(ConvexPolygon),
    Segment(Segment),
}

/// An obstacle ready for queries: its parry shape, the world → local
/// transform (pre-inverted once, so each query only applies it), and its
/// world-frame bounding box.
#[derive(Debug, Clone)]
pub(crate) struct Obstacle {
    pub(crate) collider: Collider,
    /// World frame → shape frame.
    pub(crate) to_local: Pose2,
    pub(crate) aabb: Aabb,
}

impl Obstacle {
    /// Builds the parry counterpart of a validated shape.
    pub(crate) fn from_shape(shape: &Shape) -> Result<Obstacle, SimError> {
        shape.validate()?;
        let (collider, pose) = match *shape {
            Shape::Rect {
                x,
                y,
                half_width,
                half_height,
                angle,
            } => (
                Collider::Cuboid(Cuboid::new(Vector::new(half_width, half_height))),
                Pose2::new(Vector::new(x, y), angle),
            ),
            Shape::Circle { x, y, radius } => {
                (Collider::Ball(Ball::new(radius)), Pose2::translation(x, y))
            }
            Shape::Ellipse {
                x,
                y,
                rx,
                ry,
                angle,
            } => {
                let pts: Vec<Vector> = (0..ELLIPSE_VERTICES)
                    .map(|k| {
                        let phi = std::f64::consts::TAU * k as Real / ELLIPSE_VERTICES as Real;
                        Vector::new(rx * phi.cos(), ry * phi.sin())
                    })
                    .collect();
                // Points on an ellipse in CCW order are a convex polyline; parry only
                // refuses degenerate input, which positive semi-axes rule out, but stay
                // total and report the rule instead of unwrapping.
                let poly =
                    ConvexPolygon::from_convex_polyline(pts).ok_or(SimError::NotPositive {
                        field: "rx",
                        value: rx.min(ry),
                    })?;
                (
                    Collider::Polygon(poly),
                    Pose2::new(Vector::new(x, y), angle),
                )
            }
            Shape::Wall { x1, y1, x2, y2 } => (
                Collider::Segment(Segment::new(Vector::new(x1, y1), Vector::new(x2, y2))),
                Pose2::IDENTITY,
            ),
        };
        let aabb = match &collider {
            Collider::Ball(s) => s.aabb(&pose),
            Collider::Cuboid(s) => s.aabb(&pose),
            Collider::Polygon(s) => s.aabb(&pose),
            Collider::Segment(s) => s.aabb(&pose),
        };
        Ok(Obstacle {
            collider,
            to_local: pose.inverse(),
            aabb,
        })
    }

    /// Distance along the unit ray `(ox, oy) + t·(dx, dy)` to the first hit
    /// with `t ≤ max`; 0 when the origin is inside (solid shapes).
    #[inline]
    pub(crate) fn cast(&self, ox: Real, oy: Real, dx: Real, dy: Real, max: Real) -> Option<Real> {
        let ray = Ray::new(
            self.to_local.transform_point(Vector::new(ox, oy)),
            self.to_local.transform_vector(Vector::new(dx, dy)),
        );
        match &self.collider {
            Collider::Ball(s) => s.cast_local_ray(&ray, max, true),
            Collider::Cuboid(s) => s.cast_local_ray(&ray, max, true),
            Collider::Polygon(s) => s.cast_local_ray(&ray, max, true),
            Collider::Segment(s) => s.cast_local_ray(&ray, max, true),
        }
    }

    /// Distance from a point to the shape (0 inside).
    #[inline]
    pub(crate) fn distance(&self, px: Real, py: Real) -> Real {
        let p = self.to_local.transform_point(Vector::new(px, py));
        match &self.collider {
            Collider::Ball(s) => s.distance_to_local_point(p, true),
            Collider::Cuboid(s) => s.distance_to_local_point(p, true),
            Collider::Polygon(s) => s.distance_to_local_point(p, true),
            Collider::Segment(s) => s.distance_to_local_point(p, true),
        }
    }

    /// The point of the shape nearest to `(px, py)`, in world coordinates,
    /// and whether `(px, py)` is inside.
    pub(crate) fn closest_point(&self, px: Real, py: Real) -> (Vector, bool) {
        let p = self.to_local.transform_point(Vector::new(px, py));
        let proj = match &self.collider {
            Collider::Ball(s) => s.project_local_point(p, true),
            Collider::Cuboid(s) => s.project_local_point(p, true),
            Collider::Polygon(s) => s.project_local_point(p, true),
            Collider::Segment(s) => s.project_local_point(p, true),
        };
        (
            self.to_local.inverse_transform_point(proj.point),
            proj.is_inside,
        )
    }
}
