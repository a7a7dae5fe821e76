//! The control messages between the world and its agents, and the control
//! swarm they travel on.

use armyant_core::{AgentId, Real};
use armyant_scenario::family::dlcs::DlcsConfig;
use armyant_transport::{SecureChannel, SwarmKey, Transport, swarm_id};
use serde::{Deserialize, Serialize};

/// The world's agent id on the control swarm.
pub const WORLD: AgentId = AgentId(u32::MAX - 1);

/// A control message (see the crate docs for one time step).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Ctl {
    /// Agent → world: here I am (repeated until the world answers).
    Hello,
    /// World → agent: receive until `expected` messages are accepted.
    Sync {
        /// The world's time step.
        tick: u64,
        /// Messages the agent's channel should have accepted by now.
        expected: u64,
    },
    /// Agent → world: synchronised.
    Ready {
        /// The step.
        tick: u64,
    },
    /// World → agent: act on these sensors.
    Act {
        /// The step.
        tick: u64,
        /// Left obstacle, right obstacle, left goal, right goal.
        sensors: [bool; 4],
    },
    /// Agent → world: the wheels, and where this step's messages went.
    Action {
        /// The step.
        tick: u64,
        /// Left wheel on.
        left: bool,
        /// Right wheel on.
        right: bool,
        /// Messages broadcast.
        broadcasts: u32,
        /// Messages sent to one agent: `(recipient, count)`.
        directed: Vec<(u32, u32)>,
    },
    /// World → agent: the payoff of this step.
    Reward {
        /// The step.
        tick: u64,
        /// The payoff.
        payoff: Real,
    },
    /// World → agent: the trial is over.
    EndTrial,
    /// World → agent: the run is over; report and stop.
    End,
}

/// The name of the control swarm of a `[dlcs]` scenario: `<swarm>-ctl`.
pub fn ctl_swarm(config: &DlcsConfig) -> String {
    format!("{}-ctl", config.swarm)
}

/// `transport` as a channel on the control swarm, authenticated with the
/// run's swarm `key`, from `epoch`.
pub fn ctl_channel<T: Transport>(
    config: &DlcsConfig,
    key: &SwarmKey,
    transport: T,
    epoch: u64,
) -> SecureChannel<T> {
    SecureChannel::new(transport, key, swarm_id(&ctl_swarm(config)), epoch)
}
