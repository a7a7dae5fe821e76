//! The DLCS animat as separate processes over Zenoh on 127.0.0.1: a world
//! and four agents reproduce the in-process run exactly; a killed agent
//! lets the others go on and a restarted one rejoins. Across stand-in hosts
//! (loopback addresses 127.0.0.2–4, a router on each, agents reaching the
//! world only through their host's router) the run is the same, and a
//! host whose router stops loses its agents while the others finish.

mod common;

use common::{KeyEnv, armyant_command, spawn_armyant};
use std::ffi::{OsStr, OsString};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

/// The test swarm's key (a swarm across processes started by hand needs one).
const KEY: &str = "multiprocess-test-secret";

/// Kills every child on drop, so a failing test leaves no process behind.
struct Procs(Vec<Child>);

impl Drop for Procs {
    fn drop(&mut self) {
        for c in &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .unwrap()
}

fn scenario(dir: &Path, max_steps: u32, trials: u32) -> std::path::PathBuf {
    let p = dir.join("four.toml");
    std::fs::write(
        &p,
        format!(
            "[scenario]\nname = \"dlcs-four\"\ndescription = \"four agents\"\nseed = 3\n\
             seeds = 1\ntrials = {trials}\ntrajectory_reps = 0\n\n[dlcs]\nagents = 4\n\
             max_steps = {max_steps}\ncompare_isolated = false\nrun_faulty = false\n\
             swarm = \"mp{}\"\nswarm_key = \"{KEY}\"\n",
            std::process::id()
        ),
    )
    .unwrap();
    p
}

/// The world's stdout, line by line, on a channel (reads never block the test).
fn lines(child: &mut Child) -> mpsc::Receiver<String> {
    let out = child.stdout.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for l in BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send(l).is_err() {
                break;
            }
        }
    });
    rx
}

/// Waits (bounded) for a line satisfying `want`; returns it.
fn wait_for(rx: &mpsc::Receiver<String>, secs: u64, want: impl Fn(&str) -> bool) -> String {
    let end = std::time::Instant::now() + Duration::from_secs(secs);
    loop {
        let left = end.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(l) if want(&l) => return l,
            Ok(_) => {}
            Err(e) => panic!("no matching line from the world in {secs} s: {e}"),
        }
    }
}

/// `world FILE --listen EP EXTRA…`.
fn world_args(file: &Path, ep: &str, extra: &[&str]) -> Vec<std::ffi::OsString> {
    let mut a: Vec<std::ffi::OsString> =
        vec!["world".into(), file.into(), "--listen".into(), ep.into()];
    a.extend(extra.iter().map(Into::into));
    a
}

/// `agent FILE --id ID --connect EP EXTRA…`.
fn agent_args(file: &Path, id: &str, ep: &str, extra: &[&str]) -> Vec<std::ffi::OsString> {
    let mut a: Vec<std::ffi::OsString> = vec![
        "agent".into(),
        file.into(),
        "--id".into(),
        id.into(),
        "--connect".into(),
        ep.into(),
    ];
    a.extend(extra.iter().map(Into::into));
    a
}

fn agent(file: &Path, id: u32, port: u16) -> Child {
    agent_at(file, id, &format!("tcp/127.0.0.1:{port}"))
}

fn agent_at(file: &Path, id: u32, endpoint: &str) -> Child {
    let id = id.to_string();
    spawn_armyant(
        &agent_args(file, &id, endpoint, &["--idle-timeout-ms", "20000"]),
        KeyEnv::Inherit,
        Stdio::null(),
        Stdio::inherit(),
    )
}

fn world(file: &Path, port: u16, extra: &[&str]) -> Child {
    world_at(file, &format!("tcp/127.0.0.1:{port}"), extra)
}

fn world_at(file: &Path, endpoint: &str, extra: &[&str]) -> Child {
    let mut args = world_args(file, endpoint, &["--join-timeout-ms", "20000"]);
    args.extend(extra.iter().map(Into::into));
    spawn_armyant(&args, KeyEnv::Inherit, Stdio::piped(), Stdio::inherit())
}

/// One agent trial as the world reports it: trial, agent, reached, steps,
/// crashes, payoff.
type Row = (u64, u64, bool, u64, u64, f64);

fn results(json: &str) -> Vec<Row> {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    v["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["trial"].as_u64().unwrap(),
                r["agent"].as_u64().unwrap(),
                r["reached"].as_bool().unwrap(),
                r["steps"].as_u64().unwrap(),
                r["crashes"].as_u64().unwrap(),
                r["payoff"].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn a_world_and_four_agent_processes_reproduce_the_in_process_run() {
    let dir = tempfile::tempdir().unwrap();
    let file = scenario(dir.path(), 60, 2);
    let port = free_port();
    let mut procs = Procs(vec![world(&file, port, &[])]);
    let rx = lines(&mut procs.0[0]);
    for id in 0..4 {
        procs.0.push(agent(&file, id, port));
    }
    let last = wait_for(&rx, 60, |l| l.starts_with('{'));
    let net = results(&last);
    let (local, replaced) = in_process(&file);
    assert_eq!(net.len(), 8);
    assert_eq!(
        net, local,
        "processes over Zenoh differ from the in-process run"
    );
    // Classifier passing really happened in-process (so it did over the network too).
    assert!(replaced > 0);
}

/// The DLCS rows of `file` run in this process, as [`results`] reads them
/// off the world, and how many rules classifier passing replaced.
fn in_process(file: &Path) -> (Vec<Row>, u64) {
    let loaded = armyant_scenario::load_file(file, &[]).unwrap();
    let armyant_scenario::Family::Dlcs(cfg) = &loaded.scenario.family else {
        panic!("not a dlcs scenario")
    };
    let opts = armyant_experiment::RunOptions::default();
    let ctx = armyant_experiment::RunCtx::new(&loaded.scenario, &opts, &|_, _| {});
    let rec = armyant_experiment::family::dlcs::run(&ctx, cfg).unwrap();
    let local: Vec<_> = rec
        .rows
        .iter()
        .filter(|r| r.mode == "dlcs")
        .map(|r| {
            (
                r.trial as u64,
                r.agent as u64,
                r.reached,
                u64::from(r.steps),
                u64::from(r.crashes),
                r.payoff,
            )
        })
        .collect();
    (local, rec.stats["dlcs"].replaced_rules as u64)
}

/// `armyant router` on `listen`, linked to `connect`, once it reports the
/// link.
fn router(listen: &str, connect: &str) -> Child {
    let mut child = spawn_armyant(
        &["router", "--listen", listen, "--connect", connect],
        KeyEnv::Inherit,
        Stdio::piped(),
        Stdio::inherit(),
    );
    let rx = lines(&mut child);
    wait_for(&rx, 20, |l| l.starts_with("routers 1 "));
    // Keep draining its status lines so the router never blocks on stdout.
    std::thread::spawn(move || while rx.recv().is_ok() {});
    child
}

/// A world on host 127.0.0.2 and two more hosts, 127.0.0.3 and 127.0.0.4,
/// each with its router linked to the world's and two agents that connect
/// only to their own host's router. Returns the processes (world first,
/// then the two routers, then agents 0–3; agents 0 and 1 on 127.0.0.4) and
/// the world's stdout.
fn three_hosts(file: &Path, world_extra: &[&str]) -> (Procs, mpsc::Receiver<String>) {
    let world_ep = format!("tcp/127.0.0.2:{}", free_port());
    let mut procs = Procs(vec![world_at(file, &world_ep, world_extra)]);
    let rx = lines(&mut procs.0[0]);
    let (b, c) = (
        format!("tcp/127.0.0.3:{}", free_port()),
        format!("tcp/127.0.0.4:{}", free_port()),
    );
    procs.0.push(router(&b, &world_ep));
    procs.0.push(router(&c, &world_ep));
    for id in 0..4 {
        procs
            .0
            .push(agent_at(file, id, if id < 2 { &c } else { &b }));
    }
    (procs, rx)
}

#[test]
fn agents_on_other_hosts_reach_the_world_through_routers_and_reproduce_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let file = scenario(dir.path(), 60, 2);
    let (_procs, rx) = three_hosts(&file, &[]);
    let net = results(&wait_for(&rx, 60, |l| l.starts_with('{')));
    let (local, replaced) = in_process(&file);
    assert_eq!(net.len(), 8);
    assert_eq!(
        net, local,
        "the run through routers differs from in-process"
    );
    assert!(replaced > 0);
}

#[test]
fn a_host_whose_router_stops_loses_its_agents_and_the_others_finish() {
    let dir = tempfile::tempdir().unwrap();
    let file = scenario(dir.path(), 400, 1);
    let (mut procs, rx) = three_hosts(&file, &["--agent-timeout-ms", "300", "--min-tick-ms", "5"]);
    wait_for(&rx, 30, |l| l == "tick 20");
    // Host 127.0.0.4's router (agents 0 and 1) goes.
    procs.0[2].kill().unwrap();
    procs.0[2].wait().unwrap();
    wait_for(&rx, 10, |l| l == "agent 0 gone" || l == "agent 1 gone");
    let res = results(&wait_for(&rx, 60, |l| l.starts_with('{')));
    // Agents 2 and 3, behind the other router, ran their whole trial.
    let survivors: Vec<_> = res.iter().filter(|r| r.1 >= 2).collect();
    assert_eq!(survivors.len(), 2, "{res:?}");
    for r in survivors {
        assert!(r.2 || r.3 == 400, "agent {} stopped early: {r:?}", r.1);
    }
    assert!(procs.0[0].wait().unwrap().success());
}

#[test]
fn a_killed_agent_lets_the_others_go_on_and_a_restarted_one_rejoins() {
    let dir = tempfile::tempdir().unwrap();
    let file = scenario(dir.path(), 400, 1);
    let port = free_port();
    let mut procs = Procs(vec![world(
        &file,
        port,
        &["--agent-timeout-ms", "300", "--min-tick-ms", "5"],
    )]);
    let rx = lines(&mut procs.0[0]);
    for id in 0..4 {
        procs.0.push(agent(&file, id, port));
    }
    wait_for(&rx, 30, |l| l == "tick 20");
    procs.0[4].kill().unwrap();
    procs.0[4].wait().unwrap();
    wait_for(&rx, 10, |l| l == "agent 3 gone");
    let gone_at = wait_for(&rx, 10, |l| l.starts_with("tick "));
    procs.0.push(agent(&file, 3, port));
    wait_for(&rx, 20, |l| l == "agent 3 joined");
    let back_at = wait_for(&rx, 10, |l| l.starts_with("tick "));
    let last = wait_for(&rx, 60, |l| l.starts_with('{'));
    let res = results(&last);
    assert_eq!(res.len(), 4);
    // The survivors ran their whole trial (a trial ends at the goal or after
    // max_steps); the world kept stepping while agent 3 was away.
    for r in &res[..3] {
        assert!(r.2 || r.3 == 400, "agent {} stopped early: {r:?}", r.1);
    }
    let tick = |l: &str| l["tick ".len()..].parse::<u64>().unwrap();
    assert!(tick(&back_at) > tick(&gone_at), "{gone_at} / {back_at}");
    // The world's result says who went missing, and that it came back.
    let v: serde_json::Value = serde_json::from_str(&last).unwrap();
    let gone: Vec<u64> = v["gone"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["agent"].as_u64().unwrap())
        .collect();
    assert_eq!(gone, vec![3], "{}", v["gone"]);
    assert_eq!(v["missing"], serde_json::json!([]));
    let status = procs.0[0].wait().unwrap();
    assert!(status.success());
}

/// Runs `armyant ARGS` to its end, bounded: killed after `secs`.
fn run_cli(args: &[OsString], secs: u64) -> std::process::Output {
    let child = spawn_armyant(args, KeyEnv::Inherit, Stdio::piped(), Stdio::piped());
    let pid = child.id();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(Duration::from_secs(secs)) {
        Ok(out) => out.unwrap(),
        Err(_) => {
            // The child's pid, killed by its id only.
            let _ = Command::new("kill").arg(pid.to_string()).status();
            panic!("armyant {args:?} did not finish in {secs} s");
        }
    }
}

#[test]
fn armyant_run_processes_writes_the_same_run_folder_as_in_process() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("two.toml");
    std::fs::write(
        &file,
        format!(
            "[scenario]\nname = \"dlcs-two\"\ndescription = \"two agents\"\nseed = 11\n\
             seeds = 2\ntrials = 2\ntrajectory_reps = 1\n\n[dlcs]\nagents = 2\n\
             max_steps = 80\ncompare_isolated = true\nrun_faulty = false\n\
             swarm = \"rp{}\"\n",
            std::process::id()
        ),
    )
    .unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let run = |out: &Path, extra: &[&str]| {
        let mut args: Vec<OsString> = vec!["run".into(), file.clone().into()];
        args.extend(["--out".into(), out.as_os_str().to_owned()]);
        args.extend(extra.iter().map(OsString::from));
        let o = run_cli(&args, 120);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let local = run(&a, &[]);
    let procs = run(&b, &["--processes"]);
    // The printed summary (after the run-folder line) is the same.
    let tail = |s: &str| s.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(tail(&local), tail(&procs));
    let summary = |d: &Path| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap())
                .unwrap();
        v["metrics"].clone()
    };
    let (sa, sb) = (summary(&a), summary(&b));
    assert_eq!(sa, sb);
    // The frames sent and delivered too (they were 0 over processes).
    let bus = |d: &Path| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap())
                .unwrap();
        v["bus"]["dlcs"].clone()
    };
    assert_eq!(bus(&a), bus(&b));
    assert!(bus(&b)["sent"].as_u64().unwrap() > 0, "{}", bus(&b));
    assert!(sa["dlcs.replaced_rules"].as_f64().unwrap() > 0.0, "{sa}");
    for f in [
        "metrics.csv",
        "trajectories.csv",
        "rules/dlcs/rep-000-agent-0.rules",
        "rules/dlcs/rep-000-agent-1.rules",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    assert!(b.join("plots/trajectories_side_by_side.svg").exists());
}

#[test]
fn armyant_run_processes_refuses_other_families() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/animat.toml");
    let o = run_cli(&["run".into(), root.into(), "--processes".into()], 30);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--processes runs `[dlcs]` scenarios only")
    );
}

/// A scenario without a swarm key: `agents` agents, `max_steps` steps.
fn keyless(dir: &Path, agents: u32, max_steps: u32) -> std::path::PathBuf {
    let p = dir.join("keyless.toml");
    std::fs::write(
        &p,
        format!(
            "[scenario]\nname = \"dlcs-keyless\"\ndescription = \"no key\"\nseed = 3\n\
             seeds = 1\ntrials = 1\ntrajectory_reps = 0\n\n[dlcs]\nagents = {agents}\n\
             max_steps = {max_steps}\ncompare_isolated = false\nrun_faulty = false\n\
             swarm = \"kl{}\"\n",
            std::process::id()
        ),
    )
    .unwrap();
    p
}

/// `armyant ARGS` with `ARMYANT_SWARM_KEY` set to `key` (or removed).
fn cmd<S: AsRef<OsStr>>(args: &[S], key: Option<&str>) -> Command {
    armyant_command(args, key.map_or(KeyEnv::Unset, KeyEnv::Set))
}

#[test]
fn a_swarm_across_hosts_without_a_key_refuses_to_start() {
    let dir = tempfile::tempdir().unwrap();
    let file = keyless(dir.path(), 2, 10);
    let port = free_port().to_string();
    let ep = format!("tcp/127.0.0.1:{port}");
    for args in [
        world_args(&file, &ep, &[]),
        agent_args(&file, "0", &ep, &[]),
    ] {
        let o = cmd(&args, None).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("no swarm key"), "{err}");
    }
}

#[test]
fn an_agent_with_another_key_cannot_join_the_world() {
    let dir = tempfile::tempdir().unwrap();
    let file = keyless(dir.path(), 1, 10);
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let world = cmd(
        &world_args(&file, &ep, &["--join-timeout-ms", "4000"]),
        Some("the world's secret"),
    )
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let mut procs = Procs(vec![world]);
    procs.0.push(
        cmd(
            &agent_args(&file, "0", &ep, &["--idle-timeout-ms", "6000"]),
            Some("a guess"),
        )
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap(),
    );
    let w = procs.0.remove(0);
    let o = w.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("did not join in time"), "{err}");
}

#[test]
fn idle_tcp_connections_at_the_start_do_not_stop_the_world() {
    let dir = tempfile::tempdir().unwrap();
    let file = keyless(dir.path(), 2, 20);
    let port = free_port();
    let ep = format!("tcp/127.0.0.1:{port}");
    let mut procs = Procs(vec![
        cmd(
            &world_args(&file, &ep, &["--join-timeout-ms", "40000"]),
            Some(KEY),
        )
        .stdout(Stdio::piped())
        .spawn()
        .unwrap(),
    ]);
    let rx = lines(&mut procs.0[0]);
    // 150 connections that never speak, opened as the world starts.
    let mut idle = Vec::new();
    let end = std::time::Instant::now() + Duration::from_secs(10);
    while idle.len() < 150 && std::time::Instant::now() < end {
        match std::net::TcpStream::connect(("127.0.0.1", port)) {
            Ok(c) => idle.push(c),
            Err(_) => std::thread::sleep(Duration::from_millis(10)),
        }
    }
    assert_eq!(idle.len(), 150);
    for id in 0..2 {
        procs.0.push(
            cmd(&agent_args(&file, &id.to_string(), &ep, &[]), Some(KEY))
                .stdout(Stdio::null())
                .spawn()
                .unwrap(),
        );
    }
    let last = wait_for(&rx, 90, |l| l.starts_with('{'));
    assert_eq!(results(&last).len(), 2);
    assert!(procs.0[0].wait().unwrap().success());
}

/// Processes (other than this one) whose command line holds `needle`.
fn processes_with(needle: &str) -> Vec<u32> {
    let me = std::process::id();
    std::fs::read_dir("/proc")
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter(|&pid| pid != me)
        .filter(|pid| {
            std::fs::read(format!("/proc/{pid}/cmdline"))
                .is_ok_and(|c| String::from_utf8_lossy(&c).contains(needle))
        })
        .collect()
}

/// Waits (bounded) until no process's command line holds `needle`.
fn all_gone(needle: &str, secs: u64) -> Vec<u32> {
    let end = std::time::Instant::now() + Duration::from_secs(secs);
    loop {
        let left = processes_with(needle);
        if left.is_empty() || std::time::Instant::now() > end {
            return left;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

#[test]
fn a_killed_world_stops_the_agents_it_spawned_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let file = keyless(dir.path(), 2, 5000);
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let mut procs = Procs(vec![
        cmd(
            &world_args(&file, &ep, &["--spawn", "--min-tick-ms", "20"]),
            None,
        )
        .stdout(Stdio::piped())
        .spawn()
        .unwrap(),
    ]);
    let rx = lines(&mut procs.0[0]);
    // Without a configured key, --spawn drew one and its agents joined.
    wait_for(&rx, 60, |l| l == "tick 10");
    let needle = file.to_string_lossy().into_owned();
    assert_eq!(processes_with(&needle).len(), 3, "world and two agents");
    procs.0[0].kill().unwrap();
    procs.0[0].wait().unwrap();
    // Agents wait 30 s for a silent world; the parent's pipe ends now.
    let left = all_gone(&needle, 5);
    assert!(left.is_empty(), "agents still running: {left:?}");
}

#[test]
fn an_interrupted_run_processes_leaves_no_temp_copy_and_no_children() {
    let dir = tempfile::tempdir().unwrap();
    let file = keyless(dir.path(), 2, 100_000);
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let mut run = cmd(
        &[
            OsStr::new("run"),
            file.as_os_str(),
            "--processes".as_ref(),
            "--out".as_ref(),
            dir.path().join("out").as_os_str(),
        ],
        None,
    );
    let mut procs = Procs(vec![
        run.env("TMPDIR", &tmp)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    ]);
    let needle = dir.path().to_string_lossy().into_owned();
    let end = std::time::Instant::now() + Duration::from_secs(60);
    // The run, its world and two agents.
    while processes_with(&needle).len() < 4 {
        assert!(
            std::time::Instant::now() < end,
            "the children did not start"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(500));
    procs.0[0].kill().unwrap();
    procs.0[0].wait().unwrap();
    let left = all_gone(&needle, 5);
    assert!(left.is_empty(), "children still running: {left:?}");
    let copies: Vec<_> = std::fs::read_dir(&tmp).unwrap().collect();
    assert!(copies.is_empty(), "left in the temp folder: {copies:?}");
}

/// `armyant agent … --key-stdin` with `key` written to its standard input
/// (and no key in its environment).
fn agent_key_stdin(file: &Path, ep: &str, key: &str) -> Child {
    use std::io::Write as _;
    let mut c = cmd(
        &agent_args(file, "0", ep, &["--idle-timeout-ms", "6000", "--key-stdin"]),
        None,
    )
    .stdin(Stdio::piped())
    .stdout(Stdio::null())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let mut w = c.stdin.take().unwrap();
    w.write_all(key.as_bytes()).unwrap();
    drop(w);
    c
}

/// A world on `ep` with `KEY` in its environment, waiting `join_ms` for
/// its one agent.
fn keyed_world(file: &Path, ep: &str, join_ms: &str) -> Child {
    cmd(
        &world_args(file, ep, &["--join-timeout-ms", join_ms]),
        Some(KEY),
    )
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap()
}

#[test]
fn an_agent_with_the_key_on_its_stdin_joins_and_one_with_another_key_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = keyless(dir.path(), 1, 10);
    // The right key, trimmed of its line break and spaces: the run finishes.
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let mut procs = Procs(vec![keyed_world(&file, &ep, "20000")]);
    procs
        .0
        .push(agent_key_stdin(&file, &ep, &format!("  {KEY} \n")));
    let rx = lines(&mut procs.0[0]);
    assert_eq!(results(&wait_for(&rx, 60, |l| l.starts_with('{'))).len(), 1);
    assert!(procs.0[0].wait().unwrap().success());
    assert!(procs.0[1].wait().unwrap().success());
    // Another key: the world never hears the agent.
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let mut procs = Procs(vec![keyed_world(&file, &ep, "4000")]);
    procs
        .0
        .push(agent_key_stdin(&file, &ep, "not the swarm's secret\n"));
    let w = procs.0.remove(0);
    let o = w.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("did not join in time"), "{err}");
    // An empty or short line is refused before connecting (exit 2).
    for (key, why) in [
        ("\n", "standard input held no key"),
        ("", "standard input held no key"),
        ("short\n", "shorter than the 12"),
    ] {
        let o = agent_key_stdin(&file, &ep, key).wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{key:?}: {err}");
        assert!(err.contains(why), "{key:?}: {err}");
    }
}
