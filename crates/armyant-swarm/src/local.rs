//! The world and its agents in one process: one thread per agent, over two
//! in-process [`LocalBus`]es (the DLCS swarm and the control swarm) that a
//! pump thread advances like a network's clock.

use crate::agent::{AgentOptions, run_agent};
use crate::protocol::{WORLD, ctl_channel};
use crate::report::{AgentReport, WorldReport, mode_run};
use crate::world::{WorldEvent, WorldOptions, run_world};
use crate::{Repetition, SwarmError};
use armyant_core::{AgentId, SeedStreams};
use armyant_experiment::family::dlcs::{ModeRun, configured_key as fam_key};
use armyant_scenario::Scenario;
use armyant_scenario::family::dlcs::DlcsConfig;
use armyant_transport::{FaultModel, LocalBus, SwarmKey};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Runs repetition `at` of a `[dlcs]` scenario as a world and one thread
/// per agent over perfect in-process buses; returns the world's report and
/// the agents' (in agent order). An agent marked gone fails the run.
pub fn run_local_reports(
    scenario: &Scenario,
    config: &DlcsConfig,
    at: Repetition,
) -> Result<(WorldReport, Vec<AgentReport>), SwarmError> {
    let n = config.agents;
    let key = match fam_key(config) {
        Some(k) => k,
        None => {
            SwarmKey::random()
                .map_err(armyant_experiment::ExperimentError::from)?
                .0
        }
    };
    // The buses draw nothing when perfect; their streams are their own.
    let streams = SeedStreams::new(at.seed).child("swarm-local");
    let net_bus = LocalBus::new(FaultModel::perfect(), streams.stream("net"));
    let ctl_bus = LocalBus::new(FaultModel::perfect(), streams.stream("ctl"));
    let world_ctl = ctl_channel(config, &key, ctl_bus.endpoint(WORLD), 0);
    let ends: Vec<_> = (0..n)
        .map(|i| {
            let id = AgentId(i as u32);
            (
                net_bus.endpoint(id),
                ctl_channel(config, &key, ctl_bus.endpoint(id), 0),
            )
        })
        .collect();
    // Patient: threads share the cores with whatever else runs.
    let world_opts = WorldOptions {
        agent_timeout: Duration::from_secs(20),
        settle: Duration::ZERO,
        ..WorldOptions::default()
    };
    let agent_opts = AgentOptions::default();
    let stop = AtomicBool::new(false);
    let mut gone = Vec::new();
    let (world, reports) = std::thread::scope(|s| {
        s.spawn(|| {
            while !stop.load(Ordering::Relaxed) {
                net_bus.advance();
                ctl_bus.advance();
                std::thread::sleep(Duration::from_micros(50));
            }
        });
        let agents: Vec<_> = ends
            .into_iter()
            .enumerate()
            .map(|(i, (net, ctl))| {
                let (opts, key) = (&agent_opts, &key);
                s.spawn(move || run_agent(config, key, at, i, net, ctl, opts))
            })
            .collect();
        let world = run_world(scenario, config, at, world_ctl, &world_opts, &mut |e| {
            if let WorldEvent::Gone(i) = e {
                gone.push(i);
            }
        });
        let reports: Vec<_> = agents
            .into_iter()
            .enumerate()
            .map(|(i, h)| h.join().unwrap_or(Err(SwarmError::Panicked(i))))
            .collect();
        stop.store(true, Ordering::Relaxed);
        (world, reports)
    });
    let world = world?;
    if let Some(&agent) = gone.first() {
        return Err(SwarmError::AgentGone { rep: at.rep, agent });
    }
    let reports = reports.into_iter().collect::<Result<Vec<_>, _>>()?;
    Ok((world, reports))
}

/// [`run_local_reports`] made into the `dlcs` mode's run of the
/// repetition, as [`mode_run`] makes it.
pub fn run_local_rep(
    scenario: &Scenario,
    config: &DlcsConfig,
    at: Repetition,
) -> Result<ModeRun, SwarmError> {
    let (world, reports) = run_local_reports(scenario, config, at)?;
    mode_run(at.rep, config.agents, scenario.trials, &world, &reports)
}

/// [`run_local_rep`] for every repetition of the scenario, one after
/// another: the `dlcs_runs` of `armyant_experiment::family::dlcs::run_with`.
pub fn run_local(
    scenario: &Scenario,
    config: &DlcsConfig,
    seed: u64,
) -> Result<Vec<ModeRun>, SwarmError> {
    (0..scenario.seeds)
        .map(|rep| run_local_rep(scenario, config, Repetition { seed, rep }))
        .collect()
}
