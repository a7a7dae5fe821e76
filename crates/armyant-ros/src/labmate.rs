//! The TRC Labmate of seed 001 (`armyant-envs`, SPEC §5.4) on a ROS 2
//! robot, and a simulated Labmate that behaves as one.
//!
//! Units: the Labmate's world is in metres, as ROS is; one controller step
//! is the scenario's `dt` (0.5 s by default).
//!
//! - [`LabmateRobot`] turns a `LaserScan` into the eight sonar readings
//!   with the simulator's own [`SonarRing`] (every ray of every beam's cone
//!   looks up the scan beam nearest its direction; the minimum, the cut-off
//!   and the clamping are the simulator's), or takes them from one
//!   `sensor_msgs/Range` per sonar; and the action `[u_v, u_ω]` into a
//!   `Twist` with the Labmate's jog-mode mapping (`u_v ∈ [0, 1]` spans
//!   `[min_speed, max_speed]`, `u_ω ∈ [−1, 1]` spans `±max_turn`).
//! - [`LabmateSim`] is the simulator's side: ray-cast scans over the
//!   scenario's world, one `Range` per sonar, odometry, and a body that
//!   obeys `Twist`s with the Labmate's drive (wheel speeds `v ∓ ω·half_track`,
//!   a blocked move is not carried out).
//!
//! A robot's sonars and scanner bring their own noise, so both sides read
//! the sonar ring noise-free (the scenario's cone is kept).

use crate::animat::{ScanGrid, ScanView};
use crate::msg::{LaserScan, Range, Time, Twist};
use crate::sim::{SimBody, SimRobot, quiet_readings, sonar_range};
use armyant_core::Real;
use armyant_envs::labmate::{Labmate, LabmateParams};
use armyant_sim::{Pose, SonarRing, differential_step};

/// The sonar ring of `env` without noise (ranges from the centre).
fn quiet_ring(env: &Labmate) -> SonarRing {
    SonarRing {
        noise: 0.0,
        ..env.sonar_ring().clone()
    }
}

/// The Labmate's sensors and drive on a robot.
#[derive(Debug, Clone)]
pub struct LabmateRobot {
    ring: SonarRing,
    params: LabmateParams,
}

impl LabmateRobot {
    /// The Labmate `env` (its sonar ring, ranges and speeds).
    pub fn new(env: &Labmate) -> Self {
        Self {
            ring: quiet_ring(env),
            params: env.params().clone(),
        }
    }

    /// Number of sonars.
    pub fn sonars(&self) -> usize {
        self.ring.beams()
    }

    /// The eight readings (m from the rim) from a scan taken at the body's
    /// centre: the simulator's ring read along the scan.
    pub fn sonar_from_scan(&self, scan: &LaserScan) -> Vec<Real> {
        let view = ScanView::new(scan);
        let mut out = quiet_readings(&self.ring, |rng, out| {
            self.ring.read_from(|a| view.range_at(a), rng, out)
        });
        out.iter_mut().for_each(|x| *x -= self.params.radius);
        out
    }

    /// A reading (m from the rim) from one rim-mounted sonar's `Range`:
    /// clamped to the scenario's `[min_range, max_range]`; `+∞` (nothing
    /// detected, REP 117) reads as the cut-off; `−∞` (too close) and `NaN`
    /// (invalid) read as the minimum, the cautious reading.
    pub fn sonar_from_range(&self, r: &Range) -> Real {
        let (lo, hi) = (self.params.min_range, self.params.max_range);
        let x = r.range as Real;
        if x.is_nan() { lo } else { x.max(lo).min(hi) }
    }

    /// The `Twist` for the action `[u_v, u_ω]` (non-finite components are
    /// zero): `linear.x = min_speed + clip(u_v, 0, 1)·(max_speed −
    /// min_speed)`, `angular.z = clip(u_ω, −1, 1)·max_turn`, as the
    /// simulator's jog mode.
    pub fn twist(&self, action: &[Real]) -> Twist {
        let p = &self.params;
        let get = |i: usize| action.get(i).copied().filter(|x| x.is_finite());
        let v = p.min_speed + get(0).unwrap_or(0.0).clamp(0.0, 1.0) * (p.max_speed - p.min_speed);
        let w = get(1).unwrap_or(0.0).clamp(-1.0, 1.0) * p.max_turn;
        Twist::planar(v, w)
    }

    /// The fastest forward speed (m/s) and turn rate (rad/s) it commands.
    pub fn top_speeds(&self) -> (Real, Real) {
        (self.params.max_speed, self.params.max_turn)
    }
}

/// The beams of a simulated scan on which every sonar ray lies.
pub fn sonar_grid(ring: &SonarRing) -> ScanGrid {
    let rays = ring.ray_angles();
    let spacing = if ring.rays_per_beam > 1 && ring.beam_half_angle > 0.0 {
        2.0 * ring.beam_half_angle / (ring.rays_per_beam - 1) as Real
    } else {
        let mut sorted = rays.clone();
        sorted.sort_by(Real::total_cmp);
        sorted
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|d| *d > 1e-9)
            .fold(Real::INFINITY, Real::min)
    };
    ScanGrid::for_rays(&rays, spacing)
        .unwrap_or_else(|| ScanGrid::around(0.0, 1.0_f64.to_radians()))
}

/// The simulated Labmate as a ROS robot.
#[derive(Debug, Clone)]
pub struct LabmateSim {
    body: SimBody,
    ring: SonarRing,
    params: LabmateParams,
}

impl LabmateSim {
    /// A body at `start` in `env`'s world. `range_max` (m, from the centre)
    /// bounds the scan; it should reach past the sonars' cut-off plus the
    /// radius.
    pub fn new(env: &Labmate, start: Pose, range_max: Real) -> Self {
        let ring = quiet_ring(env);
        let grid = sonar_grid(&ring);
        Self {
            body: SimBody::new(env.world().clone(), start, grid, range_max, 1.0),
            ring,
            params: env.params().clone(),
        }
    }
}

impl SimRobot for LabmateSim {
    fn body(&self) -> &SimBody {
        &self.body
    }

    fn sonars(&self) -> usize {
        self.ring.beams()
    }

    /// One `Range` per sonar (frame `sonar_<i>`, 1-based, on the rim):
    /// the simulator's reading from the rim; `+∞` when nothing is within
    /// the cut-off.
    fn ranges(&self, stamp: Time) -> Vec<Range> {
        let b = &self.body;
        let out = quiet_readings(&self.ring, |rng, out| {
            self.ring.read(&b.world, b.pose, rng, out)
        });
        let p = &self.params;
        let fov = (2.0 * self.ring.beam_half_angle) as f32;
        let limits = (p.min_range as f32, p.max_range as f32);
        out.iter()
            .enumerate()
            .map(|(i, &x)| {
                let r = x - p.radius;
                let range = if r >= p.max_range {
                    f32::INFINITY
                } else {
                    r as f32
                };
                sonar_range(stamp, i, fov, limits, range)
            })
            .collect()
    }

    /// Obeys `twist` for `dt` s with the Labmate's drive: wheel speeds
    /// `linear.x ∓ angular.z·half_track`, the simulator's differential
    /// step; a move that would hit an obstacle is not carried out (the
    /// Labmate stops on contact). Non-finite commands are zero. Returns true
    /// on a crash.
    fn apply(&mut self, twist: &Twist, dt: Real) -> bool {
        let (v, w) = self.body.obey(twist);
        let b = &mut self.body;
        let ht = self.params.half_track;
        let next = differential_step(b.pose, v - w * ht, v + w * ht, ht, dt);
        b.move_unless_hit(next, self.params.radius, b.pose)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::RosMessage;
    use armyant_core::{Environment, SeedStreams};
    use armyant_envs::labmate::{LabmateMap, SonarModel};

    fn env(sonar: SonarModel) -> Labmate {
        let params = LabmateParams {
            sonar,
            ..LabmateParams::default()
        };
        Labmate::new(params, LabmateMap::builtin("test").unwrap()).unwrap()
    }

    #[test]
    fn the_realistic_cone_sits_on_a_five_degree_grid() {
        let e = env(SonarModel::realistic());
        let g = sonar_grid(e.sonar_ring());
        assert!((g.increment.to_degrees() - 5.0).abs() < 1e-9, "{g:?}");
        assert_eq!(g.count, 72);
    }

    #[test]
    fn scan_and_range_sonars_agree_with_the_simulators_along_a_drive() {
        for sonar in [SonarModel::realistic(), SonarModel::ideal()] {
            let quiet = SonarModel {
                noise: 0.0,
                ..sonar
            };
            let mut e = env(quiet);
            let mut rng = SeedStreams::new(7).stream("env");
            e.replace(&mut rng).unwrap();
            let start = e.pose().unwrap();
            let robot = LabmateRobot::new(&e);
            let mut sim = LabmateSim::new(&e, start, 3.5);
            let mut near = 0;
            for k in 0..400 {
                let truth = e.sense(sim.pose(), &mut rng);
                let scan = LaserScan::decode(&sim.scan(Time::default(), 0.5).encode()).unwrap();
                let from_scan = robot.sonar_from_scan(&scan);
                let from_ranges: Vec<Real> = sim
                    .ranges(Time::default())
                    .iter()
                    .map(|r| robot.sonar_from_range(&Range::decode(&r.encode()).unwrap()))
                    .collect();
                for i in 0..8 {
                    // f32 on the wire: agreement to a micrometre.
                    assert!(
                        (from_scan[i] - truth[i]).abs() < 1e-5,
                        "{k} {i} {from_scan:?} {truth:?}"
                    );
                    assert!((from_ranges[i] - truth[i]).abs() < 1e-5, "{k} {i}");
                }
                near += usize::from(truth.iter().any(|&x| x < 1.0));
                let u = [
                    0.6 + 0.4 * (k as Real * 0.05).sin(),
                    (k as Real * 0.13).sin(),
                ];
                sim.apply(&robot.twist(&u), 0.5);
            }
            assert!(near > 20, "the drive met no obstacle: {near}");
        }
    }

    #[test]
    fn twists_follow_jog_mode_and_hostile_actions_are_clipped() {
        let e = env(SonarModel::realistic());
        let r = LabmateRobot::new(&e);
        let t = r.twist(&[1.0, -1.0]);
        assert_eq!((t.linear.x, t.angular.z), (0.4, -1.0));
        let t = r.twist(&[Real::NAN, 7.0]);
        assert_eq!((t.linear.x, t.angular.z), (0.1, 1.0));
        let t = r.twist(&[]);
        assert_eq!((t.linear.x, t.angular.z), (0.1, 0.0));
        let range = |x: f32| Range {
            range: x,
            ..Range::default()
        };
        assert_eq!(r.sonar_from_range(&range(f32::INFINITY)), 2.0);
        assert_eq!(r.sonar_from_range(&range(f32::NAN)), 0.15);
        assert_eq!(r.sonar_from_range(&range(f32::NEG_INFINITY)), 0.15);
        assert!((r.sonar_from_range(&range(1.25)) - 1.25).abs() < 1e-12);
    }

    #[test]
    fn a_drive_into_a_wall_stops_at_contact() {
        let mut e = env(SonarModel::realistic());
        let mut rng = SeedStreams::new(1).stream("env");
        e.reset(&mut rng);
        // Facing the east arena wall.
        let start = Pose {
            x: 11.0,
            y: 8.0,
            theta: 0.0,
        };
        let mut sim = LabmateSim::new(&e, start, 3.5);
        let fwd = Twist::planar(0.4, 0.0);
        let crashed = (0..20).any(|_| sim.apply(&fwd, 0.5));
        assert!(crashed && sim.crashes() > 0);
        assert!(sim.pose().x < 12.0 - 0.38 + 1e-9);
    }
}
