//! The DLCS animat as separate processes over Zenoh on 127.0.0.1: a world
//! and four agents reproduce the in-process run exactly; a killed agent
//! lets the others go on and a restarted one rejoins.

use std::ffi::OsString;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

const EXE: &str = env!("CARGO_BIN_EXE_armyant");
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

fn agent(file: &Path, id: u32, port: u16) -> Child {
    Command::new(EXE)
        .arg("agent")
        .arg(file)
        .args(["--id", &id.to_string()])
        .args(["--connect", &format!("tcp/127.0.0.1:{port}")])
        .args(["--idle-timeout-ms", "20000"])
        .stdout(Stdio::null())
        .spawn()
        .unwrap()
}

fn world(file: &Path, port: u16, extra: &[&str]) -> Child {
    Command::new(EXE)
        .arg("world")
        .arg(file)
        .args(["--listen", &format!("tcp/127.0.0.1:{port}")])
        .args(["--join-timeout-ms", "20000"])
        .args(extra)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap()
}

fn results(json: &str) -> Vec<(u64, u64, bool, u64, u64, f64)> {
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

    let loaded = armyant_scenario::load_file(&file, &[]).unwrap();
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
    assert_eq!(net.len(), 8);
    assert_eq!(
        net, local,
        "processes over Zenoh differ from the in-process run"
    );
    // Classifier passing really happened in-process (so it did over the network too).
    assert!(rec.stats["dlcs"].replaced_rules > 0);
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
    let status = procs.0[0].wait().unwrap();
    assert!(status.success());
}

/// Runs `armyant ARGS` to its end, bounded: killed after `secs`.
fn run_cli(args: &[OsString], secs: u64) -> std::process::Output {
    let child = Command::new(EXE)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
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
