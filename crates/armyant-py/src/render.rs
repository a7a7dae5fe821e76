//! Headless RGB images of a world (`render_mode="rgb_array"`).

use armyant_envs::animat::{Animat, AnimatMap};
use armyant_sim::World;
use pyo3::PyResult;

/// The world of a map (obstacles and arena walls), for pixel tests.
pub fn world_of(map: &AnimatMap) -> PyResult<World> {
    let (x0, y0, x1, y1) = map.bounds;
    World::new(map.obstacles.clone())
        .map(|w| w.with_bounds(x0, y0, x1, y1))
        .map_err(|e| crate::ScenarioError::new_err(format!("invalid map geometry: {e}")))
}

const BACKGROUND: [u8; 3] = [250, 250, 245];
const OBSTACLE: [u8; 3] = [90, 90, 100];
const GOAL: [u8; 3] = [40, 170, 60];
const ROBOT: [u8; 3] = [30, 80, 200];
const RAY_CLEAR: [u8; 3] = [180, 180, 190];
const RAY_HIT: [u8; 3] = [220, 40, 40];
const GOAL_SEEN: [u8; 3] = [240, 180, 0];

/// Maps world coordinates into a `width × height` image, the view fitted to
/// `view = (min_x, min_y, max_x, max_y)`, y up.
struct Canvas {
    w: usize,
    h: usize,
    px: Vec<u8>,
    x0: f64,
    y1: f64,
    scale: f64,
}

impl Canvas {
    fn new(w: usize, h: usize, view: (f64, f64, f64, f64)) -> Canvas {
        let (x0, y0, x1, y1) = view;
        let scale = (w as f64 / (x1 - x0)).min(h as f64 / (y1 - y0));
        Canvas {
            w,
            h,
            px: BACKGROUND.repeat(w * h),
            x0,
            y1,
            scale,
        }
    }
    fn world(&self, col: usize, row: usize) -> (f64, f64) {
        (
            self.x0 + (col as f64 + 0.5) / self.scale,
            self.y1 - (row as f64 + 0.5) / self.scale,
        )
    }
    fn pixel(&self, x: f64, y: f64) -> (f64, f64) {
        ((x - self.x0) * self.scale, (self.y1 - y) * self.scale)
    }
    fn put(&mut self, c: f64, r: f64, rgb: [u8; 3]) {
        if c >= 0.0 && r >= 0.0 && (c as usize) < self.w && (r as usize) < self.h {
            let i = 3 * (r as usize * self.w + c as usize);
            self.px[i..i + 3].copy_from_slice(&rgb);
        }
    }
    fn disc(&mut self, x: f64, y: f64, radius_px: f64, rgb: [u8; 3]) {
        let (c, r) = self.pixel(x, y);
        let rr = radius_px.max(1.0);
        let n = rr.ceil() as i64;
        for dr in -n..=n {
            for dc in -n..=n {
                if ((dr * dr + dc * dc) as f64) <= rr * rr {
                    self.put(c + dc as f64, r + dr as f64, rgb);
                }
            }
        }
    }
    fn line(&mut self, a: (f64, f64), b: (f64, f64), rgb: [u8; 3]) {
        let (ca, ra) = self.pixel(a.0, a.1);
        let (cb, rb) = self.pixel(b.0, b.1);
        let n = ((cb - ca).abs().max((rb - ra).abs()) * 2.0).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            self.put(ca + t * (cb - ca), ra + t * (rb - ra), rgb);
        }
    }
}

/// The animat's world: obstacles, goal (its success radius), robot with a
/// heading tick, the obstacle detectors' rays (red where they hit) and the
/// goal sectors' edges (amber when that sector sees the goal).
pub fn animat(env: &Animat, world: &World, width: usize, height: usize) -> Vec<u8> {
    let map = env.map();
    let p = env.params();
    let mut cv = Canvas::new(width, height, map.bounds);
    for row in 0..height {
        for col in 0..width {
            let (x, y) = cv.world(col, row);
            if world.contains_point(x, y) {
                cv.put(col as f64, row as f64, OBSTACLE);
            }
        }
    }
    let (gx, gy) = map.goal;
    cv.disc(gx, gy, p.goal_radius * cv.scale, GOAL);
    let pose = env.pose();
    let s = &p.sensors;
    // The sector geometry of `armyant_envs::animat` (sector_pair).
    let fan = |span_deg: f64, overlap_deg: f64| {
        let (span, overlap) = (span_deg.to_radians(), overlap_deg.to_radians());
        ((span - overlap) / 2.0, (span + overlap) / 2.0)
    };
    let (oc, ohw) = fan(s.obstacle_span_deg, s.overlap_deg);
    for side in [1.0, -1.0] {
        let base = pose.theta + side * oc;
        let rays = s.obstacle_rays.max(1);
        for k in 0..rays {
            let off = if rays == 1 {
                0.0
            } else {
                -ohw + 2.0 * ohw * k as f64 / (rays - 1) as f64
            };
            let a = base + off;
            let (len, rgb) = match world.cast_ray(pose.x, pose.y, a, s.obstacle_range) {
                Some(d) => (d, RAY_HIT),
                None => (s.obstacle_range, RAY_CLEAR),
            };
            cv.line(
                (pose.x, pose.y),
                (pose.x + len * a.cos(), pose.y + len * a.sin()),
                rgb,
            );
        }
    }
    let sensed = env.sense();
    let (gc, ghw) = fan(s.goal_span_deg, s.overlap_deg);
    let edge = 12.0 / cv.scale * 4.0;
    for (side, seen) in [(1.0, sensed.left_goal), (-1.0, sensed.right_goal)] {
        let rgb = if seen { GOAL_SEEN } else { RAY_CLEAR };
        for a in [pose.theta + side * gc - ghw, pose.theta + side * gc + ghw] {
            cv.line(
                (pose.x, pose.y),
                (pose.x + edge * a.cos(), pose.y + edge * a.sin()),
                rgb,
            );
        }
    }
    cv.disc(pose.x, pose.y, (p.radius * cv.scale).max(4.0), ROBOT);
    let tick = 8.0 / cv.scale;
    cv.line(
        (pose.x, pose.y),
        (
            pose.x + tick * pose.theta.cos(),
            pose.y + tick * pose.theta.sin(),
        ),
        [255, 255, 255],
    );
    cv.px
}

/// An RGB image `(height, width, 3)` for Python.
pub fn to_py(
    py: pyo3::Python<'_>,
    img: Vec<u8>,
    width: usize,
    height: usize,
) -> pyo3::PyResult<pyo3::Bound<'_, numpy::PyArray3<u8>>> {
    use numpy::PyArrayMethods;
    numpy::PyArray1::from_vec(py, img).reshape([height, width, 3])
}

/// The error of `render()` before the first `reset()`.
pub fn not_started() -> pyo3::PyErr {
    pyo3::exceptions::PyRuntimeError::new_err("call reset() before render()")
}

/// Refuses render sizes outside 8..=4096 pixels a side.
pub fn check_size(width: usize, height: usize) -> pyo3::PyResult<()> {
    if !(8..=4096).contains(&width) || !(8..=4096).contains(&height) {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "render size must be 8..=4096 pixels a side",
        ));
    }
    Ok(())
}

/// A robot in a world seen from above: what [`scene`] draws.
pub struct Scene<'a> {
    /// The obstacles (drawn where [`World::contains_point`]).
    pub world: &'a World,
    /// The view `(min_x, min_y, max_x, max_y)`, fitted to the image.
    pub view: (f64, f64, f64, f64),
    /// Image columns.
    pub width: usize,
    /// Image rows.
    pub height: usize,
    /// The robot.
    pub pose: armyant_sim::Pose,
    /// Its radius (m).
    pub radius: f64,
    /// Its range sensors: `(x, y, angle, range, echoed)` in world
    /// coordinates (red where they echo).
    pub rays: &'a [(f64, f64, f64, f64, bool)],
    /// A goal `(x, y, radius)`.
    pub goal: Option<(f64, f64, f64)>,
    /// Painted points (lane lines), drawn as small dots.
    pub lines: &'a [(f64, f64)],
}

/// Draws `s`: obstacles, painted lines, goal, range rays, robot with a
/// heading tick.
pub fn scene(s: &Scene<'_>) -> Vec<u8> {
    let mut cv = Canvas::new(s.width, s.height, s.view);
    for row in 0..s.height {
        for col in 0..s.width {
            let (x, y) = cv.world(col, row);
            if s.world.contains_point(x, y) {
                cv.put(col as f64, row as f64, OBSTACLE);
            }
        }
    }
    // Walls have no area: draw them as segments.
    for shape in s.world.shapes() {
        if let armyant_sim::Shape::Wall { x1, y1, x2, y2 } = *shape {
            for d in [-0.5, 0.0, 0.5] {
                let off = d / cv.scale;
                cv.line((x1 + off, y1 + off), (x2 + off, y2 + off), OBSTACLE);
            }
        }
    }
    for &(x, y) in s.lines {
        cv.disc(x, y, 1.0, [200, 200, 60]);
    }
    if let Some((gx, gy, r)) = s.goal {
        cv.disc(gx, gy, r * cv.scale, GOAL);
    }
    let p = s.pose;
    for &(x, y, a, range, hit) in s.rays {
        cv.line(
            (x, y),
            (x + range * a.cos(), y + range * a.sin()),
            if hit { RAY_HIT } else { RAY_CLEAR },
        );
    }
    cv.disc(p.x, p.y, (s.radius * cv.scale).max(3.0), ROBOT);
    let tick = (s.radius * 1.5).max(6.0 / cv.scale);
    cv.line(
        (p.x, p.y),
        (p.x + tick * p.theta.cos(), p.y + tick * p.theta.sin()),
        [255, 255, 255],
    );
    cv.px
}

/// The cart-pole: the track (to `±x_limit`), the cart at `x` and the pole
/// at angle `theta` (rad from upright, + clockwise as in Gymnasium) of
/// half-length `half_pole` (m).
pub fn cartpole(
    x: f64,
    theta: f64,
    x_limit: f64,
    half_pole: f64,
    width: usize,
    height: usize,
) -> Vec<u8> {
    let span = x_limit * 1.2;
    let mut cv = Canvas::new(width, height, (-span, -span * 0.5, span, span * 0.5));
    cv.line((-x_limit, 0.0), (x_limit, 0.0), OBSTACLE);
    let (cw, ch) = (0.25, 0.15);
    for k in 0..=20 {
        let t = k as f64 / 20.0;
        cv.line((x - cw, t * ch), (x + cw, t * ch), ROBOT);
    }
    let top = (
        x + 2.0 * half_pole * theta.sin(),
        ch + 2.0 * half_pole * theta.cos(),
    );
    for dx in [-0.01, 0.0, 0.01] {
        cv.line((x + dx, ch), (top.0 + dx, top.1), RAY_HIT);
    }
    cv.px
}
