//! Per-step traces for the replay (`armyant replay`): what a robot sensed,
//! did and was paid at every recorded step, beside the positions of
//! `trajectories.csv` (same trials, same step numbers).
//!
//! ```text
//! steps.csv (trials)   controller,rep,trial,step,x,y,theta,s3,s2,s1,s0,left,right,payoff,rule_index,rule
//! steps.csv ([dlcs])   mode,rep,trial,agent,step,x,y,theta,s3,s2,s1,s0,left,right,payoff,rule_index,rule,sent_classifiers,accepted_classifiers
//! ```
//!
//! Row `step = 0` is the pose after reset and what the detectors report
//! there (no action, payoff or rule). Row `k ≥ 1` is the pose after step
//! `k`, what the detectors report at that pose, the wheels commanded at
//! step `k` (`1` = tread on), its payoff, and the classifier that posted
//! the command (`rule_index` = its population index, `rule` = `condition :
//! action`; empty for the random controller or when no rule posted). The
//! `[dlcs]` columns `sent_classifiers` / `accepted_classifiers` count the
//! classifier messages the agent broadcast / took into its rule list during
//! step `k`.

use armyant_core::Real;
use armyant_envs::animat::{AnimatSensors, Wheels};
use armyant_lcs::ClassifierSystem;
use armyant_sim::Pose;
use std::fmt::Write as _;

/// One recorded step of an animat.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepSample {
    /// Pose after the step (after reset for step 0).
    pub pose: Pose,
    /// What the detectors report at that pose.
    pub sensors: AnimatSensors,
    /// The command of this step (`None` for step 0).
    pub wheels: Option<Wheels>,
    /// The step's payoff (`None` for step 0).
    pub payoff: Option<Real>,
    /// The classifier that posted the command: population index, `condition : action`.
    pub rule: Option<(usize, String)>,
    /// `[dlcs]`: classifier messages broadcast and accepted during the step.
    pub exchange: Option<(u64, u64)>,
}

impl StepSample {
    /// The state after reset.
    pub fn start(pose: Pose, sensors: AnimatSensors) -> Self {
        Self {
            pose,
            sensors,
            wheels: None,
            payoff: None,
            rule: None,
            exchange: None,
        }
    }
}

/// A recorded trial's steps. `who` is the controller (trials) or
/// `mode` (dlcs); `agent` is set for the `[dlcs]` family.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepTrace {
    /// Controller or mode.
    pub who: String,
    /// Repetition (0-based).
    pub rep: usize,
    /// Trial (0-based).
    pub trial: usize,
    /// Agent index (`[dlcs]`).
    pub agent: Option<usize>,
    /// Steps, from the reset on.
    pub steps: Vec<StepSample>,
}

/// The classifier that posted the last cycle's first effector message.
pub fn acting_rule(lcs: &ClassifierSystem) -> Option<(usize, String)> {
    if lcs.outputs().is_empty() {
        return None;
    }
    let &i = lcs.winners().first()?;
    let c = lcs.population().get(i)?;
    let cond: Vec<String> = c.conditions.iter().map(ToString::to_string).collect();
    Some((i, format!("{} : {}", cond.join(" "), c.action)))
}

fn bit(b: bool) -> u8 {
    u8::from(b)
}

fn row(s: &mut String, x: &StepSample) {
    let [s3, s2, s1, s0] = x.sensors.bits();
    let _ = write!(
        s,
        ",{},{},{},{},{},{},{}",
        x.pose.x,
        x.pose.y,
        x.pose.theta,
        bit(s3),
        bit(s2),
        bit(s1),
        bit(s0)
    );
    match x.wheels {
        Some(w) => {
            let _ = write!(s, ",{},{}", bit(w.left), bit(w.right));
        }
        None => s.push_str(",,"),
    }
    match x.payoff {
        Some(p) => {
            let _ = write!(s, ",{p}");
        }
        None => s.push(','),
    }
    match &x.rule {
        Some((i, text)) => {
            let _ = write!(s, ",{i},{text}");
        }
        None => s.push_str(",,"),
    }
}

/// `steps.csv` of the trials family.
pub fn trials_steps_csv(traces: &[StepTrace]) -> String {
    let mut s = String::from(
        "controller,rep,trial,step,x,y,theta,s3,s2,s1,s0,left,right,payoff,rule_index,rule\n",
    );
    for t in traces {
        for (k, x) in t.steps.iter().enumerate() {
            let _ = write!(s, "{},{},{},{k}", t.who, t.rep, t.trial + 1);
            row(&mut s, x);
            s.push('\n');
        }
    }
    s
}

/// `steps.csv` of the `[dlcs]` family.
pub fn dlcs_steps_csv(traces: &[StepTrace]) -> String {
    let mut s = String::from(
        "mode,rep,trial,agent,step,x,y,theta,s3,s2,s1,s0,left,right,payoff,rule_index,rule,sent_classifiers,accepted_classifiers\n",
    );
    for t in traces {
        for (k, x) in t.steps.iter().enumerate() {
            let _ = write!(
                s,
                "{},{},{},{},{k}",
                t.who,
                t.rep,
                t.trial,
                t.agent.unwrap_or(0)
            );
            row(&mut s, x);
            match x.exchange {
                Some((sent, acc)) => {
                    let _ = write!(s, ",{sent},{acc}");
                }
                None => s.push_str(",,"),
            }
            s.push('\n');
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_start_row_leaves_action_payoff_and_rule_empty() {
        let t = StepTrace {
            who: "a".into(),
            rep: 0,
            trial: 0,
            agent: None,
            steps: vec![
                StepSample::start(
                    Pose {
                        x: 1.0,
                        y: 2.0,
                        theta: 0.5,
                    },
                    AnimatSensors {
                        left_obstacle: true,
                        ..Default::default()
                    },
                ),
                StepSample {
                    wheels: Some(Wheels {
                        left: true,
                        right: false,
                    }),
                    payoff: Some(-1.5),
                    rule: Some((3, "011### : 11##01".into())),
                    ..StepSample::start(
                        Pose {
                            x: 3.0,
                            y: 4.0,
                            theta: 0.0,
                        },
                        AnimatSensors::default(),
                    )
                },
            ],
        };
        let csv = trials_steps_csv(&[t]);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[1], "a,0,1,0,1,2,0.5,1,0,0,0,,,,,");
        assert_eq!(lines[2], "a,0,1,1,3,4,0,0,0,0,0,1,0,-1.5,3,011### : 11##01");
        let header_cols = lines[0].split(',').count();
        assert!(lines.iter().all(|l| l.split(',').count() == header_cols));
    }
}
