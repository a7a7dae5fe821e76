//! `armyant robot` / `sim-robot` for `[dcs] task = "labmate"` scenarios: a
//! trained DCS model (`rules/rep-NNN.json` of a run) drives a ROS 2 robot
//! from its laser scan (or one `sensor_msgs/Range` per sonar) through the
//! simulator's sonar ring, taking the learned actor's mean action `μ(s)`
//! (no exploration, no learning), as the run's test trials do.

use super::robot::{
    Loop, RobotArgs, RosArgs, drive_options, finish, open_drive, open_trace, say_common, stop_flag,
    trace_writer, write_simulated,
};
use crate::CliError;
use anyhow::anyhow;
use armyant_core::{Environment, Real, SeedStreams};
use armyant_dcs::RuleSet;
use armyant_envs::labmate::{Labmate, LabmateMap, LabmateParams, SonarModel};
use armyant_ros::LabmateRobot;
use armyant_ros::drive::{Control, DriveOptions, Reading};
use armyant_ros::msg::Twist;
use armyant_scenario::Family;
use armyant_scenario::family::dcs::{DcsConfig, DcsTask};
use armyant_sim::Pose;
use std::path::Path;
use std::time::Duration;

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
    let base = config.labmate_params();
    let params = LabmateParams {
        sonar: SonarModel {
            noise: 0.0,
            ..base.sonar
        },
        ..base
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
    let text = armyant_core::input::read_text(path, armyant_core::input::MAX_INPUT_BYTES)
        .map_err(|e| bad(anyhow!("{}: {e}", path.display())))?;
    let rules: RuleSet = serde_json::from_str(&text).map_err(|e| {
        bad(anyhow!(
            "{}: not a DCS rule set (rules/rep-NNN.json of a `[dcs] task = \"labmate\"` run): {e}",
            path.display()
        ))
    })?;
    rules
        .check()
        .map_err(|e| bad(anyhow!("{}: not a whole DCS rule set: {e}", path.display())))?;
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
    write_simulated(a.trace.as_ref(), rows, summary)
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
    let n_sonars = robot.sonars();
    let n_rules = rules.rules.len();
    let mut control = LabmateControl {
        robot,
        rules,
        last: None,
    };
    let mut trace = open_trace(a.trace.as_ref(), LabmateControl::TRACE_COLUMNS)?;
    let stop = stop_flag()?;
    let range_topics = a.ranges.then(|| {
        (1..=n_sonars)
            .map(|i| format!("{}{i}", a.range_prefix))
            .collect()
    });
    let mut drive = open_drive(
        a,
        DriveOptions {
            range_topics,
            period: Duration::from_secs_f64(s.dt),
            undecodable_is_silence: true,
            ..drive_options(a)
        },
    )?;
    let input = match drive.scan_key() {
        Some(key) => key.to_string(),
        None => format!(
            "{n_sonars} Range topics {}1…{}{n_sonars}",
            a.range_prefix, a.range_prefix,
        ),
    };
    let (vmax, wmax) = control.robot.top_speeds();
    eprintln!(
        "robot: DCS model {} ({n_rules} rules) of {}, period {} s; publishing {}; reading the sonar fan from {input}; top speeds {vmax:.3} m/s, {wmax:.3} rad/s",
        model.display(),
        a.scenario,
        s.dt,
        drive.cmd_key(),
    );
    let run = drive.run(&mut control, trace_writer(&mut trace), &stop, |e| {
        say_common(&e, a.stale_ms, "sonar reading", "readings")
    });
    finish(run, Loop::Labmate)
}

/// A DCS model on a Labmate robot.
struct LabmateControl {
    robot: LabmateRobot,
    rules: RuleSet,
    /// The last decision: the sonar readings and the action.
    last: Option<(Vec<Real>, [Real; 2])>,
}

impl Control for LabmateControl {
    const TRACE_COLUMNS: &str = "s1,s2,s3,s4,s5,s6,s7,s8,u_v,u_omega";

    fn decide(&mut self, r: &Reading<'_>) -> Twist {
        let values: Vec<Real> = match r.scan {
            Some(scan) => self.robot.sonar_from_scan(scan),
            None => r
                .ranges
                .iter()
                .map(|m| self.robot.sonar_from_range(m))
                .collect(),
        };
        let u = act(&self.rules, &values);
        self.last = Some((values, u));
        self.robot.twist(&u)
    }

    fn trace_fields(&self) -> String {
        let Some((values, u)) = &self.last else {
            return String::new();
        };
        let cells: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        format!("{},{},{}", cells.join(","), u[0], u[1])
    }
}
