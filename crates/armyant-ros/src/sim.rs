//! What the simulated ROS robots ([`AnimatSim`](crate::AnimatSim),
//! [`LabmateSim`](crate::LabmateSim), [`CaveSim`](crate::CaveSim)) share:
//! a body in the scenario's world that publishes ray-cast scans and
//! odometry relative to its start, and obeys `Twist`s with its own drive.

use crate::animat::ScanGrid;
use crate::msg::{Header, LaserScan, Odometry, Quaternion, Range, Time, Twist};
use armyant_core::{Real, SeedStreams};
use armyant_sim::{Pose, SonarRing, World, wrap_angle};

/// The body of a simulated robot: its world, start and current pose, the
/// beams of its scanner, the twist it obeys and the crashes so far.
#[derive(Debug, Clone)]
pub struct SimBody {
    pub(crate) world: World,
    start: Pose,
    pub(crate) pose: Pose,
    grid: ScanGrid,
    range_max: Real,
    /// Metres per world unit.
    pub(crate) scale: Real,
    twist: Twist,
    pub(crate) crashes: u32,
}

impl SimBody {
    /// A body at `start` in `world`; `range_max` (m) bounds the scan,
    /// `scale` is metres per world unit.
    pub(crate) fn new(
        world: World,
        start: Pose,
        grid: ScanGrid,
        range_max: Real,
        scale: Real,
    ) -> Self {
        Self {
            world,
            start,
            pose: start,
            grid,
            range_max,
            scale,
            twist: Twist::default(),
            crashes: 0,
        }
    }

    /// Takes `twist` as the command being obeyed; returns its forward speed
    /// and turn rate, a non-finite one as zero.
    pub(crate) fn obey(&mut self, twist: &Twist) -> (Real, Real) {
        let finite = |v: Real| if v.is_finite() { v } else { 0.0 };
        self.twist = *twist;
        (finite(twist.linear.x), finite(twist.angular.z))
    }

    /// Moves to `next` unless a disc of `radius` there would hit something;
    /// on a hit, to `blocked` instead, counting a crash. Returns true on a
    /// crash.
    pub(crate) fn move_unless_hit(&mut self, next: Pose, radius: Real, blocked: Pose) -> bool {
        let hit = self.world.disc_collides(next.x, next.y, radius);
        self.pose = if hit { blocked } else { next };
        self.crashes += u32::from(hit);
        hit
    }
}

/// A simulated robot served as a ROS robot (`armyant sim-robot`).
pub trait SimRobot {
    /// The body.
    fn body(&self) -> &SimBody;

    /// Obeys `twist` for `dt` s with the robot's drive (non-finite commands
    /// are zero). Returns true on a crash.
    fn apply(&mut self, twist: &Twist, dt: Real) -> bool;

    /// Number of sonars, each publishing a `Range` (none by default).
    fn sonars(&self) -> usize {
        0
    }

    /// One `Range` per sonar (none by default).
    fn ranges(&self, _stamp: Time) -> Vec<Range> {
        Vec::new()
    }

    /// The pose (the world's units and frame).
    fn pose(&self) -> Pose {
        self.body().pose
    }

    /// Moves that hit something so far.
    fn crashes(&self) -> u32 {
        self.body().crashes
    }

    /// The scan's beams.
    fn grid(&self) -> ScanGrid {
        self.body().grid
    }

    /// A scan of the world from the body's centre (metres, `base_scan`).
    fn scan(&self, stamp: Time, scan_time: f32) -> LaserScan {
        let b = self.body();
        b.grid
            .scan(&b.world, b.pose, b.range_max, b.scale, stamp, scan_time)
    }

    /// Odometry (`odom` → `base_link`): the pose relative to the start in
    /// metres, the heading relative to the start's, and the twist being
    /// obeyed.
    fn odometry(&self, stamp: Time) -> Odometry {
        let b = self.body();
        let (s, c) = b.start.theta.sin_cos();
        let (dx, dy) = (b.pose.x - b.start.x, b.pose.y - b.start.y);
        let mut o = Odometry {
            header: Header {
                stamp,
                frame_id: "odom".into(),
            },
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        o.pose.pose.position.x = (c * dx + s * dy) * b.scale;
        o.pose.pose.position.y = (-s * dx + c * dy) * b.scale;
        o.pose.pose.orientation = Quaternion::from_yaw(wrap_angle(b.pose.theta - b.start.theta));
        o.twist.twist = b.twist;
        o
    }
}

/// What a noise-free `ring` reads through `read` (given the ring's output
/// slots and a generator it draws nothing from).
pub(crate) fn quiet_readings(
    ring: &SonarRing,
    read: impl FnOnce(&mut armyant_core::Rng, &mut [Real]),
) -> Vec<Real> {
    let mut out = vec![0.0; ring.beams()];
    let mut rng = SeedStreams::new(0).stream("unused");
    read(&mut rng, &mut out);
    out
}

/// The `Range` of ultrasound sonar `i` (0-based; frame `sonar_<i + 1>`)
/// with the cone `field_of_view` (rad) and the limits `[min, max]` (m).
pub(crate) fn sonar_range(
    stamp: Time,
    i: usize,
    field_of_view: f32,
    (min, max): (f32, f32),
    range: f32,
) -> Range {
    Range {
        header: Header {
            stamp,
            frame_id: format!("sonar_{}", i + 1),
        },
        radiation_type: Range::ULTRASOUND,
        field_of_view,
        min_range: min,
        max_range: max,
        range,
        variance: 0.0,
    }
}
