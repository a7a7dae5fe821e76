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
    rng: Rng,
    v_left: Vec<Real>,
    v_right: Vec<Real>,
    readings: Vec<Real>,
}

impl AnchorsRun {
    /// `n` robots; `seed` seeds the scene layout ([`anchors_scene_n`]) and the
    /// `"sim/anchors"` stream that draws wheel speeds and sonar noise.
    pub fn new(n: usize, seed: u64) -> AnchorsRun {
        let (world, swarm, sonar) = anchors_scene_n(n, seed);
        AnchorsRun {
            world,
            swarm,
            sonar,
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

    /// One env-step; returns how many moves were rejected.
    pub fn step(&mut self) -> usize {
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

    /// The readings of the last [`AnchorsRun::step`] (robot-major).
    pub fn readings(&self) -> &[Real] {
        &self.readings
    }
}
