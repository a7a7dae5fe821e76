//! World and agents over Eclipse Zenoh: the world runs a router on its
//! endpoint (the swarm's rendezvous) and every side connects to it as a
//! client, a star of connections, one session per swarm.

use crate::SwarmError;
use crate::protocol::{WORLD, ctl_swarm};
use armyant_core::AgentId;
use armyant_scenario::family::dlcs::DlcsConfig;
pub use armyant_transport::zenoh::ZenohRouter;
use armyant_transport::zenoh::{ZenohMode, ZenohOptions, ZenohTransport};
use std::time::{Duration, Instant};

/// A client session of `id` on `swarm`, connected to `endpoint`
/// (e.g. `tcp/127.0.0.1:7447`).
pub fn client(swarm: &str, id: AgentId, endpoint: &str) -> Result<ZenohTransport, SwarmError> {
    let opts = ZenohOptions {
        mode: ZenohMode::Client,
        ..ZenohOptions::peer(swarm, &[], &[endpoint.to_string()])
    };
    Ok(ZenohTransport::open(id, &opts)?)
}

/// [`client`], retried until `patience` runs out: an agent may start
/// before its world listens.
pub fn client_patient(
    swarm: &str,
    id: AgentId,
    endpoint: &str,
    patience: Duration,
) -> Result<ZenohTransport, SwarmError> {
    let end = Instant::now() + patience;
    loop {
        match client(swarm, id, endpoint) {
            Ok(t) => return Ok(t),
            Err(e) if Instant::now() >= end => return Err(e),
            Err(_) => std::thread::sleep(Duration::from_millis(100)),
        }
    }
}

/// Agent `id`'s transports, `(DLCS swarm, control swarm)`, connected to
/// the world at `endpoint`, each retried for up to `patience`.
pub fn agent_transports(
    config: &DlcsConfig,
    id: usize,
    endpoint: &str,
    patience: Duration,
) -> Result<(ZenohTransport, ZenohTransport), SwarmError> {
    let id = AgentId(id as u32);
    let net = client_patient(&config.swarm, id, endpoint, patience)?;
    let ctl = client_patient(&ctl_swarm(config), id, endpoint, patience)?;
    Ok((net, ctl))
}

/// The world's router listening on `endpoint`, and its control-swarm
/// transport connected to it, retried for up to `patience` (others may be
/// holding the router's pending connections: idle or hostile clients at
/// the start must not stop the world). Keep the router until the agents
/// have read `End`.
pub fn world_transport(
    config: &DlcsConfig,
    endpoint: &str,
    patience: Duration,
) -> Result<(ZenohRouter, ZenohTransport), SwarmError> {
    let router = ZenohRouter::start(&[endpoint.to_string()])?;
    let ctl = client_patient(&ctl_swarm(config), WORLD, endpoint, patience)?;
    Ok((router, ctl))
}
