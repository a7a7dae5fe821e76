//! `armyant ros …`: the ROS 2 wire format by hand — encode a message from
//! JSON to CDR hex, decode CDR hex to JSON, print the keys and type hashes.

use crate::CliError;
use anyhow::anyhow;
use armyant_ros::keys::{KeyStyle, data_key, qualified};
use armyant_ros::msg::{Image, LaserScan, Odometry, Range, RosMessage, Twist};
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// A message type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MsgType {
    /// geometry_msgs/msg/Twist
    Twist,
    /// sensor_msgs/msg/LaserScan
    LaserScan,
    /// sensor_msgs/msg/Range
    Range,
    /// nav_msgs/msg/Odometry
    Odometry,
    /// sensor_msgs/msg/Image
    Image,
}

/// `armyant ros …`.
#[derive(Debug, Subcommand)]
pub enum RosCommand {
    /// Encode a message given as JSON (ROS field names) to CDR, printed as hex.
    Encode(EncodeArgs),
    /// Decode a CDR payload given as hex, printed as JSON.
    Decode(DecodeArgs),
    /// Print each type's name, RIHS01 hash and data key.
    Keys(KeysArgs),
}

/// `armyant ros encode`.
#[derive(Debug, Args)]
pub struct EncodeArgs {
    /// The type.
    #[arg(value_enum)]
    pub r#type: MsgType,
    /// The message as JSON.
    pub json: String,
}

/// `armyant ros decode`.
#[derive(Debug, Args)]
pub struct DecodeArgs {
    /// The type.
    #[arg(value_enum)]
    pub r#type: MsgType,
    /// The payload as hex (with its 4-byte CDR header).
    pub hex: String,
}

/// `armyant ros keys`.
#[derive(Debug, Args)]
pub struct KeysArgs {
    /// ROS namespace.
    #[arg(long, default_value = "")]
    pub namespace: String,
    /// ROS domain id.
    #[arg(long, default_value_t = 0)]
    pub domain: u32,
    /// zenoh-bridge-ros2dds keys instead of rmw_zenoh's.
    #[arg(long, value_enum)]
    pub bridge: Option<super::robot::Bridge>,
}

fn bad(e: impl std::fmt::Display) -> CliError {
    CliError::BadInput(anyhow!("{e}"))
}

fn encode<M: RosMessage + DeserializeOwned>(json: &str) -> Result<String, CliError> {
    let m: M = serde_json::from_str(json).map_err(|e| bad(format!("{}: {e}", M::ROS_TYPE)))?;
    Ok(hex(&m.encode()))
}

fn decode<M: RosMessage + Serialize>(hexed: &str) -> Result<String, CliError> {
    let bytes = unhex(hexed)?;
    let m = M::decode(&bytes).map_err(|e| bad(format!("{}: {e}", M::ROS_TYPE)))?;
    serde_json::to_string(&m).map_err(|e| CliError::Failed(e.into()))
}

fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

fn unhex(s: &str) -> Result<Vec<u8>, CliError> {
    let s = s.trim();
    if !s.len().is_multiple_of(2) || !s.is_ascii() {
        return Err(bad("hex payload must be an even number of hex digits"));
    }
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).map_err(|_| bad("not hex")))
        .collect()
}

fn key_line<M: RosMessage>(style: KeyStyle, ns: &str, topic: &str) -> Result<String, CliError> {
    let name = qualified(ns, topic).ok_or_else(|| bad(format!("bad namespace `{ns}`")))?;
    Ok(format!(
        "{} {} {}",
        M::ROS_TYPE,
        M::TYPE_HASH,
        data_key::<M>(style, &name, true)
    ))
}

/// `armyant ros …`.
pub fn ros(c: RosCommand) -> Result<(), CliError> {
    let out = match c {
        RosCommand::Encode(a) => match a.r#type {
            MsgType::Twist => encode::<Twist>(&a.json)?,
            MsgType::LaserScan => encode::<LaserScan>(&a.json)?,
            MsgType::Range => encode::<Range>(&a.json)?,
            MsgType::Odometry => encode::<Odometry>(&a.json)?,
            MsgType::Image => encode::<Image>(&a.json)?,
        },
        RosCommand::Decode(a) => match a.r#type {
            MsgType::Twist => decode::<Twist>(&a.hex)?,
            MsgType::LaserScan => decode::<LaserScan>(&a.hex)?,
            MsgType::Range => decode::<Range>(&a.hex)?,
            MsgType::Odometry => decode::<Odometry>(&a.hex)?,
            MsgType::Image => decode::<Image>(&a.hex)?,
        },
        RosCommand::Keys(a) => {
            let style = match a.bridge {
                Some(_) => KeyStyle::DdsBridge,
                None => KeyStyle::Rmw { domain: a.domain },
            };
            [
                key_line::<Twist>(style, &a.namespace, "cmd_vel")?,
                key_line::<LaserScan>(style, &a.namespace, "scan")?,
                key_line::<Range>(style, &a.namespace, "range")?,
                key_line::<Odometry>(style, &a.namespace, "odom")?,
                key_line::<Image>(style, &a.namespace, "camera/left/image_raw")?,
            ]
            .join("\n")
        }
    };
    println!("{out}");
    Ok(())
}
