//! Zenoh key expressions for ROS 2 topics: rmw_zenoh's (data keys and
//! liveliness tokens) and zenoh-bridge-ros2dds's.
//!
//! rmw_zenoh (Jazzy and later, `rmw_zenoh_cpp`):
//!
//! - data: `<domain>/<topic>/<dds type>/<RIHS01 hash>`, the fully qualified
//!   topic without its leading `/`, e.g.
//!   `0/robot1/scan/sensor_msgs::msg::dds_::LaserScan_/RIHS01_64c1…`;
//! - liveliness: `@ros2_lv/<domain>/<zid>/<node id>/<entity id>/<NN|MP|MS>/
//!   <enclave>/<namespace>/<node>[/<topic>/<dds type>/<hash>/<qos>]`, with
//!   every `/` inside a name replaced by `%` and an empty name written `%`.
//!
//! zenoh-bridge-ros2dds (a DDS robot, e.g. Humble): `<namespace>/<topic>`,
//! no type, no hash, no attachment.

use crate::msg::RosMessage;

/// Which convention the keys follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyStyle {
    /// rmw_zenoh: domain, type and hash in the key; attachment on every sample.
    Rmw {
        /// ROS domain id (`ROS_DOMAIN_ID`).
        domain: u32,
    },
    /// zenoh-bridge-ros2dds: plain `<namespace>/<topic>`, no attachment.
    DdsBridge,
}

/// A topic name relative to a namespace, as ROS resolves it: `cmd_vel` in
/// `robot1` is `/robot1/cmd_vel`; a topic starting with `/` is absolute.
/// Returns the name without leading or trailing `/`, or `None` when the
/// result is empty or holds a character a Zenoh key cannot
/// (`*`, `$`, `?`, `#`, whitespace) or an empty level (`a//b`).
pub fn qualified(namespace: &str, topic: &str) -> Option<String> {
    let topic = topic.trim_end_matches('/');
    let full = if topic.starts_with('/') {
        topic.trim_start_matches('/').to_string()
    } else {
        let ns = namespace.trim_matches('/');
        if ns.is_empty() {
            topic.to_string()
        } else {
            format!("{ns}/{topic}")
        }
    };
    let ok = !full.is_empty()
        && full.split('/').all(|level| {
            !level.is_empty()
                && level
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '~')
        });
    ok.then_some(full)
}

/// The data key of topic `name` (already [`qualified`]) for message `M`.
/// `hash = false` puts `*` in place of the hash (what a tolerant subscriber
/// declares, so a publisher of another distribution's hash still matches).
pub fn data_key<M: RosMessage>(style: KeyStyle, name: &str, hash: bool) -> String {
    match style {
        KeyStyle::Rmw { domain } => format!(
            "{domain}/{name}/{}/{}",
            M::DDS_TYPE,
            if hash { M::TYPE_HASH } else { "*" }
        ),
        KeyStyle::DdsBridge => name.to_string(),
    }
}

/// `/` → `%`, and an empty name → `%` (rmw_zenoh's name mangling in
/// liveliness tokens).
pub fn mangle(name: &str) -> String {
    if name.is_empty() {
        "%".to_string()
    } else {
        name.replace('/', "%")
    }
}

/// Kind of graph entity a liveliness token announces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entity {
    /// A node (`NN`).
    Node,
    /// A publisher (`MP`).
    Publisher,
    /// A subscription (`MS`).
    Subscription,
}

impl Entity {
    fn code(self) -> &'static str {
        match self {
            Entity::Node => "NN",
            Entity::Publisher => "MP",
            Entity::Subscription => "MS",
        }
    }
}

/// The QoS part of a liveliness token for the default profile (reliable,
/// volatile, keep last 10; empty fields mean the default), as rmw_zenoh
/// writes it: `<reliability>:<durability>:<history>,<depth>:<deadline>:<lifespan>:<liveliness>`.
pub const DEFAULT_QOS: &str = "::,10:,:,:,,";

/// Who a liveliness token belongs to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NodeIdentity {
    /// ROS domain id.
    pub domain: u32,
    /// The Zenoh session id, lower-case hex.
    pub zid: String,
    /// Node id within the session.
    pub node_id: u32,
    /// Namespace without leading `/` (empty: the root).
    pub namespace: String,
    /// Node name.
    pub name: String,
}

impl NodeIdentity {
    fn prefix(&self, entity_id: u32, entity: Entity) -> String {
        let ns = if self.namespace.is_empty() {
            "%".to_string()
        } else {
            mangle(&format!("/{}", self.namespace.trim_matches('/')))
        };
        format!(
            "@ros2_lv/{}/{}/{}/{entity_id}/{}/%/{ns}/{}",
            self.domain,
            self.zid,
            self.node_id,
            entity.code(),
            self.name
        )
    }

    /// The node's own token (entity id = node id).
    pub fn node_token(&self) -> String {
        self.prefix(self.node_id, Entity::Node)
    }

    /// A publisher's or subscription's token for topic `name` (qualified).
    pub fn topic_token<M: RosMessage>(&self, entity_id: u32, entity: Entity, name: &str) -> String {
        format!(
            "{}/{}/{}/{}/{DEFAULT_QOS}",
            self.prefix(entity_id, entity),
            mangle(&format!("/{name}")),
            M::DDS_TYPE,
            M::TYPE_HASH
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::{LaserScan, Twist};

    #[test]
    fn names_resolve_like_ros() {
        assert_eq!(qualified("", "cmd_vel").as_deref(), Some("cmd_vel"));
        assert_eq!(
            qualified("/robot1/", "scan").as_deref(),
            Some("robot1/scan")
        );
        assert_eq!(qualified("robot1", "/odom").as_deref(), Some("odom"));
        assert_eq!(qualified("a b", "scan"), None);
        assert_eq!(qualified("", "sc*n"), None);
        assert_eq!(qualified("a//b", "scan"), None);
        assert_eq!(qualified("", ""), None);
    }

    #[test]
    fn rmw_keys_carry_domain_type_and_hash() {
        let k = data_key::<Twist>(KeyStyle::Rmw { domain: 0 }, "cmd_vel", true);
        assert_eq!(
            k,
            "0/cmd_vel/geometry_msgs::msg::dds_::Twist_/RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a"
        );
        let k = data_key::<LaserScan>(KeyStyle::Rmw { domain: 3 }, "robot1/scan", false);
        assert_eq!(k, "3/robot1/scan/sensor_msgs::msg::dds_::LaserScan_/*");
        assert_eq!(
            data_key::<LaserScan>(KeyStyle::DdsBridge, "robot1/scan", true),
            "robot1/scan"
        );
    }

    #[test]
    fn liveliness_tokens_mangle_names() {
        let id = NodeIdentity {
            domain: 0,
            zid: "ab12".into(),
            node_id: 0,
            namespace: "robot1".into(),
            name: "armyant".into(),
        };
        assert_eq!(id.node_token(), "@ros2_lv/0/ab12/0/0/NN/%/%robot1/armyant");
        assert_eq!(
            id.topic_token::<Twist>(2, Entity::Publisher, "robot1/cmd_vel"),
            format!(
                "@ros2_lv/0/ab12/0/2/MP/%/%robot1/armyant/%robot1%cmd_vel/geometry_msgs::msg::dds_::Twist_/{}/::,10:,:,:,,",
                Twist::TYPE_HASH
            )
        );
        let root = NodeIdentity {
            namespace: String::new(),
            ..id
        };
        assert_eq!(root.node_token(), "@ros2_lv/0/ab12/0/0/NN/%/%/armyant");
    }
}
