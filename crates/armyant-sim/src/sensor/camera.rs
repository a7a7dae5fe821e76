//! A ground-line camera: a binary, top-down ("inverse perspective mapped")
//! image of a rectangular patch of ground, lit where boundary paint is, with
//! glare and shadow dropouts (SPEC §7, §5.5).
//!
//! Seed 000, "Navigation of an autonomous ground vehicle using the
//! subsumption architecture" §4.4: "the biggest problems … were presented by
//! shadows and glare from the sun" — glare makes bare grass as bright as the
//! white paint (false lit blobs), shadows hide the paint (dark blobs). Both
//! vehicles thresholded to a binary image of white line on black, which is
//! what [`BinaryImage`] holds.

use crate::pose::Pose;
use armyant_core::{Real, Rng};
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// A binary image, row-major; row 0 is the far edge of the patch, column 0
/// its left edge (as seen looking along the camera's direction).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BinaryImage {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `pixels[row * width + col]`, `true` = bright.
    pub pixels: Vec<bool>,
}

impl BinaryImage {
    /// An all-dark image.
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            pixels: vec![false; width * height],
        }
    }

    /// The pixel at `(row, col)`.
    pub fn get(&self, row: usize, col: usize) -> bool {
        self.pixels[row * self.width + col]
    }

    /// Fraction of bright pixels.
    pub fn lit_fraction(&self) -> Real {
        if self.pixels.is_empty() {
            return 0.0;
        }
        self.pixels.iter().filter(|&&p| p).count() as Real / self.pixels.len() as Real
    }
}

/// Image dropouts from sun glare and shadows.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Glare {
    /// Probability that an image has glare (bright blobs on the grass).
    pub glare_probability: Real,
    /// Probability that an image has a shadow (a dark blob over the paint).
    pub shadow_probability: Real,
    /// Blobs per affected image.
    pub blobs: usize,
    /// Blob radius as a fraction of the image's smaller side.
    pub radius: Real,
}

impl Glare {
    /// No dropouts.
    pub const NONE: Glare = Glare {
        glare_probability: 0.0,
        shadow_probability: 0.0,
        blobs: 0,
        radius: 0.0,
    };
}

/// A camera looking at a rectangle of ground beside or ahead of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundCamera {
    /// Mount position ahead of the vehicle's reference point (m).
    pub mount_x: Real,
    /// Mount position to the left of it (m).
    pub mount_y: Real,
    /// Viewing direction relative to the heading (rad; 0 forward, +π/2 left).
    pub yaw: Real,
    /// Nearest ground distance seen along the viewing direction (m).
    pub near: Real,
    /// Farthest ground distance seen (m).
    pub far: Real,
    /// Ground width seen across the viewing direction (m).
    pub breadth: Real,
    /// Image columns.
    pub width: usize,
    /// Image rows.
    pub height: usize,
}

impl GroundCamera {
    /// A camera on the vehicle's axis, `mount_x` ahead of the reference
    /// point, looking straight ahead at the ground from `near` to `far`
    /// across `breadth`, with a `width` × `height` image.
    pub fn ahead(
        mount_x: Real,
        (near, far): (Real, Real),
        breadth: Real,
        (width, height): (usize, usize),
    ) -> GroundCamera {
        GroundCamera {
            mount_x,
            mount_y: 0.0,
            yaw: 0.0,
            near,
            far,
            breadth,
            width,
            height,
        }
    }

    /// The ground point (world frame) at the centre of pixel `(row, col)`.
    pub fn ground_point(&self, pose: Pose, row: usize, col: usize) -> (Real, Real) {
        let u = self.far - (row as Real + 0.5) / self.height as Real * (self.far - self.near);
        let v = self.breadth * (0.5 - (col as Real + 0.5) / self.width as Real);
        let (s, c) = self.yaw.sin_cos();
        let lx = self.mount_x + u * c - v * s;
        let ly = self.mount_y + u * s + v * c;
        let (ps, pc) = pose.theta.sin_cos();
        (pose.x + lx * pc - ly * ps, pose.y + lx * ps + ly * pc)
    }

    /// Renders the image of ground where `paint(x, y)` says there is paint,
    /// then applies `glare` with draws from `rng` (none when glare is off).
    pub fn render(
        &self,
        pose: Pose,
        paint: &dyn Fn(Real, Real) -> bool,
        glare: &Glare,
        rng: &mut Rng,
        out: &mut BinaryImage,
    ) {
        if out.width != self.width || out.height != self.height {
            *out = BinaryImage::new(self.width, self.height);
        }
        for row in 0..self.height {
            for col in 0..self.width {
                let (x, y) = self.ground_point(pose, row, col);
                out.pixels[row * self.width + col] = paint(x, y);
            }
        }
        self.add_blobs(glare, rng, out);
    }

    /// Applies `glare` to an already rendered `out`: with its probabilities,
    /// bright (glare) and dark (shadow) blobs at places drawn from `rng`.
    pub fn add_blobs(&self, glare: &Glare, rng: &mut Rng, out: &mut BinaryImage) {
        let side = self.width.min(self.height) as Real;
        let r = (glare.radius * side).max(0.5);
        for (p, value) in [
            (glare.glare_probability, true),
            (glare.shadow_probability, false),
        ] {
            if p > 0.0 && rng.random::<Real>() < p {
                for _ in 0..glare.blobs {
                    let cr = rng.random::<Real>() * self.height as Real;
                    let cc = rng.random::<Real>() * self.width as Real;
                    blob(out, cr, cc, r, value);
                }
            }
        }
    }
}

fn blob(img: &mut BinaryImage, cr: Real, cc: Real, r: Real, value: bool) {
    let r0 = (cr - r).floor().max(0.0) as usize;
    let r1 = ((cr + r).ceil() as usize).min(img.height);
    let c0 = (cc - r).floor().max(0.0) as usize;
    let c1 = ((cc + r).ceil() as usize).min(img.width);
    for row in r0..r1 {
        for col in c0..c1 {
            let (dr, dc) = (row as Real + 0.5 - cr, col as Real + 0.5 - cc);
            if dr * dr + dc * dc <= r * r {
                img.pixels[row * img.width + col] = value;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use armyant_core::SeedStreams;

    fn forward() -> GroundCamera {
        GroundCamera {
            mount_x: 0.0,
            mount_y: 0.0,
            yaw: 0.0,
            near: 1.0,
            far: 5.0,
            breadth: 4.0,
            width: 40,
            height: 20,
        }
    }

    #[test]
    fn a_line_to_the_left_appears_in_the_left_columns_of_a_forward_image() {
        let mut img = BinaryImage::default();
        let mut rng = SeedStreams::new(1).stream("cam");
        // Paint: the strip 0.9 < y < 1.1 (one metre to the left).
        forward().render(
            Pose::new(0.0, 0.0, 0.0),
            &|_, y| (0.9..1.1).contains(&y),
            &Glare::NONE,
            &mut rng,
            &mut img,
        );
        let lit_cols: Vec<usize> = (0..img.width).filter(|&c| img.get(10, c)).collect();
        assert!(
            !lit_cols.is_empty() && lit_cols.iter().all(|&c| c < 20),
            "{lit_cols:?}"
        );
    }

    #[test]
    fn certain_glare_lights_grass_where_there_is_no_paint() {
        let mut img = BinaryImage::default();
        let mut rng = SeedStreams::new(2).stream("cam");
        let g = Glare {
            glare_probability: 1.0,
            shadow_probability: 0.0,
            blobs: 2,
            radius: 0.2,
        };
        forward().render(Pose::default(), &|_, _| false, &g, &mut rng, &mut img);
        assert!(img.lit_fraction() > 0.0);
    }
}
