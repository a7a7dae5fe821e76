//! The `[navigation]` family (SPEC §7, §5.5): behaviour-based vehicles on
//! the obstacle course, and navigators in random caves.
//!
//! `task = "course"` runs each listed vehicle over `scenario.seeds` random
//! bale layouts, `attempts` times each, without glare and — when
//! `glare_probability` or `shadow_probability` is above zero — again with
//! it, on the same layouts; with `avoid_tuning = "training-layouts"` each
//! vehicle's avoidance settings are first tuned on `tuning_layouts` other
//! layouts. The reconstruction choices (`emergency_path`, `bodies`,
//! `glare_model`, `avoid_tuning`; caves: `range_bias_model`) are
//! [`armyant_core::Choice`]s, documented in `docs/results/navigation.md`.
//! `task = "ssx"` runs the SSX fuzzy navigator on one random cave per seed,
//! with and without self-tuning; `task = "compare"` runs the fuzzy
//! navigator, a two-layer subsumption network and a learned classifier
//! system on the same caves. A key of one task given for another is an
//! error ([`Violation::KeyDoesNotApply`]), not silently ignored.
//!
//! The fuzzy navigator's rule base is the `[navigation.fuzzy]` table (terms
//! and rules; see [`FuzzyWire`]); left out, the built-in one
//! ([`armyant_control::fuzzy::SsxRuleBase::default`]) is used, and `resolve`
//! spells it out like every other default.

use crate::checks::Ctx;
use crate::error::{ScenarioError, Violation};
use crate::family::FamilySpec;
use crate::family::classifier::choice;
use crate::wire::ScenarioWire;
use armyant_control::fuzzy::{Membership, NamedTerm, Rule, SsxRuleBase};
use armyant_control::subsumption::vehicles::{AvoidTuning, EmergencyPathLayer};
use armyant_core::Choice;
use armyant_envs::cave::RangeBiasModel;
use armyant_envs::course::{BodyModel, GlareModel};
use serde::{Deserialize, Serialize};

/// The `[navigation]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationWire {
    /// `"course"`, `"ssx"` (the fuzzy navigator in random caves) or
    /// `"compare"` (fuzzy vs subsumption vs a learned classifier system on
    /// the same caves).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<String>,
    /// Vehicles to run: `calvin`, `calvin-no-switch`, `bob`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicles: Option<Vec<String>>,
    /// `absent` (as raced) or `present` (the proposed emergency path
    /// following layer, on every vehicle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub emergency_path: Option<String>,
    /// `own` (each vehicle its body) or `shared` (CALVIN's for both).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bodies: Option<String>,
    /// BOB's width (m), with `bodies = "own"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bob_width_m: Option<f64>,
    /// BOB's wheelbase (m), with `bodies = "own"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bob_wheelbase_m: Option<f64>,
    /// `independent` (glare frame by frame) or `sun` (where a camera faces
    /// the sun).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glare_model: Option<String>,
    /// `none` or `training-layouts`: how the avoidance rules are set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub avoid_tuning: Option<String>,
    /// Training layouts per tuning (with `avoid_tuning = "training-layouts"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning_layouts: Option<i64>,
    /// Attempts per layout (the race's three).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attempts: Option<i64>,
    /// Lane length (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub course_length_m: Option<f64>,
    /// Lane width (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lane_width_m: Option<f64>,
    /// Hay bales per course.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bales: Option<i64>,
    /// Speed limit (km/h).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_limit_kmh: Option<f64>,
    /// Cruise speed (km/h); must not exceed the limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cruise_speed_kmh: Option<f64>,
    /// Probability that an image has glare (bright blobs), in the glare runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glare_probability: Option<f64>,
    /// Probability that an image has a shadow (dark blobs), in the glare runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shadow_probability: Option<f64>,
    /// Blobs per affected image.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glare_blobs: Option<i64>,
    /// Blob radius as a fraction of the image's smaller side.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glare_radius: Option<f64>,
    /// Ultrasonic relative noise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar_noise: Option<f64>,
    /// SSX: relative acoustic range noise (standard deviation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_noise: Option<f64>,
    /// SSX: relative acoustic range bias.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_bias: Option<f64>,
    /// SSX: `fixed` (the same bias in every cave) or `per-cave`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_bias_model: Option<String>,
    /// SSX: acoustic bearing noise (degrees, standard deviation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_noise_deg: Option<f64>,
    /// SSX: rocks per cave.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rocks: Option<i64>,
    /// SSX: also run with self-tuning off, on the same maps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare_untuned: Option<bool>,
    /// SSX and compare: learning rate of the self-tuner (0 = off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning_rate: Option<f64>,
    /// SSX and compare: the fuzzy navigator's rule base.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuzzy: Option<FuzzyWire>,
    /// Compare: training caves the classifier system learns on before it
    /// is evaluated (other caves than the evaluation ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lcs_training_caves: Option<i64>,
}

/// One membership function as written:
/// `{ name = "near", shape = "trapezoid", points = [a, b, c, d] }`.
/// Shapes: `triangle` (`[a, b, c]`: feet `a`, `c`, peak `b`), `trapezoid`
/// (`[a, b, c, d]`: 1 on `[b, c]`), `gaussian` (`[centre, sigma]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermWire {
    /// The name rules call the term by.
    pub name: String,
    /// `triangle`, `trapezoid` or `gaussian`.
    pub shape: String,
    /// The breakpoints, in the order of `shape`.
    pub points: Vec<f64>,
}

/// The `[navigation.fuzzy]` table: the SSX navigator's terms and rules.
/// Every key may be left out; a missing one takes the built-in value.
///
/// Rules are sentences:
/// - goal seeking (Sugeno, over the goal bearing):
///   `"IF bearing IS left THEN turn = 1"`, or first order
///   `"IF bearing IS ahead THEN turn = 0 + 0.5 * bearing"`;
/// - obstacle avoidance (Mamdani, over the obstacle range and bearing; a
///   variable left out is "any"):
///   `"IF range IS near AND bearing IS ahead THEN turn IS hard_left"`.
///
/// Keywords are case-insensitive. Range is metres from the robot's rim,
/// bearings radians (+ = left), turn a fraction of the top turn rate.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyWire {
    /// Terms of the obstacle range, nearest first (the first is "near":
    /// the robot slows as it holds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_terms: Option<Vec<TermWire>>,
    /// Terms of a bearing, shared by goal and obstacle; keep them symmetric
    /// about 0 (the navigator mirrors the avoidance rules to the side it
    /// chose, so write them for passing an obstacle on the left).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_terms: Option<Vec<TermWire>>,
    /// Terms of the avoidance turn on [-1, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_terms: Option<Vec<TermWire>>,
    /// Goal seeking rules.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_rules: Option<Vec<String>>,
    /// Obstacle avoidance rules.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub avoid_rules: Option<Vec<String>>,
    /// Per range term, how strongly it hands control to avoidance, in
    /// [0, 1]: the fusion weight is `max_k avoid_weight[k] · μ_k(range)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub avoid_weight: Option<Vec<f64>>,
}

/// Which task a `[navigation]` scenario runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// The obstacle course (SPEC §5.5).
    Course,
    /// The SSX fuzzy navigator on random caves, one per seed.
    Ssx,
    /// The fuzzy navigator, a subsumption network and a learned classifier
    /// system on the same caves.
    Compare,
}

/// A vehicle variant on the course (the emergency path layer is
/// `navigation.emergency_path`, for every vehicle of the run).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vehicle {
    /// CALVIN as built: two side cameras, switching after three bad images.
    Calvin,
    /// CALVIN without camera switching (the ablation).
    CalvinNoSwitch,
    /// BOB as built: one forward camera.
    Bob,
}

const VEHICLES: [(&str, Vehicle); 3] = [
    ("calvin", Vehicle::Calvin),
    ("calvin-no-switch", Vehicle::CalvinNoSwitch),
    ("bob", Vehicle::Bob),
];

impl Vehicle {
    /// The name in the scenario file.
    pub fn name(self) -> &'static str {
        VEHICLES
            .iter()
            .find(|(_, v)| *v == self)
            .map(|(n, _)| *n)
            .unwrap_or("?")
    }
}

/// The validated `[navigation]` settings.
#[derive(Debug, Clone, PartialEq)]
pub struct NavigationConfig {
    /// The task.
    pub task: Task,
    /// Vehicles, in file order.
    pub vehicles: Vec<Vehicle>,
    /// Lane length (m); default 150 (SPEC §5.5 "roughly 150 m").
    pub course_length_m: f64,
    /// Lane width (m); default 3 (ten feet).
    pub lane_width_m: f64,
    /// Bales per course; default 5.
    pub bales: usize,
    /// Speed limit (km/h); default 8 (SPEC §5.5).
    pub speed_limit_kmh: f64,
    /// Cruise speed (km/h); default 3.22 (the CALVIN paper's running speed).
    pub cruise_speed_kmh: f64,
    /// Glare probability per image in the glare runs; default 0 (no glare runs).
    pub glare_probability: f64,
    /// Shadow probability per image in the glare runs; default 0.
    pub shadow_probability: f64,
    /// Blobs per affected image; default 2.
    pub glare_blobs: usize,
    /// Blob radius (fraction of the image side); default 0.25.
    pub glare_radius: f64,
    /// Ultrasonic relative noise; default 0.02.
    pub sonar_noise: f64,
    /// The emergency path layer; default absent (the seed's future work).
    pub emergency_path: EmergencyPathLayer,
    /// The vehicles' bodies; default own.
    pub bodies: BodyModel,
    /// BOB's width (m); default 0.9 (not in the seed).
    pub bob_width_m: f64,
    /// BOB's wheelbase (m); default 1.0 (not in the seed).
    pub bob_wheelbase_m: f64,
    /// How glare falls; default independent.
    pub glare_model: GlareModel,
    /// How the avoidance rules are set; default training-layouts.
    pub avoid_tuning: AvoidTuning,
    /// Training layouts per tuning; default 10.
    pub tuning_layouts: usize,
    /// Attempts per layout; default 3 (the race's).
    pub attempts: usize,
    /// SSX range noise; default 0.1 (10 %, "imprecise" acoustic ranging).
    pub range_noise: f64,
    /// SSX range bias; default 0.
    pub range_bias: f64,
    /// SSX: how the bias varies between caves; default fixed.
    pub range_bias_model: RangeBiasModel,
    /// SSX bearing noise (deg); default 10.
    pub bearing_noise_deg: f64,
    /// SSX rocks per cave; default 14.
    pub rocks: usize,
    /// SSX: also run untuned; default true.
    pub compare_untuned: bool,
    /// Self-tuner learning rate; default 0.01.
    pub tuning_rate: f64,
    /// The fuzzy navigator's rule base; default the built-in one.
    pub rule_base: SsxRuleBase,
    /// Compare: the classifier system's training caves; default 200.
    pub lcs_training_caves: usize,
}

impl NavigationConfig {
    /// Whether the run includes glare conditions.
    pub fn has_glare(&self) -> bool {
        self.glare_probability > 0.0 || self.shadow_probability > 0.0
    }
}

impl FamilySpec for NavigationConfig {
    type Wire = NavigationWire;

    /// Validates the `[navigation]` table.
    fn validate(
        w: &NavigationWire,
        _scenario: &ScenarioWire,
        ctx: &Ctx<'_>,
    ) -> Result<NavigationConfig, ScenarioError> {
        let task = match w.task.as_deref().unwrap_or("course") {
            "course" => Task::Course,
            "ssx" => Task::Ssx,
            "compare" => Task::Compare,
            other => {
                return Err(ctx.unknown_type(
                    "navigation.task",
                    "navigation task",
                    other,
                    "course, ssx, compare",
                ));
            }
        };
        check_applicable(w, task, ctx)?;
        let names = w
            .vehicles
            .clone()
            .unwrap_or_else(|| vec!["calvin".into(), "bob".into()]);
        let mut vehicles = Vec::new();
        for n in &names {
            let v = ctx.one_of("navigation.vehicles", n, &VEHICLES, "navigation vehicle")?;
            vehicles.push(v);
        }
        if vehicles.is_empty() {
            return Err(ctx.invalid(
                "navigation.vehicles",
                Violation::MustBeAtLeastOne { got: 0 },
            ));
        }
        let speed_limit_kmh = ctx.positive("navigation.speed_limit_kmh", w.speed_limit_kmh, 8.0)?;
        let cruise_speed_kmh =
            ctx.positive("navigation.cruise_speed_kmh", w.cruise_speed_kmh, 3.22)?;
        if cruise_speed_kmh > speed_limit_kmh {
            return Err(ctx.invalid(
                "navigation.cruise_speed_kmh",
                Violation::CruiseMustNotExceedSpeedLimit {
                    cruise: cruise_speed_kmh,
                    limit: speed_limit_kmh,
                },
            ));
        }
        Ok(NavigationConfig {
            task,
            vehicles,
            course_length_m: ctx.positive(
                "navigation.course_length_m",
                w.course_length_m,
                150.0,
            )?,
            lane_width_m: ctx.positive("navigation.lane_width_m", w.lane_width_m, 3.0)?,
            bales: ctx.non_negative("navigation.bales", w.bales, 5)?,
            speed_limit_kmh,
            cruise_speed_kmh,
            glare_probability: ctx.probability(
                "navigation.glare_probability",
                w.glare_probability.unwrap_or(0.0),
            )?,
            shadow_probability: ctx.probability(
                "navigation.shadow_probability",
                w.shadow_probability.unwrap_or(0.0),
            )?,
            glare_blobs: ctx.non_negative("navigation.glare_blobs", w.glare_blobs, 2)?,
            glare_radius: ctx.positive("navigation.glare_radius", w.glare_radius, 0.25)?,
            sonar_noise: ctx
                .probability("navigation.sonar_noise", w.sonar_noise.unwrap_or(0.02))?,
            emergency_path: choice(
                ctx,
                "navigation.emergency_path",
                w.emergency_path.as_deref(),
                Default::default(),
                "emergency path layer",
            )?,
            bodies: choice(
                ctx,
                "navigation.bodies",
                w.bodies.as_deref(),
                Default::default(),
                "body model",
            )?,
            bob_width_m: {
                let v = ctx.positive("navigation.bob_width_m", w.bob_width_m, 0.9)?;
                if v > 1.5 {
                    // The rules: "less than 1.5 meters wide".
                    return Err(ctx.invalid(
                        "navigation.bob_width_m",
                        Violation::MustBeAtMost { max: 1.5, got: v },
                    ));
                }
                v
            },
            bob_wheelbase_m: ctx.positive("navigation.bob_wheelbase_m", w.bob_wheelbase_m, 1.0)?,
            glare_model: choice(
                ctx,
                "navigation.glare_model",
                w.glare_model.as_deref(),
                Default::default(),
                "glare model",
            )?,
            avoid_tuning: choice(
                ctx,
                "navigation.avoid_tuning",
                w.avoid_tuning.as_deref(),
                Default::default(),
                "avoidance tuning",
            )?,
            tuning_layouts: ctx.at_least_one("navigation.tuning_layouts", w.tuning_layouts, 10)?,
            attempts: ctx.at_least_one("navigation.attempts", w.attempts, 3)?,
            range_noise: ctx.probability("navigation.range_noise", w.range_noise.unwrap_or(0.1))?,
            range_bias: ctx.finite("navigation.range_bias", w.range_bias, 0.0)?,
            range_bias_model: choice(
                ctx,
                "navigation.range_bias_model",
                w.range_bias_model.as_deref(),
                Default::default(),
                "range bias model",
            )?,
            bearing_noise_deg: ctx.positive(
                "navigation.bearing_noise_deg",
                w.bearing_noise_deg,
                10.0,
            )?,
            rocks: {
                let rocks = ctx.non_negative("navigation.rocks", w.rocks, 14)?;
                let max = armyant_envs::course::MAX_CAVE_ROCKS;
                if rocks > max {
                    return Err(ctx.invalid(
                        "navigation.rocks",
                        Violation::MustBeAtMost {
                            max: max as f64,
                            got: rocks as f64,
                        },
                    ));
                }
                rocks
            },
            compare_untuned: w.compare_untuned.unwrap_or(true),
            tuning_rate: ctx.non_negative_real(
                "navigation.tuning_rate",
                w.tuning_rate,
                armyant_control::fuzzy::SelfTuner::default().rate,
            )?,
            rule_base: rule_base(w.fuzzy.as_ref(), ctx)?,
            lcs_training_caves: ctx.non_negative(
                "navigation.lcs_training_caves",
                w.lcs_training_caves,
                200,
            )?,
        })
    }

    /// The resolved form of the settings: every key that applies to the task,
    /// defaults spelt out (the rule base in full for the cave tasks).
    fn resolve(&self) -> NavigationWire {
        let c = self;
        let course = c.task == Task::Course;
        let on = |b: bool| move |x| if b { Some(x) } else { None };
        let (cs, cv) = (on(course), on(!course));
        NavigationWire {
            task: Some(task_name(c.task).into()),
            vehicles: course.then(|| c.vehicles.iter().map(|v| v.name().to_string()).collect()),
            course_length_m: cs(c.course_length_m),
            lane_width_m: cs(c.lane_width_m),
            bales: course.then_some(c.bales as i64),
            speed_limit_kmh: cs(c.speed_limit_kmh),
            cruise_speed_kmh: cs(c.cruise_speed_kmh),
            glare_probability: cs(c.glare_probability),
            shadow_probability: cs(c.shadow_probability),
            glare_blobs: course.then_some(c.glare_blobs as i64),
            glare_radius: cs(c.glare_radius),
            sonar_noise: cs(c.sonar_noise),
            emergency_path: course.then(|| c.emergency_path.name().into()),
            bodies: course.then(|| c.bodies.name().into()),
            bob_width_m: cs(c.bob_width_m),
            bob_wheelbase_m: cs(c.bob_wheelbase_m),
            glare_model: course.then(|| c.glare_model.name().into()),
            avoid_tuning: course.then(|| c.avoid_tuning.name().into()),
            tuning_layouts: course.then_some(c.tuning_layouts as i64),
            attempts: course.then_some(c.attempts as i64),
            range_noise: cv(c.range_noise),
            range_bias: cv(c.range_bias),
            range_bias_model: (!course).then(|| c.range_bias_model.name().into()),
            bearing_noise_deg: cv(c.bearing_noise_deg),
            rocks: (!course).then_some(c.rocks as i64),
            compare_untuned: (c.task == Task::Ssx).then_some(c.compare_untuned),
            tuning_rate: cv(c.tuning_rate),
            fuzzy: (!course).then(|| fuzzy_wire(&c.rule_base)),
            lcs_training_caves: (c.task == Task::Compare).then_some(c.lcs_training_caves as i64),
        }
    }
}

fn task_name(t: Task) -> &'static str {
    match t {
        Task::Course => "course",
        Task::Ssx => "ssx",
        Task::Compare => "compare",
    }
}

/// Rejects keys given for a task they mean nothing to.
fn check_applicable(w: &NavigationWire, task: Task, ctx: &Ctx<'_>) -> Result<(), ScenarioError> {
    let course = task == Task::Course;
    let caves = !course;
    let keys: [(&str, bool, bool); 28] = [
        ("vehicles", w.vehicles.is_some(), course),
        ("emergency_path", w.emergency_path.is_some(), course),
        ("bodies", w.bodies.is_some(), course),
        ("bob_width_m", w.bob_width_m.is_some(), course),
        ("bob_wheelbase_m", w.bob_wheelbase_m.is_some(), course),
        ("glare_model", w.glare_model.is_some(), course),
        ("avoid_tuning", w.avoid_tuning.is_some(), course),
        ("tuning_layouts", w.tuning_layouts.is_some(), course),
        ("attempts", w.attempts.is_some(), course),
        ("range_bias_model", w.range_bias_model.is_some(), caves),
        ("course_length_m", w.course_length_m.is_some(), course),
        ("lane_width_m", w.lane_width_m.is_some(), course),
        ("bales", w.bales.is_some(), course),
        ("speed_limit_kmh", w.speed_limit_kmh.is_some(), course),
        ("cruise_speed_kmh", w.cruise_speed_kmh.is_some(), course),
        ("glare_probability", w.glare_probability.is_some(), course),
        ("shadow_probability", w.shadow_probability.is_some(), course),
        ("glare_blobs", w.glare_blobs.is_some(), course),
        ("glare_radius", w.glare_radius.is_some(), course),
        ("sonar_noise", w.sonar_noise.is_some(), course),
        ("range_noise", w.range_noise.is_some(), caves),
        ("range_bias", w.range_bias.is_some(), caves),
        ("bearing_noise_deg", w.bearing_noise_deg.is_some(), caves),
        ("rocks", w.rocks.is_some(), caves),
        ("tuning_rate", w.tuning_rate.is_some(), caves),
        ("fuzzy", w.fuzzy.is_some(), caves),
        (
            "compare_untuned",
            w.compare_untuned.is_some(),
            task == Task::Ssx,
        ),
        (
            "lcs_training_caves",
            w.lcs_training_caves.is_some(),
            task == Task::Compare,
        ),
    ];
    let misplaced: Vec<(&str, bool)> = keys
        .iter()
        .map(|&(key, given, applies)| (key, given && !applies))
        .collect();
    ctx.reject_given("navigation", &misplaced, "navigation task", task_name(task))
}

fn rule_error(ctx: &Ctx<'_>, key: &str, item: String, reason: String) -> ScenarioError {
    ctx.invalid(
        &format!("navigation.fuzzy.{key}"),
        Violation::FuzzyRuleBaseInvalid { item, reason },
    )
}

fn terms(
    given: Option<&Vec<TermWire>>,
    default: &[NamedTerm],
    key: &str,
    ctx: &Ctx<'_>,
) -> Result<Vec<NamedTerm>, ScenarioError> {
    let Some(given) = given else {
        return Ok(default.to_vec());
    };
    if given.is_empty() {
        return Err(rule_error(
            ctx,
            key,
            "the term list".into(),
            "is empty; at least one term is needed".into(),
        ));
    }
    let mut out: Vec<NamedTerm> = Vec::new();
    for (k, t) in given.iter().enumerate() {
        let item = format!("term {} `{}`", k + 1, t.name);
        let name = ctx.name(&format!("navigation.fuzzy.{key}"), &t.name)?;
        if out.iter().any(|o| o.name == name) {
            return Err(rule_error(
                ctx,
                key,
                item,
                "is named twice; term names must differ".into(),
            ));
        }
        let p = &t.points;
        let m = match (t.shape.as_str(), p.len()) {
            ("triangle", 3) => Membership::Triangle {
                a: p[0],
                b: p[1],
                c: p[2],
            },
            ("trapezoid", 4) => Membership::Trapezoid {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            ("gaussian", 2) => Membership::Gaussian {
                centre: p[0],
                sigma: p[1],
            },
            ("triangle" | "trapezoid" | "gaussian", n) => {
                return Err(rule_error(
                    ctx,
                    key,
                    item,
                    format!(
                        "a {} takes {} points, got {n}",
                        t.shape,
                        match t.shape.as_str() {
                            "triangle" => "3 ([a, b, c])",
                            "trapezoid" => "4 ([a, b, c, d])",
                            _ => "2 ([centre, sigma])",
                        }
                    ),
                ));
            }
            (other, _) => {
                return Err(rule_error(
                    ctx,
                    key,
                    item,
                    format!(
                        "unknown shape `{other}`, expected one of: triangle, trapezoid, gaussian"
                    ),
                ));
            }
        };
        if p.iter().any(|x| !x.is_finite()) || m.validate().is_err() {
            return Err(rule_error(
                ctx,
                key,
                item,
                format!(
                    "points {p:?} must be finite and ordered (a ≤ b ≤ c ≤ d with a < the last; sigma > 0)"
                ),
            ));
        }
        out.push(NamedTerm::new(name, m));
    }
    Ok(out)
}

fn find_term(terms: &[NamedTerm], var: &str, name: &str) -> Result<usize, String> {
    terms.iter().position(|t| t.name == name).ok_or_else(|| {
        format!(
            "unknown {var} term `{name}`, expected one of: {}",
            terms
                .iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

/// One parsed rule: per input variable the term (by the variable's name),
/// and what follows `THEN turn`.
struct Sentence<'a> {
    clauses: Vec<(&'a str, &'a str)>,
    /// `IS <term>` or `= <expression tokens>`.
    conclusion: (&'a str, Vec<&'a str>),
}

fn parse_sentence(text: &str) -> Result<Sentence<'_>, String> {
    let tok: Vec<&str> = text.split_whitespace().collect();
    let kw = |i: usize, k: &str| tok.get(i).is_some_and(|t| t.eq_ignore_ascii_case(k));
    if !kw(0, "if") {
        return Err("must start with IF (e.g. `IF range IS near THEN turn IS soft_left`)".into());
    }
    let mut i = 1;
    let mut clauses = Vec::new();
    loop {
        match (tok.get(i), kw(i + 1, "is"), tok.get(i + 2)) {
            (Some(v), true, Some(t)) => clauses.push((*v, *t)),
            _ => return Err(format!("expected `<variable> IS <term>` after word {i}")),
        }
        i += 3;
        if kw(i, "and") {
            i += 1;
        } else if kw(i, "then") {
            i += 1;
            break;
        } else {
            return Err(format!("expected AND or THEN after word {i}"));
        }
    }
    if !kw(i, "turn") {
        return Err("the conclusion must be about `turn` (THEN turn …)".into());
    }
    let op = tok.get(i + 1).copied().unwrap_or("");
    let rest = tok.get(i + 2..).map(|r| r.to_vec()).unwrap_or_default();
    if rest.is_empty() {
        return Err("nothing follows `THEN turn`".into());
    }
    Ok(Sentence {
        clauses,
        conclusion: (op, rest),
    })
}

/// Per input variable (names as written in rules), the term index of each clause.
fn antecedent(
    s: &Sentence<'_>,
    vars: &[(&str, &[NamedTerm])],
) -> Result<Vec<Option<usize>>, String> {
    let mut out = vec![None; vars.len()];
    for &(v, t) in &s.clauses {
        let Some(k) = vars.iter().position(|(n, _)| n.eq_ignore_ascii_case(v)) else {
            return Err(format!(
                "unknown variable `{v}`, expected one of: {}",
                vars.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
            ));
        };
        if out[k].is_some() {
            return Err(format!("names `{v}` twice"));
        }
        out[k] = Some(find_term(vars[k].1, vars[k].0, t)?);
    }
    Ok(out)
}

fn parse_goal_rule(text: &str, bearing: &[NamedTerm]) -> Result<Rule<Vec<f64>>, String> {
    let s = parse_sentence(text)?;
    let antecedent = antecedent(&s, &[("bearing", bearing)])?;
    let (op, rest) = &s.conclusion;
    if *op != "=" {
        return Err(
            "a goal rule concludes `turn = <number>` or `turn = <c0> + <c1> * bearing`".into(),
        );
    }
    let num = |t: &str| {
        t.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("`{t}` is not a finite number"))
    };
    let consequent = match rest.as_slice() {
        [c0] => vec![num(c0)?],
        [c0, "+", c1, "*", v] if v.eq_ignore_ascii_case("bearing") => vec![num(c0)?, num(c1)?],
        _ => {
            return Err(
                "a goal rule concludes `turn = <number>` or `turn = <c0> + <c1> * bearing`".into(),
            );
        }
    };
    Ok(Rule {
        antecedent,
        consequent,
    })
}

fn parse_avoid_rule(
    text: &str,
    range: &[NamedTerm],
    bearing: &[NamedTerm],
    turn: &[NamedTerm],
) -> Result<Rule<usize>, String> {
    let s = parse_sentence(text)?;
    let antecedent = antecedent(&s, &[("range", range), ("bearing", bearing)])?;
    let (op, rest) = &s.conclusion;
    match rest.as_slice() {
        [t] if op.eq_ignore_ascii_case("is") => Ok(Rule {
            antecedent,
            consequent: find_term(turn, "turn", t)?,
        }),
        _ => Err("an avoidance rule concludes `turn IS <turn term>`".into()),
    }
}

/// The rule base from `[navigation.fuzzy]`, each missing part from the built-in one.
fn rule_base(w: Option<&FuzzyWire>, ctx: &Ctx<'_>) -> Result<SsxRuleBase, ScenarioError> {
    let d = SsxRuleBase::default();
    let Some(w) = w else { return Ok(d) };
    let range_terms = terms(w.range_terms.as_ref(), &d.range_terms, "range_terms", ctx)?;
    let bearing_terms = terms(
        w.bearing_terms.as_ref(),
        &d.bearing_terms,
        "bearing_terms",
        ctx,
    )?;
    let turn_terms = terms(w.turn_terms.as_ref(), &d.turn_terms, "turn_terms", ctx)?;
    // Built-in rules refer to the built-in terms by name; re-parse their
    // text so a changed term list is checked against them too.
    let goal_text = w
        .goal_rules
        .clone()
        .unwrap_or_else(|| d.goal_rules.iter().map(|r| goal_rule_text(r, &d)).collect());
    let avoid_text = w.avoid_rules.clone().unwrap_or_else(|| {
        d.avoid_rules
            .iter()
            .map(|r| avoid_rule_text(r, &d))
            .collect()
    });
    let mut goal_rules = Vec::new();
    for (k, t) in goal_text.iter().enumerate() {
        goal_rules.push(
            parse_goal_rule(t, &bearing_terms)
                .map_err(|e| rule_error(ctx, "goal_rules", format!("rule {} `{t}`", k + 1), e))?,
        );
    }
    let mut avoid_rules = Vec::new();
    for (k, t) in avoid_text.iter().enumerate() {
        avoid_rules.push(
            parse_avoid_rule(t, &range_terms, &bearing_terms, &turn_terms)
                .map_err(|e| rule_error(ctx, "avoid_rules", format!("rule {} `{t}`", k + 1), e))?,
        );
    }
    for (key, n) in [
        ("goal_rules", goal_rules.len()),
        ("avoid_rules", avoid_rules.len()),
    ] {
        if n == 0 {
            return Err(rule_error(
                ctx,
                key,
                "the rule list".into(),
                "is empty; at least one rule is needed".into(),
            ));
        }
    }
    let avoid_weight = match &w.avoid_weight {
        Some(v) => v.clone(),
        None if range_terms.len() == d.range_terms.len() => d.avoid_weight.clone(),
        None => {
            return Err(rule_error(
                ctx,
                "avoid_weight",
                "avoid_weight".into(),
                format!(
                    "is required when range_terms has {} terms (the built-in weights are for 3)",
                    range_terms.len()
                ),
            ));
        }
    };
    if avoid_weight.len() != range_terms.len()
        || avoid_weight.iter().any(|x| !(0.0..=1.0).contains(x))
    {
        return Err(rule_error(
            ctx,
            "avoid_weight",
            format!("avoid_weight {avoid_weight:?}"),
            format!(
                "needs one weight in [0, 1] per range term ({} terms)",
                range_terms.len()
            ),
        ));
    }
    let rb = SsxRuleBase {
        range_terms,
        bearing_terms,
        turn_terms,
        goal_rules,
        avoid_rules,
        avoid_weight,
    };
    // Everything the navigator needs was checked above; this is the
    // controller's own check, reported rather than trusted.
    rb.check()
        .map_err(|e| rule_error(ctx, "avoid_rules", "the rule base".into(), e.to_string()))?;
    Ok(rb)
}

fn clause_text(vars: &[(&str, &[NamedTerm])], antecedent: &[Option<usize>]) -> String {
    antecedent
        .iter()
        .zip(vars)
        .filter_map(|(t, (v, terms))| t.map(|t| format!("{v} IS {}", terms[t].name)))
        .collect::<Vec<_>>()
        .join(" AND ")
}

fn goal_rule_text(r: &Rule<Vec<f64>>, rb: &SsxRuleBase) -> String {
    let c = &r.consequent;
    let then = match c.as_slice() {
        [c0, c1] => format!("{c0} + {c1} * bearing"),
        _ => format!("{}", c.first().copied().unwrap_or(0.0)),
    };
    format!(
        "IF {} THEN turn = {then}",
        clause_text(&[("bearing", &rb.bearing_terms)], &r.antecedent)
    )
}

fn avoid_rule_text(r: &Rule<usize>, rb: &SsxRuleBase) -> String {
    format!(
        "IF {} THEN turn IS {}",
        clause_text(
            &[("range", &rb.range_terms), ("bearing", &rb.bearing_terms)],
            &r.antecedent
        ),
        rb.turn_terms[r.consequent].name
    )
}

fn term_wire(t: &NamedTerm) -> TermWire {
    TermWire {
        name: t.name.clone(),
        shape: match t.membership {
            Membership::Triangle { .. } => "triangle",
            Membership::Trapezoid { .. } => "trapezoid",
            Membership::Gaussian { .. } => "gaussian",
        }
        .into(),
        points: t.membership.params(),
    }
}

fn fuzzy_wire(rb: &SsxRuleBase) -> FuzzyWire {
    FuzzyWire {
        range_terms: Some(rb.range_terms.iter().map(term_wire).collect()),
        bearing_terms: Some(rb.bearing_terms.iter().map(term_wire).collect()),
        turn_terms: Some(rb.turn_terms.iter().map(term_wire).collect()),
        goal_rules: Some(
            rb.goal_rules
                .iter()
                .map(|r| goal_rule_text(r, rb))
                .collect(),
        ),
        avoid_rules: Some(
            rb.avoid_rules
                .iter()
                .map(|r| avoid_rule_text(r, rb))
                .collect(),
        ),
        avoid_weight: Some(rb.avoid_weight.clone()),
    }
}
