//! Ready-made scenes. [`anchors_scene`] is the multi-robot benchmark of
//! `reference/anchors.md`, built exactly as `baselines/numpy_diffdrive.py`
//! builds it, so the two can be timed side by side and cross-checked by the
//! t = 0 sonar checksum.

use crate::pose::Pose;
use crate::sensor::SonarRing;
use crate::shape::Shape;
use crate::swarm::Swarm;
use crate::world::World;
use armyant_core::{Real, Rng, SeedStreams};
use rand::Rng as _;
use std::fmt;

/// Arena side (m): the numpy baseline's `W = H = 100`.
pub const ARENA: Real = 100.0;
/// Robot body radius (m): `R_ROBOT`.
pub const ROBOT_RADIUS: Real = 0.2;
/// Half the wheel separation (m): the baseline's full `AXLE` is 0.3, since it
/// writes `ω = (v_R − v_L)/AXLE`.
pub const HALF_TRACK: Real = 0.15;
/// Wheel speeds are drawn uniformly from `[-VMAX, VMAX)` (m/s).
pub const VMAX: Real = 1.0;
/// Time step (s).
pub const DT: Real = 0.1;
/// Sonar cut-off range (m).
pub const SONAR_RANGE: Real = 5.0;
/// Sonar beams per robot, evenly spaced, one ray each.
pub const SONAR_BEAMS: usize = 8;
/// Relative sonar noise (1 %).
pub const SONAR_NOISE: Real = 0.01;
/// Robots in [`anchors_scene`] (the anchors table's small column).
pub const ANCHORS_DEFAULT_ROBOTS: usize = 100;

/// The anchors benchmark scene with [`ANCHORS_DEFAULT_ROBOTS`] robots; see
/// [`anchors_scene_n`].
pub fn anchors_scene(rng_seed: u64) -> (World, Swarm, SonarRing) {
    anchors_scene_n(ANCHORS_DEFAULT_ROBOTS, rng_seed)
}

/// The anchors benchmark scene: a 100 × 100 m walled arena with 10
/// axis-aligned rectangles and 10 circles (24 obstacles with the walls), `n`
/// robots of radius 0.2 m, and the 8-beam, 5 m, 1 %-noise sonar ring.
///
/// Start poses follow the baseline's low-discrepancy sequence (golden-ratio
/// style multiples of the index `k`, taken modulo 1 and 2π). `rng_seed`
/// picks where the sequence starts: `k = rng_seed·n, …, rng_seed·n + n − 1`,
/// so seed 0 is exactly the numpy layout. As in the baseline, a few robots
/// may start overlapping an obstacle; collision rejection then pins them in
/// place.
pub fn anchors_scene_n(n: usize, rng_seed: u64) -> (World, Swarm, SonarRing) {
    let world = anchors_world();
    let start = rng_seed.wrapping_mul(n as u64);
    let poses: Vec<Pose> = (0..n as u64)
        .map(|i| anchors_start_pose(start.wrapping_add(i)))
        .collect();
    let swarm = Swarm::new(&poses, ROBOT_RADIUS, HALF_TRACK)
        .expect("constant radius and half track are positive; poses are finite");
    let sonar = SonarRing::evenly_spaced(SONAR_BEAMS, SONAR_RANGE, SONAR_NOISE);
    (world, swarm, sonar)
}

/// The obstacles of the anchors scene, in the baseline's formulas.
pub fn anchors_obstacles() -> Vec<Shape> {
    let mut shapes = Vec::with_capacity(20);
    for i in 0..10u32 {
        let cx = 5.0 + Real::from(i * 37 % 90);
        let cy = 5.0 + Real::from(i * 53 % 90);
        let hx = 1.0 + Real::from(i % 3);
        let hy = 0.5 + 0.5 * Real::from(i % 4);
        shapes.push(Shape::Rect {
            x: cx,
            y: cy,
            half_width: hx,
            half_height: hy,
            angle: 0.0,
        });
        shapes.push(Shape::Circle {
            x: 9.0 + Real::from(i * 41 % 83),
            y: 7.0 + Real::from(i * 29 % 87),
            radius: 0.75 + 0.25 * Real::from(i % 5),
        });
    }
    shapes
}

/// The anchors world: [`anchors_obstacles`] inside a `[0, ARENA]²` arena.
pub fn anchors_world() -> World {
    World::new(anchors_obstacles())
        .expect("the anchors obstacles are valid constants")
        .with_bounds(0.0, 0.0, ARENA, ARENA)
}

/// Start pose `k` of the baseline's `init_poses`.
pub fn anchors_start_pose(k: u64) -> Pose {
    let k = k as Real;
    Pose {
        x: 1.0 + (k * 0.618_033_988_749_894_9) % 1.0 * (ARENA - 2.0),
        y: 1.0 + (k * 0.754_877_666_246_692_7) % 1.0 * (ARENA - 2.0),
        theta: (k * 2.399_963_229_728_653) % std::f64::consts::TAU,
    }
}

/// The cross-check printed by `numpy_diffdrive.py` over a set of sonar
/// readings (robot-major, as [`Swarm::sense`] writes them).
#[derive(Debug, Clone, PartialEq)]
pub struct SonarChecksum {
    /// Sum of all readings.
    pub sum: Real,
    /// Mean reading.
    pub mean: Real,
    /// Readings below `max_range − 1e-6` (the beams that hit something).
    pub hits_below_range: usize,
    /// Robot 0's readings.
    pub first_robot: Vec<Real>,
}

impl SonarChecksum {
    /// The checksum of `readings` for a ring of `beams` beams.
    pub fn of(readings: &[Real], beams: usize, max_range: Real) -> SonarChecksum {
        let sum: Real = readings.iter().sum();
        SonarChecksum {
            sum,
            mean: if readings.is_empty() {
                0.0
            } else {
                sum / readings.len() as Real
            },
            hits_below_range: readings.iter().filter(|&&r| r < max_range - 1e-6).count(),
            first_robot: readings.iter().take(beams).copied().collect(),
        }
    }
}

impl fmt::Display for SonarChecksum {
    /// Same text as the baseline: `sum=… mean=… hits<range=… r0=[…]`, with
    /// robot 0's readings rounded to 4 decimals.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "sum={:.4} mean={:.6} hits<range={} r0=[",
            self.sum, self.mean, self.hits_below_range
        )?;
        for (k, r) in self.first_robot.iter().enumerate() {
            let rounded = (r * 1e4).round() / 1e4;
            write!(f, "{}{:?}", if k == 0 { "" } else { ", " }, rounded)?;
        }
        write!(f, "]")
    }
}

/// Where an [`AnchorsRun`] gets its wheel speeds and sonar noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnchorsInputs {
    /// The run's own `"sim/anchors"` stream and the exact arc step: the
    /// simulator as every other armyant scene uses it.
    Native,
    /// Inputs any program can recompute: every wheel speed and noise draw is
    /// a [`shared_uniform`] of its index (Box–Muller for the noise), with the
    /// baseline's heading-first Euler step
    /// ([`Swarm::step_differential_euler`]). `bench/diffdrive_inputs.py`
    /// drives the numpy baseline with the same inputs, so the two runs end
    /// in the same state and their [`EndChecksum`]s can be compared.
    Shared,
}

/// Slots of the [`shared_uniform`] index space per robot and step: two wheel
/// speeds, then two uniforms (Box–Muller) per sonar beam.
pub const SHARED_SLOTS: u64 = 32;

/// The splitmix64 output function (Steele, Lea & Flood 2014) of `x`: a
/// bijective 64-bit mix, the same in any language with wrapping integers.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Uniform in `[0, 1)` for draw `slot` of robot `robot` at env-step `step`
/// of a run of `n` robots: the top 53 bits of
/// `splitmix64(seed·2⁴⁰ + (step·n + robot)·SHARED_SLOTS + slot)` (wrapping).
pub fn shared_uniform(seed: u64, step: u64, n: u64, robot: u64, slot: u64) -> Real {
    let key = seed
        .wrapping_shl(40)
        .wrapping_add(
            step.wrapping_mul(n)
                .wrapping_add(robot)
                .wrapping_mul(SHARED_SLOTS),
        )
        .wrapping_add(slot);
    (splitmix64(key) >> 11) as Real * (1.0 / (1u64 << 53) as Real)
}

/// The state at the end of an [`AnchorsRun`], to check that two programs
/// did the same work: it depends on every step's motion, collision
/// decisions and readings.
#[derive(Debug, Clone, PartialEq)]
pub struct EndChecksum {
    /// Env-steps taken (the warm-up included).
    pub steps: u64,
    /// Moves rejected over the whole run.
    pub rejected: u64,
    /// Σx over the robots.
    pub sum_x: Real,
    /// Σy.
    pub sum_y: Real,
    /// Σcos θ.
    pub sum_cos: Real,
    /// Σsin θ.
    pub sum_sin: Real,
    /// Σ of the last step's (noisy) readings.
    pub sum_readings: Real,
}

impl fmt::Display for EndChecksum {
    /// `steps=… rejected=… x=… y=… cos=… sin=… readings=…`, the line
    /// `bench/diffdrive_inputs.py` prints.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "steps={} rejected={} x={:.9} y={:.9} cos={:.9} sin={:.9} readings={:.9}",
            self.steps,
            self.rejected,
            self.sum_x,
            self.sum_y,
            self.sum_cos,
            self.sum_sin,
            self.sum_readings
        )
    }
}

/// One running copy of the anchors benchmark: the scene plus its random
/// stream and buffers. Each [`AnchorsRun::step`] is one env-step of the
/// baseline: random wheel speeds → kinematics → collision rejection → noisy
/// sonar for every robot.
#[derive(Debug, Clone)]
pub struct AnchorsRun {
    /// The arena.
    pub world: World,
    /// The robots.
    pub swarm: Swarm,
    /// The sonar ring every robot carries.
    pub sonar: SonarRing,
    inputs: AnchorsInputs,
    seed: u64,
    steps: u64,
    rejected: u64,
    rng: Rng,
    v_left: Vec<Real>,
    v_right: Vec<Real>,
    readings: Vec<Real>,
}

impl AnchorsRun {
    /// `n` robots; `seed` seeds the scene layout ([`anchors_scene_n`]) and the
    /// `"sim/anchors"` stream that draws wheel speeds and sonar noise.
    pub fn new(n: usize, seed: u64) -> AnchorsRun {
        AnchorsRun::with_inputs(n, seed, AnchorsInputs::Native)
    }

    /// As [`AnchorsRun::new`], drawing the inputs as `inputs` says.
    pub fn with_inputs(n: usize, seed: u64, inputs: AnchorsInputs) -> AnchorsRun {
        let (world, swarm, sonar) = anchors_scene_n(n, seed);
        AnchorsRun {
            world,
            swarm,
            sonar,
            inputs,
            seed,
            steps: 0,
            rejected: 0,
            rng: SeedStreams::new(seed).stream("sim/anchors"),
            v_left: vec![0.0; n],
            v_right: vec![0.0; n],
            readings: vec![0.0; n * SONAR_BEAMS],
        }
    }

    /// The noise-free readings' checksum at the current poses (at t = 0 it
    /// equals the baseline's `checksum t=0` line).
    pub fn checksum(&self) -> SonarChecksum {
        let exact = SonarRing {
            noise: 0.0,
            ..self.sonar.clone()
        };
        let mut out = vec![0.0; self.swarm.len() * exact.beams()];
        // Noise 0 draws nothing, so a throwaway generator is fine here.
        let mut unused = SeedStreams::new(0).stream("unused");
        self.swarm.sense(&self.world, &exact, &mut unused, &mut out);
        SonarChecksum::of(&out, exact.beams(), exact.max_range)
    }

    /// The end-of-run state (see [`EndChecksum`]).
    pub fn end_checksum(&self) -> EndChecksum {
        let (sum_cos, sum_sin) = self
            .swarm
            .thetas()
            .iter()
            .fold((0.0, 0.0), |(c, s), t| (c + t.cos(), s + t.sin()));
        EndChecksum {
            steps: self.steps,
            rejected: self.rejected,
            sum_x: self.swarm.xs().iter().sum(),
            sum_y: self.swarm.ys().iter().sum(),
            sum_cos,
            sum_sin,
            sum_readings: self.readings.iter().sum(),
        }
    }

    /// One env-step; returns how many moves were rejected.
    pub fn step(&mut self) -> usize {
        let rejected = match self.inputs {
            AnchorsInputs::Native => self.step_native(),
            AnchorsInputs::Shared => self.step_shared(),
        };
        self.steps += 1;
        self.rejected += rejected as u64;
        rejected
    }

    fn step_native(&mut self) -> usize {
        for (l, r) in self.v_left.iter_mut().zip(self.v_right.iter_mut()) {
            *l = self.rng.random_range(-VMAX..VMAX);
            *r = self.rng.random_range(-VMAX..VMAX);
        }
        let rejected = self
            .swarm
            .step_differential(&self.world, &self.v_left, &self.v_right, DT);
        self.swarm
            .sense(&self.world, &self.sonar, &mut self.rng, &mut self.readings);
        rejected
    }

    fn step_shared(&mut self) -> usize {
        let (seed, step, n) = (self.seed, self.steps + 1, self.swarm.len() as u64);
        let u = |robot: usize, slot: u64| shared_uniform(seed, step, n, robot as u64, slot);
        for (i, (l, r)) in self
            .v_left
            .iter_mut()
            .zip(self.v_right.iter_mut())
            .enumerate()
        {
            *l = -VMAX + 2.0 * VMAX * u(i, 0);
            *r = -VMAX + 2.0 * VMAX * u(i, 1);
        }
        let rejected =
            self.swarm
                .step_differential_euler(&self.world, &self.v_left, &self.v_right, DT);
        let exact = SonarRing {
            noise: 0.0,
            ..self.sonar.clone()
        };
        self.swarm
            .sense(&self.world, &exact, &mut self.rng, &mut self.readings);
        let beams = self.sonar.beams();
        for (k, slot) in self.readings.iter_mut().enumerate() {
            let (i, b) = (k / beams, (k % beams) as u64);
            let (u1, u2) = (u(i, 2 + 2 * b), u(i, 3 + 2 * b));
            let z = (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            *slot = (*slot * (1.0 + self.sonar.noise * z))
                .max(0.0)
                .min(self.sonar.max_range);
        }
        rejected
    }

    /// The readings of the last [`AnchorsRun::step`] (robot-major).
    pub fn readings(&self) -> &[Real] {
        &self.readings
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_is_the_published_function() {
        // The first output of the splitmix64 generator seeded with 0 (its
        // state advances by the golden gamma before mixing), as in the
        // reference C code; bench/diffdrive_inputs.py checks the same value.
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn the_shared_index_space_holds_every_draw_of_a_robot() {
        assert!(SHARED_SLOTS >= 2 + 2 * SONAR_BEAMS as u64);
        let u = shared_uniform(3, 7, 100, 5, 1);
        assert!((0.0..1.0).contains(&u));
        assert_ne!(u, shared_uniform(3, 7, 100, 5, 2));
        assert_ne!(u, shared_uniform(4, 7, 100, 5, 1));
    }

    #[test]
    fn a_shared_inputs_step_is_the_baselines_euler_step() {
        let mut run = AnchorsRun::with_inputs(50, 0, AnchorsInputs::Shared);
        // Robot 1 starts in open floor (its disc clears every obstacle by a
        // wide margin), so its move is not rejected.
        let before = run.swarm.pose(1).unwrap();
        assert!(run.world.nearest_distance(before.x, before.y) > 1.0);
        run.step();
        let (l, r) = (
            -VMAX + 2.0 * VMAX * shared_uniform(0, 1, 50, 1, 0),
            -VMAX + 2.0 * VMAX * shared_uniform(0, 1, 50, 1, 1),
        );
        let theta = before.theta + (r - l) / (2.0 * HALF_TRACK) * DT;
        let v = 0.5 * (l + r);
        let after = run.swarm.pose(1).unwrap();
        assert_eq!(after.theta, theta);
        assert_eq!(after.x, before.x + v * DT * theta.cos());
        assert_eq!(after.y, before.y + v * DT * theta.sin());
        let end = run.end_checksum();
        assert_eq!(end.steps, 1);
        assert!(end.sum_readings > 0.0 && end.sum_readings <= 50.0 * 8.0 * SONAR_RANGE);
    }

    #[test]
    fn both_input_modes_are_deterministic_and_differ() {
        let end = |inputs| {
            let mut run = AnchorsRun::with_inputs(40, 2, inputs);
            for _ in 0..30 {
                run.step();
            }
            run.end_checksum()
        };
        assert_eq!(end(AnchorsInputs::Shared), end(AnchorsInputs::Shared));
        assert_eq!(end(AnchorsInputs::Native), end(AnchorsInputs::Native));
        assert_ne!(end(AnchorsInputs::Shared), end(AnchorsInputs::Native));
    }
}
