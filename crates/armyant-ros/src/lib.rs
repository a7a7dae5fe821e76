//! ROS 2 over Zenoh for armyant, without a ROS install.
//!
//! A trained armyant controller drives a ROS 2 robot, and the armyant
//! simulator stands in for one, by speaking rmw_zenoh's conventions
//! directly (or zenoh-bridge-ros2dds's plain keys):
//!
//! - [`cdr`]: the CDR payload format (XCDR1), written little-endian, read
//!   either way, never panicking on hostile input;
//! - [`msg`]: `Twist`, `LaserScan`, `Range`, `Odometry`, `Image` and their RIHS01
//!   type hashes;
//! - [`keys`]: data keys and liveliness tokens;
//! - [`attachment`]: the 33-byte attachment on every rmw_zenoh sample;
//! - [`node`]: a Zenoh session as a ROS node (publishers, subscriptions);
//! - [`animat`]: the SPIE animat's sensors read from a laser scan and
//!   odometry with the simulator's own detectors, its drive as a `Twist`,
//!   and the simulated animat as a ROS robot;
//! - [`cave`]: what the SSX fuzzy navigator and the cave's subsumption
//!   network read (the cave's acoustic fan, the goal), from a laser scan
//!   and odometry, and their synchro-drive command as a `Twist`;
//! - [`labmate`]: the Labmate's sonar fan read from a laser scan (or one
//!   `Range` per sonar) with the simulator's sonar ring, its jog-mode drive
//!   as a `Twist`, and the simulated Labmate as a ROS robot;
//! - [`course`]: the obstacle-course vehicles (CALVIN, BOB): camera
//!   `Image`s binarised into the network's images, one `Range` per sonar,
//!   Ackermann speed and steering as a `Twist`, and the simulated course;
//! - [`sim`]: what the simulated robots share (a body that publishes scans
//!   and odometry and obeys `Twist`s).
//!
//! The wire facts and their sources are in `docs/robots.md`.

#![warn(missing_docs)]

pub mod animat;
pub mod attachment;
pub mod cave;
pub mod cdr;
pub mod course;
pub mod drive;
pub mod keys;
pub mod labmate;
pub mod msg;
pub mod node;
pub mod sim;

pub use animat::{AnimatRobot, AnimatSim, ScanGrid, ScanView};
pub use attachment::{ATTACHMENT_LEN, Attachment, AttachmentError};
pub use cave::{CaveRobot, CaveSenses, CaveSim};
pub use cdr::{CdrError, CdrReader, CdrWriter};
pub use course::{Cameras, CourseSim};
pub use drive::{Control, Drive, DriveError, DriveOptions, Event, Reading, Summary};
pub use keys::{KeyStyle, NodeIdentity};
pub use labmate::{LabmateRobot, LabmateSim};
pub use msg::{Image, LaserScan, Odometry, Range, RosMessage, Time, Twist};
pub use node::{NodeError, NodeOptions, Received, RosNode, RosPublisher, RosSubscriber};
pub use sim::{SimBody, SimRobot};
