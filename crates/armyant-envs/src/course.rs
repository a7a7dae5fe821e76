//! The obstacle course (SPEC §5.5, §7) and the SSX caves, as worlds with
//! sensors and scoring; the controllers that drive them live elsewhere
//! (`armyant-control`), and the run loops that join the two in the
//! navigation family of `armyant-experiment`.
//!
//! The course: a lane of painted boundary lines, solid and dashed, about
//! 150 m long with curves, hay-bale obstacles and a speed limit; a
//! three-wheeled cart with a forward camera (BOB), two side cameras
//! (CALVIN), five ultrasonic sensors in a front fan, three bumper banks and
//! two downward line detectors; glare and shadow dropouts; and
//! competition-like scoring. Seed 000, the CALVIN design paper: "a 139 meter
//! outdoor obstacle course … defined by painted continuous or dashed
//! boundary lines … The obstacles are … hay bales"; the vehicle ran at about
//! 6 Hz at 3.22 km/h.
//!
//! The caves: random unknown cave-like maps (SPEC §7, the SSX thesis) heard
//! through an imprecise acoustic fan.
//!
//! ```
//! use armyant_core::SeedStreams;
//! use armyant_envs::course::{Course, CourseParams};
//! let p = CourseParams { length: 30.0, bales: 1, ..CourseParams::default() };
//! let mut course = Course::new(&p, &SeedStreams::new(1));
//! // Drive straight at cruise speed until the run ends.
//! while course.begin_step().is_some() {
//!     course.apply(0.894, 0.0);
//! }
//! assert!(course.score().distance > 0.0);
//! ```

use armyant_core::{Real, SeedStreams};
use armyant_sim::sensor::{BinaryImage, Bumper, Glare, GroundCamera, LineDetector, SonarRing};
use armyant_sim::{AckermannCart, CartState, Pose, Shape, World};
use rand::Rng as _;
use rand_distr::{Distribution as _, StandardNormal};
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
    /// Time limit as a multiple of the time at `cruise_speed`.
    pub time_factor: Real,
    /// The cruise speed the time limit is reckoned from (m/s); 0.894 m/s =
    /// 3.22 km/h, the CALVIN paper's running speed.
    pub cruise_speed: Real,
    /// Wheelbase of the cart (m); 1.5, like the golf-cart chassis CALVIN
    /// was built on.
    pub wheelbase: Real,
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
            cruise_speed: 0.894,
            wheelbase: 1.5,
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

/// How one run went, scored like the competition.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseScore {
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
    /// The bales as placed (for plots).
    pub bales: Vec<Shape>,
}

/// The cart: 0.5 rad steering limit at 1 rad/s (a linear actuator).
fn cart(p: &CourseParams) -> AckermannCart {
    AckermannCart {
        wheelbase: p.wheelbase,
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

/// One run down the course: the lane, the bales, the cart and its sensors.
///
/// The protocol of one control step (about 6 Hz, [`CONTROL_DT`]):
/// [`begin_step`](Course::begin_step) scores the cart where it stands and
/// says whether the run goes on; the caller then reads the sensors it has
/// (each at most once per step, in the order camera, ultrasonics, line
/// detector, bumpers) and [`apply`](Course::apply)s a command.
///
/// Randomness: `streams.stream("course")` places the bales (the same for
/// every driver on a seed), `streams.stream("camera")` draws glare and
/// `streams.stream("sonar")` the ultrasonic noise.
pub struct Course {
    p: CourseParams,
    lane: Lane,
    bales: Vec<Shape>,
    world: World,
    cam_rng: armyant_core::Rng,
    sonar_rng: armyant_core::Rng,
    fwd: GroundCamera,
    sides: [GroundCamera; 2],
    sonar: SonarRing,
    banks: [Bumper; 3],
    detector: LineDetector,
    cart: AckermannCart,
    state: CartState,
    hint: usize,
    limit: Real,
    touched: Vec<bool>,
    was_touching: bool,
    pressed: [bool; 3],
    score: CourseScore,
    over: bool,
}

impl Course {
    /// A new run of the course `p` on the seed behind `streams`.
    pub fn new(p: &CourseParams, streams: &SeedStreams) -> Course {
        let lane = Lane::standard(p.length, p.lane_width);
        let bales = place_bales(&lane, p.bales, &mut streams.stream("course"));
        // Generated bales are finite rectangles with positive extents, which
        // `World::new` always accepts; an error here is a bug in `place_bales`.
        let world = World::new(bales.clone()).expect("generated bales are valid rectangles");
        let (fwd, sides) = cameras(p.wheelbase);
        let sonar = SonarRing {
            angles: vec![0.6, 0.3, 0.0, -0.3, -0.6],
            max_range: 6.0,
            min_range: 0.2,
            beam_half_angle: 0.15,
            rays_per_beam: 3,
            noise: p.sonar_noise,
        };
        let bank = |center: Real| Bumper {
            center,
            half_width: 0.35,
        };
        let wb = p.wheelbase;
        let start = lane.at(1.0, 0.0);
        let state = CartState {
            pose: Pose::new(
                start.x - wb * 0.5 * start.theta.cos(),
                start.y - wb * 0.5 * start.theta.sin(),
                start.theta,
            ),
            steer: 0.0,
        };
        let limit = p.time_factor * lane.length() / p.cruise_speed.max(0.1);
        Course {
            p: *p,
            touched: vec![false; bales.len()],
            score: CourseScore {
                completed: false,
                distance: 0.0,
                time: 0.0,
                out_of_bounds: false,
                collisions: 0,
                obstacles_moved: 0,
                bales: bales.clone(),
            },
            lane,
            bales,
            world,
            cam_rng: streams.stream("camera"),
            sonar_rng: streams.stream("sonar"),
            fwd,
            sides,
            sonar,
            banks: [bank(0.7), bank(0.0), bank(-0.7)],
            detector: LineDetector {
                spots: vec![(0.3, 0.55), (0.3, -0.55)],
            },
            cart: cart(p),
            state,
            hint: 0,
            limit,
            was_touching: false,
            pressed: [false; 3],
            over: false,
        }
    }

    /// The lane.
    pub fn lane(&self) -> &Lane {
        &self.lane
    }

    /// The forward camera (BOB's) and the two side cameras (CALVIN's, left
    /// then right) as mounted on this cart.
    pub fn cameras(&self) -> (GroundCamera, [GroundCamera; 2]) {
        (self.fwd, self.sides)
    }

    /// Scores the cart where it stands: the distance covered, out of bounds
    /// (the run ends), the end of the lane (completed) or the time limit.
    /// Returns the mid-body point `(x, y)` while the run goes on, `None`
    /// once it is over.
    pub fn begin_step(&mut self) -> Option<(Real, Real)> {
        if self.over || self.score.time >= self.limit {
            self.over = true;
            return None;
        }
        let f = front(self.state.pose, self.p.wheelbase);
        // Mid-body point: the reference for bounds and progress.
        let mid = (
            0.5 * (self.state.pose.x + f.x),
            0.5 * (self.state.pose.y + f.y),
        );
        let (i, s, lat) = self.lane.locate(mid.0, mid.1, self.hint, 12);
        self.hint = i;
        self.score.distance = self.score.distance.max(s.clamp(0.0, self.lane.length()));
        if lat.abs() > self.lane.half_width {
            self.score.out_of_bounds = true;
            self.over = true;
            return None;
        }
        if s >= self.lane.length() - 0.5 {
            self.score.completed = true;
            self.over = true;
            return None;
        }
        Some(mid)
    }

    /// BOB's forward camera image (glare and shadows drawn from `camera`).
    pub fn forward_image(&mut self, out: &mut BinaryImage) {
        let (lane, hint, cam) = (&self.lane, self.hint, &self.fwd);
        let seen = |x: Real, y: Real| lane.paint_within(x, y, hint, half_pixel(cam));
        cam.render(
            self.state.pose,
            &seen,
            &self.p.glare,
            &mut self.cam_rng,
            out,
        );
    }

    /// The image of side camera `which` (0 = left, 1 = right): only the
    /// camera the video switch selects is grabbed.
    pub fn side_image(&mut self, which: usize, out: &mut BinaryImage) {
        let (lane, hint, cam) = (&self.lane, self.hint, &self.sides[which.min(1)]);
        let seen = |x: Real, y: Real| lane.paint_within(x, y, hint, half_pixel(cam));
        cam.render(
            self.state.pose,
            &seen,
            &self.p.glare,
            &mut self.cam_rng,
            out,
        );
    }

    /// The five ultrasonic ranges (m), leftmost beam first, from the front
    /// of the cart.
    pub fn ranges(&mut self, out: &mut [Real]) {
        let f = front(self.state.pose, self.p.wheelbase);
        self.sonar.read(&self.world, f, &mut self.sonar_rng, out);
    }

    /// The downward line detectors at the front corners: left, right.
    pub fn line(&self, out: &mut [bool]) {
        let f = front(self.state.pose, self.p.wheelbase);
        let (lane, hint) = (&self.lane, self.hint);
        let paint = |x: Real, y: Real| lane.paint(x, y, hint);
        self.detector.read(f, &paint, out);
    }

    /// The bumper banks pressed during the last step: left, centre, right.
    pub fn bumpers(&self) -> [bool; 3] {
        self.pressed
    }

    /// Drives one control period at `speed` (m/s, negative backs up) and
    /// `steer` (rad, + = left), in sub-steps: a move that ends in contact
    /// and goes deeper is rejected; the front bumper banks report a frontal
    /// contact; a side or rear scrape drags the bale aside.
    pub fn apply(&mut self, speed: Real, steer: Real) {
        let wb = self.p.wheelbase;
        self.pressed = [false; 3];
        let mut touching = false;
        for _ in 0..SUBSTEPS {
            let next = self
                .cart
                .step(self.state, speed, steer, CONTROL_DT / SUBSTEPS as Real);
            let nf = front(next.pose, wb);
            let world = &self.world;
            let clearance = |s: &CartState| {
                let f = front(s.pose, wb);
                world
                    .nearest_distance(f.x, f.y)
                    .min(world.nearest_distance(s.pose.x, s.pose.y))
                    - BODY_RADIUS
            };
            let after = clearance(&next);
            let hit = after <= 0.0 && after < clearance(&self.state);
            if hit {
                touching = true;
                let front_hit = world.nearest_distance(nf.x, nf.y) <= BODY_RADIUS;
                let mut felt = [false; 3];
                if front_hit {
                    for (k, b) in self.banks.iter().enumerate() {
                        felt[k] = b.pressed(world, nf, BODY_RADIUS);
                    }
                }
                if felt.iter().any(|&f| f) {
                    // The front bumper carries the tactile banks: the cart
                    // stops against the bale and the banks report it.
                    for (p, f) in self.pressed.iter_mut().zip(felt) {
                        *p |= f;
                    }
                    mark_nearest(&self.bales, nf, &mut self.touched);
                    self.state.steer = next.steer;
                    break;
                }
                // A side or rear scrape, including a touch on the flank of
                // the front beyond the bumper banks' arcs, presses nothing;
                // the cart drags the bale aside (an "obstacle moved", as the
                // competition scores it). (Stopping the cart on a contact no
                // bank felt wedged it against the bale for good, silently:
                // that ended 4 of 5 failed CALVIN runs.)
                let disc = if front_hit { nf } else { next.pose };
                let k = mark_nearest(&self.bales, disc, &mut self.touched);
                if let Some(Shape::Rect { x, y, .. }) = self.bales.get_mut(k) {
                    let (dx, dy) = (*x - disc.x, *y - disc.y);
                    let d = dx.hypot(dy).max(1e-9);
                    *x += BALE_PUSH * dx / d;
                    *y += BALE_PUSH * dy / d;
                }
                self.world =
                    World::new(self.bales.clone()).expect("moved bales are valid rectangles");
            }
            self.state = next;
        }
        if touching && !self.was_touching {
            self.score.collisions += 1;
        }
        self.was_touching = touching;
        self.score.time += CONTROL_DT;
    }

    /// The score so far (final once [`begin_step`](Course::begin_step) has
    /// returned `None`).
    pub fn score(&self) -> CourseScore {
        CourseScore {
            obstacles_moved: self.touched.iter().filter(|&&t| t).count(),
            ..self.score.clone()
        }
    }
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
    fn a_cart_driven_straight_leaves_the_curving_lane() {
        let p = CourseParams {
            bales: 0,
            ..CourseParams::default()
        };
        let mut c = Course::new(&p, &SeedStreams::new(3));
        while c.begin_step().is_some() {
            c.apply(0.894, 0.0);
        }
        let s = c.score();
        assert!(s.out_of_bounds && !s.completed, "{s:?}");
        // The first curve starts at 15 % of the lane.
        assert!(
            s.distance > 0.15 * 150.0 && s.distance < 0.5 * 150.0,
            "{}",
            s.distance
        );
    }

    /// A course with no generated bales and one 1.0 × 0.8 m bale at lane
    /// distance `s`, `lateral` metres left of the centre line, aligned with
    /// the lane.
    fn course_with_one_bale(s: Real, lateral: Real) -> Course {
        let p = CourseParams {
            bales: 0,
            ..CourseParams::default()
        };
        let mut c = Course::new(&p, &SeedStreams::new(1));
        let at = c.lane.at(s, lateral);
        c.bales = vec![Shape::Rect {
            x: at.x,
            y: at.y,
            half_width: 0.5,
            half_height: 0.4,
            angle: at.theta,
        }];
        c.touched = vec![false];
        c.world = World::new(c.bales.clone()).unwrap();
        c
    }

    /// Drives `c` straight at 0.894 m/s for up to `steps` steps; which
    /// bumpers were pressed at any step.
    fn drive_straight(c: &mut Course, steps: usize) -> [bool; 3] {
        let mut pressed = [false; 3];
        for _ in 0..steps {
            if c.begin_step().is_none() {
                break;
            }
            c.apply(0.894, 0.0);
            for (p, b) in pressed.iter_mut().zip(c.bumpers()) {
                *p |= b;
            }
        }
        pressed
    }

    #[test]
    fn driving_into_a_bale_presses_the_front_bumpers_and_counts_one_collision() {
        let mut c = course_with_one_bale(6.0, 0.0);
        let pressed = drive_straight(&mut c, 60)[1];
        let s = c.score();
        assert!(
            pressed && s.collisions == 1 && s.obstacles_moved == 1,
            "{s:?}"
        );
        assert!(s.distance < 6.0, "{}", s.distance);
    }

    #[test]
    fn a_bale_touching_the_flank_of_the_front_is_dragged_not_a_dead_stop() {
        // A bale beside the front, its near edge 0.52 m left of the cart's
        // axis: the front disc meets it about 72° off the heading, beyond
        // the bumper banks' arcs (±60°). The cart must scrape past.
        let mut c = course_with_one_bale(2.75, 0.92);
        let pressed = drive_straight(&mut c, 30).contains(&true);
        let s = c.score();
        assert!(!pressed && s.obstacles_moved == 1, "{s:?}");
        assert!(s.distance > 4.0, "{}", s.distance);
    }

    #[test]
    fn the_same_seed_gives_the_same_readings() {
        let p = CourseParams {
            length: 40.0,
            bales: 2,
            glare: Glare {
                glare_probability: 0.5,
                shadow_probability: 0.5,
                blobs: 2,
                radius: 0.25,
            },
            ..CourseParams::default()
        };
        let run = || {
            let mut c = Course::new(&p, &SeedStreams::new(9));
            let (mut img, mut r) = (BinaryImage::default(), [0.0; 5]);
            let mut log = Vec::new();
            for _ in 0..20 {
                if c.begin_step().is_none() {
                    break;
                }
                c.forward_image(&mut img);
                c.ranges(&mut r);
                log.push((img.lit_fraction(), r));
                c.apply(0.894, 0.05);
            }
            (log, c.score())
        };
        assert_eq!(run(), run());
    }
}

// ---------------------------------------------------------------------------
// The caves: random unknown cave-like maps and imprecise acoustic sensing.

/// Settings of the SSX cave runs (SPEC §7; seed 000, the SSX thesis
/// abstract: acoustic obstacle distance and direction readings "anticipated
/// to be imprecise" underground).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaveParams {
    /// Side of the square cave (m).
    pub size: Real,
    /// Rocks (discs and ellipses) scattered in it; see [`MAX_CAVE_ROCKS`].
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
        }
    }
}

/// How one cave run went.
#[derive(Debug, Clone, PartialEq)]
pub struct CaveScore {
    /// Reached the goal (within 0.5 m) in time.
    pub reached: bool,
    /// Time taken (s).
    pub time: Real,
    /// Contacts with rock or wall (a contact after a step without one).
    pub collisions: usize,
    /// The robot's position at each control step.
    pub path: Vec<(Real, Real)>,
    /// The rocks.
    pub rocks: Vec<Shape>,
    /// Start and goal.
    pub start_goal: ((Real, Real), (Real, Real)),
}

/// What the robot hears and knows on one cave step (all but the goal noisy).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaveReading {
    /// Range to the nearest echo from the robot's rim (m), with bias and
    /// relative noise; `Real::INFINITY` when nothing echoes.
    pub obstacle_range: Real,
    /// Bearing of that echo (rad, + = left), with noise.
    pub obstacle_bearing: Real,
    /// Bearing of the goal (rad, + = left).
    pub goal_bearing: Real,
    /// Distance to the goal (m).
    pub goal_distance: Real,
    /// The raw ranges of the nine beams (m, from the centre, right first),
    /// without the bias and noise of the nearest-echo reading.
    pub beams: [Real; CAVE_BEAMS],
}

/// The cave robot's acoustic fan: [`CAVE_BEAMS`] beams from −90° to +90°,
/// a 0.24 rad cone of three rays each, ranges from the centre.
pub fn cave_sonar(p: &CaveParams) -> SonarRing {
    SonarRing {
        angles: (0..CAVE_BEAMS)
            .map(|k| -FRAC_PI_2 + std::f64::consts::PI * k as Real / (CAVE_BEAMS - 1) as Real)
            .collect(),
        max_range: p.max_range,
        min_range: 0.05,
        beam_half_angle: 0.12,
        rays_per_beam: 3,
        noise: 0.0,
    }
}

/// The nearest echo of the fan's `ranges` (from the centre): its beam
/// (the first on ties) and its range from the rim; `None` when nothing
/// echoes within the cut-off. [`Cave::sense`] adds bias and noise to it.
pub fn nearest_echo(ranges: &[Real], p: &CaveParams) -> Option<(usize, Real)> {
    let (k, &r) = ranges
        .iter()
        .enumerate()
        .fold((0, &Real::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    (r < p.max_range).then(|| (k, (r - p.radius).max(0.0)))
}

/// Control period of the cave robot (s).
pub const CAVE_DT: Real = 0.2;
/// Beams of the acoustic fan, from −90° (right) to +90° (left).
pub const CAVE_BEAMS: usize = 9;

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

/// The most rocks a scenario may ask for in the default 20 m cave. Measured
/// (release build, 5 seeds): 100 rocks draw a passable cave in at most
/// 50 ms, 150 take seconds, and from about 250 [`cave_map`] redraws for
/// minutes or forever, as hardly any such cave is passable.
pub const MAX_CAVE_ROCKS: usize = 100;

/// A random cave: walls all round, rocks (discs and ellipses, 0.4–1.5 m)
/// kept 1.5 m clear of the start (lower left) and goal (upper right), redrawn
/// until a robot-sized path joins them. With too many rocks for the size no
/// cave is passable and this does not return: keep `p.rocks` at most
/// [`MAX_CAVE_ROCKS`] in the default cave.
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

/// One run in a random cave: the map, the robot (a disc moving like a
/// synchro-drive) and its acoustic fan.
///
/// The protocol of one step ([`CAVE_DT`]): [`sense`](Cave::sense) returns
/// the reading, or `None` once the goal is reached or the time is up; then
/// [`apply`](Cave::apply) a command. Randomness: `streams.stream("cave")`
/// draws the map, `streams.stream("acoustic")` the range and bearing noise.
pub struct Cave {
    p: CaveParams,
    world: World,
    noise: armyant_core::Rng,
    sonar: SonarRing,
    ranges: Vec<Real>,
    pose: Pose,
    goal: (Real, Real),
    was: bool,
    score: CaveScore,
}

impl Cave {
    /// A new run on the cave of the seed behind `streams`.
    pub fn new(p: &CaveParams, streams: &SeedStreams) -> Cave {
        let (world, rocks, start, goal) = cave_map(p, &mut streams.stream("cave"));
        let sonar = cave_sonar(p);
        Cave {
            p: *p,
            world,
            noise: streams.stream("acoustic"),
            sonar,
            ranges: vec![0.0; CAVE_BEAMS],
            pose: Pose::new(start.0, start.1, std::f64::consts::FRAC_PI_4),
            goal,
            was: false,
            score: CaveScore {
                reached: false,
                time: 0.0,
                collisions: 0,
                path: Vec::new(),
                rocks,
                start_goal: (start, goal),
            },
        }
    }

    /// The robot's pose.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The cave (rocks inside walls).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The goal (m).
    pub fn goal(&self) -> (Real, Real) {
        self.goal
    }

    /// Listens: the nearest echo of the fan, from the robot's rim, with
    /// bias and relative noise, its bearing with noise, and the goal's
    /// bearing and distance. `None` once the goal is reached (within
    /// 0.5 m) or the time limit has passed.
    pub fn sense(&mut self) -> Option<CaveReading> {
        let (pose, goal) = (self.pose, self.goal);
        if self.score.time >= self.p.time_limit {
            return None;
        }
        if (pose.x - goal.0).hypot(pose.y - goal.1) < 0.5 {
            self.score.reached = true;
            return None;
        }
        self.sonar
            .read(&self.world, pose, &mut self.noise, &mut self.ranges);
        let (range, bearing) = match nearest_echo(&self.ranges, &self.p) {
            None => (Real::INFINITY, 0.0),
            Some((k, rim)) => {
                let z1: Real = StandardNormal.sample(&mut self.noise);
                let z2: Real = StandardNormal.sample(&mut self.noise);
                (
                    (rim * (1.0 + self.p.range_bias) * (1.0 + self.p.range_noise * z1)).max(0.0),
                    self.sonar.angles[k] + self.p.bearing_noise_deg.to_radians() * z2,
                )
            }
        };
        let mut beams = [0.0; CAVE_BEAMS];
        beams.copy_from_slice(&self.ranges);
        Some(CaveReading {
            obstacle_range: range,
            obstacle_bearing: bearing,
            goal_bearing: armyant_sim::wrap_angle(
                (goal.1 - pose.y).atan2(goal.0 - pose.x) - pose.theta,
            ),
            goal_distance: (goal.0 - pose.x).hypot(goal.1 - pose.y),
            beams,
        })
    }

    /// Moves one step at `speed` and `turn` (fractions of the top speed and
    /// turn rate, clamped to `[0, 1]` and `[-1, 1]`); a move into rock or
    /// wall is rejected and the robot turns in place instead. Returns
    /// whether it bumped.
    pub fn apply(&mut self, speed: Real, turn: Real) -> bool {
        let (speed, turn) = (speed.clamp(0.0, 1.0), turn.clamp(-1.0, 1.0));
        self.score.path.push((self.pose.x, self.pose.y));
        let p = &self.p;
        let next =
            armyant_sim::synchro_step(self.pose, p.speed * speed, p.turn_rate * turn, CAVE_DT);
        let hit = self.world.disc_collides(next.x, next.y, p.radius);
        self.pose = if hit {
            armyant_sim::synchro_step(self.pose, 0.0, p.turn_rate * turn, CAVE_DT)
        } else {
            next
        };
        if hit && !self.was {
            self.score.collisions += 1;
        }
        self.was = hit;
        self.score.time += CAVE_DT;
        hit
    }

    /// The score so far.
    pub fn score(&self) -> &CaveScore {
        &self.score
    }

    /// The final score.
    pub fn into_score(self) -> CaveScore {
        self.score
    }
}

#[cfg(test)]
mod cave_tests {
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
    fn heading_for_the_goal_in_an_empty_cave_reaches_it() {
        let p = CaveParams {
            rocks: 0,
            ..CaveParams::default()
        };
        let mut c = Cave::new(&p, &SeedStreams::new(1));
        while let Some(r) = c.sense() {
            c.apply(1.0, (1.5 * r.goal_bearing).clamp(-1.0, 1.0));
        }
        let s = c.into_score();
        assert!(
            s.reached && s.collisions == 0,
            "{:?}",
            (s.time, s.collisions)
        );
    }

    #[test]
    fn range_bias_lengthens_the_reading() {
        let near_wall = |bias: Real| {
            let p = CaveParams {
                rocks: 0,
                range_noise: 0.0,
                bearing_noise_deg: 0.0,
                range_bias: bias,
                ..CaveParams::default()
            };
            let mut c = Cave::new(&p, &SeedStreams::new(2));
            // Turn to face the near (left-hand) wall, then listen.
            c.pose = Pose::new(1.5, 1.5, std::f64::consts::PI);
            c.sense().unwrap().obstacle_range
        };
        let (a, b) = (near_wall(0.0), near_wall(0.2));
        assert!(a.is_finite() && (b / a - 1.2).abs() < 1e-9, "{a} {b}");
    }
}
