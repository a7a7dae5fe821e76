//! The ROS 2 messages armyant speaks, as plain structs with their CDR
//! encoding and their RIHS01 type hashes.
//!
//! Field names and order are those of the ROS 2 Jazzy message definitions
//! (`geometry_msgs/msg/Twist`, `sensor_msgs/msg/LaserScan`,
//! `sensor_msgs/msg/Range`, `nav_msgs/msg/Odometry`), so their JSON form
//! (serde) is the message's own. The hashes are the REP-2016 `RIHS01_…`
//! strings that rmw_zenoh puts in every data key; they are checked against
//! the `rosbags` package's own computation in `python/tests/test_ros_wire.py`.

use crate::cdr::{CdrError, CdrReader, CdrWriter};
use serde::{Deserialize, Serialize};

/// A value with a CDR form of its own: the primitives, strings,
/// `float32[]` and the structures the messages are made of.
trait Cdr: Sized {
    fn put(&self, w: &mut CdrWriter);
    fn get(r: &mut CdrReader<'_>) -> Result<Self, CdrError>;
}

macro_rules! cdr_primitive {
    ($($t:ident)*) => {
        $(impl Cdr for $t {
            fn put(&self, w: &mut CdrWriter) {
                w.$t(*self);
            }
            fn get(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
                r.$t()
            }
        })*
    };
}

cdr_primitive!(i32 u32 f32 f64);

impl Cdr for String {
    fn put(&self, w: &mut CdrWriter) {
        w.string(self);
    }
    fn get(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        r.string()
    }
}

impl Cdr for Vec<f32> {
    fn put(&self, w: &mut CdrWriter) {
        w.f32_seq(self);
    }
    fn get(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        r.f32_seq()
    }
}

/// A structure whose fields are written and read in declaration order.
macro_rules! cdr_struct {
    ($t:ident { $($field:ident),* $(,)? }) => {
        impl Cdr for $t {
            fn put(&self, w: &mut CdrWriter) {
                $(self.$field.put(w);)*
            }
            fn get(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
                Ok($t {
                    $($field: Cdr::get(r)?,)*
                })
            }
        }
    };
}

/// `impl RosMessage` for `$t` of ROS package `$pkg` with the RIHS01 hash
/// `$hash`: its ROS and DDS names, and its CDR form (`write` and `read`:
/// the fields in declaration order, or the ones given).
macro_rules! ros_message {
    ($t:ident in $pkg:literal, $hash:literal) => {
        ros_message!($t in $pkg, $hash, {
            fn write(&self, w: &mut CdrWriter) {
                self.put(w);
            }

            fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
                Self::get(r)
            }
        });
    };
    ($t:ident in $pkg:literal, $hash:literal, { $($body:tt)* }) => {
        impl RosMessage for $t {
            const ROS_TYPE: &'static str = concat!($pkg, "/msg/", stringify!($t));
            const DDS_TYPE: &'static str = concat!($pkg, "::msg::dds_::", stringify!($t), "_");
            const TYPE_HASH: &'static str = $hash;

            $($body)*
        }
    };
}

/// A ROS 2 message type with a CDR form.
pub trait RosMessage: Sized {
    /// The ROS type name, e.g. `geometry_msgs/msg/Twist`.
    const ROS_TYPE: &'static str;
    /// The DDS type name used in rmw_zenoh keys, e.g. `geometry_msgs::msg::dds_::Twist_`.
    const DDS_TYPE: &'static str;
    /// The RIHS01 type hash (ROS 2 Jazzy definitions).
    const TYPE_HASH: &'static str;

    /// Appends the fields.
    fn write(&self, w: &mut CdrWriter);

    /// Reads the fields.
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError>;

    /// The whole payload, little-endian CDR with its header.
    fn encode(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        self.write(&mut w);
        w.finish()
    }

    /// Decodes a whole payload; trailing bytes beyond padding are an error.
    fn decode(bytes: &[u8]) -> Result<Self, CdrError> {
        let mut r = CdrReader::new(bytes)?;
        let m = Self::read(&mut r)?;
        r.finish()?;
        Ok(m)
    }
}

/// `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, `[0, 10⁹)`.
    pub nanosec: u32,
}

impl Time {
    /// A time from seconds (negative and non-finite values give zero).
    pub fn from_secs_f64(t: f64) -> Time {
        if !t.is_finite() || t <= 0.0 {
            return Time::default();
        }
        let sec = t.floor();
        let nanosec = ((t - sec) * 1e9).round().min(999_999_999.0) as u32;
        Time {
            sec: sec.min(i32::MAX as f64) as i32,
            nanosec,
        }
    }

    /// The time in seconds.
    pub fn as_secs_f64(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }
}

cdr_struct!(Time { sec, nanosec });

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Acquisition time.
    pub stamp: Time,
    /// Coordinate frame.
    pub frame_id: String,
}

cdr_struct!(Header { stamp, frame_id });

/// `geometry_msgs/msg/Vector3`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

cdr_struct!(Vector3 { x, y, z });

/// `geometry_msgs/msg/Twist`: velocity in the robot's frame (`base_link`:
/// x forward, z up), m/s and rad/s (REP 103).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity (m/s).
    pub linear: Vector3,
    /// Angular velocity (rad/s).
    pub angular: Vector3,
}

impl Twist {
    /// A planar command: forward speed (m/s) and turn rate (rad/s, CCW positive).
    pub fn planar(forward: f64, turn: f64) -> Twist {
        Twist {
            linear: Vector3 {
                x: forward,
                ..Vector3::default()
            },
            angular: Vector3 {
                z: turn,
                ..Vector3::default()
            },
        }
    }

    /// True when every component is exactly zero.
    pub fn is_zero(&self) -> bool {
        *self == Twist::default()
    }
}

cdr_struct!(Twist { linear, angular });

ros_message!(Twist in "geometry_msgs", "RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a");

/// `sensor_msgs/msg/LaserScan`: ranges (m) at angles
/// `angle_min + i · angle_increment` (rad, CCW from the scanner's x axis).
/// A range outside `[range_min, range_max]` (or not finite) is no return
/// (REP 117: `+∞` nothing within range, `NaN` invalid).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LaserScan {
    /// Header (stamp of the first ray, scanner frame).
    pub header: Header,
    /// Angle of the first ray (rad).
    pub angle_min: f32,
    /// Angle of the last ray (rad).
    pub angle_max: f32,
    /// Angle between rays (rad).
    pub angle_increment: f32,
    /// Time between rays (s).
    pub time_increment: f32,
    /// Time between scans (s).
    pub scan_time: f32,
    /// Shortest valid range (m).
    pub range_min: f32,
    /// Longest valid range (m).
    pub range_max: f32,
    /// Ranges (m).
    pub ranges: Vec<f32>,
    /// Intensities (device units), possibly empty.
    pub intensities: Vec<f32>,
}

cdr_struct!(LaserScan {
    header,
    angle_min,
    angle_max,
    angle_increment,
    time_increment,
    scan_time,
    range_min,
    range_max,
    ranges,
    intensities,
});

ros_message!(LaserScan in "sensor_msgs", "RIHS01_64c191398013af96509d518dac71d5164f9382553fce5c1f8cca5be7924bd828");

/// `sensor_msgs/msg/Range`: one ultrasound or infrared range (m).
/// `variance` is new in Jazzy; a Humble payload (without it) decodes with
/// `variance = 0`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Range {
    /// Header (stamp, sensor frame).
    pub header: Header,
    /// 0 ultrasound, 1 infrared.
    pub radiation_type: u8,
    /// Arc of the beam (rad).
    pub field_of_view: f32,
    /// Shortest range (m).
    pub min_range: f32,
    /// Longest range (m).
    pub max_range: f32,
    /// The range (m); `+∞` nothing within `max_range`.
    pub range: f32,
    /// Variance of the range (m²), 0 when unknown.
    pub variance: f32,
}

impl Range {
    /// `radiation_type` of an ultrasound sensor.
    pub const ULTRASOUND: u8 = 0;
    /// `radiation_type` of an infrared sensor.
    pub const INFRARED: u8 = 1;
}

ros_message!(Range in "sensor_msgs", "RIHS01_b42b62562e93cbfe9d42b82fe5994dfa3d63d7d5c90a317981703f7388adff3a", {
    fn write(&self, w: &mut CdrWriter) {
        self.header.put(w);
        w.u8(self.radiation_type);
        for v in [
            self.field_of_view,
            self.min_range,
            self.max_range,
            self.range,
            self.variance,
        ] {
            w.f32(v);
        }
    }

    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        // Fields are read in the order written; a Humble payload ends
        // before `variance`, which then reads as 0.
        Ok(Range {
            header: Header::get(r)?,
            radiation_type: r.u8()?,
            field_of_view: r.f32()?,
            min_range: r.f32()?,
            max_range: r.f32()?,
            range: r.f32()?,
            variance: if r.remaining() >= 4 { r.f32()? } else { 0.0 },
        })
    }
});

/// `geometry_msgs/msg/Point`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// z (m).
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    /// The identity rotation (the ROS default, `w = 1`).
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl Quaternion {
    /// A rotation of `yaw` rad about z.
    pub fn from_yaw(yaw: f64) -> Quaternion {
        let (s, c) = (0.5 * yaw).sin_cos();
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }

    /// The rotation's yaw about z (rad, in `(−π, π]`).
    pub fn yaw(&self) -> f64 {
        let siny = 2.0 * (self.w * self.z + self.x * self.y);
        let cosy = 1.0 - 2.0 * (self.y * self.y + self.z * self.z);
        siny.atan2(cosy)
    }
}

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position (m).
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

cdr_struct!(Point { x, y, z });
cdr_struct!(Quaternion { x, y, z, w });
cdr_struct!(Pose {
    position,
    orientation,
});

/// `geometry_msgs/msg/PoseWithCovariance`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Row-major 6×6 covariance (x, y, z, rot x, rot y, rot z).
    pub covariance: Vec<f64>,
}

impl Default for PoseWithCovariance {
    fn default() -> Self {
        Self {
            pose: Pose::default(),
            covariance: vec![0.0; 36],
        }
    }
}

/// `geometry_msgs/msg/TwistWithCovariance`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Row-major 6×6 covariance.
    pub covariance: Vec<f64>,
}

impl Default for TwistWithCovariance {
    fn default() -> Self {
        Self {
            twist: Twist::default(),
            covariance: vec![0.0; 36],
        }
    }
}

/// `nav_msgs/msg/Odometry`: the pose in `header.frame_id` (`odom`), the
/// twist in `child_frame_id` (`base_link`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    /// Header (stamp, `odom`).
    pub header: Header,
    /// The body frame (`base_link`).
    pub child_frame_id: String,
    /// Pose in the odometry frame.
    pub pose: PoseWithCovariance,
    /// Velocity in the body frame.
    pub twist: TwistWithCovariance,
}

impl Odometry {
    /// True when the pose is usable: finite position and a finite,
    /// non-zero orientation quaternion.
    pub fn pose_is_finite(&self) -> bool {
        let p = self.pose.pose.position;
        let q = self.pose.pose.orientation;
        let all = [p.x, p.y, p.z, q.x, q.y, q.z, q.w];
        all.iter().all(|v| v.is_finite()) && (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) > 0.0
    }
}

fn write_cov(w: &mut CdrWriter, c: &[f64]) {
    // A fixed float64[36]: exactly 36 elements, no count.
    for i in 0..36 {
        w.f64(c.get(i).copied().unwrap_or(0.0));
    }
}

fn read_cov(r: &mut CdrReader<'_>) -> Result<Vec<f64>, CdrError> {
    (0..36).map(|_| r.f64()).collect()
}

ros_message!(Odometry in "nav_msgs", "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0", {
    fn write(&self, w: &mut CdrWriter) {
        self.header.put(w);
        w.string(&self.child_frame_id);
        self.pose.pose.put(w);
        write_cov(w, &self.pose.covariance);
        self.twist.twist.put(w);
        write_cov(w, &self.twist.covariance);
    }

    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Odometry {
            header: Header::get(r)?,
            child_frame_id: r.string()?,
            pose: PoseWithCovariance {
                pose: Pose::get(r)?,
                covariance: read_cov(r)?,
            },
            twist: TwistWithCovariance {
                twist: Twist::get(r)?,
                covariance: read_cov(r)?,
            },
        })
    }
});

/// The most pixels an [`Image`] may have (`width · height`): 4096 × 4096.
/// A larger header is refused before its data is read.
pub const MAX_IMAGE_PIXELS: u64 = 4096 * 4096;

/// `sensor_msgs/msg/Image`: an uncompressed image, row-major, row 0 at
/// the top, `step` bytes per row.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Image {
    /// Header (acquisition time, camera optical frame).
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Pixel encoding (`mono8`, `mono16`, `rgb8`, `bgr8`, …).
    pub encoding: String,
    /// 1 when multi-byte pixels are big-endian.
    pub is_bigendian: u8,
    /// Bytes per row.
    pub step: u32,
    /// `step · height` bytes.
    pub data: Vec<u8>,
}

/// Why an [`Image`] cannot be read as brightness.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ImageError {
    /// An encoding other than `mono8`, `mono16`, `rgb8`, `bgr8`.
    #[error("image encoding `{0}` is not mono8, mono16, rgb8 or bgr8")]
    Encoding(String),
    /// No pixels, or more than [`MAX_IMAGE_PIXELS`].
    #[error("image of {width} × {height} pixels (want 1 to {MAX_IMAGE_PIXELS})")]
    Size {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
    },
    /// `step` too short for the row, or `data` not `step · height` bytes.
    #[error(
        "image rows of {step} bytes and {len} data bytes do not hold {width} × {height} {encoding} pixels"
    )]
    Layout {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
        /// Bytes per row.
        step: u32,
        /// Data bytes.
        len: usize,
        /// Encoding.
        encoding: String,
    },
}

impl Image {
    /// A `mono8` image of `width × height` from row-major bytes.
    pub fn mono8(header: Header, width: u32, height: u32, data: Vec<u8>) -> Image {
        Image {
            header,
            height,
            width,
            encoding: "mono8".into(),
            is_bigendian: 0,
            step: width,
            data,
        }
    }

    /// Bytes per pixel of a readable encoding.
    fn bytes_per_pixel(&self) -> Result<usize, ImageError> {
        match self.encoding.as_str() {
            "mono8" => Ok(1),
            "mono16" => Ok(2),
            "rgb8" | "bgr8" => Ok(3),
            other => Err(ImageError::Encoding(other.to_string())),
        }
    }

    /// The brightness of every pixel, 0–255, row-major (`width · height`):
    /// `mono8` as is, `mono16` its high byte, `rgb8`/`bgr8` the luma
    /// `(299 R + 587 G + 114 B) / 1000` (ITU-R BT.601), rounded down.
    pub fn gray8(&self) -> Result<Vec<u8>, ImageError> {
        let bpp = self.bytes_per_pixel()?;
        let (w, h) = (self.width as usize, self.height as usize);
        if w == 0 || h == 0 || (w as u64) * (h as u64) > MAX_IMAGE_PIXELS {
            return Err(ImageError::Size {
                width: self.width,
                height: self.height,
            });
        }
        let step = self.step as usize;
        if step < w * bpp || Some(self.data.len()) != step.checked_mul(h) {
            return Err(ImageError::Layout {
                width: self.width,
                height: self.height,
                step: self.step,
                len: self.data.len(),
                encoding: self.encoding.clone(),
            });
        }
        let mut out = Vec::with_capacity(w * h);
        for row in self.data.chunks_exact(step) {
            for px in row[..w * bpp].chunks_exact(bpp) {
                out.push(match (self.encoding.as_str(), px) {
                    ("mono16", &[a, b]) => {
                        if self.is_bigendian != 0 {
                            a
                        } else {
                            b
                        }
                    }
                    ("rgb8", &[r, g, b]) | ("bgr8", &[b, g, r]) => {
                        ((299 * r as u32 + 587 * g as u32 + 114 * b as u32) / 1000) as u8
                    }
                    (_, p) => p[0],
                });
            }
        }
        Ok(out)
    }
}

ros_message!(Image in "sensor_msgs", "RIHS01_d31d41a9a4c4bc8eae9be757b0beed306564f7526c88ea6a4588fb9582527d47", {
    fn write(&self, w: &mut CdrWriter) {
        self.header.put(w);
        w.u32(self.height);
        w.u32(self.width);
        w.string(&self.encoding);
        w.u8(self.is_bigendian);
        w.u32(self.step);
        w.u8_seq(&self.data);
    }

    /// Refuses more than [`MAX_IMAGE_PIXELS`] pixels, or a data sequence
    /// longer than the payload, before allocating it.
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        let header = Header::get(r)?;
        let height = r.u32()?;
        let width = r.u32()?;
        if (width as u64) * (height as u64) > MAX_IMAGE_PIXELS {
            return Err(CdrError::TooLarge {
                what: "sensor_msgs/msg/Image",
                size: (width as u64) * (height as u64),
                max: MAX_IMAGE_PIXELS,
            });
        }
        Ok(Image {
            header,
            height,
            width,
            encoding: r.string()?,
            is_bigendian: r.u8()?,
            step: r.u32()?,
            data: r.u8_seq()?,
        })
    }
});

/// The message types by short name, for the CLI (`Twist`, `LaserScan`,
/// `Range`, `Odometry`, `Image`).
pub const TYPES: [(&str, &str, &str); 5] = [
    ("Twist", Twist::ROS_TYPE, Twist::TYPE_HASH),
    ("LaserScan", LaserScan::ROS_TYPE, LaserScan::TYPE_HASH),
    ("Range", Range::ROS_TYPE, Range::TYPE_HASH),
    ("Odometry", Odometry::ROS_TYPE, Odometry::TYPE_HASH),
    ("Image", Image::ROS_TYPE, Image::TYPE_HASH),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twist_is_52_bytes_in_field_order() {
        let b = Twist::planar(0.2, 0.5).encode();
        assert_eq!(b.len(), 52);
        assert_eq!(&b[..4], &[0, 1, 0, 0]);
        assert_eq!(&b[4..12], &0.2f64.to_le_bytes());
        assert!(b[12..44].iter().all(|&x| x == 0));
        assert_eq!(&b[44..], &0.5f64.to_le_bytes());
        assert_eq!(Twist::decode(&b).unwrap(), Twist::planar(0.2, 0.5));
    }

    #[test]
    fn every_message_round_trips() {
        let scan = LaserScan {
            header: Header {
                stamp: Time { sec: 3, nanosec: 7 },
                frame_id: "base_scan".into(),
            },
            angle_min: -1.0,
            angle_max: 1.0,
            angle_increment: 0.5,
            range_max: 3.5,
            ranges: vec![1.0, f32::INFINITY, 0.25, 2.0, 3.0],
            ..LaserScan::default()
        };
        assert_eq!(LaserScan::decode(&scan.encode()).unwrap(), scan);
        let range = Range {
            header: Header::default(),
            radiation_type: Range::ULTRASOUND,
            field_of_view: 0.35,
            min_range: 0.1,
            max_range: 4.0,
            range: 1.5,
            variance: 0.01,
        };
        assert_eq!(Range::decode(&range.encode()).unwrap(), range);
        let mut odom = Odometry {
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        odom.pose.pose.position.x = 1.25;
        odom.pose.pose.orientation = Quaternion::from_yaw(0.3);
        odom.twist.covariance[35] = 0.5;
        assert_eq!(Odometry::decode(&odom.encode()).unwrap(), odom);
    }

    #[test]
    fn a_humble_range_without_variance_decodes() {
        let full = Range {
            range: 2.0,
            ..Range::default()
        }
        .encode();
        let humble = &full[..full.len() - 4];
        assert_eq!(Range::decode(humble).unwrap().range, 2.0);
    }

    #[test]
    fn every_truncation_of_a_scan_is_an_error() {
        let scan = LaserScan {
            ranges: vec![1.0; 8],
            intensities: vec![2.0; 8],
            ..LaserScan::default()
        }
        .encode();
        for n in 0..scan.len() {
            assert!(LaserScan::decode(&scan[..n]).is_err(), "prefix of {n}");
        }
    }

    #[test]
    fn an_image_round_trips_and_every_truncation_is_an_error() {
        let img = Image::mono8(
            Header {
                stamp: Time { sec: 1, nanosec: 2 },
                frame_id: "cam".into(),
            },
            3,
            2,
            vec![0, 1, 2, 3, 4, 5],
        );
        let b = img.encode();
        assert_eq!(Image::decode(&b).unwrap(), img);
        assert_eq!(img.gray8().unwrap(), vec![0, 1, 2, 3, 4, 5]);
        for n in 0..b.len() {
            assert!(Image::decode(&b[..n]).is_err(), "prefix of {n}");
        }
    }

    #[test]
    fn an_oversized_or_inconsistent_image_is_refused() {
        let mut huge = Image::mono8(Header::default(), 1, 1, vec![7]);
        huge.width = 70_000;
        huge.height = 70_000;
        assert!(matches!(
            Image::decode(&huge.encode()),
            Err(CdrError::TooLarge { .. })
        ));
        let mut short = Image::mono8(Header::default(), 4, 4, vec![0; 15]);
        assert!(matches!(short.gray8(), Err(ImageError::Layout { .. })));
        short.data.push(0);
        short.step = 3;
        assert!(matches!(short.gray8(), Err(ImageError::Layout { .. })));
        let empty = Image::mono8(Header::default(), 0, 4, vec![]);
        assert!(matches!(empty.gray8(), Err(ImageError::Size { .. })));
    }

    #[test]
    fn a_nan_pose_is_not_usable() {
        let mut o = Odometry::default();
        assert!(o.pose_is_finite());
        o.pose.pose.position.x = f64::NAN;
        assert!(!o.pose_is_finite());
        let mut z = Odometry::default();
        z.pose.pose.orientation.w = 0.0;
        assert!(!z.pose_is_finite());
    }

    #[test]
    fn yaw_survives_the_quaternion() {
        for yaw in [-3.0, -1.0, 0.0, 0.7, 3.1] {
            assert!((Quaternion::from_yaw(yaw).yaw() - yaw).abs() < 1e-12);
        }
    }
}
