//! The `[navigation]` family (SPEC §7, §5.5): behaviour-based vehicles on
//! the obstacle course.
//!
//! `task = "ssx"` runs the SSX fuzzy navigator on one random cave per seed
//! (the course keys are ignored), with and without self-tuning;
//! `task = "compare"` runs the fuzzy navigator and a two-layer subsumption
//! network on the same caves.
//! `task = "course"` runs each listed vehicle over `scenario.seeds` random
//! bale layouts, without glare and — when `glare_probability` or
//! `shadow_probability` is above zero — again with it, on the same seeds.
//! Every key has a default; `resolve` spells every one out.

use crate::error::{ScenarioError, Violation};
use crate::load::Ctx;
use serde::{Deserialize, Serialize};

/// The `[navigation]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationWire {
    /// `"course"`, `"ssx"` (the fuzzy navigator in random caves) or
    /// `"compare"` (fuzzy vs subsumption on the same caves).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<String>,
    /// Vehicles to run: `calvin`, `calvin-no-switch`, `calvin-no-emergency`,
    /// `calvin-bare`, `bob`, `bob-emergency`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicles: Option<Vec<String>>,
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
    /// SSX: acoustic bearing noise (degrees, standard deviation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_noise_deg: Option<f64>,
    /// SSX: rocks per cave.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rocks: Option<i64>,
    /// SSX: also run with self-tuning off, on the same maps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare_untuned: Option<bool>,
}

/// Which task a `[navigation]` scenario runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// The obstacle course (SPEC §5.5).
    Course,
    /// The SSX fuzzy navigator on random caves, one per seed.
    Ssx,
    /// The fuzzy navigator and a subsumption network on the same caves.
    Compare,
}

/// A vehicle variant on the course.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vehicle {
    /// CALVIN with camera switching and the emergency path layer.
    Calvin,
    /// CALVIN without camera switching.
    CalvinNoSwitch,
    /// CALVIN without the emergency path layer.
    CalvinNoEmergency,
    /// CALVIN with neither (the 1996 vehicle had switching; this is the ablation).
    CalvinBare,
    /// BOB as built (no emergency path layer).
    Bob,
    /// BOB with the emergency path layer.
    BobEmergency,
}

const VEHICLES: [(&str, Vehicle); 6] = [
    ("calvin", Vehicle::Calvin),
    ("calvin-no-switch", Vehicle::CalvinNoSwitch),
    ("calvin-no-emergency", Vehicle::CalvinNoEmergency),
    ("calvin-bare", Vehicle::CalvinBare),
    ("bob", Vehicle::Bob),
    ("bob-emergency", Vehicle::BobEmergency),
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
    /// SSX range noise; default 0.1 (10 %, "imprecise" acoustic ranging).
    pub range_noise: f64,
    /// SSX range bias; default 0.
    pub range_bias: f64,
    /// SSX bearing noise (deg); default 10.
    pub bearing_noise_deg: f64,
    /// SSX rocks per cave; default 14.
    pub rocks: usize,
    /// SSX: also run untuned; default true.
    pub compare_untuned: bool,
}

impl NavigationConfig {
    /// Whether the run includes glare conditions.
    pub fn has_glare(&self) -> bool {
        self.glare_probability > 0.0 || self.shadow_probability > 0.0
    }
}

/// Validates the `[navigation]` table.
pub(crate) fn validate(
    w: &NavigationWire,
    ctx: &Ctx<'_>,
) -> Result<NavigationConfig, ScenarioError> {
    let task = match w.task.as_deref().unwrap_or("course") {
        "course" => Task::Course,
        "ssx" => Task::Ssx,
        "compare" => Task::Compare,
        other => {
            return Err(ctx.invalid(
                "navigation.task",
                Violation::UnknownType {
                    family: "navigation task",
                    got: other.into(),
                    expected: "course, ssx, compare".into(),
                },
            ));
        }
    };
    let names = w
        .vehicles
        .clone()
        .unwrap_or_else(|| vec!["calvin".into(), "bob".into()]);
    let mut vehicles = Vec::new();
    for n in &names {
        let v = VEHICLES
            .iter()
            .find(|(k, _)| k == n)
            .map(|(_, v)| *v)
            .ok_or_else(|| {
                ctx.invalid(
                    "navigation.vehicles",
                    Violation::UnknownType {
                        family: "navigation vehicle",
                        got: n.clone(),
                        expected: VEHICLES
                            .iter()
                            .map(|(k, _)| *k)
                            .collect::<Vec<_>>()
                            .join(", "),
                    },
                )
            })?;
        vehicles.push(v);
    }
    if vehicles.is_empty() {
        return Err(ctx.invalid(
            "navigation.vehicles",
            Violation::MustBeAtLeastOne { got: 0 },
        ));
    }
    let speed_limit_kmh = ctx.positive("navigation.speed_limit_kmh", w.speed_limit_kmh, 8.0)?;
    let cruise_speed_kmh = ctx.positive("navigation.cruise_speed_kmh", w.cruise_speed_kmh, 3.22)?;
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
        course_length_m: ctx.positive("navigation.course_length_m", w.course_length_m, 150.0)?,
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
        sonar_noise: ctx.probability("navigation.sonar_noise", w.sonar_noise.unwrap_or(0.02))?,
        range_noise: ctx.probability("navigation.range_noise", w.range_noise.unwrap_or(0.1))?,
        range_bias: ctx.finite("navigation.range_bias", w.range_bias, 0.0)?,
        bearing_noise_deg: ctx.positive(
            "navigation.bearing_noise_deg",
            w.bearing_noise_deg,
            10.0,
        )?,
        rocks: ctx.non_negative("navigation.rocks", w.rocks, 14)?,
        compare_untuned: w.compare_untuned.unwrap_or(true),
    })
}

/// The resolved form of the settings.
pub(crate) fn resolve(c: &NavigationConfig) -> NavigationWire {
    NavigationWire {
        task: Some(match c.task {
            Task::Course => "course".into(),
            Task::Ssx => "ssx".into(),
            Task::Compare => "compare".into(),
        }),
        vehicles: Some(c.vehicles.iter().map(|v| v.name().to_string()).collect()),
        course_length_m: Some(c.course_length_m),
        lane_width_m: Some(c.lane_width_m),
        bales: Some(c.bales as i64),
        speed_limit_kmh: Some(c.speed_limit_kmh),
        cruise_speed_kmh: Some(c.cruise_speed_kmh),
        glare_probability: Some(c.glare_probability),
        shadow_probability: Some(c.shadow_probability),
        glare_blobs: Some(c.glare_blobs as i64),
        glare_radius: Some(c.glare_radius),
        sonar_noise: Some(c.sonar_noise),
        range_noise: Some(c.range_noise),
        range_bias: Some(c.range_bias),
        bearing_noise_deg: Some(c.bearing_noise_deg),
        rocks: Some(c.rocks as i64),
        compare_untuned: Some(c.compare_untuned),
    }
}
