//! The multi-agent animat (SPEC §5.2; seed 000, "The Distributed Learning
//! Classifier System" §IV): several SPIE animats (see [`crate::animat`]) on
//! an unbounded plane with two long obstacles and one goal; the agents
//! start behind both obstacles, so the obstacles block the direct path.
//!
//! Each agent is its own [`Animat`] on the same map (same obstacles and
//! goal, its own start): the agents do not collide with or sense each
//! other — the seed's agents interact only through the network, and its
//! Figure 2 shows two independent paths.

use crate::animat::{Animat, AnimatError, AnimatMap, AnimatParams, AnimatSensors, Wheels};
use armyant_core::{Outcome, Real, Rng};
use armyant_sim::{Pose, Shape};

/// Name of the built-in two-wall map.
pub const TWO_WALLS: &str = "dlcs-two-walls";

/// The seed's Figure 2 world, reconstructed (its coordinates are not in the
/// OCR; the figure's axes run about ±600): the goal at (0, 450); two long
/// walls, 600 units long and 20 thick, at y = 100 (x from −450 to 150) and
/// at y = 250 (x from −150 to 450), so that the straight line from the
/// start area around (0, −250) to the goal crosses both; the plane is
/// "unbounded" (arena walls at ±5,000, out of every sensor's reach of the
/// action). The nominal start is (0, −250) heading north.
pub fn two_walls() -> AnimatMap {
    AnimatMap {
        name: TWO_WALLS.into(),
        bounds: (-5000.0, -5000.0, 5000.0, 5000.0),
        start: Pose {
            x: 0.0,
            y: -250.0,
            theta: std::f64::consts::FRAC_PI_2,
        },
        goal: (0.0, 450.0),
        obstacles: vec![
            Shape::Rect {
                x: -150.0,
                y: 100.0,
                half_width: 300.0,
                half_height: 10.0,
                angle: 0.0,
            },
            Shape::Rect {
                x: 150.0,
                y: 250.0,
                half_width: 300.0,
                half_height: 10.0,
                angle: 0.0,
            },
        ],
    }
}

/// Name of the map-sensitivity variant with the goal off the walls' middle.
pub const GOAL_ASIDE: &str = "dlcs-goal-aside";

/// Name of the map-sensitivity variant with a third wall.
pub const THREE_WALLS: &str = "dlcs-three-walls";

/// The multi-animat's built-in maps: [`TWO_WALLS`] (the seed's Figure 2)
/// and two map-sensitivity variants, [`GOAL_ASIDE`] and [`THREE_WALLS`]
/// (issue 14: where does the DLCS result hold?).
pub const MAPS: [&str; 3] = [TWO_WALLS, GOAL_ASIDE, THREE_WALLS];

/// A built-in multi-animat map by name (see [`MAPS`]).
pub fn builtin(name: &str) -> Option<AnimatMap> {
    match name {
        TWO_WALLS => Some(two_walls()),
        GOAL_ASIDE => Some(goal_aside()),
        THREE_WALLS => Some(three_walls()),
        _ => None,
    }
}

/// [`two_walls`] with the goal moved from above the walls' middle to
/// (−300, 450), above the left part of the second wall's gap: the
/// straight line from the start area still crosses the first wall, not
/// the second, and a rule that only steers at the goal now has to get
/// round the first wall on the side away from the goal.
pub fn goal_aside() -> AnimatMap {
    AnimatMap {
        name: GOAL_ASIDE.into(),
        goal: (-300.0, 450.0),
        ..two_walls()
    }
}

/// [`two_walls`] with a third long wall at y = −50 (x from −150 to 450,
/// the second wall's extent) between the start area and the first wall:
/// the gaps alternate left, right, left, so the path must zigzag three
/// times.
pub fn three_walls() -> AnimatMap {
    let mut m = two_walls();
    m.name = THREE_WALLS.into();
    m.obstacles.push(Shape::Rect {
        x: 150.0,
        y: -50.0,
        half_width: 300.0,
        half_height: 10.0,
        angle: 0.0,
    });
    m
}

/// Several animats on one map.
#[derive(Debug, Clone)]
pub struct MultiAnimat {
    agents: Vec<Animat>,
    done: Vec<bool>,
}

impl MultiAnimat {
    /// `count` agents on `map`; agent `i` starts at the map's start shifted
    /// along x by `(i − (count − 1)/2)·spacing` (then jittered as the
    /// single animat is).
    pub fn new(
        params: AnimatParams,
        map: AnimatMap,
        count: usize,
        spacing: Real,
    ) -> Result<MultiAnimat, AnimatError> {
        let mid = (count as Real - 1.0) / 2.0;
        let agents = (0..count)
            .map(|i| {
                let mut m = map.clone();
                m.start.x += (i as Real - mid) * spacing;
                Animat::new(params.clone(), m)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(MultiAnimat {
            done: vec![false; agents.len()],
            agents,
        })
    }

    /// Number of agents.
    pub fn len(&self) -> usize {
        self.agents.len()
    }

    /// True when there are no agents.
    pub fn is_empty(&self) -> bool {
        self.agents.is_empty()
    }

    /// Starts a trial: every agent draws its start pose from `rng` in agent
    /// order; returns what each senses.
    pub fn reset(&mut self, rng: &mut Rng) -> Vec<AnimatSensors> {
        use armyant_core::Environment;
        self.done.iter_mut().for_each(|d| *d = false);
        self.agents.iter_mut().map(|a| a.reset(rng)).collect()
    }

    /// Moves agent `i` (no-op returning `None` once it is done: reached the
    /// goal or ran out of steps).
    pub fn step(
        &mut self,
        i: usize,
        wheels: &Wheels,
        rng: &mut Rng,
    ) -> Option<Outcome<AnimatSensors>> {
        use armyant_core::Environment;
        if self.done.get(i).copied().unwrap_or(true) {
            return None;
        }
        let out = self.agents[i].step(wheels, rng);
        self.done[i] = out.done();
        Some(out)
    }

    /// True when agent `i` is done.
    pub fn is_done(&self, i: usize) -> bool {
        self.done.get(i).copied().unwrap_or(true)
    }

    /// True when every agent is done.
    pub fn all_done(&self) -> bool {
        self.done.iter().all(|&d| d)
    }

    /// Agent `i`'s animat.
    pub fn agent(&self, i: usize) -> &Animat {
        &self.agents[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animat::interface;
    use armyant_core::SeedStreams;
    use armyant_lcs::{
        ClassifierSystem, CreditParams, DiscoveryParams, LcsParams, Message, RuleBase,
    };

    #[test]
    fn the_walls_block_the_straight_line_to_the_goal() {
        let mut env = MultiAnimat::new(AnimatParams::default(), two_walls(), 2, 200.0).unwrap();
        let mut rng = SeedStreams::new(1).stream("env");
        env.reset(&mut rng);
        for i in 0..2 {
            let a = env.agent(i);
            let (x0, y0) = (a.pose().x, a.pose().y);
            let (gx, gy) = a.map().goal;
            let world = armyant_sim::World::new(a.map().obstacles.clone()).unwrap();
            let blocked = (0..=200).any(|s| {
                let t = s as f64 / 200.0;
                world.disc_collides(x0 + t * (gx - x0), y0 + t * (gy - y0), 1.0)
            });
            assert!(blocked, "agent {i} at ({x0}, {y0}) sees a clear line");
        }
    }

    #[test]
    fn every_multi_animat_map_builds_with_its_start_and_goal_free() {
        for name in MAPS {
            let m = builtin(name).unwrap();
            assert_eq!(m.name, name);
            MultiAnimat::new(AnimatParams::default(), m, 2, 200.0).unwrap();
        }
        assert!(builtin("moon").is_none());
    }

    /// The hand-coded Boolean rules of the single animat get round both
    /// walls from nearly every start: the task is solvable by a reactive
    /// 4-bit controller.
    #[test]
    fn the_boolean_rules_reach_the_goal_from_nearly_every_start() {
        let rules = RuleBase::parse(interface::BOOLEAN_RULES).unwrap();
        let params = interface::fit_params(LcsParams::default());
        let mut reached = 0;
        for seed in 0..10 {
            let mut env = MultiAnimat::new(AnimatParams::default(), two_walls(), 2, 200.0).unwrap();
            let mut rng = SeedStreams::new(seed).stream("env");
            let mut crng = SeedStreams::new(seed).stream("controller");
            let mut obs = env.reset(&mut rng);
            let mut lcs: Vec<ClassifierSystem> = (0..2)
                .map(|_| {
                    ClassifierSystem::from_rules(
                        params.clone(),
                        rules.clone(),
                        CreditParams::None,
                        DiscoveryParams::None,
                    )
                    .unwrap()
                })
                .collect();
            let mut msg = Message::zeros(6);
            while !env.all_done() {
                for (i, sys) in lcs.iter_mut().enumerate() {
                    if env.is_done(i) {
                        continue;
                    }
                    interface::encode(&obs[i], &mut msg);
                    let out = sys.cycle(std::slice::from_ref(&msg), &mut crng);
                    let w = out.first().map(interface::decode).unwrap_or_default();
                    if let Some(o) = env.step(i, &w, &mut rng) {
                        obs[i] = o.observation;
                    }
                }
            }
            reached += (0..2).filter(|&i| env.agent(i).reached_goal()).count();
        }
        assert!(
            reached >= 18,
            "the Boolean rules reached the goal {reached} times of 20"
        );
    }
}
