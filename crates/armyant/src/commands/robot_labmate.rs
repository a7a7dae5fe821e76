//! `armyant robot` / `sim-robot` for `[dcs] task = "labmate"` scenarios: a
//! trained DCS model (`rules/rep-NNN.json` of a run) drives a ROS 2 robot
//! from its laser scan (or one `sensor_msgs/Range` per sonar) through the
//! simulator's sonar ring, taking the learned actor's mean action `μ(s)`
//! (no exploration, no learning), as the run's test trials do.

use super::robot::{RobotArgs, RosArgs, percentile, stop_flag};
use crate::CliError;
use anyhow::anyhow;
use armyant_core::{Environment, Real, SeedStreams};
use armyant_dcs::RuleSet;
use armyant_envs::labmate::{Labmate, LabmateMap, LabmateParams, SonarModel};
use armyant_ros::msg::{LaserScan, Range, RosMessage, Time, Twist};
use armyant_ros::{LabmateRobot, NodeOptions, RosNode, RosSubscriber};
use armyant_scenario::Family;
use armyant_scenario::family::dcs::{DcsConfig, DcsTask, Sonar};
use armyant_sim::Pose;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

fn bad(e: impl Into<anyhow::Error>) -> CliError {
    CliError::BadInput(e.into())
}

fn failed(e: impl Into<anyhow::Error>) -> CliError {
    CliError::Failed(e.into())
}

/// A Labmate scenario's robot: its environment (noise-free sonars) and start.
pub struct LabmateSetup {
    /// The environment on the chosen map.
    pub env: Labmate,
    /// The start pose (m, rad).
    pub start: Pose,
    /// The control period (s): the scenario's `dt`.
    pub dt: Real,
}

/// The `[dcs]` config of a Labmate scenario, or `None` for another family.
pub fn labmate_config(family: &Family) -> Option<&DcsConfig> {
    match family {
        Family::Dcs(c) if matches!(c.task, DcsTask::Labmate) => Some(c),
        _ => None,
    }
}

/// The Labmate of `config` on `map` with noise-free sonars (a robot's
/// sensors bring their own noise), placed where `armyant run`'s first test
/// trial starts for `(seed, rep)` (or at `--start`).
pub fn setup(config: &DcsConfig, ros: &RosArgs, seed: u64) -> Result<LabmateSetup, CliError> {
    let sonar = match config.sonar {
        Sonar::Ideal => SonarModel::ideal(),
        Sonar::Realistic => SonarModel::realistic(),
    };
    let params = LabmateParams {
        sonar: SonarModel {
            noise: 0.0,
            ..sonar
        },
        speed_bonus: config.speed_bonus,
        straight_bonus: config.straight_bonus,
        phi_exponent: config.phi_exponent,
        min_speed: config.min_speed,
        ..LabmateParams::default()
    };
    let map = LabmateMap::builtin(&ros.map).map_err(bad)?;
    let mut env = Labmate::new(params, map).map_err(bad)?;
    let streams = SeedStreams::new(seed).child(&format!("rep-{}", ros.rep));
    let mut rng = streams.stream("labmate/test");
    env.replace(&mut rng).map_err(failed)?;
    let start = match &ros.start {
        Some(s) => {
            let p = super::robot::parse_pose(s)?;
            env.set_pose(p, &mut rng);
            p
        }
        None => env.pose().unwrap_or_default(),
    };
    let dt = env.params().dt;
    Ok(LabmateSetup { env, start, dt })
}

/// Reads a DCS model (`rules/rep-NNN.json`) for the Labmate's 8 sonars and
/// 2 actions.
pub fn load_model(path: &Path) -> Result<RuleSet, CliError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| bad(anyhow!("{}: {e}", path.display())))?;
    let rules: RuleSet = serde_json::from_str(&text).map_err(|e| {
        bad(anyhow!(
            "{}: not a DCS rule set (rules/rep-NNN.json of a `[dcs] task = \"labmate\"` run): {e}",
            path.display()
        ))
    })?;
    rules.evaluate(&[1.0; 8]).map_err(|e| {
        bad(anyhow!(
            "{}: not a Labmate model (8 sonar inputs): {e}",
            path.display()
        ))
    })?;
    if rules.rules.first().map(|r| r.action.len()) != Some(2) {
        return Err(bad(anyhow!(
            "{}: a Labmate model has 2 actions (v, omega)",
            path.display()
        )));
    }
    if rules.links.is_empty() {
        eprintln!(
            "robot: {} has no `links` (written before they were exported): every rule takes part in the output, which differs from the trained network's",
            path.display()
        );
    }
    Ok(rules)
}

/// The mean action `μ(s)` (an unusable reading gives the prior's `[0, 0]`:
/// slowest speed, straight).
fn act(rules: &RuleSet, s: &[Real]) -> [Real; 2] {
    match rules.evaluate(s) {
        Ok((_, mu, _)) => [mu[0], mu[1]],
        Err(_) => [0.0, 0.0],
    }
}

/// The in-process trajectory: the simulator's Labmate (its own sonar ring
/// on its world, its own step) driven by the model's mean action for
/// `steps` steps, with no trial ends (a robot has none). Written as
/// `step,x,y,theta,crashed` like `sim-robot --trace`.
pub fn in_process(a: &RobotArgs, config: &DcsConfig, seed: u64) -> Result<(), CliError> {
    let model = a
        .model
        .as_ref()
        .ok_or_else(|| bad(anyhow!("--in-process needs --model rules/rep-NNN.json")))?;
    let rules = load_model(model)?;
    let mut s = setup(config, &a.ros, seed)?;
    let steps = a.steps.unwrap_or(200);
    let mut rng = SeedStreams::new(0).stream("unused");
    let mut rows = String::from("step,x,y,theta,crashed\n");
    let p0 = s.start;
    rows.push_str(&format!("0,{},{},{},0\n", p0.x, p0.y, p0.theta));
    let mut crashes = 0u64;
    let robot = LabmateRobot::new(&s.env);
    for k in 1..=steps {
        let before = s.env.pose().unwrap_or_default();
        let obs = s.env.sense(before, &mut rng);
        let u = act(&rules, &obs);
        s.env.step(&u, &mut rng);
        let p = s.env.pose().unwrap_or_default();
        // The Labmate stops on contact: a blocked move leaves the pose.
        let crashed = p == before && !robot.twist(&u).is_zero();
        crashes += u64::from(crashed);
        rows.push_str(&format!(
            "{k},{},{},{},{}\n",
            p.x, p.y, p.theta, crashed as u8
        ));
    }
    let p = s.env.pose().unwrap_or_default();
    let summary =
        serde_json::json!({"steps": steps, "crashes": crashes, "pose": [p.x, p.y, p.theta]});
    match &a.trace {
        Some(path) => {
            std::fs::write(path, rows).map_err(|e| failed(anyhow!("{}: {e}", path.display())))?;
            println!("{summary}");
        }
        None => {
            print!("{rows}");
            eprintln!("{summary}");
        }
    }
    Ok(())
}

#[derive(Debug, Default)]
struct Counts {
    scans: u64,
    ranges: u64,
    bad: u64,
    decisions: u64,
    stale_stops: u64,
    duplicates: u64,
}

/// The newest `Range` of each sonar.
struct Sonars {
    subs: Vec<RosSubscriber>,
    last: Vec<Option<(Range, Instant)>>,
}

/// `armyant robot` on a Labmate scenario.
pub fn robot(a: &RobotArgs, config: &DcsConfig, seed: u64) -> Result<(), CliError> {
    if a.rules.is_some() {
        return Err(bad(anyhow!(
            "{}: a Labmate scenario runs a DCS model: pass --model rules/rep-NNN.json of its run (not --rules)",
            a.scenario
        )));
    }
    let model = a.model.as_ref().ok_or_else(|| {
        bad(anyhow!(
            "{}: pass the trained DCS model with --model runs/{}/<run-id>/rules/rep-000.json",
            a.scenario,
            a.scenario
        ))
    })?;
    let rules = load_model(model)?;
    let s = setup(config, &a.ros, seed)?;
    let robot = LabmateRobot::new(&s.env);
    let mut trace = match &a.trace {
        Some(p) => {
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(p).map_err(|e| failed(anyhow!("{}: {e}", p.display())))?,
            );
            writeln!(
                f,
                "step,stamp,s1,s2,s3,s4,s5,s6,s7,s8,u_v,u_omega,linear_x,angular_z,latency_us"
            )?;
            Some(f)
        }
        None => None,
    };
    let stop = stop_flag()?;
    let mut node = RosNode::open(&NodeOptions {
        connect: a.connect.clone(),
        listen: Vec::new(),
        style: a.ros.style(),
        namespace: a.ros.namespace.clone(),
        name: "armyant_robot".into(),
    })
    .map_err(failed)?;
    let bad_name = |e| bad(anyhow!("{e}"));
    let mut cmd = node
        .publisher::<Twist>(&a.ros.cmd_topic)
        .map_err(bad_name)?;
    let scans = if a.ranges {
        None
    } else {
        Some(
            node.subscriber::<LaserScan>(&a.ros.scan_topic, 64)
                .map_err(bad_name)?,
        )
    };
    let mut sonars = Sonars {
        subs: Vec::new(),
        last: vec![None; robot.sonars()],
    };
    if a.ranges {
        for i in 1..=robot.sonars() {
            sonars.subs.push(
                node.subscriber::<Range>(&format!("{}{i}", a.range_prefix), 64)
                    .map_err(bad_name)?,
            );
        }
    }
    let input = match &scans {
        Some(sub) => sub.key().to_string(),
        None => format!(
            "{} Range topics {}1…{}{}",
            robot.sonars(),
            a.range_prefix,
            a.range_prefix,
            robot.sonars()
        ),
    };
    let (vmax, wmax) = robot.top_speeds();
    eprintln!(
        "robot: DCS model {} ({} rules) of {}, period {} s; publishing {}; reading the sonar fan from {input}; top speeds {vmax:.3} m/s, {wmax:.3} rad/s",
        model.display(),
        rules.rules.len(),
        a.scenario,
        s.dt,
        cmd.key(),
    );
    let zero = Twist::default();
    if !a.lockstep {
        cmd.publish(&zero).map_err(failed)?;
    }
    let stale = Duration::from_millis(a.stale_ms.max(1));
    let period = Duration::from_secs_f64(s.dt);
    let idle = a.idle_exit.map(Duration::from_secs_f64);
    let mut counts = Counts::default();
    let mut latencies: Vec<u64> = Vec::new();
    let mut last_input = Instant::now();
    let mut last_any = Instant::now();
    let mut last_decision: Option<Instant> = None;
    let mut last_stamp: Option<Time> = None;
    let mut stopped = true;
    let mut last_zero = Instant::now();
    let mut outcome = Ok(());
    while !stop.load(Ordering::SeqCst) {
        if a.steps.is_some_and(|n| counts.decisions >= n) {
            break;
        }
        // One reading of the fan: (stamp, readings, arrival of its newest part).
        let mut reading: Option<(Time, Vec<Real>, Instant)> = None;
        if let Some(sub) = &scans {
            match sub.recv_timeout(Duration::from_millis(20)) {
                Err(e) => {
                    outcome = Err(failed(e));
                    break;
                }
                Ok(None) => {}
                Ok(Some(r)) => {
                    last_any = r.at;
                    match LaserScan::decode(&r.payload) {
                        Ok(scan) => {
                            counts.scans += 1;
                            reading = Some((scan.header.stamp, robot.sonar_from_scan(&scan), r.at));
                        }
                        Err(e) => {
                            counts.bad += 1;
                            eprintln!("robot: undecodable LaserScan ({e}): stopping");
                            cmd.publish(&zero).map_err(failed)?;
                            stopped = true;
                        }
                    }
                }
            }
        } else {
            let mut fresh = false;
            for (i, sub) in sonars.subs.iter().enumerate() {
                for r in sub.drain().map_err(failed)? {
                    last_any = r.at;
                    match Range::decode(&r.payload) {
                        Ok(m) => {
                            counts.ranges += 1;
                            sonars.last[i] = Some((m, r.at));
                            fresh = true;
                        }
                        Err(e) => {
                            counts.bad += 1;
                            eprintln!(
                                "robot: undecodable Range on sonar {} ({e}): stopping",
                                i + 1
                            );
                            cmd.publish(&zero).map_err(failed)?;
                            stopped = true;
                        }
                    }
                }
            }
            if !fresh {
                std::thread::sleep(Duration::from_millis(2));
            }
            if fresh && sonars.last.iter().all(Option::is_some) {
                let parts: Vec<&(Range, Instant)> = sonars.last.iter().flatten().collect();
                let stamp = parts[0].0.header.stamp;
                let newest = parts.iter().map(|p| p.1).max().unwrap_or_else(Instant::now);
                let oldest = parts.iter().map(|p| p.1).min().unwrap_or_else(Instant::now);
                let same = parts.iter().all(|p| p.0.header.stamp == stamp);
                // Lock-step: a complete set of one step; real time: all fresh.
                let complete = if a.lockstep {
                    same
                } else {
                    newest.duration_since(oldest) <= stale
                };
                if complete {
                    let values = parts.iter().map(|p| robot.sonar_from_range(&p.0)).collect();
                    reading = Some((stamp, values, newest));
                }
            }
        }
        let now = Instant::now();
        let Some((stamp, values, at)) = reading else {
            if now.duration_since(last_input) > stale {
                if !stopped {
                    counts.stale_stops += 1;
                    eprintln!(
                        "robot: no sonar reading for {} ms: stopping (zero Twist)",
                        a.stale_ms
                    );
                    stopped = true;
                    cmd.publish(&zero).map_err(failed)?;
                    last_zero = now;
                } else if now.duration_since(last_zero) > Duration::from_secs(1) {
                    cmd.publish(&zero).map_err(failed)?;
                    last_zero = now;
                }
            }
            if idle.is_some_and(|d| now.duration_since(last_any) > d) {
                eprintln!(
                    "robot: nothing arrived for {:?}: exiting",
                    idle.unwrap_or_default()
                );
                break;
            }
            continue;
        };
        if a.lockstep && last_stamp == Some(stamp) {
            counts.duplicates += 1;
            continue;
        }
        last_input = at;
        if !a.lockstep && last_decision.is_some_and(|t| at.duration_since(t) < period) {
            continue;
        }
        if stopped && counts.decisions > 0 {
            eprintln!("robot: valid readings again: resuming");
        }
        stopped = false;
        let u = act(&rules, &values);
        let twist = robot.twist(&u);
        cmd.publish(&twist).map_err(failed)?;
        let latency = at.elapsed().as_micros() as u64;
        latencies.push(latency);
        last_decision = Some(at);
        last_stamp = Some(stamp);
        if let Some(f) = trace.as_mut() {
            let cells: Vec<String> = values.iter().map(|v| v.to_string()).collect();
            writeln!(
                f,
                "{},{},{},{},{},{},{},{}",
                counts.decisions,
                stamp.as_secs_f64(),
                cells.join(","),
                u[0],
                u[1],
                twist.linear.x,
                twist.angular.z,
                latency
            )?;
        }
        counts.decisions += 1;
    }
    let _ = cmd.publish(&zero);
    std::thread::sleep(Duration::from_millis(100));
    if let Some(f) = trace.as_mut() {
        f.flush()?;
    }
    latencies.sort_unstable();
    let dropped: u64 = scans.iter().map(|s| s.dropped()).sum::<u64>()
        + sonars.subs.iter().map(|s| s.dropped()).sum::<u64>();
    let summary = serde_json::json!({
        "decisions": counts.decisions,
        "scans": counts.scans,
        "ranges": counts.ranges,
        "undecodable": counts.bad,
        "dropped": dropped,
        "duplicate_readings": counts.duplicates,
        "stale_stops": counts.stale_stops,
        "latency_us": {
            "n": latencies.len(),
            "median": percentile(&latencies, 50.0),
            "p99": percentile(&latencies, 99.0),
            "max": latencies.last().copied().unwrap_or(0),
        },
        "interrupted": stop.load(Ordering::SeqCst),
    });
    println!("{summary}");
    eprintln!("robot: stopped (zero Twist sent)");
    outcome
}
