//! Sonar / ultrasonic rings: beams with a cone, minimum and cut-off range,
//! and multiplicative Gaussian noise (SPEC §5.4; the benchmark's 8-ray ring).

use crate::error::{SimError, finite, non_negative, positive};
use crate::pose::Pose;
use crate::world::{Nearby, World};
use armyant_core::{Real, Rng};
use rand::Rng as _;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// A ring of sonar beams around the body's centre.
///
/// A reading is the minimum over the beam's rays (`rays_per_beam` spread
/// evenly over `±beam_half_angle`; one ray = the beam axis), `max_range` when
/// nothing is hit, times `1 + noise·z` with `z ~ N(0, 1)`, then clamped to
/// `[min_range, max_range]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SonarRing {
    /// Beam axes relative to the heading (rad, CCW positive).
    pub angles: Vec<Real>,
    /// Cut-off range (m): the reading when nothing is hit.
    pub max_range: Real,
    /// Closest reportable range (m); nearer echoes read as this.
    pub min_range: Real,
    /// Half the beam cone (rad); 0 for a single-ray beam.
    pub beam_half_angle: Real,
    /// Rays cast per beam across the cone.
    pub rays_per_beam: usize,
    /// Relative noise standard deviation (0.01 = 1 %); 0 is exact and draws
    /// nothing from the generator.
    pub noise: Real,
}

impl SonarRing {
    /// `beams` single-ray beams evenly around the body (the first dead
    /// ahead), no minimum range: the benchmark scene's ring.
    pub fn evenly_spaced(beams: usize, max_range: Real, noise: Real) -> SonarRing {
        SonarRing {
            angles: (0..beams)
                .map(|k| std::f64::consts::TAU * k as Real / beams as Real)
                .collect(),
            max_range,
            min_range: 0.0,
            beam_half_angle: 0.0,
            rays_per_beam: 1,
            noise,
        }
    }

    /// Number of readings per body.
    pub fn beams(&self) -> usize {
        self.angles.len()
    }

    /// Checks finite angles, positive `max_range`, `0 ≤ min_range ≤
    /// max_range`, non-negative cone and noise, at least one ray per beam.
    pub fn validate(&self) -> Result<(), SimError> {
        for &a in &self.angles {
            finite("angles", a)?;
        }
        positive("max_range", self.max_range)?;
        non_negative("min_range", self.min_range)?;
        if self.min_range > self.max_range {
            return Err(SimError::RangeOrder {
                min_range: self.min_range,
                max_range: self.max_range,
            });
        }
        non_negative("beam_half_angle", self.beam_half_angle)?;
        if self.rays_per_beam == 0 {
            return Err(SimError::NoRays {
                field: "rays_per_beam",
            });
        }
        non_negative("noise", self.noise)
    }

    /// The direction (rad from the heading) of every ray, beam by beam in
    /// `angles` order, `rays_per_beam` per beam: the directions
    /// [`SonarRing::read`] casts.
    pub fn ray_angles(&self) -> Vec<Real> {
        let n = self.rays_per_beam.max(1);
        self.angles
            .iter()
            .flat_map(|&a| {
                (0..n).map(move |k| {
                    if n == 1 {
                        a
                    } else {
                        a + (-self.beam_half_angle
                            + 2.0 * self.beam_half_angle * k as Real / (n - 1) as Real)
                    }
                })
            })
            .collect()
    }

    /// Reads every beam as [`SonarRing::read`] does, but with the range
    /// along each ray (direction in rad from the heading) given by
    /// `distance` (`+∞` for no return) instead of cast in a world: the
    /// same rays, minimum, noise and clamping, so a real robot's laser scan
    /// gives a controller the readings the simulator would.
    ///
    /// # Panics
    /// If `out.len() != self.beams()` (a caller bug, not input).
    pub fn read_from(
        &self,
        mut distance: impl FnMut(Real) -> Real,
        rng: &mut Rng,
        out: &mut [Real],
    ) {
        assert_eq!(out.len(), self.beams(), "one output slot per sonar beam");
        let rays = self.ray_angles();
        let n = self.rays_per_beam.max(1);
        for (slot, beam) in out.iter_mut().zip(rays.chunks_exact(n)) {
            let mut t = self.max_range;
            for &a in beam {
                let d = distance(a);
                // NaN is no return.
                if d < t {
                    t = d;
                }
            }
            *slot = t;
        }
        if self.noise > 0.0 {
            for slot in out.iter_mut() {
                let z: Real = rng.sample(StandardNormal);
                *slot *= 1.0 + self.noise * z;
            }
        }
        for slot in out.iter_mut() {
            *slot = slot.max(self.min_range).min(self.max_range);
        }
    }

    /// Reads every beam from `pose` into `out` (one value per beam, in
    /// `angles` order). Noise draws come from `rng`, one per beam in order.
    ///
    /// # Panics
    /// If `out.len() != self.beams()` (a caller bug, not input).
    pub fn read(&self, world: &World, pose: Pose, rng: &mut Rng, out: &mut [Real]) {
        assert_eq!(out.len(), self.beams(), "one output slot per sonar beam");
        let offsets = RayOffsets::new(self);
        offsets.read(self, world, pose, pose.theta.sin_cos(), rng, out);
    }
}

/// Cosine and sine of every ray's angle relative to the heading, computed
/// once per read (or once per swarm sense call) so a body needs a single
/// `sin_cos` of its heading; each ray direction is then a 2×2 rotation.
pub(crate) struct RayOffsets {
    dirs: Vec<(Real, Real)>,
    per_beam: usize,
}

impl RayOffsets {
    pub(crate) fn new(sonar: &SonarRing) -> RayOffsets {
        let n = sonar.rays_per_beam.max(1);
        let mut dirs = Vec::with_capacity(sonar.angles.len() * n);
        for &a in &sonar.angles {
            for k in 0..n {
                let off = if n == 1 {
                    0.0
                } else {
                    -sonar.beam_half_angle
                        + 2.0 * sonar.beam_half_angle * k as Real / (n - 1) as Real
                };
                let (s, c) = (a + off).sin_cos();
                dirs.push((c, s));
            }
        }
        RayOffsets { dirs, per_beam: n }
    }

    /// The sonar's readings from `pose` (see [`SonarRing`]), whose heading
    /// has sine `hs` and cosine `hc`.
    #[inline]
    pub(crate) fn read(
        &self,
        sonar: &SonarRing,
        world: &World,
        pose: Pose,
        (hs, hc): (Real, Real),
        rng: &mut Rng,
        out: &mut [Real],
    ) {
        let max = sonar.max_range;
        // Gather the obstacles within range once; every ray then tests only
        // those (usually none: most of an arena is open floor).
        let mut nearby = Nearby::new();
        let gathered = world.nearby(pose.x, pose.y, max, &mut nearby);
        let clear = gathered && world.clear_of_walls(pose.x, pose.y, max);
        if clear && nearby.is_empty() {
            // Nothing within reach: every ray would return +∞ and every beam
            // `max`, exactly what the loop below computes (profiled: most
            // robots of the anchors scene take this path).
            out.fill(max);
        } else {
            self.cast_beams(world, &nearby, gathered, !clear, pose, (hs, hc), max, out);
        }
        if sonar.noise > 0.0 {
            for slot in out.iter_mut() {
                let z: Real = rng.sample(StandardNormal);
                *slot *= 1.0 + sonar.noise * z;
            }
        }
        for slot in out.iter_mut() {
            // max/min rather than `clamp`, which panics on an unvalidated min > max.
            *slot = slot.max(sonar.min_range).min(max);
        }
    }

    /// Each beam's minimum over its rays, capped at `max`, into `out`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn cast_beams(
        &self,
        world: &World,
        nearby: &Nearby,
        gathered: bool,
        walls: bool,
        pose: Pose,
        (hs, hc): (Real, Real),
        max: Real,
        out: &mut [Real],
    ) {
        for (slot, beam) in out.iter_mut().zip(self.dirs.chunks_exact(self.per_beam)) {
            let mut t = max;
            for &(c, s) in beam {
                let (dx, dy) = (hc * c - hs * s, hs * c + hc * s);
                let hit = if gathered {
                    world.ray_distance_among(nearby, walls, pose.x, pose.y, dx, dy, t)
                } else {
                    world.ray_distance(pose.x, pose.y, dx, dy, t)
                };
                t = t.min(hit);
            }
            *slot = t;
        }
    }
}
