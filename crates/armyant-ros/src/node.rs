//! A ROS 2 node over Zenoh: one Zenoh session, publishers that attach
//! rmw_zenoh's 33-byte attachment and declare liveliness tokens, and
//! subscriptions that hand over raw samples (decoding is the caller's, so a
//! malformed sample is counted, never fatal).

use crate::attachment::{Attachment, GID_LEN};
use crate::keys::{Entity, KeyStyle, NodeIdentity, data_key, qualified};
use crate::msg::RosMessage;
use sha2::{Digest, Sha256};
use std::marker::PhantomData;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, TryRecvError};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};
use zenoh::Wait;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::sample::Sample;

/// Why the node failed.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// Zenoh refused a configuration, a declaration or a put.
    #[error("zenoh: {0}")]
    Zenoh(String),
    /// A namespace or topic that is not a valid ROS name.
    #[error("`{0}` is not a valid ROS topic or namespace (letters, digits, `_`, `/`)")]
    BadName(String),
    /// The session was closed.
    #[error("the zenoh session closed")]
    Closed,
}

fn zerr(e: impl std::fmt::Display) -> NodeError {
    NodeError::Zenoh(e.to_string())
}

/// How to reach the ROS graph.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeOptions {
    /// Endpoints to connect to, e.g. `tcp/192.168.1.20:7447` (the robot's
    /// `rmw_zenohd` router or a bridge).
    pub connect: Vec<String>,
    /// Endpoints to listen on (a simulated robot listens).
    pub listen: Vec<String>,
    /// Key convention.
    pub style: KeyStyle,
    /// ROS namespace (e.g. `robot1`; empty for none).
    pub namespace: String,
    /// Node name (for `ros2 node list`).
    pub name: String,
}

/// An open node.
pub struct RosNode {
    session: zenoh::Session,
    style: KeyStyle,
    namespace: String,
    identity: NodeIdentity,
    tokens: Vec<LivelinessToken>,
    next_entity: u32,
}

impl std::fmt::Debug for RosNode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RosNode")
            .field("zid", &self.identity.zid)
            .field("style", &self.style)
            .finish()
    }
}

impl RosNode {
    /// Opens a Zenoh peer session (multicast scouting off, as rmw_zenoh's
    /// sessions) and, in the rmw_zenoh style, declares the node's
    /// liveliness token.
    pub fn open(opts: &NodeOptions) -> Result<RosNode, NodeError> {
        let namespace = opts.namespace.trim_matches('/').to_string();
        if !namespace.is_empty() && qualified(&namespace, "x").is_none() {
            return Err(NodeError::BadName(opts.namespace.clone()));
        }
        if qualified("", &opts.name).is_none() || opts.name.contains('/') {
            return Err(NodeError::BadName(opts.name.clone()));
        }
        let mut c = zenoh::Config::default();
        let list = |v: &[String]| serde_json_list(v);
        c.insert_json5("mode", "\"peer\"").map_err(zerr)?;
        c.insert_json5("connect/endpoints", &list(&opts.connect))
            .map_err(zerr)?;
        c.insert_json5("listen/endpoints", &list(&opts.listen))
            .map_err(zerr)?;
        c.insert_json5("scouting/multicast/enabled", "false")
            .map_err(zerr)?;
        let session = zenoh::open(c).wait().map_err(zerr)?;
        let domain = match opts.style {
            KeyStyle::Rmw { domain } => domain,
            KeyStyle::DdsBridge => 0,
        };
        let identity = NodeIdentity {
            domain,
            zid: session.zid().to_string(),
            node_id: 0,
            namespace: namespace.clone(),
            name: opts.name.clone(),
        };
        let mut node = RosNode {
            session,
            style: opts.style,
            namespace,
            identity,
            tokens: Vec::new(),
            next_entity: 1,
        };
        if matches!(node.style, KeyStyle::Rmw { .. }) {
            let t = node.identity.node_token();
            node.declare_token(t)?;
        }
        Ok(node)
    }

    fn declare_token(&mut self, key: String) -> Result<(), NodeError> {
        let token = self
            .session
            .liveliness()
            .declare_token(key)
            .wait()
            .map_err(zerr)?;
        self.tokens.push(token);
        Ok(())
    }

    fn topic(&self, topic: &str) -> Result<String, NodeError> {
        qualified(&self.namespace, topic).ok_or_else(|| NodeError::BadName(topic.to_string()))
    }

    /// The data key this node publishes `topic` on.
    pub fn publish_key<M: RosMessage>(&self, topic: &str) -> Result<String, NodeError> {
        Ok(data_key::<M>(self.style, &self.topic(topic)?, true))
    }

    /// The key expression this node subscribes `topic` with (`*` for the
    /// hash, so any distribution's hash matches).
    pub fn subscribe_key<M: RosMessage>(&self, topic: &str) -> Result<String, NodeError> {
        Ok(data_key::<M>(self.style, &self.topic(topic)?, false))
    }

    /// Declares a publisher of `M` on `topic` (relative to the namespace).
    pub fn publisher<M: RosMessage>(&mut self, topic: &str) -> Result<RosPublisher<M>, NodeError> {
        let name = self.topic(topic)?;
        let key = data_key::<M>(self.style, &name, true);
        let entity = self.next_entity;
        self.next_entity += 1;
        let publisher = self
            .session
            .declare_publisher(key.clone())
            .congestion_control(CongestionControl::Block)
            .wait()
            .map_err(zerr)?;
        let attach = matches!(self.style, KeyStyle::Rmw { .. });
        if attach {
            let t = self
                .identity
                .topic_token::<M>(entity, Entity::Publisher, &name);
            self.declare_token(t)?;
        }
        Ok(RosPublisher {
            publisher,
            key,
            attach,
            sequence: 0,
            gid: gid(&self.identity.zid, entity),
            _m: PhantomData,
        })
    }

    /// Subscribes to `M` on `topic`. Each sample is stamped with its
    /// arrival time in Zenoh's receive callback and queued (at most
    /// `capacity`; when full, the newest is dropped and counted).
    pub fn subscriber<M: RosMessage>(
        &mut self,
        topic: &str,
        capacity: usize,
    ) -> Result<RosSubscriber, NodeError> {
        let name = self.topic(topic)?;
        let key = data_key::<M>(self.style, &name, false);
        let entity = self.next_entity;
        self.next_entity += 1;
        let (tx, rx) = std::sync::mpsc::sync_channel(capacity.max(1));
        let dropped = Arc::new(AtomicU64::new(0));
        let overflow = Arc::clone(&dropped);
        let sub = self
            .session
            .declare_subscriber(key.clone())
            .callback(move |s: Sample| {
                if tx.try_send(received(s)).is_err() {
                    overflow.fetch_add(1, Ordering::Relaxed);
                }
            })
            .wait()
            .map_err(zerr)?;
        if matches!(self.style, KeyStyle::Rmw { .. }) {
            let t = self
                .identity
                .topic_token::<M>(entity, Entity::Subscription, &name);
            self.declare_token(t)?;
        }
        Ok(RosSubscriber {
            _sub: sub,
            rx,
            dropped,
            key,
        })
    }

    /// Other Zenoh sessions (peers and routers) connected to this one.
    pub fn connected(&self) -> usize {
        let info = self.session.info();
        info.peers_zid().wait().count() + info.routers_zid().wait().count()
    }

    /// The liveliness tokens declared so far.
    pub fn token_count(&self) -> usize {
        self.tokens.len()
    }
}

fn serde_json_list(v: &[String]) -> String {
    let quoted: Vec<String> = v
        .iter()
        .map(|s| format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\"")))
        .collect();
    format!("[{}]", quoted.join(","))
}

/// A publisher GID: 16 bytes of SHA-256 over the session id and entity id
/// (unique per publisher, stable within a session).
fn gid(zid: &str, entity: u32) -> [u8; GID_LEN] {
    let mut h = Sha256::new();
    h.update(zid.as_bytes());
    h.update(entity.to_le_bytes());
    let d = h.finalize();
    let mut out = [0u8; GID_LEN];
    out.copy_from_slice(&d[..GID_LEN]);
    out
}

fn now_ns() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos().min(i64::MAX as u128) as i64)
        .unwrap_or(0)
}

/// Publishes `M` on one key.
pub struct RosPublisher<M> {
    publisher: Publisher<'static>,
    key: String,
    attach: bool,
    sequence: i64,
    gid: [u8; GID_LEN],
    _m: PhantomData<fn(M)>,
}

impl<M> std::fmt::Debug for RosPublisher<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RosPublisher")
            .field("key", &self.key)
            .finish()
    }
}

impl<M: RosMessage> RosPublisher<M> {
    /// The key.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// Publishes one message (CDR), with the attachment in the rmw_zenoh style.
    pub fn publish(&mut self, msg: &M) -> Result<(), NodeError> {
        self.publish_bytes(msg.encode())
    }

    /// Publishes an already encoded payload.
    pub fn publish_bytes(&mut self, payload: Vec<u8>) -> Result<(), NodeError> {
        self.sequence += 1;
        let put = self.publisher.put(payload);
        let put = if self.attach {
            let a = Attachment {
                sequence_number: self.sequence,
                source_timestamp: now_ns(),
                source_gid: self.gid,
            };
            put.attachment(a.encode().to_vec())
        } else {
            put
        };
        put.wait().map_err(zerr)
    }
}

/// One received sample.
#[derive(Debug, Clone)]
pub struct Received {
    /// The payload (CDR, still to be decoded).
    pub payload: Vec<u8>,
    /// The attachment, if the sample had one.
    pub attachment: Option<Vec<u8>>,
    /// When it arrived (in Zenoh's receive callback).
    pub at: Instant,
}

fn received(s: Sample) -> Received {
    Received {
        payload: s.payload().to_bytes().into_owned(),
        attachment: s.attachment().map(|a| a.to_bytes().into_owned()),
        at: Instant::now(),
    }
}

/// A subscription's queue.
pub struct RosSubscriber {
    _sub: Subscriber<()>,
    rx: Receiver<Received>,
    dropped: Arc<AtomicU64>,
    key: String,
}

impl std::fmt::Debug for RosSubscriber {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RosSubscriber")
            .field("key", &self.key)
            .finish()
    }
}

impl RosSubscriber {
    /// The key expression.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// Samples dropped because the queue was full.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    /// The next queued sample, if any.
    pub fn try_recv(&self) -> Result<Option<Received>, NodeError> {
        match self.rx.try_recv() {
            Ok(r) => Ok(Some(r)),
            Err(TryRecvError::Empty) => Ok(None),
            Err(TryRecvError::Disconnected) => Err(NodeError::Closed),
        }
    }

    /// The next sample, waiting at most `timeout`.
    pub fn recv_timeout(&self, timeout: Duration) -> Result<Option<Received>, NodeError> {
        match self.rx.recv_timeout(timeout) {
            Ok(r) => Ok(Some(r)),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => Err(NodeError::Closed),
        }
    }

    /// Everything queued, oldest first.
    pub fn drain(&self) -> Result<Vec<Received>, NodeError> {
        let mut out = Vec::new();
        while let Some(r) = self.try_recv()? {
            out.push(r);
        }
        Ok(out)
    }
}
