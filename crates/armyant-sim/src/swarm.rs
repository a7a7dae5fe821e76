//! Many robots at once, stored as structure-of-arrays for the hot loops.

use crate::error::{SimError, finite, positive};
use crate::kinematics::arc_step_with_heading;
use crate::pose::Pose;
use crate::sensor::SonarRing;
use crate::sensor::sonar::RayOffsets;
use crate::world::World;
use armyant_core::{Real, Rng};

/// N round differential-drive robots: pose, body radius and half track per
/// robot, one `Vec` per field. Robot–robot contact is not modelled (as in
/// the numpy baseline).
#[derive(Debug, Clone, PartialEq)]
pub struct Swarm {
    x: Vec<Real>,
    y: Vec<Real>,
    theta: Vec<Real>,
    /// `(sin θ, cos θ)` per robot, kept in step with `theta` so sensing
    /// needs no trigonometry.
    heading: Vec<(Real, Real)>,
    radius: Vec<Real>,
    half_track: Vec<Real>,
}

impl Swarm {
    /// Robots at `poses`, all with the same body `radius` and `half_track`.
    ///
    /// Fails with [`SimError::Robot`] on a non-finite pose, or
    /// [`SimError::NotPositive`]/[`SimError::NotFinite`] on the sizes.
    pub fn new(poses: &[Pose], radius: Real, half_track: Real) -> Result<Swarm, SimError> {
        positive("radius", radius)?;
        positive("half_track", half_track)?;
        let mut s = Swarm {
            x: Vec::with_capacity(poses.len()),
            y: Vec::with_capacity(poses.len()),
            theta: Vec::with_capacity(poses.len()),
            heading: Vec::with_capacity(poses.len()),
            radius: Vec::with_capacity(poses.len()),
            half_track: Vec::with_capacity(poses.len()),
        };
        for p in poses {
            s.push(*p, radius, half_track)?;
        }
        Ok(s)
    }

    /// Adds one robot; returns its index.
    pub fn push(&mut self, pose: Pose, radius: Real, half_track: Real) -> Result<usize, SimError> {
        let index = self.len();
        let check = || -> Result<(), SimError> {
            finite("x", pose.x)?;
            finite("y", pose.y)?;
            finite("theta", pose.theta)?;
            positive("radius", radius)?;
            positive("half_track", half_track)
        };
        check().map_err(|e| SimError::Robot {
            index,
            source: Box::new(e),
        })?;
        self.x.push(pose.x);
        self.y.push(pose.y);
        self.theta.push(pose.theta);
        self.heading.push(pose.theta.sin_cos());
        self.radius.push(radius);
        self.half_track.push(half_track);
        Ok(index)
    }

    /// Number of robots.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no robots.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Robot `i`'s pose, `None` past the end.
    pub fn pose(&self, i: usize) -> Option<Pose> {
        Some(Pose::new(*self.x.get(i)?, self.y[i], self.theta[i]))
    }

    /// Moves robot `i` (teleport; no collision check). Returns false past the end.
    pub fn set_pose(&mut self, i: usize, pose: Pose) -> bool {
        if i >= self.len() {
            return false;
        }
        self.x[i] = pose.x;
        self.y[i] = pose.y;
        self.theta[i] = pose.theta;
        self.heading[i] = pose.theta.sin_cos();
        true
    }

    /// All poses, in robot order.
    pub fn poses(&self) -> impl Iterator<Item = Pose> + '_ {
        (0..self.len()).map(|i| Pose::new(self.x[i], self.y[i], self.theta[i]))
    }

    /// Positions, x.
    pub fn xs(&self) -> &[Real] {
        &self.x
    }

    /// Positions, y.
    pub fn ys(&self) -> &[Real] {
        &self.y
    }

    /// Headings (rad).
    pub fn thetas(&self) -> &[Real] {
        &self.theta
    }

    /// Body radii.
    pub fn radii(&self) -> &[Real] {
        &self.radius
    }

    /// Half tracks.
    pub fn half_tracks(&self) -> &[Real] {
        &self.half_track
    }

    /// Moves every robot `dt` seconds at wheel speeds `(v_left[i],
    /// v_right[i])` ([`crate::differential_step`]'s exact arc), with
    /// collision rejection: a robot whose new disc would collide keeps its
    /// old position but takes its new heading (it turns on the spot), the
    /// rule of `numpy_diffdrive.py`. Returns how many moves were rejected.
    ///
    /// # Panics
    /// If a speed slice's length differs from [`Swarm::len`] (a caller bug).
    pub fn step_differential(
        &mut self,
        world: &World,
        v_left: &[Real],
        v_right: &[Real],
        dt: Real,
    ) -> usize {
        self.step_by(world, v_left, v_right, dt, arc_step_with_heading)
    }

    /// The numpy baseline's update, for benchmarks that must do exactly its
    /// work: the heading turns first (`θ += ω·dt`), then the robot moves
    /// `v·dt` straight along the new heading, with the same collision
    /// rejection as [`Swarm::step_differential`]. A first-order (Euler) step,
    /// less exact than the arc; [`crate::scenes::AnchorsRun`] uses it in its
    /// [`crate::scenes::AnchorsInputs::Shared`] mode. Returns how many moves
    /// were rejected.
    ///
    /// # Panics
    /// If a speed slice's length differs from [`Swarm::len`] (a caller bug).
    pub fn step_differential_euler(
        &mut self,
        world: &World,
        v_left: &[Real],
        v_right: &[Real],
        dt: Real,
    ) -> usize {
        self.step_by(world, v_left, v_right, dt, euler_step_with_heading)
    }

    /// The one loop behind both steps: wheel speeds → `(v, ω)` → `motion`
    /// (the new pose and the `(sin, cos)` of its heading) → collision
    /// rejection. Monomorphised per motion, so each step compiles to the
    /// loop it was when written out by hand.
    #[inline]
    fn step_by(
        &mut self,
        world: &World,
        v_left: &[Real],
        v_right: &[Real],
        dt: Real,
        motion: impl Fn(Pose, Real, Real, Real) -> (Pose, (Real, Real)),
    ) -> usize {
        assert_eq!(v_left.len(), self.len(), "one left wheel speed per robot");
        assert_eq!(v_right.len(), self.len(), "one right wheel speed per robot");
        let mut rejected = 0;
        for i in 0..self.len() {
            let v = 0.5 * (v_right[i] + v_left[i]);
            let omega = (v_right[i] - v_left[i]) / (2.0 * self.half_track[i]);
            let pose = Pose::new(self.x[i], self.y[i], self.theta[i]);
            let (new, heading) = motion(pose, v, omega, dt);
            self.theta[i] = new.theta;
            self.heading[i] = heading;
            if world.disc_collides(new.x, new.y, self.radius[i]) {
                rejected += 1;
            } else {
                self.x[i] = new.x;
                self.y[i] = new.y;
            }
        }
        rejected
    }

    /// Every robot's sonar readings into `out` (robot-major: robot `i`'s
    /// beam `b` at `out[i·beams + b]`); noise draws robot by robot, beam by
    /// beam, so a run is reproducible from the generator's seed.
    ///
    /// # Panics
    /// If `out.len() != self.len() · sonar.beams()` (a caller bug).
    pub fn sense(&self, world: &World, sonar: &SonarRing, rng: &mut Rng, out: &mut [Real]) {
        let beams = sonar.beams();
        assert_eq!(out.len(), self.len() * beams, "N × beams output slots");
        if beams == 0 {
            return;
        }
        let offsets = RayOffsets::new(sonar);
        for (i, chunk) in out.chunks_exact_mut(beams).enumerate() {
            let pose = Pose::new(self.x[i], self.y[i], self.theta[i]);
            offsets.read(sonar, world, pose, self.heading[i], rng, chunk);
        }
    }
}

/// The baseline's heading-first Euler step (see
/// [`Swarm::step_differential_euler`]), with the `(sin, cos)` of the new
/// heading; the heading is not wrapped, as in the baseline.
#[inline]
fn euler_step_with_heading(pose: Pose, v: Real, omega: Real, dt: Real) -> (Pose, (Real, Real)) {
    let theta = pose.theta + omega * dt;
    let (s, c) = theta.sin_cos();
    let new = Pose {
        x: pose.x + v * dt * c,
        y: pose.y + v * dt * s,
        theta,
    };
    (new, (s, c))
}
