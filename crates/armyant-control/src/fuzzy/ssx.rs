//! The SSX navigator: goal seeking and obstacle avoidance, each a tiny fuzzy
//! system, fused by how near the nearest obstacle is; the distance terms
//! tune themselves without supervision.
//!
//! Seed 000, the SSX thesis abstract: "a combination of simple fusion of
//! robot behaviors and self-tuning membership functions", for a robot whose
//! acoustic distance and direction readings are imprecise, with a small rule
//! base. The rule base here has nine rules (three goal seeking, six
//! avoidance).

use super::inference::{DEFAULT_SAMPLES, Mamdani, Rule, Sugeno, Variable};
use super::membership::Membership;
use super::tuning::SelfTuner;
use crate::error::ControlError;
use armyant_core::Real;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// What the navigator reads each step (all may be noisy).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SsxSenses {
    /// Range to the nearest obstacle echo (m); `Real::INFINITY` when none.
    pub obstacle_range: Real,
    /// Bearing of that echo (rad, + = left).
    pub obstacle_bearing: Real,
    /// Bearing of the goal (rad, + = left).
    pub goal_bearing: Real,
    /// Distance to the goal (m).
    pub goal_distance: Real,
}

/// What the navigator commands.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SsxCommand {
    /// Turn rate as a fraction of the maximum, in `[-1, 1]` (+ = left).
    pub turn: Real,
    /// Speed as a fraction of the maximum, in `[0, 1]`.
    pub speed: Real,
    /// How much obstacle avoidance weighed in the fusion, `[0, 1]`.
    pub avoid_weight: Real,
}

/// Settings of the SSX navigator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SsxParams {
    /// Range (m, from the robot's rim) below which an obstacle is fully
    /// "near": 0.2 m, tuned on the cave maps — with 0.6 m the robot read
    /// every passage narrower than about 1.8 m as blocked and stalled on
    /// two thirds of the maps.
    pub near: Real,
    /// Range (m) beyond which an obstacle is fully "far": 0.9 m, for the
    /// same reason (2 m made medium-range echoes dominate in narrow caves).
    pub far: Real,
    /// The self-tuner applied to the distance terms (`rate = 0` turns it off).
    pub tuner: SelfTuner,
}

impl Default for SsxParams {
    fn default() -> Self {
        Self {
            near: 0.2,
            far: 0.9,
            tuner: SelfTuner::default(),
        }
    }
}

/// The navigator.
#[derive(Debug, Clone)]
pub struct Ssx {
    params: SsxParams,
    goal: Sugeno,
    avoid: Mamdani,
    distance: Variable,
    /// The side (+1 left, −1 right) avoidance turns to for an obstacle dead
    /// ahead: chosen toward the goal when avoidance starts, kept while it
    /// lasts, so the robot follows one side of an obstacle instead of
    /// dithering in front of it.
    side: Real,
    /// Best goal distance so far, and steps since it last improved.
    best: Real,
    stalled: u32,
    /// Steps left of boundary following (goal seeking off).
    follow: u32,
}

/// Steps without 0.5 m of progress before the robot gives up seeking the
/// goal directly and follows the obstacle boundary (75 steps: 15 s at the
/// 5 Hz the cave runs use); it follows for as long again.
const STALL_STEPS: u32 = 75;

fn tri(a: Real, b: Real, c: Real) -> Membership {
    Membership::Triangle { a, b, c }
}

impl Ssx {
    /// Builds the navigator and its rule bases.
    pub fn new(params: SsxParams) -> Result<Ssx, ControlError> {
        let (n, f) = (params.near, params.far);
        let mid = 0.5 * (n + f);
        // Distance: near / medium / far, shoulders open to both ends.
        let distance = Variable::new(
            "obstacle_range",
            vec![
                Membership::Trapezoid {
                    a: -1.0,
                    b: -1.0,
                    c: n,
                    d: mid,
                },
                tri(n, mid, f),
                Membership::Trapezoid {
                    a: mid,
                    b: f,
                    c: 1e9,
                    d: 1e9,
                },
            ],
        );
        let p = std::f64::consts::PI;
        let bearing = |name: &str| {
            Variable::new(
                name,
                vec![
                    Membership::Trapezoid {
                        a: -p - 1.0,
                        b: -p - 1.0,
                        c: -FRAC_PI_2,
                        d: 0.0,
                    },
                    tri(-FRAC_PI_2, 0.0, FRAC_PI_2),
                    Membership::Trapezoid {
                        a: 0.0,
                        b: FRAC_PI_2,
                        c: p + 1.0,
                        d: p + 1.0,
                    },
                ],
            )
        };
        // Goal seeking (Sugeno, zero order): right → turn right, ahead → straight, left → left.
        let goal = Sugeno::new(
            vec![bearing("goal_bearing")],
            vec![
                Rule {
                    antecedent: vec![Some(0)],
                    consequent: vec![-1.0],
                },
                Rule {
                    antecedent: vec![Some(1)],
                    consequent: vec![0.0],
                },
                Rule {
                    antecedent: vec![Some(2)],
                    consequent: vec![1.0],
                },
            ],
        )?;
        // Avoidance (Mamdani): ahead and near → hard left, ahead at medium
        // range → soft left (the remembered side mirrors both); near on one
        // side → veer softly away; medium on one side → hold course, so the
        // robot slides along a wall instead of bouncing off it.
        let turn = Variable::new(
            "turn",
            vec![
                tri(-1.0, -1.0, -0.5),
                tri(-1.0, -0.5, 0.0),
                tri(-0.5, 0.0, 0.5),
                tri(0.0, 0.5, 1.0),
                tri(0.5, 1.0, 1.0),
            ],
        );
        let (soft_r, straight, soft_l, hard_l) = (1, 2, 3, 4);
        let avoid = Mamdani::new(
            vec![distance.clone(), bearing("obstacle_bearing")],
            turn,
            vec![
                Rule {
                    antecedent: vec![Some(0), Some(0)],
                    consequent: soft_l,
                },
                Rule {
                    antecedent: vec![Some(0), Some(1)],
                    consequent: hard_l,
                },
                Rule {
                    antecedent: vec![Some(0), Some(2)],
                    consequent: soft_r,
                },
                Rule {
                    antecedent: vec![Some(1), Some(0)],
                    consequent: straight,
                },
                Rule {
                    antecedent: vec![Some(1), Some(1)],
                    consequent: soft_l,
                },
                Rule {
                    antecedent: vec![Some(1), Some(2)],
                    consequent: straight,
                },
            ],
            (-1.0, 1.0),
            DEFAULT_SAMPLES,
        )?;
        Ok(Ssx {
            params,
            goal,
            avoid,
            distance,
            side: 1.0,
            best: Real::INFINITY,
            stalled: 0,
            follow: 0,
        })
    }

    /// The current (possibly tuned) distance terms.
    pub fn distance_terms(&self) -> &Variable {
        &self.distance
    }

    /// One control step; tunes the distance terms on the reading first.
    pub fn step(&mut self, s: SsxSenses) -> SsxCommand {
        let range = if s.obstacle_range.is_finite() {
            s.obstacle_range
        } else {
            1e6
        };
        if self.params.tuner.rate > 0.0 && s.obstacle_range.is_finite() {
            // Only the interior "medium" term is tuned: its centre follows
            // where mid-range echoes fall (a biased sensor shifts it). The
            // open shoulders stay anchored — pulling "near" toward the data
            // widened it until every echo read as near (on the caves the
            // all-terms tuner lost 12 points of success rate).
            let mut medium = Variable::new("medium", vec![self.distance.terms[1]]);
            self.params.tuner.observe(&mut medium, range);
            let (lo, hi) = (self.params.near, self.params.far);
            let c = medium.terms[0]
                .centre()
                .clamp(lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo));
            self.distance.terms[1] = Membership::Triangle { a: lo, b: c, c: hi };
            self.avoid.inputs_mut()[0] = self.distance.clone();
        }
        if s.goal_distance < self.best - 0.5 {
            self.best = s.goal_distance;
            self.stalled = 0;
        } else {
            self.stalled += 1;
        }
        if self.stalled >= STALL_STEPS && self.follow == 0 {
            // Stuck in a pocket: follow the boundary on the other side.
            self.follow = STALL_STEPS;
            self.stalled = 0;
            self.side = -self.side;
        }
        let following = self.follow > 0;
        self.follow = self.follow.saturating_sub(1);
        if following && s.goal_distance < self.best - 0.5 {
            self.follow = 0;
        }
        // While following, "goal seeking" turns toward the remembered side's
        // obstacle so the robot hugs it rather than leaving it.
        let goal_turn = if following {
            -0.5 * self.side
        } else {
            self.goal.evaluate(&[s.goal_bearing]).unwrap_or(0.0)
        };
        let near = self.distance.terms[0].degree(range);
        let medium = self.distance.terms[1].degree(range);
        let w = near.max(0.6 * medium).clamp(0.0, 1.0);
        if w < 0.1 && !following {
            self.side = if s.goal_bearing >= 0.0 { 1.0 } else { -1.0 };
        }
        // The rule base prefers left for an obstacle ahead; mirror the
        // inputs and output to prefer the remembered side instead.
        let avoid_turn = if w > 0.0 {
            self.side
                * self
                    .avoid
                    .evaluate(&[range, self.side * s.obstacle_bearing])
                    .unwrap_or(0.0)
        } else {
            0.0
        };
        let turn = ((1.0 - w) * goal_turn + w * avoid_turn).clamp(-1.0, 1.0);
        // Slow down near obstacles and while turning hard.
        let speed = ((1.0 - 0.8 * near) * (1.0 - 0.5 * turn.abs())).clamp(0.1, 1.0);
        SsxCommand {
            turn,
            speed,
            avoid_weight: w,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_no_obstacle_the_navigator_turns_toward_the_goal() {
        let mut s = Ssx::new(SsxParams::default()).unwrap();
        let left = s.step(SsxSenses {
            obstacle_range: Real::INFINITY,
            obstacle_bearing: 0.0,
            goal_bearing: 1.0,
            goal_distance: 10.0,
        });
        let right = s.step(SsxSenses {
            obstacle_range: Real::INFINITY,
            obstacle_bearing: 0.0,
            goal_bearing: -1.0,
            goal_distance: 10.0,
        });
        assert!(left.turn > 0.3 && right.turn < -0.3, "{left:?} {right:?}");
        assert_eq!(left.avoid_weight, 0.0);
    }

    #[test]
    fn a_near_obstacle_on_the_right_overrides_a_goal_on_the_right() {
        let mut s = Ssx::new(SsxParams::default()).unwrap();
        let c = s.step(SsxSenses {
            obstacle_range: 0.1,
            obstacle_bearing: -0.6,
            goal_bearing: -0.6,
            goal_distance: 10.0,
        });
        assert!(c.turn > 0.0 && c.avoid_weight > 0.9, "{c:?}");
        assert!(c.speed < 0.5);
    }

    #[test]
    fn self_tuning_moves_the_medium_term_toward_biased_readings() {
        let mut s = Ssx::new(SsxParams {
            tuner: SelfTuner {
                rate: 0.05,
                min_gap: 0.05,
            },
            ..SsxParams::default()
        })
        .unwrap();
        let before = s.distance_terms().terms[1].centre();
        for _ in 0..200 {
            s.step(SsxSenses {
                obstacle_range: 0.8,
                obstacle_bearing: 0.0,
                goal_bearing: 0.0,
                goal_distance: 10.0,
            });
        }
        let after = s.distance_terms().terms[1].centre();
        assert!(after > before && after <= 0.8, "{before} → {after}");
    }
}
