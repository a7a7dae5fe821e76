//! `armyant robot` for the SSX cave scenarios (`[navigation] task = "ssx"`
//! or `"compare"`): the SSX fuzzy navigator (`--controller fuzzy`, the
//! default; self-tuning as the scenario says) or the cave's two-layer
//! subsumption network (`--controller subsumption`: goal seeking, crisp
//! obstacle avoidance) drives a ROS 2 robot from its laser scan (the cave's
//! acoustic fan) and odometry (the goal's bearing and distance).
//!
//! The course scenarios (CALVIN, BOB) read camera images instead:
//! `robot_course.rs`.

use super::robot::{
    Loop, RobotArgs, drive_options, finish, open_drive, open_trace, say_common, stop_flag,
    trace_writer, write_simulated,
};
use crate::CliError;
use anyhow::anyhow;
use armyant_control::fuzzy::{SelfTuner, Ssx, SsxParams, SsxSenses};
use armyant_control::subsumption::{Network, cave};
use armyant_core::SeedStreams;
use armyant_envs::course::{Cave, CaveParams, cave_sonar, nearest_echo};
use armyant_ros::drive::{Control, DriveOptions, Event, Reading};
use armyant_ros::msg::Twist;
use armyant_ros::{CaveRobot, CaveSenses};
use armyant_scenario::Family;
use armyant_scenario::family::navigation::{NavigationConfig, Task};
use std::time::Duration;

fn bad(e: impl Into<anyhow::Error>) -> CliError {
    CliError::BadInput(e.into())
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
    write_simulated(a.trace.as_ref(), rows, summary)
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
    let (name, driver) = driver(a, config)?;
    let params = cave_params(config);
    let goal = match &a.goal {
        Some(g) => parse_goal(g)?,
        None => CaveRobot::default_goal(&params),
    };
    let robot = CaveRobot::new(&params, goal);
    let mut control = CaveControl {
        robot,
        driver,
        last: None,
    };
    let mut trace = open_trace(a.trace.as_ref(), CaveControl::TRACE_COLUMNS)?;
    let stop = stop_flag()?;
    let mut drive = open_drive(
        a,
        DriveOptions {
            odom_topic: Some(a.ros.odom_topic.clone()),
            period: Duration::from_secs_f64(armyant_envs::course::CAVE_DT),
            ..drive_options(a)
        },
    )?;
    let (vmax, wmax) = control.robot.top_speeds();
    eprintln!(
        "robot: cave controller `{name}` of {}, goal ({:.2}, {:.2}) m in the odometry frame; publishing {}; subscribed {} and {}; top speeds {vmax:.3} m/s, {wmax:.3} rad/s",
        a.scenario,
        goal.0,
        goal.1,
        drive.cmd_key(),
        drive.scan_key().unwrap_or_default(),
        drive.odom_key().unwrap_or_default(),
    );
    let run = drive.run(&mut control, trace_writer(&mut trace), &stop, |e| match e {
        Event::NonFiniteOdometry | Event::UndecodableOdometry(_) => {
            eprintln!("robot: undecodable or non-finite Odometry: stopping")
        }
        // The cave's loop exits silently and says nothing more.
        Event::WaitingForOdometry | Event::Resumed | Event::IdleExit(_) => {}
        e => say_common(&e, a.stale_ms, "LaserScan", "scans"),
    });
    finish(run, Loop::Cave)
}

/// A cave navigator on a robot.
struct CaveControl {
    robot: CaveRobot,
    driver: Driver,
    /// The last decision: senses, speed and turn.
    last: Option<(CaveSenses, f64, f64)>,
}

impl Control for CaveControl {
    const TRACE_COLUMNS: &str =
        "obstacle_range,obstacle_bearing,goal_bearing,goal_distance,speed,turn";

    fn decide(&mut self, r: &Reading<'_>) -> Twist {
        let (Some(scan), Some(o)) = (r.scan, r.odometry) else {
            return Twist::default();
        };
        let s = self.robot.sense(scan, o);
        let (speed, turn) = self.driver.act(&s);
        self.last = Some((s, speed, turn));
        self.robot.twist(speed, turn)
    }

    fn trace_fields(&self) -> String {
        let Some((s, speed, turn)) = &self.last else {
            return String::new();
        };
        format!(
            "{},{},{},{},{speed},{turn}",
            s.obstacle_range, s.obstacle_bearing, s.goal_bearing, s.goal_distance,
        )
    }
}
