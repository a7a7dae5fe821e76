//! The `[tracking]` family (SPEC §9): the vision timing model, the catch
//! experiment, the sweep showing where catching breaks down and the
//! catch margin over an unknown lag bias and variation (`catch-margin`).
//!
//! Times are in milliseconds (`*_ms`), lengths in millimetres (`*_mm`),
//! speeds in mm/s. Every key has a default taken from the seed's workcell
//! (seed 002 §II-A and §III-A); `resolve` spells every one out.

use crate::checks::Ctx;
use crate::error::{ScenarioError, Violation};
use crate::family::FamilySpec;
use crate::wire::ScenarioWire;
use armyant_tracking::{Buffering, Completion, Controller, Release, TimingParams};
use serde::{Deserialize, Serialize};

/// The `[tracking]` table as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingWire {
    /// `"timeline"`, `"catch"`, `"catch-sweep"` or `"catch-margin"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub experiment: Option<String>,
    /// Sensing interval `s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub s_ms: Option<f64>,
    /// Frame grabber → main memory transfer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transfer_ms: Option<f64>,
    /// Mean image processing time `u`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_ms: Option<f64>,
    /// Half-width of the uniform variation of `u`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_jitter_ms: Option<f64>,
    /// Display time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub display_ms: Option<f64>,
    /// `"double"` or `"single"` (frame grabber and main memory).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub buffering: Option<String>,
    /// When a main-memory buffer is freed: `"processing"` or `"display"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<String>,
    /// Camera frames simulated on the time line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames: Option<i64>,
    /// Tracking periods `q` (the catch table has one block per value).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_ms: Option<Vec<f64>>,
    /// Sub-motion command interval `c`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_ms: Option<f64>,
    /// Largest distance of one sub-motion `d`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub d_mm: Option<f64>,
    /// Median motion completion `f`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_median_ms: Option<f64>,
    /// Shortest completion `f`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_min_ms: Option<f64>,
    /// Longest completion `f`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_max_ms: Option<f64>,
    /// Conveyor speeds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speeds_mm_s: Option<Vec<f64>>,
    /// Standard deviation of the object's velocity, redrawn every frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_sd_mm_s: Option<f64>,
    /// Image centroid noise (standard deviation per axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measurement_sd_mm: Option<f64>,
    /// Delay the tracking line does not know of, added to every result.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra_lag_ms: Option<f64>,
    /// The lag's unknown bias, true minus assumed (either sign).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lag_bias_ms: Option<f64>,
    /// Standard deviation of the lag's unknown per-image variation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lag_sd_ms: Option<f64>,
    /// Bowl height above the object while following.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_mm: Option<f64>,
    /// Bowl diameter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bowl_mm: Option<f64>,
    /// Object diameter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_mm: Option<f64>,
    /// Following time before the lunge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub follow_ms: Option<f64>,
    /// Kalman white-noise acceleration density (mm²/ms³).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kalman_q: Option<f64>,
    /// Kalman measurement standard deviation (mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kalman_r_mm: Option<f64>,
    /// Sweep axes (`catch-sweep`): each varied alone, the rest at the values above.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepWire>,
    /// The grid of `catch-margin`: lag bias × lag variation × speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margin: Option<MarginWire>,
}

/// `[tracking.margin]` as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarginWire {
    /// Lag biases (ms, either sign), ascending.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lag_bias_ms: Option<Vec<f64>>,
    /// Lag variations (ms, standard deviation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lag_sd_ms: Option<Vec<f64>>,
    /// Conveyor speeds (mm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mm_s: Option<Vec<f64>>,
}

/// The validated `catch-margin` grid (empty outside `catch-margin`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MarginGrid {
    /// Lag biases (ms), ascending.
    pub lag_bias_ms: Vec<f64>,
    /// Lag variations (ms).
    pub lag_sd_ms: Vec<f64>,
    /// Conveyor speeds (mm/s).
    pub speed_mm_s: Vec<f64>,
}

/// `[tracking.sweep]` as written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepWire {
    /// Conveyor speeds (mm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mm_s: Option<Vec<f64>>,
    /// Unmodelled extra lag (ms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra_lag_ms: Option<Vec<f64>>,
    /// Processing jitter half-widths (ms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_jitter_ms: Option<Vec<f64>>,
    /// Tracking periods (ms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_ms: Option<Vec<f64>>,
    /// Velocity noise (mm/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_sd_mm_s: Option<Vec<f64>>,
}

/// Which experiment a `[tracking]` scenario runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Experiment {
    /// The timing model's event time line, waits and lag (the seed's Figure 6).
    Timeline,
    /// The catch table (the seed's Table II).
    Catch,
    /// Catch rate as one setting at a time is varied.
    CatchSweep,
    /// Catch rate over a grid of lag bias × lag variation × speed, and the
    /// distance to the failure boundary (issue 15).
    CatchMargin,
}

impl Experiment {
    fn name(self) -> &'static str {
        match self {
            Experiment::Timeline => "timeline",
            Experiment::Catch => "catch",
            Experiment::CatchSweep => "catch-sweep",
            Experiment::CatchMargin => "catch-margin",
        }
    }
}

/// The validated sweep axes (empty = not swept).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepAxes {
    /// Conveyor speeds (mm/s).
    pub speed_mm_s: Vec<f64>,
    /// Unmodelled extra lag (ms).
    pub extra_lag_ms: Vec<f64>,
    /// Processing jitter (ms).
    pub u_jitter_ms: Vec<f64>,
    /// Tracking periods (ms).
    pub q_ms: Vec<f64>,
    /// Velocity noise (mm/s).
    pub velocity_sd_mm_s: Vec<f64>,
}

/// The validated `[tracking]` settings.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingConfig {
    /// What to run.
    pub experiment: Experiment,
    /// The vision timing model.
    pub timing: TimingParams,
    /// Frames on the time line.
    pub frames: usize,
    /// Tracking periods `q` (ms).
    pub q_ms: Vec<f64>,
    /// Robot controller (`c`, `d`, median `f`), ms and mm.
    pub controller: Controller,
    /// Completion distribution (ms).
    pub completion: Completion,
    /// Conveyor speeds (mm/s).
    pub speeds_mm_s: Vec<f64>,
    /// Velocity noise (mm/s).
    pub velocity_sd_mm_s: f64,
    /// Centroid noise (mm).
    pub measurement_sd_mm: f64,
    /// Unmodelled extra lag (ms).
    pub extra_lag_ms: f64,
    /// The lag's unknown bias (ms, either sign): true minus assumed.
    pub lag_bias_ms: f64,
    /// The lag's unknown per-image variation (ms, standard deviation).
    pub lag_sd_ms: f64,
    /// Bowl height while following (mm).
    pub height_mm: f64,
    /// Bowl diameter (mm).
    pub bowl_mm: f64,
    /// Object diameter (mm).
    pub object_mm: f64,
    /// Following time before the lunge (ms).
    pub follow_ms: f64,
    /// Kalman white-noise acceleration density (mm²/ms³).
    pub kalman_q: f64,
    /// Kalman measurement standard deviation (mm).
    pub kalman_r_mm: f64,
    /// Sweep axes.
    pub sweep: SweepAxes,
    /// The `catch-margin` grid.
    pub margin: MarginGrid,
}

/// Frames on the time line: 60 frames (2 s) is 15 of the seed's 3-image
/// cycles after its 4-image warm-up.
pub const DEFAULT_FRAMES: usize = 60;
/// The seed's two tracking periods (§III-A: "We set q to two different
/// values, 40 and 80").
pub const DEFAULT_Q_MS: [f64; 2] = [40.0, 80.0];
/// Largest sub-motion: the seed does not state `d`; 5 mm per 4 ms Alter is
/// 1.25 m/s, within an RX-130's Cartesian speed and ample for a conveyor.
pub const DEFAULT_D_MM: f64 = 5.0;
/// Conveyor speeds: the seed's Table II values were lost in OCR; three
/// belt speeds of a bench-top conveyor.
pub const DEFAULT_SPEEDS_MM_S: [f64; 3] = [50.0, 100.0, 200.0];
/// Velocity noise: the seed's "relatively fixed velocity" belt (Table II
/// reports a small standard deviation per run; the values were lost in OCR).
pub const DEFAULT_VELOCITY_SD_MM_S: f64 = 5.0;
/// Centroid noise of the occupancy-map centroid (an assumption: a few mm).
pub const DEFAULT_MEASUREMENT_SD_MM: f64 = 2.0;
/// Following time before the lunge: long enough for the filter to settle
/// (about 45 images).
pub const DEFAULT_FOLLOW_MS: f64 = 2000.0;
/// Kalman process noise: the belt's mean velocity is constant (frame-to-
/// frame fluctuation averages out), so the filter should remember about a
/// second of images. 1e-8 mm²/ms³ gave the smallest mean catch error of
/// 1e-7, 1e-8 and 1e-9 on `scenarios/catch.toml` (2.5, 1.8, 2.0 mm).
pub const DEFAULT_KALMAN_Q: f64 = 1e-8;
/// Kalman measurement deviation: the 2 mm centroid noise plus the position
/// error of the lag cycling ±11 ms about its mean at 200 mm/s (±2.2 mm),
/// which the tracking line cannot see (the seed does not time-stamp images).
pub const DEFAULT_KALMAN_R_MM: f64 = 3.0;

fn pos(ctx: &Ctx<'_>, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
    ctx.positive(&format!("tracking.{key}"), v, default)
}

/// A finite value ≥ 0.
fn non_neg(ctx: &Ctx<'_>, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
    ctx.non_negative_real(&format!("tracking.{key}"), v, default)
}

/// The largest processing-time jitter accepted (ms): the draw `u ±
/// u_jitter` needs a finite width (1e308 panicked the run); 10⁹ ms, eleven
/// days a frame, is far beyond any camera.
const MAX_JITTER_MS: f64 = 1e9;

/// The longest tracking period accepted (ms): one minute. The catch is
/// simulated in sub-motion steps over periods, so a period of 2³² ms ran
/// for minutes and took gigabytes (found by the boundary sweep); a tracker
/// that looks once a minute catches nothing.
const MAX_Q_MS: f64 = 60_000.0;

/// The longest controller completion time accepted (ms): one minute, as
/// [`MAX_Q_MS`] (the seed's Adept completes in 120–150 ms). 1e308 passed
/// validation and panicked the timeline figure (found by bench/boundary.sh).
const MAX_COMPLETION_MS: f64 = 60_000.0;

/// The most camera frames one catch may simulate: the seed's workcell
/// (s = 33 ms) follows for seconds, a few hundred frames.
const MAX_CATCH_FRAMES: f64 = 1e7;

/// Every value of the list at `key` is at most `max`.
fn all_at_most(ctx: &Ctx<'_>, key: &str, xs: &[f64], max: f64) -> Result<(), ScenarioError> {
    for (i, &x) in xs.iter().enumerate() {
        if x > max {
            return Err(ctx.invalid(
                &format!("tracking.{key}[{i}]"),
                Violation::MustBeAtMost { max, got: x },
            ));
        }
    }
    Ok(())
}

/// A jitter (ms): not negative, at most [`MAX_JITTER_MS`].
fn jitter(ctx: &Ctx<'_>, key: &str, v: Option<f64>, default: f64) -> Result<f64, ScenarioError> {
    let j = non_neg(ctx, key, v, default)?;
    if j > MAX_JITTER_MS {
        return Err(ctx.invalid(
            &format!("tracking.{key}"),
            Violation::MustBeAtMost {
                max: MAX_JITTER_MS,
                got: j,
            },
        ));
    }
    Ok(j)
}

fn list(
    ctx: &Ctx<'_>,
    key: &str,
    v: &Option<Vec<f64>>,
    default: &[f64],
    zero_ok: bool,
) -> Result<Vec<f64>, ScenarioError> {
    let xs = v.clone().unwrap_or_else(|| default.to_vec());
    for (i, &x) in xs.iter().enumerate() {
        let k = format!("{key}[{i}]");
        if zero_ok {
            non_neg(ctx, &k, Some(x), 0.0)?;
        } else {
            pos(ctx, &k, Some(x), 1.0)?;
        }
    }
    Ok(xs)
}

fn choice<T: Copy>(
    ctx: &Ctx<'_>,
    key: &str,
    v: &Option<String>,
    options: &[(&str, T)],
) -> Result<T, ScenarioError> {
    let got = v.as_deref().unwrap_or(options[0].0);
    ctx.one_of(&format!("tracking.{key}"), got, options, "tracking setting")
}

impl FamilySpec for TrackingConfig {
    type Wire = TrackingWire;

    /// Validates the `[tracking]` table.
    fn validate(
        w: &TrackingWire,
        _scenario: &ScenarioWire,
        ctx: &Ctx<'_>,
    ) -> Result<TrackingConfig, ScenarioError> {
        let experiment = choice(
            ctx,
            "experiment",
            &w.experiment,
            &[
                ("timeline", Experiment::Timeline),
                ("catch", Experiment::Catch),
                ("catch-sweep", Experiment::CatchSweep),
                ("catch-margin", Experiment::CatchMargin),
            ],
        )?;
        let buffering = choice(
            ctx,
            "buffering",
            &w.buffering,
            &[("double", Buffering::Double), ("single", Buffering::Single)],
        )?;
        let release = choice(
            ctx,
            "release",
            &w.release,
            &[
                ("processing", Release::AfterProcessing),
                ("display", Release::AfterDisplay),
            ],
        )?;
        let seed = TimingParams::seed_workcell();
        let timing = TimingParams {
            s: pos(ctx, "s_ms", w.s_ms, seed.s)?,
            transfer: pos(ctx, "transfer_ms", w.transfer_ms, seed.transfer)?,
            u: pos(ctx, "u_ms", w.u_ms, seed.u)?,
            u_jitter: jitter(ctx, "u_jitter_ms", w.u_jitter_ms, seed.u_jitter)?,
            display: pos(ctx, "display_ms", w.display_ms, seed.display)?,
            grabber: buffering,
            memory: buffering,
            release,
        };
        let frames = ctx.at_least_one("tracking.frames", w.frames, DEFAULT_FRAMES)?;
        let q_ms = list(ctx, "q_ms", &w.q_ms, &DEFAULT_Q_MS, false)?;
        all_at_most(ctx, "q_ms", &q_ms, MAX_Q_MS)?;
        if q_ms.is_empty() {
            return Err(ctx.invalid("tracking.q_ms", Violation::MustBeAtLeastOne { got: 0 }));
        }
        // The seed's Adept MV-19 (§II-A): an Alter every 4 ms; completion 120–150
        // ms, median 130.
        let controller = Controller {
            c: pos(ctx, "c_ms", w.c_ms, 4.0)?,
            d: pos(ctx, "d_mm", w.d_mm, DEFAULT_D_MM)?,
            f: pos(ctx, "f_median_ms", w.f_median_ms, 130.0)?,
        };
        let f_max = pos(ctx, "f_max_ms", w.f_max_ms, 150.0)?;
        for (key, x) in [("f_median_ms", controller.f), ("f_max_ms", f_max)] {
            if x > MAX_COMPLETION_MS {
                return Err(ctx.invalid(
                    &format!("tracking.{key}"),
                    Violation::MustBeAtMost {
                        max: MAX_COMPLETION_MS,
                        got: x,
                    },
                ));
            }
        }
        let f_min = non_neg(ctx, "f_min_ms", w.f_min_ms, 120.0)?.min(controller.f);
        let f_max = f_max.max(controller.f);
        let completion = Completion {
            min: f_min,
            median: controller.f,
            max: f_max,
        };
        let speeds_mm_s = list(
            ctx,
            "speeds_mm_s",
            &w.speeds_mm_s,
            &DEFAULT_SPEEDS_MM_S,
            false,
        )?;
        let sw = w.sweep.clone().unwrap_or_default();
        let sweep = SweepAxes {
            speed_mm_s: list(ctx, "sweep.speed_mm_s", &sw.speed_mm_s, &[], false)?,
            extra_lag_ms: list(ctx, "sweep.extra_lag_ms", &sw.extra_lag_ms, &[], true)?,
            u_jitter_ms: {
                let xs = list(ctx, "sweep.u_jitter_ms", &sw.u_jitter_ms, &[], true)?;
                for (i, &x) in xs.iter().enumerate() {
                    jitter(ctx, &format!("sweep.u_jitter_ms[{i}]"), Some(x), 0.0)?;
                }
                xs
            },
            q_ms: {
                let xs = list(ctx, "sweep.q_ms", &sw.q_ms, &[], false)?;
                all_at_most(ctx, "sweep.q_ms", &xs, MAX_Q_MS)?;
                xs
            },
            velocity_sd_mm_s: list(
                ctx,
                "sweep.velocity_sd_mm_s",
                &sw.velocity_sd_mm_s,
                &[],
                true,
            )?,
        };
        let lag_sd_ms = non_neg(ctx, "lag_sd_ms", w.lag_sd_ms, 0.0)?;
        let mw = w.margin.clone().unwrap_or_default();
        let mut margin = MarginGrid::default();
        if experiment == Experiment::CatchMargin {
            let biases = mw.lag_bias_ms.clone().unwrap_or_default();
            if biases.is_empty() {
                return Err(ctx.invalid(
                    "tracking.margin.lag_bias_ms",
                    Violation::MustBeAtLeastOne { got: 0 },
                ));
            }
            for (i, &b) in biases.iter().enumerate() {
                ctx.finite(&format!("tracking.margin.lag_bias_ms[{i}]"), Some(b), 0.0)?;
                if i > 0 && b <= biases[i - 1] {
                    return Err(ctx.invalid(
                        &format!("tracking.margin.lag_bias_ms[{i}]"),
                        Violation::MustFit {
                            expected: "ascending lag biases".into(),
                            got: format!("{b} after {}", biases[i - 1]),
                        },
                    ));
                }
            }
            margin = MarginGrid {
                lag_bias_ms: biases,
                lag_sd_ms: list(ctx, "margin.lag_sd_ms", &mw.lag_sd_ms, &[lag_sd_ms], true)?,
                speed_mm_s: list(
                    ctx,
                    "margin.speed_mm_s",
                    &mw.speed_mm_s,
                    &speeds_mm_s,
                    false,
                )?,
            };
        } else if w.margin.is_some() {
            return Err(ctx.invalid(
                "tracking.margin",
                Violation::MustFit {
                    expected: "no [tracking.margin] unless experiment = \"catch-margin\"".into(),
                    got: format!("experiment = \"{}\"", experiment.name()),
                },
            ));
        }
        // The seed's constraint (equation 5), checked for the fastest planned
        // speed. Sweep speeds are exempt: showing where catching breaks is
        // their point.
        if experiment == Experiment::Catch {
            let fastest = speeds_mm_s.iter().copied().fold(0.0, f64::max);
            let per_command = fastest / 1000.0 * controller.c;
            if per_command >= controller.d {
                return Err(ctx.invalid(
                    "tracking.speeds_mm_s",
                    Violation::InterceptNeedsVcBelowD {
                        speed: fastest,
                        per_command,
                        c: controller.c,
                        d: controller.d,
                    },
                ));
            }
        }
        let follow_ms = pos(ctx, "follow_ms", w.follow_ms, DEFAULT_FOLLOW_MS)?;
        if experiment != Experiment::Timeline {
            // A catch simulates the camera over follow + 4q + 2 s of frames
            // (`armyant_tracking::catch::catch_run`): bound that count, or a
            // tiny s_ms or a huge follow_ms runs for ever (found by the
            // boundary sweep: s_ms = 5e-324 never finished).
            let q = q_ms
                .iter()
                .chain(&sweep.q_ms)
                .fold(0.0f64, |a, &b| a.max(b));
            let frames = (follow_ms + 4.0 * q + 2000.0) / timing.s;
            if !frames.is_finite() || frames > MAX_CATCH_FRAMES {
                return Err(ctx.invalid(
                    "tracking.s_ms",
                    Violation::MustFit {
                        expected: format!(
                            "a period for which a catch simulates at most {MAX_CATCH_FRAMES:.0e} \
                             camera frames ((follow_ms + 4·q_ms + 2000 ms) / s_ms); raise s_ms \
                             or lower follow_ms"
                        ),
                        got: format!("{frames:.3e} frames"),
                    },
                ));
            }
            // The tracker acts once a period q over the same span: a tiny
            // q runs for ever the same way (q_ms = 5e-324 hung the margin
            // experiment; found by bench/boundary.sh).
            let q_min = q_ms
                .iter()
                .chain(&sweep.q_ms)
                .fold(f64::INFINITY, |a, &b| a.min(b));
            let periods = (follow_ms + 4.0 * q + 2000.0) / q_min;
            if !periods.is_finite() || periods > MAX_CATCH_FRAMES {
                return Err(ctx.invalid(
                    "tracking.q_ms",
                    Violation::MustFit {
                        expected: format!(
                            "tracking periods for which a catch simulates at most \
                             {MAX_CATCH_FRAMES:.0e} of them ((follow_ms + 4·q_ms + 2000 ms) / \
                             the shortest q_ms); raise q_ms"
                        ),
                        got: format!("{periods:.3e} periods"),
                    },
                ));
            }
        }
        Ok(TrackingConfig {
            experiment,
            timing,
            frames,
            q_ms,
            controller,
            completion,
            speeds_mm_s,
            velocity_sd_mm_s: non_neg(
                ctx,
                "velocity_sd_mm_s",
                w.velocity_sd_mm_s,
                DEFAULT_VELOCITY_SD_MM_S,
            )?,
            measurement_sd_mm: non_neg(
                ctx,
                "measurement_sd_mm",
                w.measurement_sd_mm,
                DEFAULT_MEASUREMENT_SD_MM,
            )?,
            extra_lag_ms: non_neg(ctx, "extra_lag_ms", w.extra_lag_ms, 0.0)?,
            lag_bias_ms: ctx.finite("tracking.lag_bias_ms", w.lag_bias_ms, 0.0)?,
            lag_sd_ms,
            // §III-A: "approximately 300 mm above the object", a 70 mm object
            // and a 90 mm bowl.
            height_mm: pos(ctx, "height_mm", w.height_mm, 300.0)?,
            bowl_mm: pos(ctx, "bowl_mm", w.bowl_mm, 90.0)?,
            object_mm: pos(ctx, "object_mm", w.object_mm, 70.0)?,
            follow_ms,
            kalman_q: pos(ctx, "kalman_q", w.kalman_q, DEFAULT_KALMAN_Q)?,
            kalman_r_mm: pos(ctx, "kalman_r_mm", w.kalman_r_mm, DEFAULT_KALMAN_R_MM)?,
            sweep,
            margin,
        })
    }

    /// The resolved form of the settings.
    fn resolve(&self) -> TrackingWire {
        let c = self;
        let opt = |v: &Vec<f64>| (!v.is_empty()).then(|| v.clone());
        TrackingWire {
            experiment: Some(c.experiment.name().to_string()),
            s_ms: Some(c.timing.s),
            transfer_ms: Some(c.timing.transfer),
            u_ms: Some(c.timing.u),
            u_jitter_ms: Some(c.timing.u_jitter),
            display_ms: Some(c.timing.display),
            buffering: Some(
                match c.timing.memory {
                    Buffering::Double => "double",
                    Buffering::Single => "single",
                }
                .to_string(),
            ),
            release: Some(
                match c.timing.release {
                    Release::AfterProcessing => "processing",
                    Release::AfterDisplay => "display",
                }
                .to_string(),
            ),
            frames: Some(c.frames as i64),
            q_ms: Some(c.q_ms.clone()),
            c_ms: Some(c.controller.c),
            d_mm: Some(c.controller.d),
            f_median_ms: Some(c.controller.f),
            f_min_ms: Some(c.completion.min),
            f_max_ms: Some(c.completion.max),
            speeds_mm_s: Some(c.speeds_mm_s.clone()),
            velocity_sd_mm_s: Some(c.velocity_sd_mm_s),
            measurement_sd_mm: Some(c.measurement_sd_mm),
            extra_lag_ms: Some(c.extra_lag_ms),
            lag_bias_ms: Some(c.lag_bias_ms),
            lag_sd_ms: Some(c.lag_sd_ms),
            height_mm: Some(c.height_mm),
            bowl_mm: Some(c.bowl_mm),
            object_mm: Some(c.object_mm),
            follow_ms: Some(c.follow_ms),
            kalman_q: Some(c.kalman_q),
            kalman_r_mm: Some(c.kalman_r_mm),
            sweep: (c.sweep != SweepAxes::default()).then(|| SweepWire {
                speed_mm_s: opt(&c.sweep.speed_mm_s),
                extra_lag_ms: opt(&c.sweep.extra_lag_ms),
                u_jitter_ms: opt(&c.sweep.u_jitter_ms),
                q_ms: opt(&c.sweep.q_ms),
                velocity_sd_mm_s: opt(&c.sweep.velocity_sd_mm_s),
            }),
            margin: (c.experiment == Experiment::CatchMargin).then(|| MarginWire {
                lag_bias_ms: Some(c.margin.lag_bias_ms.clone()),
                lag_sd_ms: Some(c.margin.lag_sd_ms.clone()),
                speed_mm_s: Some(c.margin.speed_mm_s.clone()),
            }),
        }
    }
}
