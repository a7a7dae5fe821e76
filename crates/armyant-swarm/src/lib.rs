//! # armyant-swarm
//!
//! The DLCS animat as separate agents (SPEC §3 "Transport" (b)): a *world*
//! that owns the multi-agent animat and one *agent* per robot, each a
//! `DlcsAgent`, in lock step over any [`Transport`] — Zenoh between
//! processes (`armyant world` / `armyant agent`, `armyant run --processes`;
//! feature `zenoh`, module `zenoh`) or the in-process [`LocalBus`](armyant_transport::LocalBus),
//! one thread per agent ([`local::run_local`]).
//!
//! Two swarms carry the traffic: the DLCS swarm (`<swarm>`), where the
//! agents' classifier messages go to each other directly, and the control
//! swarm (`<swarm>-ctl`, [`protocol::ctl_swarm`]), where the world drives
//! the agents ([`protocol::Ctl`]). Both are HMAC-authenticated with the
//! swarm key. There is no default key: in one process
//! ([`local::run_local`]) a run without a configured key draws a random one
//! of its own; `armyant run --processes` does the same and hands it to its
//! children on their standard input; `armyant world` and `armyant agent`
//! across hosts refuse to start without one.
//!
//! One time step `t`, for every agent still in its trial:
//! 1. world → agent `Sync { expected }`: the agent receives until its
//!    channel has accepted `expected` messages — every message the others
//!    sent up to step `t − 1` — and answers `Ready`;
//! 2. world → agent `Act { sensors }`: the agent runs its DLCS cycle
//!    (without receiving again) and answers `Action { wheels, sent }`,
//!    saying where its messages went;
//! 3. the world moves the robots in agent order and sends each `Reward`.
//!
//! So every agent sees exactly the messages it would see on a perfect
//! in-process bus, and the run reproduces the `dlcs` mode of the `[dlcs]`
//! family (`armyant_experiment::family::dlcs`) for the same scenario and
//! seed: [`report::mode_run`] turns the world's and the agents' reports
//! into that mode's [`ModeRun`](armyant_experiment::family::dlcs::ModeRun).
//! An agent that does not answer within
//! [`WorldOptions::agent_timeout`](world::WorldOptions) is marked gone: its
//! robot stands still and the others go on; when a new agent for that id
//! says `Hello` it rejoins at the next step (with its initial rules: the
//! old one's learning is lost), from a new epoch so its messages are not
//! mistaken for replays.
//!
//! Nothing here prints or exits: the world reports what happens as
//! [`world::WorldEvent`]s, both sides return their reports, and every
//! failure is a [`SwarmError`].
#![warn(missing_docs)]

pub mod agent;
pub mod local;
pub mod protocol;
pub mod report;
pub mod world;
#[cfg(feature = "zenoh")]
pub mod zenoh;

pub use agent::{AgentOptions, run_agent};
pub use local::run_local;
pub use report::{Absence, AgentReport, PathReport, TrialReport, WorldReport, mode_run};
pub use world::{WorldEvent, WorldOptions, run_world};

use armyant_transport::{EncodeError, TransportError};

/// Which repetition of which run seed a world or an agent plays: its
/// random streams are [`armyant_experiment::family::dlcs::rep_streams`]`(seed, rep)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Repetition {
    /// The run seed.
    pub seed: u64,
    /// The repetition.
    pub rep: usize,
}

/// Why a world or an agent stopped.
#[derive(Debug, thiserror::Error)]
pub enum SwarmError {
    /// The agent id is not one of the scenario's agents.
    #[error("--id {id} but the scenario has {agents} agents")]
    NoSuchAgent {
        /// The id asked for.
        id: usize,
        /// Agents in the scenario.
        agents: usize,
    },
    /// The world or an agent could not be built.
    #[error(transparent)]
    Experiment(#[from] armyant_experiment::ExperimentError),
    /// A control message could not be sent.
    #[error(transparent)]
    Encode(#[from] EncodeError),
    /// The transport failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// The agent heard nothing from the world for too long.
    #[error("agent {0}: the world is silent")]
    WorldSilent(usize),
    /// Agents that had not said hello when the join time ran out.
    #[error("agents {0:?} did not join in time")]
    JoinTimeout(Vec<usize>),
    /// An agent was marked gone in a run that needs every agent.
    #[error("seed repetition {rep}: agent {agent} gone")]
    AgentGone {
        /// Repetition.
        rep: usize,
        /// The agent.
        agent: usize,
    },
    /// A report lacks something or does not parse.
    #[error("seed repetition {rep}: {what}")]
    BadReport {
        /// Repetition.
        rep: usize,
        /// What is wrong.
        what: String,
    },
    /// An agent thread of an in-process run panicked.
    #[error("agent thread {0} panicked")]
    Panicked(usize),
}

/// Microseconds since the Unix epoch: a start's epoch for its channels
/// (it must grow from one start of an agent to the next).
pub fn clock_epoch() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_micros() as u64)
        .unwrap_or(0)
}
