//! The obstacle-course vehicles (CALVIN, BOB; `armyant-envs::course`, SPEC
//! §7) on a ROS 2 robot: their ground cameras as `sensor_msgs/Image`, their
//! five ultrasonic sensors as one `sensor_msgs/Range` each, their speed and
//! steering as a `Twist`, and the simulated course as a ROS robot.
//!
//! - Images: the simulator renders each camera as a [`BinaryImage`]
//!   (`true` = paint); on the wire it is `mono8`, paint 255, grass 0, row 0
//!   the far edge of the patch, column 0 its left edge looking along the
//!   camera. A robot's image (`mono8`, `mono16`, `rgb8`, `bgr8`) is turned
//!   into brightness ([`Image::gray8`]) and binarised: a pixel is paint when
//!   its brightness is above [`PAINT_THRESHOLD`] (127, the middle of the
//!   8-bit range). An image of another size than the camera the network
//!   expects is resampled to it by the nearest pixel.
//! - Ranges: sonar `i` (1 = leftmost beam, as the simulator orders them)
//!   on `sonar_<i>`, metres from its mount on the front bumper; `+∞` (or
//!   anything at or past `max_range`) reads as the simulator's longest
//!   range, [`SONAR_MAX_RANGE`].
//! - Bumpers: the three banks of the front bumper (left, centre, right) on
//!   `bumper_left`, `bumper_centre`, `bumper_right`, each a fixed-distance
//!   `Range` (`min_range = max_range = 0`) as `sensor_msgs/Range` defines
//!   one: `−∞` a contact, `+∞` none ([`bumper_range`], [`pressed`]).
//! - Drive: the cart is steered like a car (Ackermann). The network gives a
//!   speed `v` (m/s, negative backs up) and a steering angle `δ` (rad, + =
//!   left); the `Twist` is `linear.x = v`, `angular.z = v · tan δ / L`
//!   with `L` the wheelbase. The simulated cart inverts it,
//!   `δ = atan(L · ω / v)`, clamped to its ±0.5 rad lock; when `|v|` is
//!   under [`STILL_SPEED`] a Twist carries no steering angle, and the cart
//!   keeps the last one it was given.

use crate::msg::{Header, Image, ImageError, Odometry, Quaternion, Range, Time, Twist};
use crate::sim::sonar_range;
use armyant_core::{Real, SeedStreams};
use armyant_envs::course::{Course, CourseParams, CourseScore, SONAR_MAX_RANGE, cameras};
use armyant_sim::sensor::{BinaryImage, GroundCamera};
use armyant_sim::{Pose, wrap_angle};

/// Brightness (0–255) above which a pixel is paint.
pub const PAINT_THRESHOLD: u8 = 127;

/// Speeds (m/s) under which a `Twist` carries no steering angle.
pub const STILL_SPEED: Real = 1e-9;

/// Which camera a vehicle reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cameras {
    /// BOB: one forward camera (topic `camera/forward/image_raw`).
    Forward,
    /// CALVIN: two side cameras, left then right
    /// (`camera/left/image_raw`, `camera/right/image_raw`).
    Sides,
}

impl Cameras {
    /// The image topics, in the order images are read.
    pub fn topics(self) -> &'static [&'static str] {
        match self {
            Cameras::Forward => &["camera/forward/image_raw"],
            Cameras::Sides => &["camera/left/image_raw", "camera/right/image_raw"],
        }
    }

    /// The optical frames, in the same order.
    pub fn frames(self) -> &'static [&'static str] {
        match self {
            Cameras::Forward => &["camera_forward"],
            Cameras::Sides => &["camera_left", "camera_right"],
        }
    }
}

/// The five sonar topics (`sonar_1` leftmost … `sonar_5`).
pub fn sonar_topics() -> Vec<String> {
    (1..=5).map(|i| format!("sonar_{i}")).collect()
}

/// The three bumper topics: left, centre, right.
pub const BUMPER_TOPICS: [&str; 3] = ["bumper_left", "bumper_centre", "bumper_right"];

/// Bumper bank `i` (0 left, 1 centre, 2 right) as a fixed-distance
/// `Range`: `−∞` pressed, `+∞` free.
pub fn bumper_range(stamp: Time, i: usize, pressed: bool) -> Range {
    Range {
        header: Header {
            stamp,
            frame_id: BUMPER_TOPICS[i.min(2)].into(),
        },
        radiation_type: Range::INFRARED,
        field_of_view: 0.0,
        min_range: 0.0,
        max_range: 0.0,
        range: if pressed {
            f32::NEG_INFINITY
        } else {
            f32::INFINITY
        },
        variance: 0.0,
    }
}

/// Whether a bumper's `Range` reports a contact: `−∞`, or a finite range
/// within its `max_range` (a contact switch reporting 0); `+∞` and `NaN`
/// are free.
pub fn pressed(r: &Range) -> bool {
    r.range == f32::NEG_INFINITY || (r.range.is_finite() && r.range <= r.max_range)
}

/// `image` binarised for `camera`: paint where the brightness is above
/// [`PAINT_THRESHOLD`], resampled to the camera's size by the nearest
/// pixel when it differs.
pub fn binarise(
    image: &Image,
    camera: &GroundCamera,
    out: &mut BinaryImage,
) -> Result<(), ImageError> {
    let gray = image.gray8()?;
    let (w, h) = (image.width as usize, image.height as usize);
    let (cw, ch) = (camera.width, camera.height);
    if out.width != cw || out.height != ch {
        *out = BinaryImage::new(cw, ch);
    }
    for row in 0..ch {
        let r = ((2 * row + 1) * h / (2 * ch)).min(h - 1);
        for col in 0..cw {
            let c = ((2 * col + 1) * w / (2 * cw)).min(w - 1);
            out.pixels[row * cw + col] = gray[r * w + c] > PAINT_THRESHOLD;
        }
    }
    Ok(())
}

/// A binary camera image as `mono8` (paint 255, grass 0).
pub fn mono8_of(image: &BinaryImage, header: Header) -> Image {
    let data = image
        .pixels
        .iter()
        .map(|&p| if p { 255 } else { 0 })
        .collect();
    Image::mono8(header, image.width as u32, image.height as u32, data)
}

/// The five ranges (m, leftmost first) of one `Range` per sonar.
pub fn ranges_of(msgs: &[Range], out: &mut [Real; 5]) {
    for (o, m) in out.iter_mut().zip(msgs) {
        let r = m.range as Real;
        let max = if m.max_range > 0.0 {
            (m.max_range as Real).min(SONAR_MAX_RANGE)
        } else {
            SONAR_MAX_RANGE
        };
        *o = if r.is_finite() && r < max {
            r
        } else {
            SONAR_MAX_RANGE
        };
    }
}

/// The `Twist` of the cart's `speed` (m/s) and `steer` (rad, + = left) on
/// wheelbase `wheelbase` (m): `ω = v · tan δ / L`. Non-finite is zero.
pub fn twist_of(speed: Real, steer: Real, wheelbase: Real) -> Twist {
    let f = |x: Real| if x.is_finite() { x } else { 0.0 };
    let (v, d) = (f(speed), f(steer));
    Twist::planar(v, f(v * d.tan() / wheelbase))
}

/// The steering angle of a `Twist` on wheelbase `wheelbase`:
/// `atan(L · ω / v)`; `None` when `|v|` is under [`STILL_SPEED`] (no
/// angle to recover). Non-finite components are zero.
pub fn steer_of(twist: &Twist, wheelbase: Real) -> (Real, Option<Real>) {
    let f = |x: Real| if x.is_finite() { x } else { 0.0 };
    let (v, w) = (f(twist.linear.x), f(twist.angular.z));
    if v.abs() < STILL_SPEED {
        return (0.0, None);
    }
    (v, Some((wheelbase * w / v).atan()))
}

/// The simulated course as a ROS robot: the cart of `armyant-envs::course`
/// with its cameras, sonars and Ackermann drive, stepped one control period
/// (1/6 s) per `Twist`.
pub struct CourseSim {
    course: Course,
    cameras: Cameras,
    params: CourseParams,
    start: Pose,
    steer: Real,
    twist: Twist,
}

impl std::fmt::Debug for CourseSim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CourseSim")
            .field("cameras", &self.cameras)
            .field("pose", &self.course.pose())
            .finish_non_exhaustive()
    }
}

impl CourseSim {
    /// Attempt `attempt` at the layout of `streams` (as `armyant run` draws
    /// it) for a vehicle with `cameras`.
    pub fn new(p: &CourseParams, streams: &SeedStreams, attempt: usize, cameras: Cameras) -> Self {
        let course = Course::attempt(p, streams, attempt);
        let start = course.pose();
        Self {
            course,
            cameras,
            params: *p,
            start,
            steer: 0.0,
            twist: Twist::default(),
        }
    }

    /// Scores the cart where it stands ([`Course::begin_step`]); the
    /// mid-body point while the run goes on, `None` once it is over.
    pub fn begin_step(&mut self) -> Option<(Real, Real)> {
        self.course.begin_step()
    }

    /// The step's images, in [`Cameras::topics`] order, rendered by the
    /// simulator's own cameras. CALVIN's two side cameras are both
    /// rendered (the left first); `armyant run` renders only the one its
    /// switch selects, so with glare on their draws differ from a run's.
    pub fn images(&mut self, stamp: Time) -> Vec<Image> {
        let frames = self.cameras.frames();
        let mut out = Vec::with_capacity(frames.len());
        let mut img = BinaryImage::default();
        for (i, frame) in frames.iter().enumerate() {
            match self.cameras {
                Cameras::Forward => self.course.forward_image(&mut img),
                Cameras::Sides => self.course.side_image(i, &mut img),
            }
            let header = Header {
                stamp,
                frame_id: (*frame).into(),
            };
            out.push(mono8_of(&img, header));
        }
        out
    }

    /// The bumper banks pressed during the last step, one `Range` each
    /// ([`bumper_range`]).
    pub fn bumpers(&self, stamp: Time) -> Vec<Range> {
        self.course
            .bumpers()
            .iter()
            .enumerate()
            .map(|(i, &p)| bumper_range(stamp, i, p))
            .collect()
    }

    /// The five ultrasonic ranges, one `Range` each (frame `sonar_<i>`,
    /// leftmost first; metres from the mount; `+∞` nothing within 6 m).
    pub fn ranges(&mut self, stamp: Time) -> Vec<Range> {
        let mut r = [0.0; 5];
        self.course.ranges(&mut r);
        r.iter()
            .enumerate()
            .map(|(i, &x)| {
                let range = if x >= SONAR_MAX_RANGE {
                    f32::INFINITY
                } else {
                    x as f32
                };
                sonar_range(stamp, i, 0.3, (0.2, SONAR_MAX_RANGE as f32), range)
            })
            .collect()
    }

    /// Odometry (`odom` → `base_link`, the rear axle): the pose relative to
    /// the start, and the twist being obeyed.
    pub fn odometry(&self, stamp: Time) -> Odometry {
        let pose = self.course.pose();
        let (s, c) = self.start.theta.sin_cos();
        let (dx, dy) = (pose.x - self.start.x, pose.y - self.start.y);
        let mut o = Odometry {
            header: Header {
                stamp,
                frame_id: "odom".into(),
            },
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        o.pose.pose.position.x = c * dx + s * dy;
        o.pose.pose.position.y = -s * dx + c * dy;
        o.pose.pose.orientation = Quaternion::from_yaw(wrap_angle(pose.theta - self.start.theta));
        o.twist.twist = self.twist;
        o
    }

    /// Obeys `twist` for one control period: speed `linear.x`, steering
    /// `atan(L · ω / v)` (the last one when the cart is still). Returns
    /// true when the step began a new contact.
    pub fn apply(&mut self, twist: &Twist) -> bool {
        let (v, steer) = steer_of(twist, self.params.body.wheelbase);
        if let Some(d) = steer {
            self.steer = d;
        }
        self.twist = *twist;
        let before = self.course.score().collisions;
        self.course.apply(v, self.steer);
        self.course.score().collisions > before
    }

    /// The rear-axle pose (course frame, m).
    pub fn pose(&self) -> Pose {
        self.course.pose()
    }

    /// The mid-body point and heading, as `armyant run`'s track records it.
    pub fn mid_pose(&self) -> Pose {
        let p = self.course.pose();
        let h = 0.5 * self.params.body.wheelbase;
        Pose::new(p.x + h * p.theta.cos(), p.y + h * p.theta.sin(), p.theta)
    }

    /// The score so far.
    pub fn score(&self) -> CourseScore {
        self.course.score()
    }

    /// The cameras of this cart's body: forward, then left and right.
    pub fn cameras(&self) -> (GroundCamera, [GroundCamera; 2]) {
        cameras(&self.params.body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::RosMessage;

    #[test]
    fn a_rendered_image_survives_the_wire_and_the_threshold() {
        let p = CourseParams {
            length: 20.0,
            ..CourseParams::default()
        };
        let streams = SeedStreams::new(3).child("course/0");
        let mut sim = CourseSim::new(&p, &streams, 0, Cameras::Sides);
        let mut truth = Course::attempt(&p, &streams, 0);
        let (_, sides) = sim.cameras();
        assert!(sim.begin_step().is_some() && truth.begin_step().is_some());
        let imgs = sim.images(Time::default());
        assert_eq!(imgs.len(), 2);
        let mut lit = 0;
        for (i, img) in imgs.iter().enumerate() {
            let wire = Image::decode(&img.encode()).unwrap();
            let mut got = BinaryImage::default();
            binarise(&wire, &sides[i], &mut got).unwrap();
            let mut want = BinaryImage::default();
            truth.side_image(i, &mut want);
            assert_eq!(got, want, "camera {i}");
            lit += want.pixels.iter().filter(|&&x| x).count();
        }
        // At the start the cart stands in the lane between its two lines:
        // each side camera sees paint.
        assert!(lit > 0);
    }

    #[test]
    fn colour_and_larger_images_binarise_like_mono8() {
        let cam = GroundCamera::ahead(0.0, (1.0, 5.0), 5.0, (4, 2));
        // 8 × 4 rgb8, a bright column pair at columns 2–3 (camera column 1).
        let (w, h) = (8u32, 4u32);
        let mut data = Vec::new();
        for _ in 0..h {
            for c in 0..w {
                let v = if (2..4).contains(&c) { 200 } else { 30 };
                data.extend_from_slice(&[v, v, v]);
            }
        }
        let img = Image {
            width: w,
            height: h,
            encoding: "rgb8".into(),
            step: 3 * w,
            data,
            ..Image::default()
        };
        let mut out = BinaryImage::default();
        binarise(&img, &cam, &mut out).unwrap();
        assert_eq!(
            out.pixels,
            vec![false, true, false, false, false, true, false, false]
        );
        let mono16 = Image {
            width: 1,
            height: 1,
            encoding: "mono16".into(),
            step: 2,
            data: vec![0xff, 0x7f],
            ..Image::default()
        };
        assert_eq!(mono16.gray8().unwrap(), vec![0x7f]);
        let be = Image {
            is_bigendian: 1,
            ..mono16.clone()
        };
        assert_eq!(be.gray8().unwrap(), vec![0xff]);
        let bad = Image {
            encoding: "rgba8".into(),
            ..mono16
        };
        assert!(matches!(bad.gray8(), Err(ImageError::Encoding(_))));
    }

    #[test]
    fn ackermann_twists_invert_and_a_still_cart_keeps_its_steering() {
        for (v, d) in [(0.9, 0.3), (-0.4, -0.2), (0.45, 0.0), (2.0, -0.5)] {
            let t = twist_of(v, d, 1.5);
            let (v2, d2) = steer_of(&t, 1.5);
            assert_eq!(v2, v);
            assert!((d2.unwrap() - d).abs() < 1e-12, "{d} {d2:?}");
        }
        assert_eq!(steer_of(&twist_of(0.0, 0.4, 1.5), 1.5), (0.0, None));
        for p in [true, false] {
            let r = Range::decode(&bumper_range(Time::default(), 1, p).encode()).unwrap();
            assert_eq!(pressed(&r), p);
        }
        let switch = Range {
            range: 0.0,
            ..bumper_range(Time::default(), 0, false)
        };
        assert!(pressed(&switch));
        let nan = Range {
            range: f32::NAN,
            ..switch
        };
        assert!(!pressed(&nan));
        assert!(twist_of(Real::NAN, 0.1, 1.5).is_zero());
        let p = CourseParams {
            length: 20.0,
            ..CourseParams::default()
        };
        let mut sim = CourseSim::new(&p, &SeedStreams::new(1), 0, Cameras::Forward);
        sim.apply(&twist_of(0.9, 0.4, 1.5));
        sim.apply(&Twist::default());
        assert!((sim.steer - 0.4).abs() < 1e-12);
    }

    #[test]
    fn ranges_read_back_with_no_echo_as_the_longest_range() {
        let p = CourseParams::default();
        let mut sim = CourseSim::new(&p, &SeedStreams::new(2), 0, Cameras::Forward);
        let msgs = sim.ranges(Time::default());
        assert_eq!(msgs.len(), 5);
        let mut r = [0.0; 5];
        ranges_of(&msgs, &mut r);
        for (m, x) in msgs.iter().zip(r) {
            if m.range.is_finite() {
                assert_eq!(x, m.range as Real);
            } else {
                assert_eq!(x, SONAR_MAX_RANGE);
            }
        }
    }
}
