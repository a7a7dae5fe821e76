//! `armyant agent` and `armyant world`: the DLCS animat as separate
//! processes over Zenoh (SPEC §3 "Transport" (b)); `armyant run
//! --processes` spawns them. The protocol is `armyant_swarm`; this module
//! parses the arguments, connects, spawns the processes and prints: the
//! world one line per event and, last, its report as one JSON line; an
//! agent its report as one JSON line.

use crate::CliError;
use anyhow::{Context, anyhow};
use armyant_experiment::family::dlcs as fam;
use armyant_scenario::Family;
use armyant_scenario::family::dlcs::DlcsConfig;
use armyant_swarm::{
    AgentOptions, AgentReport, Repetition, SwarmError, WorldOptions, WorldReport, zenoh,
};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// `armyant agent`: run one DLCS agent as its own process.
#[derive(Debug, clap::Args)]
pub struct AgentArgs {
    /// The `[dlcs]` scenario file (the same the world runs).
    pub scenario: PathBuf,
    /// This agent's index (0-based).
    #[arg(long)]
    pub id: u32,
    /// The world's endpoint, e.g. tcp/127.0.0.1:7447.
    #[arg(long)]
    pub connect: String,
    /// Replace the scenario's run seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Repetition whose random streams to use.
    #[arg(long, default_value_t = 0)]
    pub rep: usize,
    /// Give up when the world is silent this long (ms).
    #[arg(long, default_value_t = 30_000)]
    pub idle_timeout_ms: u64,
}

/// `armyant world`: serve the multi-agent animat to agent processes.
#[derive(Debug, clap::Args)]
pub struct WorldArgs {
    /// The `[dlcs]` scenario file.
    pub scenario: PathBuf,
    /// Endpoint to listen on (the swarm's router), e.g. tcp/127.0.0.1:7447.
    #[arg(long)]
    pub listen: String,
    /// Replace the scenario's run seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Repetition to run.
    #[arg(long, default_value_t = 0)]
    pub rep: usize,
    /// Start the agents as child processes of this one (on loopback).
    #[arg(long)]
    pub spawn: bool,
    /// How long to wait for an agent's answer before marking it gone (ms).
    #[arg(long, default_value_t = 2_000)]
    pub agent_timeout_ms: u64,
    /// How long to wait for every agent to say hello (ms).
    #[arg(long, default_value_t = 30_000)]
    pub join_timeout_ms: u64,
    /// Make every time step last at least this long (ms), to watch a run.
    #[arg(long, default_value_t = 0)]
    pub min_tick_ms: u64,
}

fn load(path: &Path) -> Result<(armyant_scenario::Scenario, DlcsConfig), CliError> {
    let loaded =
        armyant_scenario::load_file(path, &[]).map_err(|e| CliError::BadInput(anyhow!(e)))?;
    let scenario = loaded.scenario;
    match &scenario.family {
        Family::Dlcs(c) => {
            let c = c.clone();
            Ok((scenario, c))
        }
        other => Err(CliError::BadInput(anyhow!(
            "{}: a `[dlcs]` scenario is needed, this is `{}`",
            path.display(),
            other.name()
        ))),
    }
}

fn failed(e: SwarmError) -> CliError {
    match e {
        SwarmError::NoSuchAgent { .. } => CliError::BadInput(e.into()),
        e => CliError::Failed(e.into()),
    }
}

/// Prints one line and flushes it (a reader waits for it).
fn say(line: &str) {
    let mut o = std::io::stdout().lock();
    let _ = writeln!(o, "{line}");
    let _ = o.flush();
}

/// Runs one agent process until the world says `End` (or goes silent);
/// prints its report, for `armyant run --processes`.
pub fn agent(a: AgentArgs) -> Result<(), CliError> {
    let (scenario, config) = load(&a.scenario)?;
    let id = a.id as usize;
    if id >= config.agents {
        return Err(failed(SwarmError::NoSuchAgent {
            id,
            agents: config.agents,
        }));
    }
    let at = Repetition {
        seed: a.seed.unwrap_or(scenario.seed),
        rep: a.rep,
    };
    let opts = AgentOptions {
        idle_timeout: Duration::from_millis(a.idle_timeout_ms),
        ..AgentOptions::default()
    };
    let epoch = armyant_swarm::clock_epoch();
    let (net, ctl) =
        zenoh::agent_transports(&config, id, &a.connect, opts.idle_timeout).map_err(failed)?;
    let report =
        armyant_swarm::run_agent(&config, at, id, epoch, net, ctl, &opts).map_err(failed)?;
    say(&serde_json::to_string(&report).map_err(|e| CliError::Failed(e.into()))?);
    Ok(())
}

/// Kills the spawned agents when the world ends, however it ends.
struct Children(Vec<Child>);

impl Drop for Children {
    fn drop(&mut self) {
        for c in &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// Serves one repetition of a `[dlcs]` scenario to agent processes; prints
/// progress lines and, last, one JSON line with every agent's result.
pub fn world(a: WorldArgs) -> Result<(), CliError> {
    let (scenario, config) = load(&a.scenario)?;
    let at = Repetition {
        seed: a.seed.unwrap_or(scenario.seed),
        rep: a.rep,
    };
    let (_router, ctl) = zenoh::world_transport(&config, &a.listen).map_err(failed)?;
    let mut children = Children(Vec::new());
    if a.spawn {
        let exe = std::env::current_exe()
            .context("cannot find the armyant program")
            .map_err(CliError::Failed)?;
        for i in 0..config.agents {
            let mut cmd = Command::new(&exe);
            cmd.arg("agent")
                .arg(&a.scenario)
                .args(["--id", &i.to_string(), "--connect", &a.listen])
                .args(["--rep", &a.rep.to_string(), "--seed", &at.seed.to_string()])
                .stdin(Stdio::null())
                .stdout(Stdio::null());
            children.0.push(
                cmd.spawn()
                    .context("cannot start an agent")
                    .map_err(CliError::Failed)?,
            );
        }
    }
    let opts = WorldOptions {
        agent_timeout: Duration::from_millis(a.agent_timeout_ms),
        join_timeout: Duration::from_millis(a.join_timeout_ms),
        min_tick: Duration::from_millis(a.min_tick_ms),
        ..WorldOptions::default()
    };
    let epoch = armyant_swarm::clock_epoch();
    let report = armyant_swarm::run_world(&scenario, &config, at, epoch, ctl, &opts, &mut |e| {
        say(&e.to_string())
    })
    .map_err(failed)?;
    say(&serde_json::to_string(&report).map_err(|e| CliError::Failed(e.into()))?);
    // Give the agents a moment to read `End` before the router goes.
    std::thread::sleep(Duration::from_millis(200));
    for c in &mut children.0 {
        let end = Instant::now() + Duration::from_secs(2);
        while Instant::now() < end {
            if let Ok(Some(_)) = c.try_wait() {
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    Ok(())
}

/// How long `armyant run --processes` waits for any line from a child
/// before it gives up on the repetition.
const SILENCE: Duration = Duration::from_secs(60);

/// Deletes the scenario copy handed to the child processes.
struct TempFile(PathBuf);

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn free_port() -> Result<u16, CliError> {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .context("cannot find a free port on 127.0.0.1")
        .map_err(CliError::Failed)
}

/// Who wrote a line: the world (`None`) or agent `i`; `None` line: end of
/// that child's output.
type Line = (Option<usize>, Option<String>);

fn read_lines(child: &mut Child, who: Option<usize>, tx: &std::sync::mpsc::Sender<Line>) {
    use std::io::BufRead as _;
    let Some(out) = child.stdout.take() else {
        let _ = tx.send((who, None));
        return;
    };
    let tx = tx.clone();
    std::thread::spawn(move || {
        for l in std::io::BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send((who, Some(l))).is_err() {
                return;
            }
        }
        let _ = tx.send((who, None));
    });
}

fn who_name(who: Option<usize>) -> String {
    who.map_or_else(
        || "the world process".into(),
        |i| format!("agent process {i}"),
    )
}

/// Runs the `dlcs` mode of every repetition of a `[dlcs]` scenario as
/// separate processes of this program on 127.0.0.1: per repetition a world
/// (`armyant world`) on a free port and one `armyant agent` per agent, all
/// over Zenoh, one repetition after another. Returns the runs in the shape
/// the in-process mode produces, for
/// [`armyant_experiment::family::dlcs::run_with`]. The children get the
/// resolved scenario (overrides applied) in a temporary file; every wait is
/// bounded and the children are killed when this returns, however it
/// returns. An agent the world reports gone, or a child that exits before
/// its report, fails the run.
pub fn run_processes(
    loaded: &armyant_scenario::LoadedScenario,
    seed: u64,
) -> Result<Vec<fam::ModeRun>, CliError> {
    let scenario = &loaded.scenario;
    let Family::Dlcs(config) = &scenario.family else {
        return Err(CliError::BadInput(anyhow!(
            "--processes runs `[dlcs]` scenarios only; `{}` is `{}`",
            scenario.name,
            scenario.family.name()
        )));
    };
    let exe = std::env::current_exe()
        .context("cannot find the armyant program")
        .map_err(CliError::Failed)?;
    let nanos = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let file = TempFile(std::env::temp_dir().join(format!(
        "armyant-processes-{}-{nanos}.toml",
        std::process::id()
    )));
    std::fs::write(&file.0, &loaded.resolved_toml)
        .with_context(|| format!("cannot write {}", file.0.display()))
        .map_err(CliError::Failed)?;
    (0..scenario.seeds)
        .map(|rep| run_rep(&exe, &file.0, scenario, config, seed, rep))
        .collect()
}

fn run_rep(
    exe: &Path,
    file: &Path,
    scenario: &armyant_scenario::Scenario,
    config: &DlcsConfig,
    seed: u64,
    rep: usize,
) -> Result<fam::ModeRun, CliError> {
    let n = config.agents;
    let endpoint = format!("tcp/127.0.0.1:{}", free_port()?);
    let (seed_s, rep_s) = (seed.to_string(), rep.to_string());
    let spawn = |cmd: &mut Command, what: String| {
        cmd.stdin(Stdio::null())
            .stdout(Stdio::piped())
            .spawn()
            .with_context(|| format!("cannot start {what}"))
            .map_err(CliError::Failed)
    };
    let (tx, rx) = std::sync::mpsc::channel::<Line>();
    let mut children = Children(Vec::with_capacity(n + 1));
    let mut world = spawn(
        Command::new(exe)
            .arg("world")
            .arg(file)
            .args(["--listen", &endpoint, "--seed", &seed_s, "--rep", &rep_s])
            .args(["--agent-timeout-ms", "20000", "--join-timeout-ms", "30000"]),
        who_name(None),
    )?;
    read_lines(&mut world, None, &tx);
    children.0.push(world);
    for i in 0..n {
        let mut c = spawn(
            Command::new(exe)
                .arg("agent")
                .arg(file)
                .args(["--id", &i.to_string(), "--connect", &endpoint])
                .args(["--seed", &seed_s, "--rep", &rep_s])
                .args(["--idle-timeout-ms", "30000"]),
            who_name(Some(i)),
        )?;
        read_lines(&mut c, Some(i), &tx);
        children.0.push(c);
    }
    drop(tx);
    let mut world_report: Option<WorldReport> = None;
    let mut agent_reports: Vec<Option<AgentReport>> = vec![None; n];
    let fail = |children: &mut Children, who: Option<usize>, why: String| {
        let idx = who.map_or(0, |i| i + 1);
        let status = children.0.get_mut(idx).and_then(|c| {
            let end = Instant::now() + Duration::from_secs(2);
            loop {
                match c.try_wait() {
                    Ok(Some(s)) => return Some(s),
                    Ok(None) if Instant::now() < end => {
                        std::thread::sleep(Duration::from_millis(20))
                    }
                    _ => return None,
                }
            }
        });
        let status = status.map_or_else(|| "still running".to_string(), |s| s.to_string());
        CliError::Failed(anyhow!(
            "seed repetition {rep}: {} {why} ({status}); see its messages above",
            who_name(who)
        ))
    };
    while world_report.is_none() || agent_reports.iter().any(Option::is_none) {
        let (who, line) = match rx.recv_timeout(SILENCE) {
            Ok(x) => x,
            Err(_) => {
                return Err(CliError::Failed(anyhow!(
                    "seed repetition {rep}: no word from the processes in {} s",
                    SILENCE.as_secs()
                )));
            }
        };
        let Some(line) = line else {
            let done = match who {
                None => world_report.is_some(),
                Some(i) => agent_reports[i].is_some(),
            };
            if !done {
                return Err(fail(&mut children, who, "ended before its report".into()));
            }
            continue;
        };
        if who.is_none() && line.ends_with(" gone") {
            return Err(fail(&mut children, None, format!("says `{line}`")));
        }
        if line.starts_with('{') {
            let bad =
                |e: serde_json::Error| fail(&mut children, who, format!("wrote a bad report: {e}"));
            match who {
                None => world_report = Some(serde_json::from_str(&line).map_err(bad)?),
                Some(i) => agent_reports[i] = Some(serde_json::from_str(&line).map_err(bad)?),
            }
        }
    }
    let world_report = world_report.unwrap_or_default();
    let agent_reports: Vec<AgentReport> = agent_reports.into_iter().flatten().collect();
    let out = armyant_swarm::mode_run(rep, n, scenario.trials, &world_report, &agent_reports)
        .map_err(failed)?;
    // Let the children end on their own (bounded); `children` kills the rest.
    for c in &mut children.0 {
        let end = Instant::now() + Duration::from_secs(2);
        while Instant::now() < end && !matches!(c.try_wait(), Ok(Some(_))) {
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    Ok(out)
}

/// `armyant router`: one host's Zenoh router in a swarm across machines.
#[derive(Debug, clap::Args)]
pub struct RouterArgs {
    /// Endpoint this host's agents connect to, e.g. tcp/192.168.1.12:7447.
    #[arg(long, required = true)]
    pub listen: Vec<String>,
    /// The world's endpoint (its router), or another host's router; repeatable.
    #[arg(long)]
    pub connect: Vec<String>,
}

/// `armyant router`: routes until it is stopped (SIGINT/SIGTERM), printing a
/// line whenever the number of linked routers or connected sessions changes
/// (`routers R sessions S`).
pub fn router(a: RouterArgs) -> Result<(), CliError> {
    let router = zenoh::ZenohRouter::linked(&a.listen, &a.connect)
        .map_err(|e| CliError::BadInput(anyhow!(e).context("cannot start the router")))?;
    let mut out = std::io::stdout();
    writeln!(out, "router listening on {}", a.listen.join(", "))?;
    out.flush()?;
    let mut last = None;
    loop {
        let now = (router.routers(), router.connected());
        if last != Some(now) {
            writeln!(out, "routers {} sessions {}", now.0, now.1)?;
            out.flush()?;
            last = Some(now);
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}
