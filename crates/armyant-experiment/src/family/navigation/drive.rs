//! The run loops of the navigation family: a controller from
//! `armyant-control` driving a world from `armyant-envs` (the obstacle
//! course, a cave), one control step at a time, with the trace of which
//! layer or behaviour was in control.

use armyant_control::fuzzy::{Ssx, SsxSenses};
use armyant_control::learned::LcsNavigator;
use armyant_control::subsumption::vehicles::{self, VehicleParams, VehicleSenses};
use armyant_control::subsumption::{Control, Network};
use armyant_core::{Real, SeedStreams};
use armyant_envs::course::{
    Cave, CaveParams, CaveReading, CaveScore, Course, CourseParams, CourseScore,
};

/// Which vehicle drives the course.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Driver {
    /// BOB: one forward camera, absolute obstacle avoidance.
    Bob {
        /// Include the proposed emergency path following layer.
        emergency_path: bool,
    },
    /// CALVIN: two side cameras with a switch, steering-delta avoidance.
    Calvin {
        /// Include the proposed emergency path following layer.
        emergency_path: bool,
        /// Switch cameras after three bad images (off = always the left camera).
        switching: bool,
    },
}

/// One step of a recorded trajectory.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrackPoint {
    /// Position of the mid-body (m).
    pub x: Real,
    /// Position of the mid-body (m).
    pub y: Real,
    /// The layer in control (index into [`vehicles::LAYER_NAMES`]).
    pub control: Control,
}

/// How one vehicle's run down the course went.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CourseOutcome {
    /// The competition score.
    pub score: CourseScore,
    /// Camera switches (CALVIN).
    pub switches: u32,
    /// Steps each layer was in control, by layer index.
    pub control_steps: [usize; 4],
    /// The path, one point per control step.
    pub track: Vec<TrackPoint>,
    /// What was sensed and commanded at each point of `track` (`course_steps.csv`, for the replay).
    pub steps: Vec<CourseStep>,
}

/// One control step of a course run beside its [`TrackPoint`]: the
/// heading, the five sonar ranges, bumpers and line detectors read at that
/// point, and the command the network gave.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CourseStep {
    /// Heading (rad).
    pub theta: Real,
    /// Sonar ranges (m), leftmost beam first.
    pub ranges: [Real; 5],
    /// Bumper banks: left, centre, right.
    pub bumpers: [bool; 3],
    /// Line detectors: left, right.
    pub line: [bool; 2],
    /// Commanded speed (m/s).
    pub speed: Real,
    /// Commanded steering angle (rad, + = left).
    pub steer: Real,
}

/// Runs `driver` down the course `p` with the network settings `vp` (its
/// lane width and wheelbase are taken from the course and its body), attempt
/// `attempt` at the layout. Randomness as in [`Course::attempt`].
pub fn run_course(
    p: &CourseParams,
    vp: VehicleParams,
    driver: Driver,
    streams: &SeedStreams,
    attempt: usize,
) -> CourseOutcome {
    let mut course = Course::attempt(p, streams, attempt);
    let (fwd, sides) = course.cameras();
    let vp = VehicleParams {
        lane_width: p.lane_width,
        wheelbase: p.body.wheelbase,
        ..vp
    };
    let (mut net, switch): (Network<VehicleSenses>, Option<vehicles::CameraSwitch>) = match driver {
        Driver::Bob { emergency_path } => (vehicles::bob(fwd, vp, emergency_path), None),
        Driver::Calvin {
            emergency_path,
            switching,
        } => {
            let vp = VehicleParams {
                switch_after: if switching { vp.switch_after } else { 0 },
                ..vp
            };
            let (n, s) = vehicles::calvin(sides, vp, emergency_path);
            (n, Some(s))
        }
    };
    let mut senses = VehicleSenses::default();
    let mut control_steps = [0; 4];
    let mut track = Vec::new();
    let mut steps = Vec::new();
    while let Some((x, y)) = course.begin_step() {
        match &switch {
            None => course.forward_image(&mut senses.forward),
            Some(s) => {
                let a = s.active();
                course.side_image(a, &mut senses.side[a]);
            }
        }
        course.ranges(&mut senses.ranges);
        course.line(&mut senses.line);
        senses.bumpers = course.bumpers();
        let (cmd, control) = net.step(&senses);
        if let Some(c) = control {
            control_steps[c] += 1;
        }
        track.push(TrackPoint { x, y, control });
        // Replay (issue 17): heading, sensors and command of this step.
        steps.push(CourseStep {
            theta: course.pose().theta,
            ranges: senses.ranges,
            bumpers: senses.bumpers,
            line: senses.line,
            speed: cmd.speed,
            steer: cmd.steer,
        });
        course.apply(cmd.speed, cmd.steer);
    }
    CourseOutcome {
        score: course.score(),
        switches: switch.map(|s| s.switches()).unwrap_or(0),
        control_steps,
        track,
        steps,
    }
}

/// What drives the robot in a cave.
pub enum CaveDriver {
    /// The SSX fuzzy navigator.
    Fuzzy(Box<Ssx>),
    /// The two-layer subsumption network
    /// ([`armyant_control::subsumption::cave::network`]).
    Subsumption(Network<SsxSenses>),
    /// The classifier system, learning (training) or frozen (evaluation).
    Lcs(Box<LcsNavigator>),
}

/// How one cave run went.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaveRun {
    /// The score, with the path.
    pub score: CaveScore,
    /// Per path point, which behaviour dominated: 1 = obstacle avoidance
    /// (fuzzy: its fusion weight above 0.5; subsumption: layer 1 in
    /// control), 0 = goal seeking; for the classifier system, the action index.
    pub dominant: Vec<usize>,
}

fn senses(r: &CaveReading) -> SsxSenses {
    SsxSenses {
        obstacle_range: r.obstacle_range,
        obstacle_bearing: r.obstacle_bearing,
        goal_bearing: r.goal_bearing,
        goal_distance: r.goal_distance,
    }
}

/// Runs `driver` on the cave of `streams` (randomness as in [`Cave::new`];
/// the classifier system's selection draws from `streams.stream("lcs")`).
/// A learning classifier system is paid each step: progress toward the goal
/// as a fraction of a full-speed step, −1 when it bumps.
pub(crate) fn run_cave(p: &CaveParams, driver: &mut CaveDriver, streams: &SeedStreams) -> CaveRun {
    let mut cave = Cave::new(p, streams);
    let mut rng = streams.stream("lcs");
    let mut dominant = Vec::new();
    let step = p.speed * armyant_envs::course::CAVE_DT;
    while let Some(r) = cave.sense() {
        let s = senses(&r);
        match driver {
            CaveDriver::Fuzzy(nav) => {
                let c = nav.step(s);
                dominant.push(usize::from(c.avoid_weight > 0.5));
                cave.apply(c.speed, c.turn);
            }
            CaveDriver::Subsumption(net) => {
                let (c, who) = net.step(&s);
                dominant.push(usize::from(who == Some(1)));
                cave.apply(c.speed, c.steer);
            }
            CaveDriver::Lcs(nav) => {
                let (turn, speed, a) = nav.act(&s, &mut rng);
                dominant.push(a);
                let hit = cave.apply(speed, turn);
                let pose = cave.pose();
                let goal = cave.score().start_goal.1;
                let progress = r.goal_distance - (goal.0 - pose.x).hypot(goal.1 - pose.y);
                let payoff = if hit { -1.0 } else { progress / step };
                nav.reward(payoff, &mut rng);
            }
        }
    }
    if let CaveDriver::Lcs(nav) = driver {
        nav.end_episode();
    }
    CaveRun {
        score: cave.into_score(),
        dominant,
    }
}
