//! The obstacle course (SPEC §5.5, §7): a lane of painted boundary lines,
//! solid and dashed, about 150 m long with curves, hay-bale obstacles and a
//! speed limit; a three-wheeled cart with a forward camera (BOB), two side
//! cameras (CALVIN), five ultrasonic sensors in a front fan, three bumper
//! banks and two downward line detectors; glare and shadow dropouts; and
//! competition-like scoring.
//!
//! Seed 000, the CALVIN design paper: "a 139 meter outdoor obstacle course
//! … defined by painted continuous or dashed boundary lines … The obstacles
//! are … hay bales"; the vehicle ran at about 6 Hz at 3.22 km/h.
//!
//! ```
//! use armyant_core::SeedStreams;
//! use armyant_envs::course::{run_course, CourseParams, Driver};
//! let p = CourseParams { length: 30.0, bales: 1, ..CourseParams::default() };
//! let out = run_course(&p, Driver::Calvin { emergency_path: true, switching: true }, &SeedStreams::new(1));
//! assert!(out.distance > 0.0);
//! ```

use armyant_control::subsumption::vehicles::{self, VehicleParams, VehicleSenses};
use armyant_control::subsumption::{Control, Network};
use armyant_core::{Real, SeedStreams};
use armyant_sim::sensor::{Bumper, Glare, GroundCamera, LineDetector, SonarRing};
use armyant_sim::{AckermannCart, CartState, Pose, Shape, World};
use rand::Rng as _;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Sampling step of the centreline (m).
const DS: Real = 0.25;
/// Width of the painted line (m): about four inches of lime or paint.
const PAINT_WIDTH: Real = 0.1;
/// Dashes: 2 m painted, 2 m gap.
const DASH: Real = 2.0;
/// Control period: the CALVIN paper's "maximum update rate … of about 6 Hz".
pub const CONTROL_DT: Real = 1.0 / 6.0;
/// Kinematic sub-steps per control period.
const SUBSTEPS: usize = 4;

/// Which vehicle drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Driver {
    /// BOB: one forward camera, absolute obstacle avoidance.
    Bob {
        /// Include the proposed emergency path following layer.
        emergency_path: bool,
    },
    /// CALVIN: two side cameras with a switch, steering-delta avoidance.
    Calvin {
        /// Include the proposed emergency path following layer.
        emergency_path: bool,
        /// Switch cameras after three bad images (off = always the left camera).
        switching: bool,
    },
}

/// The course's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CourseParams {
    /// Lane length along the centreline (m); 150 m (SPEC §5.5, "roughly
    /// 150 m"; the 1996 course was 139 m).
    pub length: Real,
    /// Lane width between the lines (m); 3 m (ten feet).
    pub lane_width: Real,
    /// Hay bales placed at random along the lane.
    pub bales: usize,
    /// Speed limit (km/h); 8 (SPEC §5.5).
    pub speed_limit_kmh: Real,
    /// Image dropouts.
    pub glare: Glare,
    /// Ultrasonic relative noise (0.02 = 2 %).
    pub sonar_noise: Real,
    /// Time limit as a multiple of the time at cruise speed.
    pub time_factor: Real,
    /// The vehicles' network settings.
    pub vehicle: VehicleParams,
}

impl Default for CourseParams {
    fn default() -> Self {
        Self {
            length: 150.0,
            lane_width: 3.0,
            bales: 5,
            speed_limit_kmh: 8.0,
            glare: Glare::NONE,
            sonar_noise: 0.02,
            time_factor: 3.0,
            vehicle: VehicleParams::default(),
        }
    }
}

/// The lane: a sampled centreline and which sections are dashed.
#[derive(Debug, Clone)]
pub struct Lane {
    /// Centreline samples `(x, y, heading)` every 0.25 m.
    pub centre: Vec<(Real, Real, Real)>,
    /// Half the lane width (m).
    pub half_width: Real,
    /// Dashed sections `(s_from, s_to, side)`; side 0 = left line, 1 = right.
    pub dashed: Vec<(Real, Real, usize)>,
}

impl Lane {
    /// The shipped course shape scaled to `length`: straights and left/right
    /// curves (radii 12–20 m), a dashed section on each side.
    pub fn standard(length: Real, lane_width: Real) -> Lane {
        // (fraction of length, curvature 1/m)
        let plan: [(Real, Real); 7] = [
            (0.15, 0.0),
            (0.15, 1.0 / 18.0),
            (0.12, 0.0),
            (0.18, -1.0 / 14.0),
            (0.12, 0.0),
            (0.13, 1.0 / 20.0),
            (0.15, 0.0),
        ];
        let mut centre = vec![(0.0, 0.0, 0.0)];
        let (mut x, mut y, mut th) = (0.0, 0.0, 0.0);
        for (frac, k) in plan {
            let n = (frac * length / DS).round() as usize;
            for _ in 0..n {
                th += k * DS * 0.5;
                x += DS * th.cos();
                y += DS * th.sin();
                th += k * DS * 0.5;
                centre.push((x, y, th));
            }
        }
        let dashed = vec![
            (0.3 * length, 0.45 * length, 0),
            (0.6 * length, 0.75 * length, 1),
        ];
        Lane {
            centre,
            half_width: 0.5 * lane_width,
            dashed,
        }
    }

    /// Lane length (m).
    pub fn length(&self) -> Real {
        (self.centre.len() - 1) as Real * DS
    }

    /// `(index, arc length, lateral offset + = left)` of the point `(x, y)`,
    /// searching centreline samples within `window` of `hint`.
    pub fn locate(&self, x: Real, y: Real, hint: usize, window: usize) -> (usize, Real, Real) {
        let lo = hint.saturating_sub(window);
        let hi = (hint + window).min(self.centre.len() - 1);
        let mut best = (lo, Real::INFINITY);
        for i in lo..=hi {
            let (cx, cy, _) = self.centre[i];
            let d = (x - cx).powi(2) + (y - cy).powi(2);
            if d < best.1 {
                best = (i, d);
            }
        }
        let i = best.0;
        let (cx, cy, th) = self.centre[i];
        let (s, c) = th.sin_cos();
        let along = (x - cx) * c + (y - cy) * s;
        let lateral = -(x - cx) * s + (y - cy) * c;
        (i, i as Real * DS + along, lateral)
    }

    /// Whether there is paint at `(x, y)` (near sample `hint`).
    pub fn paint(&self, x: Real, y: Real, hint: usize) -> bool {
        self.paint_within(x, y, hint, 0.0)
    }

    /// Whether there is paint within `tolerance` (m, across the line) of
    /// `(x, y)`: a camera pixel is lit when the paint covers part of its
    /// footprint, so a line narrower than a pixel does not vanish between
    /// pixel centres.
    pub fn paint_within(&self, x: Real, y: Real, hint: usize, tolerance: Real) -> bool {
        let (_, s, lat) = self.locate(x, y, hint, 40);
        if s < 0.0 || s > self.length() {
            return false;
        }
        let side = if lat >= 0.0 { 0 } else { 1 };
        if (lat.abs() - self.half_width).abs() > 0.5 * PAINT_WIDTH + tolerance {
            return false;
        }
        let gap = self.dashed.iter().any(|&(a, b, sd)| {
            sd == side && s >= a && s <= b && (s - a).rem_euclid(2.0 * DASH) > DASH
        });
        !gap
    }

    /// The world pose of the point at arc length `s`, `lateral` to the left.
    pub fn at(&self, s: Real, lateral: Real) -> Pose {
        let i = ((s / DS).round() as usize).min(self.centre.len() - 1);
        let (x, y, th) = self.centre[i];
        Pose::new(x - lateral * th.sin(), y + lateral * th.cos(), th)
    }
}

/// One step of a recorded trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// Position (m).
    pub x: Real,
    /// Position (m).
    pub y: Real,
    /// The layer in control (index into [`vehicles::LAYER_NAMES`]).
    pub control: Control,
}

/// How one run went, scored like the competition.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseOutcome {
    /// Reached the end of the lane in bounds and in time.
    pub completed: bool,
    /// Distance covered along the lane (m).
    pub distance: Real,
    /// Time taken (s).
    pub time: Real,
    /// Left the lane (the run ends, as in the competition).
    pub out_of_bounds: bool,
    /// Bumper contacts (a contact after a step without one).
    pub collisions: usize,
    /// Distinct bales touched ("obstacles moved").
    pub obstacles_moved: usize,
    /// Camera switches (CALVIN).
    pub switches: u32,
    /// Steps each layer was in control, by layer index.
    pub control_steps: [usize; 4],
    /// The path, one point per control step.
    pub track: Vec<TrackPoint>,
    /// The bales (for plots).
    pub bales: Vec<Shape>,
}

/// The cart: wheelbase 1.5 m, like the golf-cart chassis CALVIN was built
/// on; 0.5 rad steering limit at 1 rad/s (a linear actuator).
fn cart(p: &CourseParams) -> AckermannCart {
    AckermannCart {
        wheelbase: p.vehicle.wheelbase,
        max_steer: 0.5,
        max_steer_rate: 1.0,
        max_speed: p.speed_limit_kmh / 3.6,
    }
}

/// Body: two discs of 0.55 m radius (rear axle and front), a 1.1 m wide cart.
const BODY_RADIUS: Real = 0.55;

fn front(pose: Pose, wheelbase: Real) -> Pose {
    Pose::new(
        pose.x + wheelbase * pose.theta.cos(),
        pose.y + wheelbase * pose.theta.sin(),
        pose.theta,
    )
}

/// The cameras: BOB's forward camera near the middle of the vehicle, seeing
/// 1–5 m ahead across 5 m; CALVIN's two side cameras near the front, each
/// seeing 0.3–2.3 m out across 2 m of ground.
pub fn cameras(wheelbase: Real) -> (GroundCamera, [GroundCamera; 2]) {
    let fwd = GroundCamera {
        mount_x: 0.5 * wheelbase,
        mount_y: 0.0,
        yaw: 0.0,
        near: 1.0,
        far: 5.0,
        breadth: 5.0,
        width: 32,
        height: 16,
    };
    let side = |sign: Real| GroundCamera {
        mount_x: wheelbase,
        mount_y: 0.5 * sign,
        yaw: sign * FRAC_PI_2,
        near: 0.3,
        far: 2.3,
        breadth: 2.0,
        width: 16,
        height: 16,
    };
    (fwd, [side(1.0), side(-1.0)])
}

/// How far a scraped bale is dragged aside per kinematic sub-step (m).
const BALE_PUSH: Real = 0.05;

/// Marks the bale nearest `p` as touched and returns its index.
fn mark_nearest(bales: &[Shape], p: Pose, touched: &mut [bool]) -> usize {
    let mut best = (0, Real::INFINITY);
    for (k, s) in bales.iter().enumerate() {
        if let Shape::Rect { x, y, .. } = s {
            let d = (p.x - x).hypot(p.y - y);
            if d < best.1 {
                best = (k, d);
            }
        }
    }
    if let Some(t) = touched.get_mut(best.0) {
        *t = true;
    }
    best.0
}

/// Half the larger side of a camera's pixel footprint on the ground (m).
fn half_pixel(cam: &GroundCamera) -> Real {
    0.5 * ((cam.far - cam.near) / cam.height as Real).max(cam.breadth / cam.width as Real)
}

/// Random bale placement along the lane from `rng`: spaced at least 12 m,
/// each 0.7 m left or right of the centre.
pub fn place_bales(lane: &Lane, n: usize, rng: &mut armyant_core::Rng) -> Vec<Shape> {
    let len = lane.length();
    let (lo, hi) = (15.0, len - 10.0);
    let mut shapes = Vec::new();
    if hi <= lo || n == 0 {
        return shapes;
    }
    let slot = (hi - lo) / n as Real;
    for k in 0..n {
        let s = lo + slot * (k as Real + 0.2 + 0.6 * rng.random::<Real>());
        let side = if rng.random::<bool>() { 1.0 } else { -1.0 };
        let p = lane.at(s, 0.7 * side);
        shapes.push(Shape::Rect {
            x: p.x,
            y: p.y,
            half_width: 0.5,
            half_height: 0.4,
            angle: p.theta,
        });
    }
    shapes
}

/// Runs one vehicle down the course. Randomness: `streams.stream("course")`
/// places the bales (the same for every driver on a seed),
/// `streams.stream("camera")` draws glare and `streams.stream("sonar")` the
/// ultrasonic noise.
pub fn run_course(p: &CourseParams, driver: Driver, streams: &SeedStreams) -> CourseOutcome {
    let lane = Lane::standard(p.length, p.lane_width);
    let bales = place_bales(&lane, p.bales, &mut streams.stream("course"));
    // Generated bales are finite rectangles with positive extents, which
    // `World::new` always accepts; an error here is a bug in `place_bales`.
    let mut bales = bales;
    let mut world = World::new(bales.clone()).expect("generated bales are valid rectangles");
    let mut cam_rng = streams.stream("camera");
    let mut sonar_rng = streams.stream("sonar");
    let (fwd, sides) = cameras(p.vehicle.wheelbase);
    let vp = VehicleParams {
        lane_width: p.lane_width,
        ..p.vehicle
    };
    let (mut net, switch): (Network<VehicleSenses>, Option<vehicles::CameraSwitch>) = match driver {
        Driver::Bob { emergency_path } => (vehicles::bob(fwd, vp, emergency_path), None),
        Driver::Calvin {
            emergency_path,
            switching,
        } => {
            let vp = VehicleParams {
                switch_after: if switching { vp.switch_after } else { 0 },
                ..vp
            };
            let (n, s) = vehicles::calvin(sides, vp, emergency_path);
            (n, Some(s))
        }
    };
    let sonar = SonarRing {
        angles: vec![0.6, 0.3, 0.0, -0.3, -0.6],
        max_range: 6.0,
        min_range: 0.2,
        beam_half_angle: 0.15,
        rays_per_beam: 3,
        noise: p.sonar_noise,
    };
    let banks = [
        Bumper {
            center: 0.7,
            half_width: 0.35,
        },
        Bumper {
            center: 0.0,
            half_width: 0.35,
        },
        Bumper {
            center: -0.7,
            half_width: 0.35,
        },
    ];
    let detector = LineDetector {
        spots: vec![(0.3, 0.55), (0.3, -0.55)],
    };
    let cart = cart(p);
    let wb = p.vehicle.wheelbase;
    let mut state = CartState {
        pose: lane.at(1.0, 0.0),
        steer: 0.0,
    };
    state.pose = Pose::new(
        state.pose.x - wb * 0.5 * state.pose.theta.cos(),
        state.pose.y - wb * 0.5 * state.pose.theta.sin(),
        state.pose.theta,
    );
    let mut hint = 0usize;
    let limit = p.time_factor * lane.length() / p.vehicle.cruise_speed.max(0.1);
    let mut senses = VehicleSenses::default();
    let mut out = CourseOutcome {
        completed: false,
        distance: 0.0,
        time: 0.0,
        out_of_bounds: false,
        collisions: 0,
        obstacles_moved: 0,
        switches: 0,
        control_steps: [0; 4],
        track: Vec::new(),
        bales: bales.clone(),
    };
    let mut touched = vec![false; bales.len()];
    let mut was_touching = false;
    let mut pressed = [false; 3];
    while out.time < limit {
        let f = front(state.pose, wb);
        // Mid-body point: the reference for bounds and progress.
        let mid = Pose::new(
            0.5 * (state.pose.x + f.x),
            0.5 * (state.pose.y + f.y),
            state.pose.theta,
        );
        let (i, s, lat) = lane.locate(mid.x, mid.y, hint, 12);
        hint = i;
        out.distance = out.distance.max(s.clamp(0.0, lane.length()));
        if lat.abs() > lane.half_width {
            out.out_of_bounds = true;
            break;
        }
        if s >= lane.length() - 0.5 {
            out.completed = true;
            break;
        }
        let paint = |x: Real, y: Real| lane.paint(x, y, hint);
        match driver {
            Driver::Bob { .. } => {
                let seen = |x: Real, y: Real| lane.paint_within(x, y, hint, half_pixel(&fwd));
                fwd.render(
                    state.pose,
                    &seen,
                    &p.glare,
                    &mut cam_rng,
                    &mut senses.forward,
                )
            }
            Driver::Calvin { .. } => {
                let a = switch.as_ref().map(|s| s.active()).unwrap_or(0);
                let seen = |x: Real, y: Real| lane.paint_within(x, y, hint, half_pixel(&sides[a]));
                sides[a].render(
                    state.pose,
                    &seen,
                    &p.glare,
                    &mut cam_rng,
                    &mut senses.side[a],
                );
            }
        }
        sonar.read(&world, f, &mut sonar_rng, &mut senses.ranges);
        detector.read(f, &paint, &mut senses.line);
        senses.bumpers = pressed;
        let (cmd, control) = net.step(&senses);
        if let Some(c) = control {
            out.control_steps[c] += 1;
        }
        out.track.push(TrackPoint {
            x: mid.x,
            y: mid.y,
            control,
        });
        pressed = [false; 3];
        let mut touching = false;
        for _ in 0..SUBSTEPS {
            let next = cart.step(state, cmd.speed, cmd.steer, CONTROL_DT / SUBSTEPS as Real);
            let nf = front(next.pose, wb);
            // A move that ends in contact is rejected when it goes deeper;
            // backing away or scraping along a bale is allowed.
            let clearance = |s: &CartState| {
                let f = front(s.pose, wb);
                world
                    .nearest_distance(f.x, f.y)
                    .min(world.nearest_distance(s.pose.x, s.pose.y))
                    - BODY_RADIUS
            };
            let after = clearance(&next);
            let hit = after <= 0.0 && after < clearance(&state);
            if hit {
                touching = true;
                let front_hit = world.nearest_distance(nf.x, nf.y) <= BODY_RADIUS;
                if front_hit {
                    // The front bumper carries the tactile banks: the cart
                    // stops against the bale and the banks report it.
                    for (k, b) in banks.iter().enumerate() {
                        pressed[k] |= b.pressed(&world, nf, BODY_RADIUS);
                    }
                    mark_nearest(&bales, nf, &mut touched);
                    state.steer = next.steer;
                    break;
                }
                // A side or rear scrape presses nothing; the cart drags the
                // bale aside (an "obstacle moved", as the competition scores it).
                let k = mark_nearest(&bales, next.pose, &mut touched);
                if let Some(Shape::Rect { x, y, .. }) = bales.get_mut(k) {
                    let (dx, dy) = (*x - next.pose.x, *y - next.pose.y);
                    let d = dx.hypot(dy).max(1e-9);
                    let push = BALE_PUSH;
                    *x += push * dx / d;
                    *y += push * dy / d;
                }
                world = World::new(bales.clone()).expect("moved bales are valid rectangles");
            }
            state = next;
        }
        if touching && !was_touching {
            out.collisions += 1;
        }
        was_touching = touching;
        out.time += CONTROL_DT;
    }
    out.obstacles_moved = touched.iter().filter(|&&t| t).count();
    out.switches = switch.map(|s| s.switches()).unwrap_or(0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_lane_has_the_asked_length() {
        let lane = Lane::standard(150.0, 3.0);
        assert!((lane.length() - 150.0).abs() < 1.0, "{}", lane.length());
    }

    #[test]
    fn paint_lies_on_the_two_boundary_lines_only() {
        let lane = Lane::standard(150.0, 3.0);
        let on = lane.at(5.0, 1.5);
        let off = lane.at(5.0, 0.5);
        assert!(lane.paint(on.x, on.y, 20));
        assert!(!lane.paint(off.x, off.y, 20));
    }

    #[test]
    fn a_dashed_section_has_gaps_in_its_line() {
        let lane = Lane::standard(150.0, 3.0);
        let (a, _, side) = lane.dashed[0];
        let lat = if side == 0 { 1.5 } else { -1.5 };
        let hits: usize = (0..16)
            .filter(|k| {
                let p = lane.at(a + 0.25 * *k as Real + 0.1, lat);
                lane.paint(p.x, p.y, ((a / DS) as usize) + k)
            })
            .count();
        assert!(hits > 0 && hits < 16, "{hits}");
    }

    #[test]
    fn calvin_completes_a_clear_course_without_glare() {
        let p = CourseParams {
            bales: 0,
            ..CourseParams::default()
        };
        let out = run_course(
            &p,
            Driver::Calvin {
                emergency_path: true,
                switching: true,
            },
            &SeedStreams::new(3),
        );
        assert!(
            out.completed,
            "{:?}",
            (out.distance, out.out_of_bounds, out.time)
        );
    }

    #[test]
    fn the_same_seed_gives_the_same_run() {
        let p = CourseParams {
            length: 40.0,
            bales: 2,
            ..CourseParams::default()
        };
        let d = Driver::Bob {
            emergency_path: true,
        };
        let a = run_course(&p, d, &SeedStreams::new(9));
        let b = run_course(&p, d, &SeedStreams::new(9));
        assert_eq!(a, b);
    }
}

// ---------------------------------------------------------------------------
// SSX: random unknown cave-like maps and imprecise acoustic sensing.

/// Settings of the SSX cave runs (SPEC §7; seed 000, the SSX thesis
/// abstract: acoustic obstacle distance and direction readings "anticipated
/// to be imprecise" underground).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaveParams {
    /// Side of the square cave (m).
    pub size: Real,
    /// Rocks (discs and ellipses) scattered in it.
    pub rocks: usize,
    /// Relative range noise (standard deviation as a fraction of the range).
    pub range_noise: Real,
    /// Relative range bias (0.1 = readings 10% long).
    pub range_bias: Real,
    /// Bearing noise, standard deviation (degrees).
    pub bearing_noise_deg: Real,
    /// Acoustic cut-off range (m).
    pub max_range: Real,
    /// Top speed (m/s).
    pub speed: Real,
    /// Top turn rate (rad/s).
    pub turn_rate: Real,
    /// Robot radius (m).
    pub radius: Real,
    /// Time limit (s).
    pub time_limit: Real,
    /// Tune the distance terms on line.
    pub self_tuning: bool,
}

impl Default for CaveParams {
    fn default() -> Self {
        Self {
            size: 20.0,
            rocks: 14,
            range_noise: 0.1,
            range_bias: 0.0,
            bearing_noise_deg: 10.0,
            max_range: 3.0,
            speed: 0.5,
            turn_rate: 1.5,
            radius: 0.3,
            time_limit: 300.0,
            self_tuning: true,
        }
    }
}

/// How one SSX run went.
#[derive(Debug, Clone, PartialEq)]
pub struct CaveOutcome {
    /// Reached the goal (within 0.5 m) in time.
    pub reached: bool,
    /// Time taken (s).
    pub time: Real,
    /// Contacts with rock or wall (a contact after a step without one).
    pub collisions: usize,
    /// Path points with the avoidance weight in `[0, 1]` at each.
    pub path: Vec<(Real, Real, Real)>,
    /// The rocks.
    pub rocks: Vec<Shape>,
    /// Start and goal.
    pub start_goal: ((Real, Real), (Real, Real)),
}

/// Control period of the SSX robot (s).
const SSX_DT: Real = 0.2;

fn reachable(p: &CaveParams, world: &World, start: (Real, Real), goal: (Real, Real)) -> bool {
    let cell = 0.25;
    let n = (p.size / cell).ceil() as usize;
    let idx =
        |x: Real, y: Real| ((x / cell) as usize).min(n - 1) + n * ((y / cell) as usize).min(n - 1);
    let free = |i: usize| {
        let (cx, cy) = (
            ((i % n) as Real + 0.5) * cell,
            ((i / n) as Real + 0.5) * cell,
        );
        world.nearest_distance(cx, cy) > p.radius + 0.05
    };
    let (s, g) = (idx(start.0, start.1), idx(goal.0, goal.1));
    let mut seen = vec![false; n * n];
    let mut queue = std::collections::VecDeque::from([s]);
    seen[s] = true;
    while let Some(i) = queue.pop_front() {
        if i == g {
            return true;
        }
        let (x, y) = (i % n, i / n);
        let nbrs = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ];
        for (a, b) in nbrs {
            if a < n && b < n {
                let j = a + n * b;
                if !seen[j] && free(j) {
                    seen[j] = true;
                    queue.push_back(j);
                }
            }
        }
    }
    false
}

/// A random cave: walls all round, rocks (discs and ellipses, 0.4–1.5 m)
/// kept 1.5 m clear of the start (lower left) and goal (upper right), redrawn
/// until a robot-sized path joins them.
pub fn cave_map(
    p: &CaveParams,
    rng: &mut armyant_core::Rng,
) -> (World, Vec<Shape>, (Real, Real), (Real, Real)) {
    let start = (1.5, 1.5);
    let goal = (p.size - 1.5, p.size - 1.5);
    loop {
        let mut rocks = Vec::new();
        while rocks.len() < p.rocks {
            let (x, y) = (rng.random::<Real>() * p.size, rng.random::<Real>() * p.size);
            let r = 0.4 + 1.1 * rng.random::<Real>();
            let clear = |q: (Real, Real)| (x - q.0).hypot(y - q.1) > r + 1.5;
            if !(clear(start) && clear(goal)) {
                continue;
            }
            if rng.random::<bool>() {
                rocks.push(Shape::Circle { x, y, radius: r });
            } else {
                let ry = r * (0.4 + 0.6 * rng.random::<Real>());
                rocks.push(Shape::Ellipse {
                    x,
                    y,
                    rx: r,
                    ry,
                    angle: rng.random::<Real>() * std::f64::consts::PI,
                });
            }
        }
        let world = World::new(rocks.clone())
            .expect("generated rocks are valid shapes")
            .with_bounds(0.0, 0.0, p.size, p.size);
        if reachable(p, &world, start, goal) {
            return (world, rocks, start, goal);
        }
    }
}

/// Runs the SSX navigator on one random cave. Randomness:
/// `streams.stream("cave")` draws the map, `streams.stream("acoustic")` the
/// range and bearing noise.
pub fn run_ssx(
    p: &CaveParams,
    ssx: armyant_control::fuzzy::SsxParams,
    streams: &SeedStreams,
) -> Result<CaveOutcome, armyant_control::ControlError> {
    use armyant_control::fuzzy::{SelfTuner, Ssx};
    let tuner = if p.self_tuning {
        ssx.tuner
    } else {
        SelfTuner {
            rate: 0.0,
            ..ssx.tuner
        }
    };
    let nav = Ssx::new(armyant_control::fuzzy::SsxParams { tuner, ..ssx })?;
    Ok(run_cave(p, CaveDriver::Fuzzy(Box::new(nav)), streams))
}

/// What drives the robot in a cave.
pub enum CaveDriver {
    /// The SSX fuzzy navigator.
    Fuzzy(Box<armyant_control::fuzzy::Ssx>),
    /// A two-layer subsumption network: goal seeking below, crisp IF-THEN
    /// obstacle avoidance above (suppressing it), from the same senses.
    Subsumption(armyant_control::subsumption::Network<armyant_control::fuzzy::SsxSenses>),
}

/// The subsumption network for the caves (see [`CaveDriver::Subsumption`]).
pub fn cave_subsumption() -> armyant_control::subsumption::Network<armyant_control::fuzzy::SsxSenses>
{
    use armyant_control::subsumption::{Layer, Network};
    // Avoidance holds for 3 steps (0.6 s) so a turn away is not undone at once.
    Network::new(vec![
        Layer::new(Box::new(GoalSeek), 0),
        Layer::new(Box::new(CrispAvoid), 3),
    ])
}

struct GoalSeek;
impl armyant_control::subsumption::Behaviour<armyant_control::fuzzy::SsxSenses> for GoalSeek {
    fn name(&self) -> &str {
        "goal seeking"
    }
    fn act(
        &mut self,
        s: &armyant_control::fuzzy::SsxSenses,
    ) -> Option<armyant_control::subsumption::Output> {
        use armyant_control::subsumption::{Command, Output};
        Some(Output::Absolute(Command {
            steer: (1.5 * s.goal_bearing).clamp(-1.0, 1.0),
            speed: 1.0,
        }))
    }
}

struct CrispAvoid;
impl armyant_control::subsumption::Behaviour<armyant_control::fuzzy::SsxSenses> for CrispAvoid {
    fn name(&self) -> &str {
        "obstacle avoidance"
    }
    fn act(
        &mut self,
        s: &armyant_control::fuzzy::SsxSenses,
    ) -> Option<armyant_control::subsumption::Output> {
        use armyant_control::subsumption::{Command, Output};
        // IF an echo is within 0.5 m THEN turn away from it (left when dead
        // ahead), slowly; IF within 1 m and ahead THEN veer away at half speed.
        let r = s.obstacle_range;
        let away = if s.obstacle_bearing.abs() < 0.2 {
            1.0
        } else {
            -s.obstacle_bearing.signum()
        };
        if r < 0.5 {
            Some(Output::Absolute(Command {
                steer: away,
                speed: 0.2,
            }))
        } else if r < 1.0 && s.obstacle_bearing.abs() < 0.8 {
            Some(Output::Absolute(Command {
                steer: 0.5 * away,
                speed: 0.5,
            }))
        } else {
            None
        }
    }
}

/// Runs `driver` on one random cave (the map and noise streams as in [`run_ssx`]).
pub fn run_cave(p: &CaveParams, mut driver: CaveDriver, streams: &SeedStreams) -> CaveOutcome {
    use armyant_control::fuzzy::{SsxCommand, SsxSenses};
    use rand_distr_free::normal;
    let (world, rocks, start, goal) = cave_map(p, &mut streams.stream("cave"));
    let mut noise = streams.stream("acoustic");
    let beams = 9;
    let sonar = SonarRing {
        angles: (0..beams)
            .map(|k| -FRAC_PI_2 + std::f64::consts::PI * k as Real / (beams - 1) as Real)
            .collect(),
        max_range: p.max_range,
        min_range: 0.05,
        beam_half_angle: 0.12,
        rays_per_beam: 3,
        noise: 0.0,
    };
    let mut ranges = vec![0.0; beams];
    let mut pose = Pose::new(start.0, start.1, std::f64::consts::FRAC_PI_4);
    let mut out = CaveOutcome {
        reached: false,
        time: 0.0,
        collisions: 0,
        path: Vec::new(),
        rocks,
        start_goal: (start, goal),
    };
    let mut was = false;
    while out.time < p.time_limit {
        if (pose.x - goal.0).hypot(pose.y - goal.1) < 0.5 {
            out.reached = true;
            break;
        }
        sonar.read(&world, pose, &mut noise, &mut ranges);
        let (k, &r) = ranges
            .iter()
            .enumerate()
            .fold((0, &Real::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        // Range from the robot's rim, with bias and relative noise; bearing with noise.
        let rim = (r - p.radius).max(0.0);
        let (range, bearing) = if r >= p.max_range {
            (Real::INFINITY, 0.0)
        } else {
            let z1 = normal(&mut noise);
            let z2 = normal(&mut noise);
            (
                (rim * (1.0 + p.range_bias) * (1.0 + p.range_noise * z1)).max(0.0),
                sonar.angles[k] + p.bearing_noise_deg.to_radians() * z2,
            )
        };
        let goal_bearing =
            armyant_sim::wrap_angle((goal.1 - pose.y).atan2(goal.0 - pose.x) - pose.theta);
        let goal_distance = (goal.0 - pose.x).hypot(goal.1 - pose.y);
        let senses = SsxSenses {
            obstacle_range: range,
            obstacle_bearing: bearing,
            goal_bearing,
            goal_distance,
        };
        let cmd = match &mut driver {
            CaveDriver::Fuzzy(nav) => nav.step(senses),
            CaveDriver::Subsumption(net) => {
                let (c, who) = net.step(&senses);
                SsxCommand {
                    turn: c.steer.clamp(-1.0, 1.0),
                    speed: c.speed.clamp(0.0, 1.0),
                    avoid_weight: if who == Some(1) { 1.0 } else { 0.0 },
                }
            }
        };
        out.path.push((pose.x, pose.y, cmd.avoid_weight));
        let next =
            armyant_sim::synchro_step(pose, p.speed * cmd.speed, p.turn_rate * cmd.turn, SSX_DT);
        let hit = world.disc_collides(next.x, next.y, p.radius);
        if hit {
            // The move is rejected; turn in place instead.
            pose = armyant_sim::synchro_step(pose, 0.0, p.turn_rate * cmd.turn, SSX_DT);
        } else {
            pose = next;
        }
        if hit && !was {
            out.collisions += 1;
        }
        was = hit;
        out.time += SSX_DT;
    }
    out
}

/// A standard normal draw (Box–Muller; a few per step, so speed is moot).
mod rand_distr_free {
    use armyant_core::{Real, Rng};
    use rand::Rng as _;
    pub fn normal(rng: &mut Rng) -> Real {
        let u1: Real = rng.random::<Real>().max(1e-300);
        let u2: Real = rng.random();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod ssx_tests {
    use super::*;

    #[test]
    fn every_generated_cave_joins_start_and_goal() {
        let p = CaveParams::default();
        for k in 0..5 {
            let (world, _, s, g) = cave_map(&p, &mut SeedStreams::new(k).stream("cave"));
            assert!(reachable(&p, &world, s, g));
        }
    }

    #[test]
    fn the_cave_subsumption_network_reaches_the_goal_in_an_empty_cave() {
        let p = CaveParams {
            rocks: 0,
            ..CaveParams::default()
        };
        let out = run_cave(
            &p,
            CaveDriver::Subsumption(cave_subsumption()),
            &SeedStreams::new(1),
        );
        assert!(
            out.reached && out.collisions == 0,
            "{:?}",
            (out.time, out.collisions)
        );
    }

    #[test]
    fn the_ssx_navigator_reaches_the_goal_in_an_empty_cave() {
        let p = CaveParams {
            rocks: 0,
            ..CaveParams::default()
        };
        let out = run_ssx(
            &p,
            armyant_control::fuzzy::SsxParams::default(),
            &SeedStreams::new(1),
        )
        .unwrap();
        assert!(
            out.reached && out.collisions == 0,
            "{:?}",
            (out.time, out.collisions)
        );
    }
}
