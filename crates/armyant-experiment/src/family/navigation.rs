//! The `[navigation]` family's run (SPEC §7, §5.5): subsumption vehicles on
//! the obstacle course, scored like the competition; navigators in random
//! caves. The run loops joining controllers (`armyant-control`) to worlds
//! (`armyant-envs`) are in [`drive`].
//!
//! Randomness: `SeedStreams::new(seed)` → child `course/<k>` for layout
//! `k` (its streams `course` place the bales, `camera` draws glare, `sonar`
//! the ultrasonic noise, `sun` the sun; attempts after the first draw these
//! from its child `attempt/<a>` on the same bales), child `tune/<k>` for the
//! avoidance tuning's training layouts (never raced), child `cave/<k>` for
//! cave `k` (`cave` draws the map,
//! `acoustic` the noise, `lcs` the classifier system's choices), and
//! `lcs-train/<k>` for the classifier system's training caves, which are
//! other caves than the evaluation ones. Every vehicle and condition of seed
//! `k` sees the same bales or cave, so controllers are compared on the same
//! maps. Runs go to the pool and are collected in order (training is one
//! sequential pass before), so results do not depend on the thread count.

pub mod drive;

use crate::recorded::{Recorded, doc_table};
use crate::run::{ExperimentError, RunCtx, run_seed};
use crate::stats::mean;
use armyant_control::fuzzy::{SelfTuner, Ssx, SsxParams};
use armyant_control::learned::{LcsNavParams, LcsNavigator};
use armyant_control::subsumption::vehicles::{
    AvoidRules, AvoidTuning, EmergencyPathLayer, LAYER_NAMES, VehicleParams,
};
use armyant_core::{Real, SeedStreams};
use armyant_envs::course::{Body, BodyModel, CaveParams, CourseParams, Lane};
use armyant_plot::{LayeredPath, LayeredPlot, PlotError, layered_trajectory};
use armyant_scenario::Scenario;
use armyant_scenario::family::navigation::{NavigationConfig, Task, Vehicle};
use armyant_sim::Shape;
use armyant_sim::sensor::Glare;
use drive::{CaveDriver, CaveRun, CourseOutcome, Driver, run_cave, run_course};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

family_run!(NavigationConfig => NavigationRecord);

/// One vehicle under one lighting condition, over every layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// Metric prefix: the vehicle name with `_` for `-`, plus `_glare`.
    pub label: String,
    /// The vehicle's name.
    pub vehicle: String,
    /// With glare.
    pub glare: bool,
    /// Attempts per layout.
    pub attempts: usize,
    /// One outcome per layout and attempt, layout-major (tracks kept for
    /// layout 0's first attempt only).
    pub runs: Vec<CourseOutcome>,
    /// Per layout, the vehicle's place among the run's vehicles in the same
    /// lighting (1 = first; ties share the mean place).
    pub ranks: Vec<Real>,
    /// The avoidance settings the vehicle raced with.
    pub avoid: AvoidRules,
}

impl Condition {
    /// The attempts at layout `k`.
    pub fn layout(&self, k: usize) -> &[CourseOutcome] {
        let a = self.attempts.max(1);
        &self.runs[(k * a).min(self.runs.len())..((k + 1) * a).min(self.runs.len())]
    }

    /// Layouts raced.
    pub fn layouts(&self) -> usize {
        self.runs.len() / self.attempts.max(1)
    }
}

/// A layout's race result: the shortest time among completed attempts,
/// else the furthest distance in any one (the CALVIN paper: "the vehicle to
/// complete the course in the shortest amount of time, or to proceed the
/// furthest in any one run would be declared the winner").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaceResult {
    /// Some attempt completed.
    pub completed: bool,
    /// The shortest completed time (s; NaN when none completed).
    pub time: Real,
    /// The furthest distance of any attempt (m).
    pub distance: Real,
}

impl RaceResult {
    /// The race result of `attempts`.
    pub fn of(attempts: &[CourseOutcome]) -> RaceResult {
        let times = attempts
            .iter()
            .filter(|o| o.score.completed)
            .map(|o| o.score.time);
        let time = times.fold(Real::NAN, Real::min);
        RaceResult {
            completed: time.is_finite(),
            time,
            distance: attempts
                .iter()
                .map(|o| o.score.distance)
                .fold(0.0, Real::max),
        }
    }

    /// Whether `self` places ahead of `other`: a completion beats none, a
    /// shorter time a longer one, else the longer distance.
    fn ahead_of(&self, other: &RaceResult) -> std::cmp::Ordering {
        use std::cmp::Ordering;
        match (self.completed, other.completed) {
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            (true, true) => self.time.total_cmp(&other.time),
            (false, false) => other.distance.total_cmp(&self.distance),
        }
    }
}

/// Places of `results` (1 = first, ties share the mean place).
fn places(results: &[RaceResult]) -> Vec<Real> {
    results
        .iter()
        .map(|r| {
            let ahead = results
                .iter()
                .filter(|o| o.ahead_of(r) == std::cmp::Ordering::Less)
                .count();
            let tied = results
                .iter()
                .filter(|o| o.ahead_of(r) == std::cmp::Ordering::Equal)
                .count();
            ahead as Real + 0.5 * (tied as Real + 1.0)
        })
        .collect()
}

/// One avoidance setting tried for one vehicle on the training layouts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuningRow {
    /// The setting.
    pub avoid: AvoidRules,
    /// Mean race score over the training layouts and lighting conditions
    /// (completed: 2 − time / time limit; else distance / length).
    pub objective: Real,
    /// Fraction of training runs completed.
    pub completion: Real,
}

/// What a `[navigation]` run recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NavigationRecord {
    /// Conditions in file order (each vehicle clear, then with glare).
    pub conditions: Vec<Condition>,
    /// The course length and lane width, for plots.
    pub lane: (Real, Real),
    /// Per vehicle (file order), the avoidance tuning on the training
    /// layouts (empty without tuning).
    pub tuning: Vec<(String, Vec<TuningRow>)>,
    /// Cave runs: `(label, one outcome per map)` (paths kept for map 0 only).
    pub caves: Vec<(String, Vec<CaveRun>)>,
    /// The classifier system's training caves, in order: reached or not.
    pub lcs_training: Vec<bool>,
}

/// The network that drives vehicle `v`, with or without the emergency
/// path layer.
pub fn driver(v: Vehicle, emergency: EmergencyPathLayer) -> Driver {
    let emergency_path = emergency == EmergencyPathLayer::Present;
    match v {
        Vehicle::Calvin => Driver::Calvin {
            emergency_path,
            switching: true,
        },
        Vehicle::CalvinNoSwitch => Driver::Calvin {
            emergency_path,
            switching: false,
        },
        Vehicle::Bob => Driver::Bob { emergency_path },
    }
}

/// The body vehicle `v` drives on under `c` (`navigation.bodies`).
pub fn vehicle_body(c: &NavigationConfig, v: Vehicle) -> Body {
    match (c.bodies, v) {
        (BodyModel::Own, Vehicle::Bob) => Body {
            wheelbase: c.bob_wheelbase_m,
            width: c.bob_width_m,
        },
        _ => Body::CALVIN,
    }
}

/// The network settings of vehicle `v` as the race runs it, with the
/// avoidance settings `avoid` (the course sets lane width and wheelbase).
pub fn vehicle_params(c: &NavigationConfig, v: Vehicle, avoid: AvoidRules) -> VehicleParams {
    VehicleParams {
        cruise_speed: c.cruise_speed_kmh / 3.6,
        wheelbase: vehicle_body(c, v).wheelbase,
        avoid,
        ..VehicleParams::default()
    }
}

/// The caves of a `[navigation]` SSX scenario, as its runs build them.
pub fn cave_params(config: &NavigationConfig) -> CaveParams {
    CaveParams {
        rocks: config.rocks,
        range_noise: config.range_noise,
        range_bias: config.range_bias,
        bias_model: config.range_bias_model,
        bearing_noise_deg: config.bearing_noise_deg,
        ..CaveParams::default()
    }
}

/// The course of vehicle `v` in a `[navigation]` course scenario, as its
/// runs build it, with the scenario's glare and shadows when `glare`.
pub fn course_params(c: &NavigationConfig, v: Vehicle, glare: bool) -> CourseParams {
    params(c, v, glare)
}

fn params(c: &NavigationConfig, v: Vehicle, glare: bool) -> CourseParams {
    CourseParams {
        length: c.course_length_m,
        lane_width: c.lane_width_m,
        bales: c.bales,
        speed_limit_kmh: c.speed_limit_kmh,
        glare: if glare {
            Glare {
                glare_probability: c.glare_probability,
                shadow_probability: c.shadow_probability,
                blobs: c.glare_blobs,
                radius: c.glare_radius,
            }
        } else {
            Glare::NONE
        },
        sonar_noise: c.sonar_noise,
        cruise_speed: c.cruise_speed_kmh / 3.6,
        body: vehicle_body(c, v),
        glare_model: c.glare_model,
        ..CourseParams::default()
    }
}

/// The race score of one run, for tuning: a completion beats any
/// non-completion (2 − time / time limit ≥ 1), else the fraction of the
/// lane covered.
fn run_score(o: &CourseOutcome, p: &CourseParams) -> Real {
    let length = Lane::standard(p.length, p.lane_width).length().max(1e-9);
    if o.score.completed {
        let limit = p.time_factor * length / p.cruise_speed.max(0.1);
        2.0 - o.score.time / limit
    } else {
        o.score.distance / length
    }
}

/// Tunes every vehicle's avoidance rules over [`AvoidRules::grid`] on
/// `tuning_layouts` training layouts (`tune/<k>`, never raced), one attempt
/// each, under every lighting condition of the run; returns per vehicle
/// the grid's rows (in grid order) and the best setting (the first of
/// equals).
fn tune(
    config: &NavigationConfig,
    lighting: &[bool],
    streams: &SeedStreams,
    ctx: &RunCtx<'_>,
) -> Result<Vec<(Vec<TuningRow>, AvoidRules)>, ExperimentError> {
    let grid = AvoidRules::grid();
    let n = config.tuning_layouts;
    let tasks: Vec<(usize, usize, usize, bool)> = (0..config.vehicles.len())
        .flat_map(|v| {
            (0..grid.len()).flat_map(move |g| {
                (0..n).flat_map(move |k| lighting.iter().map(move |&l| (v, g, k, l)))
            })
        })
        .collect();
    let outs = ctx.par_map(&tasks, |&(v, g, k, glare)| {
        let vehicle = config.vehicles[v];
        let p = params(config, vehicle, glare);
        let o = run_course(
            &p,
            vehicle_params(config, vehicle, grid[g]),
            driver(vehicle, config.emergency_path),
            &streams.child(&format!("tune/{k}")),
            0,
        );
        Ok((run_score(&o, &p), o.score.completed))
    })?;
    let per = grid.len() * n * lighting.len();
    Ok(outs
        .chunks(per.max(1))
        .map(|vehicle| {
            let rows: Vec<TuningRow> = vehicle
                .chunks((n * lighting.len()).max(1))
                .zip(&grid)
                .map(|(r, &avoid)| TuningRow {
                    avoid,
                    objective: mean(r.iter().map(|x| x.0)),
                    completion: mean(r.iter().map(|x| if x.1 { 1.0 } else { 0.0 })),
                })
                .collect();
            let best = rows
                .iter()
                .fold(None::<&TuningRow>, |b, r| match b {
                    Some(b) if b.objective >= r.objective => Some(b),
                    _ => Some(r),
                })
                .map_or(AvoidRules::default(), |r| r.avoid);
            (rows, best)
        })
        .collect())
}

/// Runs a `[navigation]` scenario.
pub fn run(
    ctx: &RunCtx<'_>,
    config: &NavigationConfig,
) -> Result<NavigationRecord, ExperimentError> {
    let (scenario, opts) = (ctx.scenario, ctx.opts);
    let streams = SeedStreams::new(run_seed(scenario, opts));
    if config.task != Task::Course {
        return run_caves(ctx, config, &streams);
    }
    let lighting: Vec<bool> = if config.has_glare() {
        vec![false, true]
    } else {
        vec![false]
    };
    let (tuning, chosen): (Vec<(String, Vec<TuningRow>)>, Vec<AvoidRules>) =
        match config.avoid_tuning {
            AvoidTuning::None => (
                Vec::new(),
                vec![AvoidRules::default(); config.vehicles.len()],
            ),
            AvoidTuning::TrainingLayouts => {
                let t = tune(config, &lighting, &streams, ctx)?;
                let chosen = t.iter().map(|(_, b)| *b).collect();
                let rows = config
                    .vehicles
                    .iter()
                    .zip(t)
                    .map(|(v, (rows, _))| (v.name().to_string(), rows))
                    .collect();
                (rows, chosen)
            }
        };
    let mut conds: Vec<(String, usize, bool)> = Vec::new();
    for (i, &v) in config.vehicles.iter().enumerate() {
        let base = v.name().replace('-', "_");
        conds.push((base.clone(), i, false));
        if config.has_glare() {
            conds.push((format!("{base}_glare"), i, true));
        }
    }
    let (seeds, attempts) = (scenario.seeds, config.attempts);
    let tasks: Vec<(usize, usize, usize)> = (0..conds.len())
        .flat_map(|c| (0..seeds).flat_map(move |k| (0..attempts).map(move |a| (c, k, a))))
        .collect();
    let outs = ctx.par_map(&tasks, |&(c, k, a)| {
        let (_, i, glare) = conds[c];
        let v = config.vehicles[i];
        let mut out = run_course(
            &params(config, v, glare),
            vehicle_params(config, v, chosen[i]),
            driver(v, config.emergency_path),
            &streams.child(&format!("course/{k}")),
            a,
        );
        if k > 0 || a > 0 {
            out.track = Vec::new();
            out.steps = Vec::new();
        }
        Ok(out)
    })?;
    let mut it = outs.into_iter();
    let mut conditions: Vec<Condition> = conds
        .iter()
        .map(|(label, i, glare)| Condition {
            label: label.clone(),
            vehicle: config.vehicles[*i].name().to_string(),
            glare: *glare,
            attempts,
            runs: it.by_ref().take(seeds * attempts).collect(),
            ranks: Vec::new(),
            avoid: chosen[*i],
        })
        .collect();
    // Places among the vehicles under the same lighting, layout by layout.
    for &l in &lighting {
        let idx: Vec<usize> = (0..conditions.len())
            .filter(|&c| conditions[c].glare == l)
            .collect();
        for k in 0..seeds {
            let results: Vec<RaceResult> = idx
                .iter()
                .map(|&c| RaceResult::of(conditions[c].layout(k)))
                .collect();
            for (&c, place) in idx.iter().zip(places(&results)) {
                conditions[c].ranks.push(place);
            }
        }
    }
    Ok(NavigationRecord {
        conditions,
        lane: (config.course_length_m, config.lane_width_m),
        tuning,
        caves: Vec::new(),
        lcs_training: Vec::new(),
    })
}

fn run_caves(
    ctx: &RunCtx<'_>,
    config: &NavigationConfig,
    streams: &SeedStreams,
) -> Result<NavigationRecord, ExperimentError> {
    let scenario = ctx.scenario;
    let base = cave_params(config);
    #[derive(Clone, Copy)]
    enum Kind {
        Fuzzy { tuning: bool },
        Subsumption,
        Lcs,
    }
    let mut conds = vec![("fuzzy".to_string(), Kind::Fuzzy { tuning: true })];
    if config.task == Task::Compare {
        conds.push(("subsumption".to_string(), Kind::Subsumption));
        conds.push(("lcs".to_string(), Kind::Lcs));
    } else if config.compare_untuned {
        conds.push(("fuzzy_untuned".to_string(), Kind::Fuzzy { tuning: false }));
    }
    let fuzzy = |tuning: bool| SsxParams {
        rule_base: config.rule_base.clone(),
        tuner: SelfTuner {
            rate: if tuning { config.tuning_rate } else { 0.0 },
            ..SelfTuner::default()
        },
    };
    // The rule base was checked when the scenario loaded; a failure here is a bug.
    let build_error = |name: &str, e: String| {
        ExperimentError::Controller(crate::controllers::BuildError {
            name: name.into(),
            reason: e,
        })
    };
    Ssx::new(fuzzy(true)).map_err(|e| build_error("fuzzy", e.to_string()))?;
    // The classifier system learns on its own training caves, one pass in
    // order, before it is frozen and evaluated on the same caves as the others.
    let mut lcs_training = Vec::new();
    let trained = if config.task == Task::Compare {
        let fresh = LcsNavigator::new(LcsNavParams::default())
            .map_err(|e| build_error("lcs", e.to_string()))?;
        let mut d = CaveDriver::Lcs(Box::new(fresh));
        for k in 0..config.lcs_training_caves {
            let run = run_cave(&base, &mut d, &streams.child(&format!("lcs-train/{k}")));
            lcs_training.push(run.score.reached);
        }
        match d {
            CaveDriver::Lcs(n) => Some((n.params(), n.rules())),
            _ => None,
        }
    } else {
        None
    };
    let maps = scenario.seeds;
    let tasks: Vec<(usize, usize)> = (0..conds.len())
        .flat_map(|c| (0..maps).map(move |k| (c, k)))
        .collect();
    let outs = ctx.par_map(&tasks, |&(c, k)| {
        let cave = streams.child(&format!("cave/{k}"));
        let mut driver = match conds[c].1 {
            Kind::Fuzzy { tuning } => CaveDriver::Fuzzy(Box::new(
                Ssx::new(fuzzy(tuning)).map_err(|e| build_error("fuzzy", e.to_string()))?,
            )),
            Kind::Subsumption => {
                CaveDriver::Subsumption(armyant_control::subsumption::cave::network())
            }
            Kind::Lcs => CaveDriver::Lcs(Box::new({
                let (params, rules) = trained
                    .as_ref()
                    .ok_or_else(|| build_error("lcs", "no trained classifier system".into()))?;
                LcsNavigator::from_trained(*params, rules.clone())
                    .map_err(|e| build_error("lcs", e.to_string()))?
            })),
        };
        let mut out = run_cave(&base, &mut driver, &cave);
        if k > 0 {
            out.score.path = Vec::new();
            out.dominant = Vec::new();
        }
        Ok(out)
    })?;
    let mut it = outs.into_iter();
    let caves = conds
        .iter()
        .map(|(l, _)| (l.clone(), it.by_ref().take(maps).collect()))
        .collect();
    Ok(NavigationRecord {
        conditions: Vec::new(),
        lane: (0.0, 0.0),
        tuning: Vec::new(),
        caves,
        lcs_training,
    })
}

/// The corners of the rectangle centred at (`x`, `y`) with half-sides
/// `hw`, `hh`, turned by `angle` (rad), anticlockwise from the
/// (−, −) corner.
fn rect_corners(x: Real, y: Real, hw: Real, hh: Real, angle: Real) -> Vec<(Real, Real)> {
    let (sn, cs) = angle.sin_cos();
    [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
        .iter()
        .map(|&(u, v)| (x + u * cs - v * sn, y + u * sn + v * cs))
        .collect()
}

fn polygon(s: &Shape) -> Vec<(f64, f64)> {
    let ring = |cx: f64, cy: f64, rx: f64, ry: f64, a: f64| {
        let (sn, cs) = a.sin_cos();
        (0..48)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 48.0;
                let (u, v) = (rx * t.cos(), ry * t.sin());
                (cx + u * cs - v * sn, cy + u * sn + v * cs)
            })
            .collect()
    };
    match *s {
        Shape::Circle { x, y, radius } => ring(x, y, radius, radius, 0.0),
        Shape::Ellipse {
            x,
            y,
            rx,
            ry,
            angle,
        } => ring(x, y, rx, ry, angle),
        Shape::Rect {
            x,
            y,
            half_width,
            half_height,
            angle,
        } => rect_corners(x, y, half_width, half_height, angle),
        Shape::Wall { x1, y1, x2, y2 } => vec![(x1, y1), (x2, y2)],
    }
}

/// What each metric of a [`NavigationRecord`] means: `metric | meaning`, one a line.
const NAVIGATION_RECORD_DOCS: &str = r#"
<vehicle>[_glare].completion_rate | fraction of attempts (every layout, every attempt) in which the vehicle reached the end of the lane in bounds within the time limit
<vehicle>[_glare].out_of_bounds_rate | fraction of attempts that ended by leaving the lane (the competition ends the run)
<vehicle>[_glare].distance_mean | mean distance covered along the lane per attempt (m)
<vehicle>[_glare].time_mean | mean time of the completed attempts (s; absent when none completed)
<vehicle>[_glare].collisions_mean | mean bumper contacts per attempt
<vehicle>[_glare].obstacles_moved_mean | mean distinct bales touched per attempt
<vehicle>[_glare].switches_mean | mean camera switches per attempt (CALVIN)
<vehicle>[_glare].race_completion_rate | fraction of layouts on which at least one of the attempts completed (the race's result)
<vehicle>[_glare].race_distance_mean | mean over layouts of the furthest distance in any attempt (m)
<vehicle>[_glare].race_time_mean | mean over the layouts completed of the shortest completed time (s; absent when none)
<vehicle>[_glare].race_place_mean | mean place among the run's vehicles under the same lighting, layout by layout (1 = first; ties share the mean place): the shortest completed time, else the furthest distance
<vehicle>[_glare].race_win_rate | fraction of layouts on which the vehicle placed first (a tie for first counts as half)
<vehicle>.avoid_range | the obstacle avoidance range (m) the vehicle raced with (tuned on training layouts or the untuned default)
<vehicle>.avoid_gain | the avoidance steering gain it raced with
<vehicle>.avoid_curve_rule | 1 when it raced with the curve rule (pass an obstacle ahead on the inside of a curve), 0 without
fuzzy[_untuned].success_rate | fraction of random caves in which the SSX navigator reached the goal in time
<controller>.success_rate | caves: fraction of random caves in which the controller reached the goal in time (the comparison's subsumption and lcs)
<controller>.completion_rate | caves: the same as success_rate (the comparison's name; controllers fuzzy, subsumption, lcs)
<controller>.collisions_mean | caves: mean contacts with rock or wall per cave (fuzzy, subsumption, lcs)
<controller>.time_mean | caves: mean time of the successful runs (s; absent when none succeeded)
lcs.training_success_first_half | fraction of the classifier system's training caves reached, first half of training (learning on)
lcs.training_success_second_half | the same over the second half; above the first half when it learned
fuzzy[_untuned].collisions_mean | mean contacts with rock or wall per cave
fuzzy[_untuned].time_mean | mean time of the successful runs (s; absent when none succeeded)
"#;

impl Recorded for NavigationRecord {
    fn summary(&self) -> BTreeMap<String, Real> {
        let mut m = BTreeMap::new();
        for c in &self.conditions {
            let r = &c.runs;
            let rate = |f: fn(&CourseOutcome) -> bool| {
                mean(r.iter().map(|o| if f(o) { 1.0 } else { 0.0 }))
            };
            m.insert(
                format!("{}.completion_rate", c.label),
                rate(|o| o.score.completed),
            );
            m.insert(
                format!("{}.out_of_bounds_rate", c.label),
                rate(|o| o.score.out_of_bounds),
            );
            m.insert(
                format!("{}.distance_mean", c.label),
                mean(r.iter().map(|o| o.score.distance)),
            );
            m.insert(
                format!("{}.time_mean", c.label),
                mean(r.iter().filter(|o| o.score.completed).map(|o| o.score.time)),
            );
            m.insert(
                format!("{}.collisions_mean", c.label),
                mean(r.iter().map(|o| o.score.collisions as Real)),
            );
            m.insert(
                format!("{}.obstacles_moved_mean", c.label),
                mean(r.iter().map(|o| o.score.obstacles_moved as Real)),
            );
            m.insert(
                format!("{}.switches_mean", c.label),
                mean(r.iter().map(|o| o.switches as Real)),
            );
            let race: Vec<RaceResult> = (0..c.layouts())
                .map(|k| RaceResult::of(c.layout(k)))
                .collect();
            m.insert(
                format!("{}.race_completion_rate", c.label),
                mean(race.iter().map(|r| if r.completed { 1.0 } else { 0.0 })),
            );
            m.insert(
                format!("{}.race_distance_mean", c.label),
                mean(race.iter().map(|r| r.distance)),
            );
            m.insert(
                format!("{}.race_time_mean", c.label),
                mean(race.iter().filter(|r| r.completed).map(|r| r.time)),
            );
            m.insert(
                format!("{}.race_place_mean", c.label),
                mean(c.ranks.iter().copied()),
            );
            m.insert(
                format!("{}.race_win_rate", c.label),
                mean(c.ranks.iter().map(|&p| {
                    if p == 1.0 {
                        1.0
                    } else if p < 2.0 {
                        0.5
                    } else {
                        0.0
                    }
                })),
            );
            if !c.glare {
                let v = c.vehicle.replace('-', "_");
                m.insert(format!("{v}.avoid_range"), c.avoid.range);
                m.insert(format!("{v}.avoid_gain"), c.avoid.gain);
                m.insert(
                    format!("{v}.avoid_curve_rule"),
                    if c.avoid.curve_steer.is_finite() {
                        1.0
                    } else {
                        0.0
                    },
                );
            }
        }
        for (label, r) in &self.caves {
            let rate = mean(r.iter().map(|o| if o.score.reached { 1.0 } else { 0.0 }));
            m.insert(format!("{label}.success_rate"), rate);
            m.insert(format!("{label}.completion_rate"), rate);
            m.insert(
                format!("{label}.collisions_mean"),
                mean(r.iter().map(|o| o.score.collisions as Real)),
            );
            m.insert(
                format!("{label}.time_mean"),
                mean(r.iter().filter(|o| o.score.reached).map(|o| o.score.time)),
            );
        }
        let t = &self.lcs_training;
        if !t.is_empty() {
            let rate = |xs: &[bool]| mean(xs.iter().map(|&r| if r { 1.0 } else { 0.0 }));
            let (a, b) = t.split_at(t.len() / 2);
            m.insert("lcs.training_success_first_half".into(), rate(a));
            m.insert("lcs.training_success_second_half".into(), rate(b));
        }
        // A mean over no runs (the time of completed runs when none
        // completed) is NaN: left out rather than reported as 0 s.
        m.retain(|_, v| !v.is_nan()); // undefined (no data): left out; overflow (±inf) is kept and written as `non_finite` (output::summary_json)
        m
    }

    fn metric_docs(&self) -> Vec<(&'static str, &'static str)> {
        doc_table(NAVIGATION_RECORD_DOCS)
    }

    fn info(&self) -> serde_json::Value {
        serde_json::json!({
            "conditions": self.conditions.iter().map(|c| c.label.clone()).collect::<Vec<_>>(),
            "layers": LAYER_NAMES,
        })
    }

    fn files(&self) -> Vec<(String, Vec<u8>)> {
        let mut runs = String::from(
            "condition,seed,attempt,completed,out_of_bounds,distance_m,time_s,collisions,obstacles_moved,switches,steps_path,steps_avoid,steps_emergency_path,steps_bump\n",
        );
        let mut race = String::from(
            "condition,vehicle,glare,layout,completed,best_time_s,best_distance_m,place\n",
        );
        for c in &self.conditions {
            for k in 0..c.layouts() {
                let r = RaceResult::of(c.layout(k));
                let _ = writeln!(
                    race,
                    "{},{},{},{k},{},{},{:.3},{}",
                    c.label,
                    c.vehicle,
                    c.glare,
                    r.completed,
                    if r.completed {
                        format!("{:.3}", r.time)
                    } else {
                        String::new()
                    },
                    r.distance,
                    c.ranks.get(k).copied().unwrap_or(Real::NAN)
                );
            }
        }
        let mut tuning = String::from(
            "vehicle,avoid_range_m,avoid_gain,curve_steer_rad,objective,completion,chosen\n",
        );
        for (v, rows) in &self.tuning {
            let chosen = self
                .conditions
                .iter()
                .find(|c| &c.vehicle == v)
                .map(|c| c.avoid);
            for r in rows {
                let _ = writeln!(
                    tuning,
                    "{v},{},{},{},{:.4},{:.4},{}",
                    r.avoid.range,
                    r.avoid.gain,
                    if r.avoid.curve_steer.is_finite() {
                        r.avoid.curve_steer.to_string()
                    } else {
                        "off".into()
                    },
                    r.objective,
                    r.completion,
                    chosen == Some(r.avoid)
                );
            }
        }
        let mut track = String::from("condition,step,x,y,layer\n");
        // Replay (issue 17): beside track.csv, row for row.
        let mut course_steps = String::from(
            "condition,step,theta,range_0,range_1,range_2,range_3,range_4,bump_left,bump_centre,bump_right,line_left,line_right,speed,steer\n",
        );
        for c in &self.conditions {
            for (i, o) in c.runs.iter().enumerate() {
                let (k, a) = (i / c.attempts.max(1), i % c.attempts.max(1));
                let s = o.control_steps;
                let _ = writeln!(
                    runs,
                    "{},{k},{a},{},{},{:.3},{:.3},{},{},{},{},{},{},{}",
                    c.label,
                    o.score.completed,
                    o.score.out_of_bounds,
                    o.score.distance,
                    o.score.time,
                    o.score.collisions,
                    o.score.obstacles_moved,
                    o.switches,
                    s[0],
                    s[1],
                    s[2],
                    s[3]
                );
                for (i, p) in o.track.iter().enumerate() {
                    let layer = p.control.map(|l| LAYER_NAMES[l]).unwrap_or("none");
                    let _ = writeln!(track, "{},{i},{:.3},{:.3},{layer}", c.label, p.x, p.y);
                }
                for (i, q) in o.steps.iter().enumerate() {
                    let r = q.ranges;
                    let b = |x: bool| u8::from(x);
                    let _ = writeln!(
                        course_steps,
                        "{},{i},{:.4},{:.3},{:.3},{:.3},{:.3},{:.3},{},{},{},{},{},{:.3},{:.4}",
                        c.label,
                        q.theta,
                        r[0],
                        r[1],
                        r[2],
                        r[3],
                        r[4],
                        b(q.bumpers[0]),
                        b(q.bumpers[1]),
                        b(q.bumpers[2]),
                        b(q.line[0]),
                        b(q.line[1]),
                        q.speed,
                        q.steer
                    );
                }
            }
        }
        let mut caves = String::from("condition,map,reached,time_s,collisions,range_bias\n");
        // Replay (issue 17): the recorded cave paths (map 0), one row per step.
        let mut cave_paths = String::from("condition,map,step,x,y,dominant\n");
        for (label, r) in &self.caves {
            for (k, o) in r.iter().enumerate() {
                for (i, &(x, y)) in o.score.path.iter().enumerate() {
                    let d = o
                        .dominant
                        .get(i)
                        .map(ToString::to_string)
                        .unwrap_or_default();
                    let _ = writeln!(cave_paths, "{label},{k},{i},{x:.3},{y:.3},{d}");
                }
            }
            for (k, o) in r.iter().enumerate() {
                let _ = writeln!(
                    caves,
                    "{label},{k},{},{:.3},{},{:.4}",
                    o.score.reached, o.score.time, o.score.collisions, o.score.bias
                );
            }
        }
        // The comparison table: one row per controller.
        let mut table =
            String::from("controller,maps,completion_rate,collisions_mean,time_mean_s\n");
        for (label, r) in &self.caves {
            let _ = writeln!(
                table,
                "{label},{},{:.4},{:.4},{:.3}",
                r.len(),
                mean(r.iter().map(|o| if o.score.reached { 1.0 } else { 0.0 })),
                mean(r.iter().map(|o| o.score.collisions as Real)),
                mean(r.iter().filter(|o| o.score.reached).map(|o| o.score.time)),
            );
        }
        if !self.lcs_training.is_empty() {
            let mut t = String::from("training_cave,reached\n");
            for (k, r) in self.lcs_training.iter().enumerate() {
                let _ = writeln!(t, "{k},{r}");
            }
            return vec![
                ("caves.csv".into(), caves.into_bytes()),
                ("table.csv".into(), table.into_bytes()),
                ("lcs_training.csv".into(), t.into_bytes()),
                ("cave_paths.csv".into(), cave_paths.into_bytes()),
            ];
        }
        if self.caves.is_empty() {
            let mut files = vec![
                ("runs.csv".into(), runs.into_bytes()),
                ("race.csv".into(), race.into_bytes()),
                ("track.csv".into(), track.into_bytes()),
                ("course_steps.csv".into(), course_steps.into_bytes()),
            ];
            if !self.tuning.is_empty() {
                files.push(("tuning.csv".into(), tuning.into_bytes()));
            }
            files
        } else {
            vec![
                ("caves.csv".into(), caves.into_bytes()),
                ("table.csv".into(), table.into_bytes()),
                ("cave_paths.csv".into(), cave_paths.into_bytes()),
            ]
        }
    }

    fn render(&self, scenario: &Scenario, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let mut files = Vec::new();
        for (label, r) in &self.caves {
            let Some(first) = r.first() else { continue };
            let rate = mean(r.iter().map(|o| if o.score.reached { 1.0 } else { 0.0 }));
            let ((sx, sy), (gx, gy)) = first.score.start_goal;
            let size = (gx + 1.5).max(sy + 1.5);
            let fig = LayeredPlot {
                title: format!(
                    "{} — {label}: map 0 {}, {:.0}% of {} maps reached",
                    scenario.name,
                    if first.score.reached {
                        "reached"
                    } else {
                        "not reached"
                    },
                    100.0 * rate,
                    r.len()
                ),
                layer_names: if label == "lcs" {
                    ["straight", "hard left", "hard right", "soft left"]
                        .iter()
                        .map(|a| format!("action: {a}"))
                        .collect()
                } else if label == "subsumption" {
                    vec![
                        "goal seeking in control".into(),
                        "obstacle avoidance in control".into(),
                    ]
                } else {
                    vec![
                        "goal seeking dominant".into(),
                        "obstacle avoidance dominant".into(),
                    ]
                },
                lines: vec![
                    vec![
                        (0.0, 0.0),
                        (size, 0.0),
                        (size, size),
                        (0.0, size),
                        (0.0, 0.0),
                    ],
                    vec![(sx, sy), (gx, gy)],
                ],
                obstacles: first.score.rocks.iter().map(polygon).collect(),
                paths: vec![LayeredPath {
                    points: first.score.path.clone(),
                    layers: first.dominant.iter().map(|&d| Some(d)).collect(),
                }],
            };
            files.extend(layered_trajectory(&fig, dir, &format!("cave-{label}"))?);
        }
        if !self.caves.is_empty() {
            return Ok(files);
        }
        let (length, width) = self.lane;
        let lane = Lane::standard(length, width);
        let mut lines = Vec::new();
        for side in [1.0, -1.0] {
            let mut run: Vec<(f64, f64)> = Vec::new();
            for i in 0..lane.centre.len() {
                let p = lane.at(i as Real * 0.25, side * lane.half_width);
                if lane.paint(p.x, p.y, i) {
                    run.push((p.x, p.y));
                } else if !run.is_empty() {
                    lines.push(std::mem::take(&mut run));
                }
            }
            if !run.is_empty() {
                lines.push(run);
            }
        }
        for c in &self.conditions {
            let Some(first) = c.runs.first() else {
                continue;
            };
            let obstacles = first
                .score
                .bales
                .iter()
                .filter_map(|s| match *s {
                    Shape::Rect {
                        x,
                        y,
                        half_width,
                        half_height,
                        angle,
                    } => Some(rect_corners(x, y, half_width, half_height, angle)),
                    _ => None,
                })
                .collect();
            let rate = mean(
                c.runs
                    .iter()
                    .map(|o| if o.score.completed { 1.0 } else { 0.0 }),
            );
            let outcome = if first.score.completed {
                "completed"
            } else if first.score.out_of_bounds {
                "out of bounds"
            } else {
                "timed out"
            };
            let fig = LayeredPlot {
                title: format!(
                    "{} — {}: layout 0 attempt 1 {outcome}, {:.0}% of {} attempts completed",
                    scenario.name,
                    c.label,
                    100.0 * rate,
                    c.runs.len()
                ),
                layer_names: LAYER_NAMES.iter().map(|s| s.to_string()).collect(),
                lines: lines.clone(),
                obstacles,
                paths: vec![LayeredPath {
                    points: first.track.iter().map(|p| (p.x, p.y)).collect(),
                    layers: first.track.iter().map(|p| p.control).collect(),
                }],
            };
            files.extend(layered_trajectory(
                &fig,
                dir,
                &format!("track-{}", c.label),
            )?);
        }
        Ok(files)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::RunOptions;
    use armyant_scenario::Family;

    fn scenario(text: &str) -> Scenario {
        crate::family::test_support::scenario(text)
    }

    fn files_with(s: &Scenario, threads: usize) -> Vec<(String, Vec<u8>)> {
        let Family::Navigation(c) = &s.family else {
            panic!("{:?}", s.family)
        };
        let opts = RunOptions {
            seed: Some(5),
            threads: Some(threads),
        };
        run(&RunCtx::new(s, &opts, &|_, _| {}), c).unwrap().files()
    }

    fn outcome(completed: bool, distance: Real, time: Real) -> CourseOutcome {
        CourseOutcome {
            score: armyant_envs::course::CourseScore {
                completed,
                distance,
                time,
                out_of_bounds: !completed,
                collisions: 0,
                obstacles_moved: 0,
                bales: Vec::new(),
            },
            switches: 0,
            control_steps: [0; 4],
            track: Vec::new(),
            steps: Vec::new(),
        }
    }

    #[test]
    fn the_race_takes_the_shortest_completed_time_else_the_furthest_distance() {
        let a = RaceResult::of(&[
            outcome(false, 80.0, 50.0),
            outcome(true, 150.0, 200.0),
            outcome(true, 150.0, 190.0),
        ]);
        assert!(
            a.completed && a.time == 190.0 && a.distance == 150.0,
            "{a:?}"
        );
        let b = RaceResult::of(&[outcome(false, 80.0, 50.0), outcome(false, 95.0, 60.0)]);
        assert!(!b.completed && b.distance == 95.0, "{b:?}");
        let c = RaceResult::of(&[outcome(false, 40.0, 50.0)]);
        let slow = RaceResult::of(&[outcome(true, 150.0, 300.0)]);
        // Any completion beats any distance; among completions the faster;
        // ties share the place.
        assert_eq!(places(&[b, a, c, slow]), vec![3.0, 1.0, 4.0, 2.0]);
        assert_eq!(places(&[b, b]), vec![1.5, 1.5]);
    }

    #[test]
    fn a_tuned_race_records_every_setting_tried_and_races_the_best_on_other_layouts() {
        let s = scenario(
            "[scenario]\nname = \"r\"\nseeds = 2\n\n[navigation]\nvehicles = [\"calvin\", \"bob\"]\ncourse_length_m = 3.0\ntuning_layouts = 1\nattempts = 2\nglare_probability = 0.3\nglare_model = \"sun\"\n",
        );
        let files = files_with(&s, 2);
        let text = |name: &str| {
            String::from_utf8(files.iter().find(|(n, _)| n == name).unwrap().1.clone()).unwrap()
        };
        let tuning = text("tuning.csv");
        for v in ["calvin", "bob"] {
            let rows: Vec<Vec<&str>> = tuning
                .lines()
                .filter(|l| l.starts_with(&format!("{v},")))
                .map(|l| l.split(',').collect())
                .collect();
            assert_eq!(rows.len(), AvoidRules::grid().len(), "{tuning}");
            let best = rows
                .iter()
                .map(|r| r[4].parse::<f64>().unwrap())
                .fold(f64::MIN, f64::max);
            let chosen: Vec<_> = rows.iter().filter(|r| r[6] == "true").collect();
            assert_eq!(chosen.len(), 1, "{tuning}");
            assert_eq!(chosen[0][4].parse::<f64>().unwrap(), best);
        }
        // Two layouts × two lighting conditions × two vehicles, places 1–2.
        let race = text("race.csv");
        assert_eq!(race.lines().count(), 1 + 8, "{race}");
        for l in race.lines().skip(1) {
            let place: f64 = l.rsplit(',').next().unwrap().parse().unwrap();
            assert!((1.0..=2.0).contains(&place), "{l}");
        }
        assert_eq!(text("runs.csv").lines().count(), 1 + 16);
        assert_eq!(files, files_with(&s, 1));
    }

    #[test]
    fn per_cave_bias_gives_each_cave_its_own_bias_for_both_navigators() {
        let s = scenario(
            "[scenario]\nname = \"b\"\nseeds = 3\n\n[navigation]\ntask = \"ssx\"\nrocks = 2\nrange_bias = 0.5\nrange_bias_model = \"per-cave\"\n",
        );
        let files = files_with(&s, 2);
        let caves = String::from_utf8(
            files
                .iter()
                .find(|(n, _)| n == "caves.csv")
                .unwrap()
                .1
                .clone(),
        )
        .unwrap();
        let bias = |label: &str| -> Vec<String> {
            caves
                .lines()
                .filter(|l| l.starts_with(&format!("{label},")))
                .map(|l| l.rsplit(',').next().unwrap().to_string())
                .collect()
        };
        let (tuned, untuned) = (bias("fuzzy"), bias("fuzzy_untuned"));
        assert_eq!(tuned, untuned, "both navigators hear the same cave");
        assert!(tuned.iter().any(|b| b != &tuned[0]), "{caves}");
    }

    #[test]
    fn the_comparison_runs_all_three_controllers_on_the_same_caves() {
        let s = scenario(
            "[scenario]\nname = \"c\"\nseeds = 2\n\n[navigation]\ntask = \"compare\"\nrocks = 4\nlcs_training_caves = 4\n",
        );
        let one = files_with(&s, 1);
        assert_eq!(one, files_with(&s, 2));
        let caves = String::from_utf8(
            one.iter()
                .find(|(n, _)| n == "caves.csv")
                .unwrap()
                .1
                .clone(),
        )
        .unwrap();
        for c in ["fuzzy", "subsumption", "lcs"] {
            assert_eq!(
                caves
                    .lines()
                    .filter(|l| l.starts_with(&format!("{c},")))
                    .count(),
                2,
                "{caves}"
            );
        }
        let table = &one.iter().find(|(n, _)| n == "table.csv").unwrap().1;
        assert_eq!(String::from_utf8_lossy(table).lines().count(), 4);
        let training = &one.iter().find(|(n, _)| n == "lcs_training.csv").unwrap().1;
        assert_eq!(String::from_utf8_lossy(training).lines().count(), 5);
    }
}
