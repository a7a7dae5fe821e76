//! The distributed LCS (SPEC §3, §5.2; the seed's Figure 2) as a swarm
//! stepped from Python: the Rust half of
//! `armyant.pettingzoo.DlcsParallelEnv`.
//!
//! Each agent is the same [`DlcsAgent`] as in `armyant run dlcs-animat`
//! (built by [`make_agent`] from the repetition's streams, on one in-process
//! [`LocalBus`]), and one `step` is one time step of that run's `dlcs` mode
//! (`crates/armyant-experiment/src/family/dlcs.rs`, `run_mode`): the live
//! agents, in id order, read their sensors, run their DLCS cycle (which
//! receives and sends classifiers, actions and payments over the bus), move
//! and are reinforced; then the bus advances one tick. The agents' own
//! classifier systems choose every action — a DLCS agent's action is its
//! effector posting, so a Python-chosen action would credit rules that did
//! not act; a Python policy on the same world is
//! `armyant.pettingzoo.MultiAnimatParallelEnv`. Learning carries over from
//! one `reset()` to the next (a trial each); `reset(seed=s)` starts
//! repetition 0 of run seed `s` afresh, so the trials that follow equal
//! repetition 0's `dlcs` rows of `armyant run … --seed s` (a test checks
//! it against `trials.csv`).

use crate::animat::OBS_BITS;
use crate::scenario::load_family;
use armyant_core::{AgentId, Rng};
use armyant_dlcs::DlcsAgent;
use armyant_envs::animat::interface;
use armyant_envs::multi_animat::MultiAnimat;
use armyant_experiment::family::dlcs::{make_agent, rep_streams, run_key};
use armyant_lcs::Message;
use armyant_scenario::Family;
use armyant_scenario::family::dlcs::DlcsConfig;
use armyant_transport::{FaultModel, LocalBus, LocalEndpoint};
use numpy::{PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// One repetition's swarm: agents, bus, world and streams.
struct Swarm {
    // A Mutex only to make the class `Sync` (the agents' credit and
    // discovery schemes are `Send` trait objects); every access has
    // `&mut self` or holds the GIL.
    agents: Agents,
    bus: LocalBus,
    env: MultiAnimat,
    env_rng: Rng,
    rngs: Vec<Rng>,
    obs: Vec<armyant_envs::animat::AnimatSensors>,
    in_trial: bool,
}

impl Swarm {
    fn new(config: &DlcsConfig, seed: u64) -> PyResult<Swarm> {
        let fail = |e: String| PyRuntimeError::new_err(format!("cannot build the DLCS swarm: {e}"));
        let streams = rep_streams(seed, 0);
        let key = run_key(config).map_err(|e| fail(e.to_string()))?;
        let bus = LocalBus::new(FaultModel::perfect(), streams.stream("bus"));
        let agents = (0..config.agents)
            .map(|i| {
                let ep = bus.endpoint(AgentId(i as u32));
                make_agent(config, &key, &streams, i, config.net.clone(), ep, 0)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| fail(e.to_string()))?;
        let env = MultiAnimat::new(
            config.animat.clone(),
            config.map.clone(),
            config.agents,
            config.spacing,
        )
        .map_err(|e| crate::ScenarioError::new_err(format!("cannot build the animats: {e}")))?;
        Ok(Swarm {
            agents: std::sync::Mutex::new(agents),
            bus,
            env,
            env_rng: streams.stream("env"),
            rngs: (0..config.agents)
                .map(|i| streams.stream(&format!("controller/agent-{i}")))
                .collect(),
            obs: Vec::new(),
            in_trial: false,
        })
    }

    /// Ends the trial under way (the agents' end-of-trial bookkeeping).
    fn end_trial(&mut self) {
        if self.in_trial {
            for a in lock(&mut self.agents) {
                a.end_trial();
            }
            self.in_trial = false;
        }
    }
}

type Agents = std::sync::Mutex<Vec<DlcsAgent<LocalEndpoint>>>;

/// The agents, even after a panic poisoned the lock (every step leaves
/// them whole: the lock is held by one call at a time, under the GIL).
fn lock(m: &mut Agents) -> &mut Vec<DlcsAgent<LocalEndpoint>> {
    m.get_mut().unwrap_or_else(|e| e.into_inner())
}

fn lock_ref(m: &Agents) -> std::sync::MutexGuard<'_, Vec<DlcsAgent<LocalEndpoint>>> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// What one agent did in one step.
type StepRow = (usize, Vec<i8>, f64, bool, bool, usize);

/// The DLCS swarm on the multi-agent animat of a `[dlcs]` scenario.
#[pyclass(module = "armyant._native")]
pub struct DlcsSwarmCore {
    config: DlcsConfig,
    seed: u64,
    swarm: Option<Swarm>,
}

fn obs_of(s: &Swarm) -> Vec<i8> {
    s.obs.iter().flat_map(|o| o.bits().map(i8::from)).collect()
}

#[pymethods]
impl DlcsSwarmCore {
    #[new]
    #[pyo3(signature = (scenario = "dlcs-animat", overrides = Vec::new()))]
    fn new(scenario: &str, overrides: Vec<String>) -> PyResult<Self> {
        let needs = "the DLCS environment needs a `[dlcs]` scenario such as `dlcs-animat`";
        let (s, c) = load_family!(scenario, &overrides, Family::Dlcs(c) => c, needs);
        // Built once here so a bad setting fails at construction.
        Swarm::new(&c, s.seed)?;
        Ok(DlcsSwarmCore {
            config: c,
            seed: s.seed,
            swarm: None,
        })
    }

    #[getter]
    fn num_agents(&self) -> usize {
        self.config.agents
    }

    #[getter]
    fn max_steps(&self) -> u32 {
        self.config.animat.max_steps
    }

    /// Starts a trial: with `seed`, a fresh swarm (repetition 0 of run
    /// seed `seed`); without, the next trial of the swarm so far (the first
    /// time, of the scenario's seed). Returns every agent's observation
    /// (agents × 4).
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray2<i8>>> {
        if seed.is_some() || self.swarm.is_none() {
            self.swarm = Some(Swarm::new(&self.config, seed.unwrap_or(self.seed))?);
        }
        let s = self.swarm.as_mut().expect("made above");
        s.end_trial();
        s.obs = s.env.reset(&mut s.env_rng);
        s.in_trial = true;
        numpy::PyArray1::from_vec(py, obs_of(s)).reshape([s.env.len(), OBS_BITS])
    }

    /// One time step: every live agent senses, runs its DLCS cycle, moves
    /// and is reinforced, in id order; then the bus advances. Returns
    /// `(index, observation, reward, terminated, truncated, action)` for
    /// each agent that moved (`action` = `2·RW + LW`, what its classifier
    /// system posted).
    fn step(&mut self) -> PyResult<Vec<StepRow>> {
        let s = match self.swarm.as_mut() {
            Some(s) if s.in_trial => s,
            _ => return Err(PyRuntimeError::new_err("call reset() before step()")),
        };
        if s.env.all_done() {
            return Err(PyRuntimeError::new_err(
                "every agent has finished: call reset() before step()",
            ));
        }
        let mut msg = Message::zeros(interface::MESSAGE_LEN);
        let mut out = Vec::new();
        for (i, agent) in lock(&mut s.agents).iter_mut().enumerate() {
            if s.env.is_done(i) {
                continue;
            }
            interface::encode(&s.obs[i], &mut msg);
            let outputs = agent.step(std::slice::from_ref(&msg), &mut s.rngs[i]);
            let wheels = outputs.first().map(interface::decode).unwrap_or_default();
            if let Some(o) = s.env.step(i, &wheels, &mut s.env_rng) {
                agent.reinforce(o.payoff, &mut s.rngs[i]);
                s.obs[i] = o.observation;
                let action = 2 * usize::from(wheels.right) + usize::from(wheels.left);
                out.push((
                    i,
                    o.observation.bits().map(i8::from).to_vec(),
                    o.payoff,
                    o.terminated,
                    o.truncated,
                    action,
                ));
            }
        }
        s.bus.advance();
        Ok(out)
    }

    /// Agent `i`: steps, crashes, goal flag, pose `(x, y, theta)`, its
    /// rule count, and its classifiers sent and accepted so far.
    #[allow(clippy::type_complexity)]
    fn agent_info(&self, i: usize) -> PyResult<(u32, u32, bool, (f64, f64, f64), usize, u64, u64)> {
        let s = self
            .swarm
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("call reset() first"))?;
        if i >= s.env.len() {
            return Err(PyValueError::new_err(format!("no agent {i}")));
        }
        let a = s.env.agent(i);
        let p = a.pose();
        let agents = lock_ref(&s.agents);
        let st = agents[i].stats();
        Ok((
            a.steps(),
            a.crashes(),
            a.reached_goal(),
            (p.x, p.y, p.theta),
            agents[i].lcs().population().len(),
            st.sent_classifiers,
            st.accepted_classifiers,
        ))
    }

    /// Agent `i`'s rule list in the `.rules` text format.
    fn rules(&self, i: usize) -> PyResult<String> {
        let s = self
            .swarm
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("call reset() first"))?;
        let agents = lock_ref(&s.agents);
        let a = agents
            .get(i)
            .ok_or_else(|| PyValueError::new_err(format!("no agent {i}")))?;
        Ok(a.lcs().rules().to_text())
    }

    /// Frames the bus carried so far: `(sent, deliveries)`.
    fn bus_counts(&self) -> (u64, u64) {
        self.swarm.as_ref().map_or((0, 0), |s| {
            let b = s.bus.stats();
            (b.sent, b.deliveries)
        })
    }
}
