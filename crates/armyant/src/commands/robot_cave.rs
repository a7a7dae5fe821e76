//! `armyant robot` for the SSX cave scenarios (`[navigation] task = "ssx"`
//! or `"compare"`): the SSX fuzzy navigator (`--controller fuzzy`, the
//! default; self-tuning as the scenario says) or the cave's two-layer
//! subsumption network (`--controller subsumption`: goal seeking, crisp
//! obstacle avoidance) drives a ROS 2 robot from its laser scan (the cave's
//! acoustic fan) and odometry (the goal's bearing and distance).
//!
//! The course scenarios (CALVIN, BOB) are refused: their path-following
//! layers read cameras and line detectors, which a laser scan cannot give.

use super::robot::{RobotArgs, percentile, stop_flag};
use crate::CliError;
use anyhow::anyhow;
use armyant_control::fuzzy::{SelfTuner, Ssx, SsxParams, SsxSenses};
use armyant_control::subsumption::{Network, cave};
use armyant_core::SeedStreams;
use armyant_envs::course::{Cave, CaveParams, cave_sonar, nearest_echo};
use armyant_ros::msg::{LaserScan, Odometry, RosMessage, Twist};
use armyant_ros::{CaveRobot, CaveSenses, NodeOptions, RosNode};
use armyant_scenario::Family;
use armyant_scenario::family::navigation::{NavigationConfig, Task};
use std::io::Write;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

fn bad(e: impl Into<anyhow::Error>) -> CliError {
    CliError::BadInput(e.into())
}

fn failed(e: impl Into<anyhow::Error>) -> CliError {
    CliError::Failed(e.into())
}

/// The `[navigation]` config of a cave scenario, or `None`.
pub fn cave_config(family: &Family) -> Option<&NavigationConfig> {
    match family {
        Family::Navigation(c) if matches!(c.task, Task::Ssx | Task::Compare) => Some(c),
        _ => None,
    }
}

enum Driver {
    Fuzzy(Box<Ssx>),
    Subsumption(Network<SsxSenses>),
}

impl Driver {
    /// `(speed, turn)` as fractions of the top speed and turn rate.
    fn act(&mut self, s: &CaveSenses) -> (f64, f64) {
        let s = SsxSenses {
            obstacle_range: s.obstacle_range,
            obstacle_bearing: s.obstacle_bearing,
            goal_bearing: s.goal_bearing,
            goal_distance: s.goal_distance,
        };
        match self {
            Driver::Fuzzy(nav) => {
                let c = nav.step(s);
                (c.speed, c.turn)
            }
            Driver::Subsumption(net) => {
                let (c, _) = net.step(&s);
                (c.speed, c.steer)
            }
        }
    }
}

/// The cave robot's settings of `config`.
pub fn cave_params(config: &NavigationConfig) -> CaveParams {
    CaveParams {
        rocks: config.rocks,
        range_noise: config.range_noise,
        range_bias: config.range_bias,
        bearing_noise_deg: config.bearing_noise_deg,
        ..CaveParams::default()
    }
}

/// The cave `armyant run` draws for map `rep` of `seed`.
pub fn cave(config: &NavigationConfig, seed: u64, rep: usize) -> Cave {
    Cave::new(
        &cave_params(config),
        &SeedStreams::new(seed).child(&format!("cave/{rep}")),
    )
}

fn parse_goal(s: &str) -> Result<(f64, f64), CliError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| bad(anyhow!("--goal {s}: {e}")))?;
    match v[..] {
        [x, y] if x.is_finite() && y.is_finite() => Ok((x, y)),
        _ => Err(bad(anyhow!(
            "--goal wants X,Y (metres, odometry frame), got `{s}`"
        ))),
    }
}

fn driver(a: &RobotArgs, config: &NavigationConfig) -> Result<(String, Driver), CliError> {
    let name = a.controller.clone().unwrap_or_else(|| "fuzzy".into());
    let driver = match name.as_str() {
        "fuzzy" => Driver::Fuzzy(Box::new(
            Ssx::new(SsxParams {
                rule_base: config.rule_base.clone(),
                tuner: SelfTuner {
                    rate: config.tuning_rate,
                    ..SelfTuner::default()
                },
            })
            .map_err(bad)?,
        )),
        "fuzzy_untuned" => Driver::Fuzzy(Box::new(
            Ssx::new(SsxParams {
                rule_base: config.rule_base.clone(),
                tuner: SelfTuner {
                    rate: 0.0,
                    ..SelfTuner::default()
                },
            })
            .map_err(bad)?,
        )),
        "subsumption" => Driver::Subsumption(cave::network()),
        "lcs" => {
            return Err(bad(anyhow!(
                "{}: the cave's classifier system learns during the run and is not saved; `armyant robot` drives `fuzzy`, `fuzzy_untuned` or `subsumption` here",
                a.scenario
            )));
        }
        other => {
            return Err(bad(anyhow!(
                "{}: no cave controller `{other}` (fuzzy, fuzzy_untuned, subsumption)",
                a.scenario
            )));
        }
    };
    Ok((name, driver))
}

/// The in-process trajectory: the simulator's own cave robot (its fan on
/// its world without noise, its own step) driven by the
/// controller until the goal or the time limit (or `--steps`), written as
/// `step,x,y,theta,crashed` like `sim-robot --trace`.
pub fn in_process(a: &RobotArgs, config: &NavigationConfig, seed: u64) -> Result<(), CliError> {
    let (_, mut driver) = driver(a, config)?;
    let mut cave = cave(config, seed, a.ros.rep);
    let params = cave_params(config);
    let sonar = cave_sonar(&params);
    let steps = a.steps.unwrap_or(u64::MAX);
    let mut rows = String::from("step,x,y,theta,crashed\n");
    let p0 = cave.pose();
    rows.push_str(&format!("0,{},{},{},0\n", p0.x, p0.y, p0.theta));
    let mut k = 0u64;
    while k < steps {
        let Some(r) = cave.sense() else { break };
        // The fan's raw ranges, without the simulator's noise (a robot's
        // scanner brings its own): the nearest echo by the simulator's rule.
        let (obstacle_range, obstacle_bearing) = match nearest_echo(&r.beams, &params) {
            Some((k, rim)) => (rim, sonar.angles[k]),
            None => (f64::INFINITY, 0.0),
        };
        let s = CaveSenses {
            obstacle_range,
            obstacle_bearing,
            goal_bearing: r.goal_bearing,
            goal_distance: r.goal_distance,
        };
        let (speed, turn) = driver.act(&s);
        let hit = cave.apply(speed, turn);
        k += 1;
        let p = cave.pose();
        rows.push_str(&format!("{k},{},{},{},{}\n", p.x, p.y, p.theta, hit as u8));
    }
    let score = cave.score();
    let summary =
        serde_json::json!({"steps": k, "reached": score.reached, "collisions": score.collisions});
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

/// `armyant robot` on a cave scenario.
pub fn robot(a: &RobotArgs, config: &NavigationConfig, seed: u64) -> Result<(), CliError> {
    if a.rules.is_some() || a.model.is_some() || a.ranges {
        return Err(bad(anyhow!(
            "{}: the cave navigators take no --rules, --model or --ranges (choose one with --controller fuzzy|subsumption)",
            a.scenario
        )));
    }
    if a.in_process {
        return in_process(a, config, seed);
    }
    let (name, mut driver) = driver(a, config)?;
    let params = cave_params(config);
    let goal = match &a.goal {
        Some(g) => parse_goal(g)?,
        None => CaveRobot::default_goal(&params),
    };
    let robot = CaveRobot::new(&params, goal);
    let mut trace = match &a.trace {
        Some(p) => {
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(p).map_err(|e| failed(anyhow!("{}: {e}", p.display())))?,
            );
            writeln!(
                f,
                "step,stamp,obstacle_range,obstacle_bearing,goal_bearing,goal_distance,speed,turn,linear_x,angular_z,latency_us"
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
    let scans = node
        .subscriber::<LaserScan>(&a.ros.scan_topic, 64)
        .map_err(bad_name)?;
    let odoms = node
        .subscriber::<Odometry>(&a.ros.odom_topic, 256)
        .map_err(bad_name)?;
    let (vmax, wmax) = robot.top_speeds();
    eprintln!(
        "robot: cave controller `{name}` of {}, goal ({:.2}, {:.2}) m in the odometry frame; publishing {}; subscribed {} and {}; top speeds {vmax:.3} m/s, {wmax:.3} rad/s",
        a.scenario,
        goal.0,
        goal.1,
        cmd.key(),
        scans.key(),
        odoms.key()
    );
    let zero = Twist::default();
    if !a.lockstep {
        cmd.publish(&zero).map_err(failed)?;
    }
    let stale = Duration::from_millis(a.stale_ms.max(1));
    let period = Duration::from_secs_f64(armyant_envs::course::CAVE_DT);
    let idle = a.idle_exit.map(Duration::from_secs_f64);
    let (mut n_scans, mut n_odoms, mut bad_scans, mut bad_odoms) = (0u64, 0u64, 0u64, 0u64);
    let (mut decisions, mut stale_stops) = (0u64, 0u64);
    let mut latencies: Vec<u64> = Vec::new();
    let mut odom: Option<Odometry> = None;
    let (mut last_scan, mut last_odom, mut last_any) =
        (Instant::now(), Instant::now(), Instant::now());
    let mut last_decision: Option<Instant> = None;
    let mut last_stamp = None;
    let mut stopped = true;
    let mut last_zero = Instant::now();
    let mut outcome = Ok(());
    while !stop.load(Ordering::SeqCst) {
        if a.steps.is_some_and(|n| decisions >= n) {
            break;
        }
        let got = match scans.recv_timeout(Duration::from_millis(20)) {
            Ok(g) => g,
            Err(e) => {
                outcome = Err(failed(e));
                break;
            }
        };
        for r in odoms.drain().map_err(failed)? {
            last_any = r.at;
            match Odometry::decode(&r.payload) {
                Ok(o) if o.pose_is_finite() => {
                    n_odoms += 1;
                    odom = Some(o);
                    last_odom = r.at;
                }
                _ => {
                    bad_odoms += 1;
                    eprintln!("robot: undecodable or non-finite Odometry: stopping");
                    cmd.publish(&zero).map_err(failed)?;
                    stopped = true;
                }
            }
        }
        let now = Instant::now();
        let Some(r) = got else {
            if now.duration_since(last_scan) > stale {
                if !stopped {
                    stale_stops += 1;
                    eprintln!(
                        "robot: no LaserScan for {} ms: stopping (zero Twist)",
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
                break;
            }
            continue;
        };
        last_any = r.at;
        let scan = match LaserScan::decode(&r.payload) {
            Ok(s) => s,
            Err(e) => {
                bad_scans += 1;
                eprintln!("robot: undecodable LaserScan ({e}): stopping");
                cmd.publish(&zero).map_err(failed)?;
                stopped = true;
                continue;
            }
        };
        n_scans += 1;
        if a.lockstep && last_stamp == Some(scan.header.stamp) {
            continue;
        }
        last_scan = r.at;
        let Some(o) = &odom else { continue };
        if !a.lockstep && last_decision.is_some_and(|t| r.at.duration_since(t) < period) {
            continue;
        }
        if r.at.saturating_duration_since(last_odom) > stale {
            if !stopped {
                stale_stops += 1;
                eprintln!(
                    "robot: no Odometry for {} ms: stopping (zero Twist)",
                    a.stale_ms
                );
                stopped = true;
                cmd.publish(&zero).map_err(failed)?;
            }
            continue;
        }
        stopped = false;
        let s = robot.sense(&scan, o);
        let (speed, turn) = driver.act(&s);
        let twist = robot.twist(speed, turn);
        cmd.publish(&twist).map_err(failed)?;
        let latency = r.at.elapsed().as_micros() as u64;
        latencies.push(latency);
        last_decision = Some(r.at);
        last_stamp = Some(scan.header.stamp);
        if let Some(f) = trace.as_mut() {
            writeln!(
                f,
                "{decisions},{},{},{},{},{},{speed},{turn},{},{},{latency}",
                scan.header.stamp.as_secs_f64(),
                s.obstacle_range,
                s.obstacle_bearing,
                s.goal_bearing,
                s.goal_distance,
                twist.linear.x,
                twist.angular.z,
            )?;
        }
        decisions += 1;
    }
    let _ = cmd.publish(&zero);
    std::thread::sleep(Duration::from_millis(100));
    if let Some(f) = trace.as_mut() {
        f.flush()?;
    }
    latencies.sort_unstable();
    println!(
        "{}",
        serde_json::json!({
            "decisions": decisions,
            "scans": n_scans,
            "odometry": n_odoms,
            "undecodable": {"scan": bad_scans, "odometry": bad_odoms},
            "stale_stops": stale_stops,
            "latency_us": {
                "n": latencies.len(),
                "median": percentile(&latencies, 50.0),
                "p99": percentile(&latencies, 99.0),
            },
            "interrupted": stop.load(Ordering::SeqCst),
        })
    );
    eprintln!("robot: stopped (zero Twist sent)");
    outcome
}
