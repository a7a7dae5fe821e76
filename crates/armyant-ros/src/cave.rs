//! The SSX cave robot (`armyant-envs::course::Cave`, SPEC §7) on a ROS 2
//! robot: what the SSX fuzzy navigator and the cave's subsumption network
//! read, from a laser scan and odometry, and their command as a `Twist`.
//!
//! - The acoustic fan is the simulator's own ([`cave_sonar`]: nine beams
//!   from −90° to +90°, each a cone of three rays), read along the scan
//!   with [`SonarRing::read_from`]; the nearest echo and its bearing are
//!   the simulator's rule ([`nearest_echo`]). A robot's scanner brings its
//!   own noise, so none is added.
//! - The goal is a point of the odometry frame (metres); its bearing and
//!   distance come from the odometry pose.
//! - The command (speed and turn as fractions of the top speed and turn
//!   rate) is the cave robot's synchro drive: `linear.x = speed · top
//!   speed`, `angular.z = turn · top turn rate`.

use crate::animat::{ScanGrid, ScanView};
use crate::msg::{LaserScan, Odometry, Range, Time, Twist};
use crate::sim::{SimBody, SimRobot, quiet_readings, sonar_range};
use armyant_core::Real;
use armyant_envs::course::{Cave, CaveParams, cave_sonar, nearest_echo};
use armyant_sim::{SonarRing, synchro_step, wrap_angle};

/// What the cave navigators read on one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaveSenses {
    /// Range to the nearest echo from the rim (m); `+∞` when none.
    pub obstacle_range: Real,
    /// Bearing of that echo (rad, + = left); 0 when none.
    pub obstacle_bearing: Real,
    /// Bearing of the goal (rad, + = left).
    pub goal_bearing: Real,
    /// Distance to the goal (m).
    pub goal_distance: Real,
}

/// The cave robot's sensors and drive on a robot.
#[derive(Debug, Clone)]
pub struct CaveRobot {
    params: CaveParams,
    sonar: SonarRing,
    goal: (Real, Real),
}

impl CaveRobot {
    /// The cave robot of `params`, heading for `goal` (m, odometry frame).
    pub fn new(params: &CaveParams, goal: (Real, Real)) -> Self {
        Self {
            params: *params,
            sonar: cave_sonar(params),
            goal,
        }
    }

    /// The goal of the simulated cave in the frame of its start pose: the
    /// start is (1.5, 1.5) heading 45°, the goal `size − 1.5` on both axes,
    /// so it lies straight ahead.
    pub fn default_goal(params: &CaveParams) -> (Real, Real) {
        // (size − 3)·√2 along the start heading.
        let d = (params.size - 3.0) * std::f64::consts::SQRT_2;
        (d, 0.0)
    }

    /// The nine beam readings (m from the centre) from a scan.
    pub fn fan(&self, scan: &LaserScan) -> Vec<Real> {
        let view = ScanView::new(scan);
        quiet_readings(&self.sonar, |rng, out| {
            self.sonar.read_from(|a| view.range_at(a), rng, out)
        })
    }

    /// The senses from a scan and the odometry pose.
    pub fn sense(&self, scan: &LaserScan, odom: &Odometry) -> CaveSenses {
        let fan = self.fan(scan);
        let (range, bearing) = match nearest_echo(&fan, &self.params) {
            Some((k, rim)) => (rim, self.sonar.angles[k]),
            None => (Real::INFINITY, 0.0),
        };
        let p = odom.pose.pose.position;
        let yaw = odom.pose.pose.orientation.yaw();
        let (dx, dy) = (self.goal.0 - p.x, self.goal.1 - p.y);
        CaveSenses {
            obstacle_range: range,
            obstacle_bearing: bearing,
            goal_bearing: wrap_angle(dy.atan2(dx) - yaw),
            goal_distance: dx.hypot(dy),
        }
    }

    /// The `Twist` for `speed` (fraction of the top speed, clipped to
    /// `[0, 1]`) and `turn` (fraction of the top turn rate, `[−1, 1]`, + =
    /// left); non-finite is zero.
    pub fn twist(&self, speed: Real, turn: Real) -> Twist {
        let f = |x: Real| if x.is_finite() { x } else { 0.0 };
        Twist::planar(
            f(speed).clamp(0.0, 1.0) * self.params.speed,
            f(turn).clamp(-1.0, 1.0) * self.params.turn_rate,
        )
    }

    /// The fastest forward speed (m/s) and turn rate (rad/s) it commands.
    pub fn top_speeds(&self) -> (Real, Real) {
        (self.params.speed, self.params.turn_rate)
    }
}

/// The simulated cave robot as a ROS robot: a fine full-circle scan (the
/// fan's rays lie on no common grid, so each ray reads the nearest of
/// 0.1° beams), odometry from its start, and the cave's drive.
#[derive(Debug, Clone)]
pub struct CaveSim {
    body: SimBody,
    params: CaveParams,
}

impl CaveSim {
    /// The robot of `cave` at its start; `range_max` (m, from the centre)
    /// bounds the scan.
    pub fn new(cave: &Cave, params: &CaveParams, range_max: Real) -> Self {
        let grid = ScanGrid::around(0.0, 0.1_f64.to_radians());
        Self {
            body: SimBody::new(cave.world().clone(), cave.pose(), grid, range_max, 1.0),
            params: *params,
        }
    }
}

impl SimRobot for CaveSim {
    fn body(&self) -> &SimBody {
        &self.body
    }

    fn sonars(&self) -> usize {
        armyant_envs::course::CAVE_BEAMS
    }

    /// One `Range` per beam of the acoustic fan (frame `sonar_<i>`,
    /// 1-based from the right, on the rim): the simulator's noise-free
    /// reading from the rim; `+∞` when nothing echoes within the cut-off.
    fn ranges(&self, stamp: Time) -> Vec<Range> {
        let sonar = cave_sonar(&self.params);
        let b = &self.body;
        let out = quiet_readings(&sonar, |rng, out| sonar.read(&b.world, b.pose, rng, out));
        let p = &self.params;
        let fov = (2.0 * sonar.beam_half_angle) as f32;
        let limits = (
            (sonar.min_range - p.radius).max(0.0) as f32,
            (p.max_range - p.radius) as f32,
        );
        out.iter()
            .enumerate()
            .map(|(i, &x)| {
                let range = if x >= p.max_range {
                    f32::INFINITY
                } else {
                    (x - p.radius).max(0.0) as f32
                };
                sonar_range(stamp, i, fov, limits, range)
            })
            .collect()
    }

    /// Obeys `twist` for `dt` s as the cave robot moves: a synchro-drive
    /// step; a move into rock or wall is rejected and the robot turns in
    /// place instead. Non-finite commands are zero. Returns true on a hit.
    fn apply(&mut self, twist: &Twist, dt: Real) -> bool {
        let (v, w) = self.body.obey(twist);
        let b = &mut self.body;
        let next = synchro_step(b.pose, v, w, dt);
        let in_place = synchro_step(b.pose, 0.0, w, dt);
        b.move_unless_hit(next, self.params.radius, in_place)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animat::ScanGrid;
    use crate::msg::{Header, Quaternion, RosMessage};
    use armyant_core::SeedStreams;
    use armyant_sim::{Pose, Shape, World};

    fn scan_of(world: &World, pose: Pose, grid: ScanGrid) -> LaserScan {
        LaserScan {
            header: Header::default(),
            angle_min: grid.angle_min as f32,
            angle_max: grid.angle(grid.count - 1) as f32,
            angle_increment: grid.increment as f32,
            range_max: 5.0,
            ranges: (0..grid.count)
                .map(
                    |i| match world.cast_ray(pose.x, pose.y, pose.theta + grid.angle(i), 5.0) {
                        Some(t) => t as f32,
                        None => f32::INFINITY,
                    },
                )
                .collect(),
            ..LaserScan::default()
        }
    }

    #[test]
    fn the_fan_from_a_scan_is_the_simulators_fan() {
        let p = CaveParams::default();
        let robot = CaveRobot::new(&p, (10.0, 0.0));
        let sonar = cave_sonar(&p);
        // The fan's rays (multiples of 22.5° ± 0.12 rad) lie on no common
        // grid: a 0.25° scan reads the nearest beam of each ray.
        let grid = ScanGrid::around(0.0, 0.25_f64.to_radians());
        let world = World::new(vec![
            Shape::Circle {
                x: 1.5,
                y: 0.4,
                radius: 0.5,
            },
            Shape::Circle {
                x: -1.0,
                y: -1.2,
                radius: 0.6,
            },
        ])
        .unwrap()
        .with_bounds(-5.0, -5.0, 5.0, 5.0);
        let mut rng = SeedStreams::new(1).stream("t");
        let mut seen = 0;
        for k in 0..50 {
            let pose = Pose::new(0.0, 0.0, k as Real * 0.13);
            let mut truth = vec![0.0; 9];
            sonar.read(&world, pose, &mut rng, &mut truth);
            // The same rays cast exactly: the same readings (to rounding:
            // the simulator rotates direction vectors, a cast adds angles).
            let mut exact = vec![0.0; 9];
            sonar.read_from(
                |a| {
                    world
                        .cast_ray(pose.x, pose.y, pose.theta + a, 10.0)
                        .unwrap_or(Real::INFINITY)
                },
                &mut rng,
                &mut exact,
            );
            for i in 0..9 {
                assert!((exact[i] - truth[i]).abs() < 1e-9, "{exact:?} {truth:?}");
            }
            // Through a scan: the nearest echo within a couple of centimetres.
            let scan = LaserScan::decode(&scan_of(&world, pose, grid).encode()).unwrap();
            let fan = robot.fan(&scan);
            let (a, b) = (nearest_echo(&fan, &p), nearest_echo(&truth, &p));
            assert_eq!(a.map(|x| x.0), b.map(|x| x.0), "{k}: {fan:?} {truth:?}");
            if let (Some(a), Some(b)) = (a, b) {
                assert!((a.1 - b.1).abs() < 0.02, "{k}: {a:?} {b:?}");
                seen += 1;
            }
        }
        assert!(seen > 10, "{seen}");
    }

    #[test]
    fn an_echo_ahead_left_and_the_goal_are_read_from_scan_and_odometry() {
        let p = CaveParams::default();
        let robot = CaveRobot::new(&p, (3.0, 4.0));
        // 360 beams, an echo at 1.0 m from the centre, 20°–40° left.
        let scan = LaserScan {
            angle_min: -std::f32::consts::PI,
            angle_increment: std::f32::consts::PI / 180.0,
            range_max: 5.0,
            ranges: (0..360)
                .map(|i| {
                    if (200..=220).contains(&i) {
                        1.0
                    } else {
                        f32::INFINITY
                    }
                })
                .collect(),
            ..LaserScan::default()
        };
        let mut odom = Odometry::default();
        odom.pose.pose.orientation = Quaternion::from_yaw(0.0);
        let s = robot.sense(&scan, &odom);
        assert!((s.obstacle_range - (1.0 - p.radius)).abs() < 1e-6, "{s:?}");
        // The 22.5° and 45° beams see it; the first on ties is 22.5°.
        assert!(
            (s.obstacle_bearing - 22.5_f64.to_radians()).abs() < 1e-9,
            "{s:?}"
        );
        assert!((s.goal_distance - 5.0).abs() < 1e-12);
        assert!((s.goal_bearing - (4.0_f64).atan2(3.0)).abs() < 1e-12);
        let t = robot.twist(2.0, -0.5);
        assert_eq!((t.linear.x, t.angular.z), (p.speed, -0.5 * p.turn_rate));
        assert!(robot.twist(Real::NAN, Real::NAN).is_zero());
        let empty = robot.sense(&LaserScan::default(), &odom);
        assert_eq!(empty.obstacle_range, Real::INFINITY);
    }

    #[test]
    fn the_simulated_caves_ranges_give_the_nearest_echo_of_its_scan() {
        let p = CaveParams::default();
        let cave = Cave::new(&p, &SeedStreams::new(4).child("cave/0"));
        let mut sim = CaveSim::new(&cave, &p, 3.5);
        let robot = CaveRobot::new(&p, CaveRobot::default_goal(&p));
        let mut seen = 0;
        for k in 0..150 {
            let ranges = sim.ranges(Time::default());
            assert_eq!(ranges.len(), 9);
            let nearest = ranges
                .iter()
                .map(|r| r.range as Real)
                .fold(Real::INFINITY, Real::min);
            let s = robot.sense(
                &sim.scan(Time::default(), 0.2),
                &sim.odometry(Time::default()),
            );
            if nearest.is_finite() {
                assert!(
                    (nearest - s.obstacle_range).abs() < 0.05,
                    "{k}: {nearest} {s:?}"
                );
                seen += 1;
            } else {
                assert_eq!(s.obstacle_range, Real::INFINITY);
            }
            let turn = if k % 40 < 20 { 0.3 } else { -0.4 };
            sim.apply(&robot.twist(1.0, turn), 0.2);
        }
        assert!(seen > 10, "{seen}");
    }
}
