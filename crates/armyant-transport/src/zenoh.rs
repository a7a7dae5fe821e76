//! [`ZenohTransport`]: the [`Transport`] over Eclipse Zenoh (SPEC §3
//! "Transport" (b)), for agents in separate processes and on separate
//! machines.
//!
//! Each endpoint opens one Zenoh session. Broadcasts are published on the
//! key `armyant/<swarm>/all`, frames for one agent on
//! `armyant/<swarm>/to/<id>`; an endpoint subscribes to both. Publications
//! use [`CongestionControl::Block`] and subscriptions a bounded FIFO
//! handler, so a slow receiver slows its senders down instead of losing
//! frames (a ring handler would drop them). Broadcasts never come back to
//! the publishing session.
//!
//! ## Embedded default: peers on explicit endpoints
//!
//! [`ZenohOptions::peer`] needs no separately started server: the session is
//! a Zenoh *peer*, listens on `tcp/127.0.0.1:PORT` (port 0 picks a free
//! one), connects to the endpoints given, and multicast scouting is off, so
//! nothing leaves the machine unless an endpoint says so. Gossip scouting
//! (on by default in Zenoh) lets peers that connect to one seed peer find
//! the others.
//!
//! ## Many machines: a router
//!
//! A full peer mesh grows as N² connections (41 peers opened about 1,300
//! TCP connections in a measurement; a router with 40 clients, 40). For
//! more than a handful of agents start one Zenoh router (`zenohd`, or any
//! process with a session in router mode) and make the agents *clients* of
//! it:
//!
//! ```text
//! # on the router host
//! zenohd --listen tcp/0.0.0.0:7447 --no-multicast-scouting
//! # every agent
//! ZenohOptions { mode: ZenohMode::Client, listen: vec![],
//!                connect: vec!["tcp/ROUTER_HOST:7447".into()], .. }
//! ```
//!
//! Across several machines, one router per host linked to the world's
//! ([`ZenohRouter::linked`], `armyant router --listen … --connect …`): each
//! host's agents are clients of their own router, and only the routers
//! cross between hosts.
//!
//! The swarm key (HMAC in [`crate::wire`]) still authenticates every
//! message end to end, whatever the routing; Zenoh's own TLS transport can
//! be added for confidentiality.

use crate::transport::{Transport, TransportError};
use armyant_core::AgentId;
use std::collections::HashMap;
use std::time::{Duration, Instant};
use zenoh::Wait;
use zenoh::handlers::{FifoChannel, FifoChannelHandler};
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::sample::{Locality, Sample};

/// A free TCP port on 127.0.0.1 (bound, then released): where a local
/// swarm, or a test, can listen.
pub fn free_local_port() -> std::io::Result<u16> {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
}

/// How a session takes part in the Zenoh network.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZenohMode {
    /// Talks to other peers directly (the embedded default).
    Peer,
    /// Talks only through a router it connects to.
    Client,
    /// Routes for the peers and clients connected to it (see [`ZenohRouter`]).
    Router,
}

/// Settings of one [`ZenohTransport`] endpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct ZenohOptions {
    /// The swarm's name, part of every key (letters, digits, `-`, `_`).
    pub swarm: String,
    /// Peer or client.
    pub mode: ZenohMode,
    /// Endpoints to listen on, e.g. `tcp/127.0.0.1:7447`.
    pub listen: Vec<String>,
    /// Endpoints to connect to.
    pub connect: Vec<String>,
    /// Multicast scouting (off in the embedded default).
    pub multicast_scouting: bool,
    /// Capacity of each subscription's FIFO, in frames.
    pub fifo_capacity: usize,
    /// Largest frame sent.
    pub max_frame: usize,
}

impl ZenohOptions {
    /// A peer listening on `listen` and connecting to `connect`, multicast
    /// scouting off.
    pub fn peer(swarm: &str, listen: &[String], connect: &[String]) -> ZenohOptions {
        ZenohOptions {
            swarm: swarm.to_string(),
            mode: ZenohMode::Peer,
            listen: listen.to_vec(),
            connect: connect.to_vec(),
            multicast_scouting: false,
            fifo_capacity: 16 * 1024,
            max_frame: crate::wire::DEFAULT_MAX_FRAME,
        }
    }

    fn config(&self) -> Result<zenoh::Config, TransportError> {
        let mut c = zenoh::Config::default();
        let json = |v: &[String]| serde_json_list(v);
        let mode = match self.mode {
            ZenohMode::Peer => "\"peer\"",
            ZenohMode::Client => "\"client\"",
            ZenohMode::Router => "\"router\"",
        };
        let set = |c: &mut zenoh::Config, k: &str, v: &str| {
            c.insert_json5(k, v)
                .map_err(|e| TransportError::Engine(format!("config {k}: {e}")))
        };
        set(&mut c, "mode", mode)?;
        set(&mut c, "listen/endpoints", &json(&self.listen))?;
        set(&mut c, "connect/endpoints", &json(&self.connect))?;
        set(
            &mut c,
            "scouting/multicast/enabled",
            if self.multicast_scouting {
                "true"
            } else {
                "false"
            },
        )?;
        Ok(c)
    }
}

/// A Zenoh router inside this process: the rendezvous of a swarm whose
/// agents connect as clients (a star: N connections for N agents). It
/// subscribes to nothing itself; it lives as long as this value.
pub struct ZenohRouter {
    session: zenoh::Session,
}

impl std::fmt::Debug for ZenohRouter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ZenohRouter").finish_non_exhaustive()
    }
}

impl ZenohRouter {
    /// Starts a router listening on `listen` (e.g. `tcp/127.0.0.1:7447`),
    /// multicast scouting off.
    pub fn start(listen: &[String]) -> Result<ZenohRouter, TransportError> {
        ZenohRouter::linked(listen, &[])
    }

    /// A router listening on `listen` that also connects to the routers at
    /// `connect`: one router per host, linked to the swarm's rendezvous
    /// router, so a host's agents (its clients) reach every other host
    /// through the routers, one connection per agent and one per link
    /// instead of a peer mesh's N².
    pub fn linked(listen: &[String], connect: &[String]) -> Result<ZenohRouter, TransportError> {
        let opts = ZenohOptions {
            mode: ZenohMode::Router,
            ..ZenohOptions::peer("router", listen, connect)
        };
        let session = zenoh::open(opts.config()?).wait().map_err(engine)?;
        Ok(ZenohRouter { session })
    }

    /// Routers this one is connected to.
    pub fn routers(&self) -> usize {
        self.session.info().routers_zid().wait().count()
    }

    /// Sessions connected to the router.
    pub fn connected(&self) -> usize {
        let info = self.session.info();
        info.peers_zid().wait().count() + info.routers_zid().wait().count()
    }
}

fn serde_json_list(v: &[String]) -> String {
    let items: Vec<String> = v
        .iter()
        .map(|s| format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\"")))
        .collect();
    format!("[{}]", items.join(","))
}

fn valid_swarm(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

fn engine(e: impl std::fmt::Display) -> TransportError {
    TransportError::Engine(e.to_string())
}

/// One agent's endpoint on Zenoh.
pub struct ZenohTransport {
    id: AgentId,
    prefix: String,
    max_frame: usize,
    session: zenoh::Session,
    all: Publisher<'static>,
    direct: HashMap<AgentId, Publisher<'static>>,
    sub_all: Subscriber<FifoChannelHandler<Sample>>,
    sub_me: Subscriber<FifoChannelHandler<Sample>>,
    turn: bool,
}

impl std::fmt::Debug for ZenohTransport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ZenohTransport")
            .field("id", &self.id)
            .field("prefix", &self.prefix)
            .finish_non_exhaustive()
    }
}

impl ZenohTransport {
    /// Opens a session for agent `id` and subscribes to its keys.
    pub fn open(id: AgentId, opts: &ZenohOptions) -> Result<ZenohTransport, TransportError> {
        if !valid_swarm(&opts.swarm) {
            return Err(TransportError::Engine(format!(
                "swarm name `{}` must be letters, digits, `-` or `_`",
                opts.swarm
            )));
        }
        let prefix = format!("armyant/{}", opts.swarm);
        let session = zenoh::open(opts.config()?).wait().map_err(engine)?;
        let cap = opts.fifo_capacity.max(1);
        let sub_all = session
            .declare_subscriber(format!("{prefix}/all"))
            .with(FifoChannel::new(cap))
            .wait()
            .map_err(engine)?;
        let sub_me = session
            .declare_subscriber(format!("{prefix}/to/{}", id.0))
            .with(FifoChannel::new(cap))
            .wait()
            .map_err(engine)?;
        let all = session
            .declare_publisher(format!("{prefix}/all"))
            .congestion_control(CongestionControl::Block)
            .allowed_destination(Locality::Remote)
            .wait()
            .map_err(engine)?;
        Ok(ZenohTransport {
            id,
            prefix,
            max_frame: opts.max_frame,
            session,
            all,
            direct: HashMap::new(),
            sub_all,
            sub_me,
            turn: false,
        })
    }

    /// Waits until at least `peers` other Zenoh sessions are connected, or
    /// `timeout` passes; true when they are.
    pub fn wait_for_peers(&self, peers: usize, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        loop {
            let n = self.connected_peers();
            if n >= peers {
                return true;
            }
            if Instant::now() >= end {
                return false;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Other sessions (peers and routers) this one is connected to (a
    /// client counts its router).
    pub fn connected_peers(&self) -> usize {
        let info = self.session.info();
        info.peers_zid().wait().count() + info.routers_zid().wait().count()
    }

    fn check(&self, len: usize) -> Result<(), TransportError> {
        if len > self.max_frame {
            return Err(TransportError::FrameTooLarge {
                len,
                max: self.max_frame,
            });
        }
        Ok(())
    }
}

impl Transport for ZenohTransport {
    fn local_id(&self) -> AgentId {
        self.id
    }

    fn broadcast(&mut self, frame: &[u8]) -> Result<(), TransportError> {
        self.check(frame.len())?;
        self.all.put(frame.to_vec()).wait().map_err(engine)
    }

    fn send_to(&mut self, to: AgentId, frame: &[u8]) -> Result<(), TransportError> {
        self.check(frame.len())?;
        if to == self.id {
            return Ok(());
        }
        if !self.direct.contains_key(&to) {
            let p = self
                .session
                .declare_publisher(format!("{}/to/{}", self.prefix, to.0))
                .congestion_control(CongestionControl::Block)
                .wait()
                .map_err(engine)?;
            self.direct.insert(to, p);
        }
        match self.direct.get(&to) {
            Some(p) => p.put(frame.to_vec()).wait().map_err(engine),
            None => Err(TransportError::Closed),
        }
    }

    fn try_recv(&mut self) -> Result<Option<Vec<u8>>, TransportError> {
        // Alternate between the two subscriptions so neither starves.
        self.turn = !self.turn;
        let (first, second) = if self.turn {
            (&self.sub_all, &self.sub_me)
        } else {
            (&self.sub_me, &self.sub_all)
        };
        for s in [first, second] {
            if let Some(sample) = s.try_recv().map_err(|_| TransportError::Closed)? {
                return Ok(Some(sample.payload().to_bytes().into_owned()));
            }
        }
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoint_lists_are_json() {
        assert_eq!(
            serde_json_list(&["tcp/127.0.0.1:1".into(), "a\"b".into()]),
            r#"["tcp/127.0.0.1:1","a\"b"]"#
        );
    }

    #[test]
    fn a_bad_swarm_name_is_refused() {
        let o = ZenohOptions::peer("a/b", &[], &[]);
        assert!(ZenohTransport::open(AgentId(0), &o).is_err());
    }
}
