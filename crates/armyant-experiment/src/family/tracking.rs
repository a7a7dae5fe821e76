//! The `[tracking]` family's run (SPEC §9): the timing model's time line,
//! the catch table and the catch sweep.
//!
//! Randomness: `SeedStreams::new(seed)` → child `timeline` (stream `u`:
//! processing jitter; `motion`: completion draws) and, per catch run, child
//! `catch/q<q>/v<speed>` or `sweep/<axis>/<value>`, stream `run-<r>` (jitter,
//! velocity, noise, phase and completion of that run). Jobs run on the pool
//! and are collected in job order, so results do not depend on the number
//! of threads.

use crate::recorded::{Recorded, doc_table};
use crate::run::{ExperimentError, RunCtx, run_seed};
use crate::stats::mean;
use armyant_core::{Real, SeedStreams};
use armyant_plot::{Bar, Lane, LearningCurve, PlotError, Series, TimelinePlot};
use armyant_scenario::Scenario;
use armyant_scenario::family::tracking::{Experiment, TrackingConfig};
use armyant_tracking::{
    CatchOutcome, CatchParams, Release, SteadyState, Timeline, TimingParams, catch_run, simulate,
    steady_state, uniform_u,
};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

family_run!(TrackingConfig => TrackingRecord);

/// Images ignored before averaging when the time line has no exact
/// repeating pattern (processing jitter): the seed's "after 4 iterations".
const FALLBACK_WARMUP: usize = 4;
/// Completion draws for the motion-lag distribution.
const MOTION_DRAWS: usize = 1000;
/// A sweep value "breaks" catching when the rate falls below this.
const BREAK_RATE: f64 = 0.9;

/// One catch run and where it sits in the table or sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CatchRow {
    /// `catch` or the sweep axis.
    pub group: String,
    /// The sweep value (or speed for `catch`).
    pub value: f64,
    /// Tracking period (ms).
    pub q: f64,
    /// Conveyor speed (mm/s).
    pub speed: f64,
    /// The lag's unknown per-image variation (ms, standard deviation).
    pub lag_sd: f64,
    /// Run number.
    pub run: usize,
    /// What happened.
    pub outcome: CatchOutcome,
}

/// What a `[tracking]` run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingRecord {
    /// Which experiment.
    pub experiment: Experiment,
    /// The time line (with the scenario's processing jitter).
    pub timeline: Timeline,
    /// Its steady state.
    pub steady: Option<SteadyState>,
    /// The jitter-free model's steady state (what the tracking line assumes).
    pub nominal: Option<SteadyState>,
    /// The other reading of the seed (main memory freed after display).
    pub other_reading: Option<SteadyState>,
    /// Motion lags `a·c + f` of one tracking period's sub-motions (ms).
    pub motion_lags: Vec<f64>,
    /// Catch runs (catch and sweep).
    pub catches: Vec<CatchRow>,
    /// The catch tolerance, (bowl − object)/2 (mm).
    pub tolerance: f64,
}

fn jitter_free(t: &TimingParams) -> TimingParams {
    TimingParams {
        u_jitter: 0.0,
        ..t.clone()
    }
}

fn nominal_state(t: &TimingParams, frames: usize) -> Option<SteadyState> {
    let p = jitter_free(t);
    steady_state(&simulate(&p, frames, || p.u), FALLBACK_WARMUP)
}

fn catch_params(cfg: &TrackingConfig, assumed_lag: f64, q: f64, speed: f64) -> CatchParams {
    CatchParams {
        timing: cfg.timing.clone(),
        assumed_lag,
        extra_lag: cfg.extra_lag_ms + cfg.lag_bias_ms,
        lag_sd: cfg.lag_sd_ms,
        q,
        controller: cfg.controller,
        completion: cfg.completion,
        speed: speed / 1000.0,
        velocity_sd: cfg.velocity_sd_mm_s / 1000.0,
        measurement_sd: cfg.measurement_sd_mm,
        height: cfg.height_mm,
        bowl: cfg.bowl_mm,
        object: cfg.object_mm,
        follow: cfg.follow_ms,
        kalman_q: cfg.kalman_q,
        kalman_r: cfg.kalman_r_mm.powi(2),
    }
}

/// `40` for 40.0, `2.5` for 2.5: numbers in metric names and stream names.
fn num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else if x != 0.0 && (x.abs() < 1e-4 || x.abs() >= 1e15) {
        // Exponent form: `{x}` writes 5e-324 with 324 digits, a file name
        // too long for the file system (found by bench/boundary.sh).
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A time for a plot label: whole milliseconds when exact, else to 0.1 ms
/// (jittered runs would otherwise print seventeen digits per bar).
fn label_ms(x: f64) -> String {
    let r = (x * 10.0).round() / 10.0;
    num(r)
}

/// Runs a `[tracking]` scenario.
pub fn run(ctx: &RunCtx<'_>, config: &TrackingConfig) -> Result<TrackingRecord, ExperimentError> {
    let (scenario, opts, progress) = (ctx.scenario, ctx.opts, ctx.progress);
    let seed = run_seed(scenario, opts);
    let streams = SeedStreams::new(seed);
    let tl_streams = streams.child("timeline");
    let timeline = {
        let mut rng = tl_streams.stream("u");
        let draw = uniform_u(&config.timing, &mut rng);
        simulate(&config.timing, config.frames, draw)
    };
    let steady = steady_state(&timeline, FALLBACK_WARMUP);
    let nominal = nominal_state(&config.timing, config.frames.max(60));
    let other = TimingParams {
        release: match config.timing.release {
            Release::AfterProcessing => Release::AfterDisplay,
            Release::AfterDisplay => Release::AfterProcessing,
        },
        ..config.timing.clone()
    };
    let other_reading = nominal_state(&other, config.frames.max(60));
    let motion_lags = {
        let mut rng = tl_streams.stream("motion");
        let q = config.q_ms[0];
        let a = (q / config.controller.c).floor().max(1.0);
        (0..MOTION_DRAWS)
            .map(|_| a * config.controller.c + config.completion.draw(&mut rng))
            .collect()
    };
    let assumed_lag = nominal.as_ref().map_or(0.0, |s| s.lag);

    // Catch jobs: (group, value, q, speed, params, stream child).
    let mut jobs: Vec<(String, f64, f64, f64, CatchParams, String)> = Vec::new();
    match config.experiment {
        Experiment::Timeline | Experiment::CatchMargin => {}
        Experiment::Catch => {
            for &q in &config.q_ms {
                for &v in &config.speeds_mm_s {
                    let p = catch_params(config, assumed_lag, q, v);
                    jobs.push((
                        "catch".into(),
                        v,
                        q,
                        v,
                        p,
                        format!("catch/q{}/v{}", num(q), num(v)),
                    ));
                }
            }
        }
        Experiment::CatchSweep => {
            let q0 = config.q_ms[0];
            let v0 = config.speeds_mm_s.iter().copied().fold(0.0, f64::max);
            let base = catch_params(config, assumed_lag, q0, v0);
            let sw = &config.sweep;
            let axes: [(&str, &Vec<f64>); 5] = [
                ("speed_mm_s", &sw.speed_mm_s),
                ("extra_lag_ms", &sw.extra_lag_ms),
                ("u_jitter_ms", &sw.u_jitter_ms),
                ("q_ms", &sw.q_ms),
                ("velocity_sd_mm_s", &sw.velocity_sd_mm_s),
            ];
            for (axis, values) in axes {
                for &x in values {
                    let mut p = base.clone();
                    let (mut q, mut v) = (q0, v0);
                    match axis {
                        "speed_mm_s" => {
                            p.speed = x / 1000.0;
                            v = x;
                        }
                        "extra_lag_ms" => p.extra_lag = x,
                        "u_jitter_ms" => p.timing.u_jitter = x,
                        "q_ms" => {
                            p.q = x;
                            q = x;
                        }
                        _ => p.velocity_sd = x / 1000.0,
                    }
                    jobs.push((
                        axis.to_string(),
                        x,
                        q,
                        v,
                        p,
                        format!("sweep/{axis}/{}", num(x)),
                    ));
                }
            }
        }
    }
    if config.experiment == Experiment::CatchMargin {
        let g = &config.margin;
        for &q in &config.q_ms {
            for &v in &g.speed_mm_s {
                for &sd in &g.lag_sd_ms {
                    for &bias in &g.lag_bias_ms {
                        let mut p = catch_params(config, assumed_lag, q, v);
                        p.extra_lag = config.extra_lag_ms + bias;
                        p.lag_sd = sd;
                        jobs.push((
                            format!("margin/sd{}", num(sd)),
                            bias,
                            q,
                            v,
                            p,
                            format!(
                                "margin/q{}/v{}/sd{}/b{}",
                                num(q),
                                num(v),
                                num(sd),
                                num(bias)
                            ),
                        ));
                    }
                }
            }
        }
    }
    let runs = scenario.seeds;
    let tasks: Vec<(usize, usize)> = (0..jobs.len())
        .flat_map(|j| (0..runs).map(move |r| (j, r)))
        .collect();
    let catches = ctx.par_map(&tasks, |&(j, r)| {
        let (group, value, q, speed, p, child) = &jobs[j];
        let mut rng = streams.child(child).stream(&format!("run-{r}"));
        let outcome = catch_run(p, &mut rng);
        Ok(CatchRow {
            group: group.clone(),
            value: *value,
            q: *q,
            speed: *speed,
            lag_sd: p.lag_sd,
            run: r,
            outcome,
        })
    })?;
    if tasks.is_empty() {
        progress(runs, runs);
    }
    Ok(TrackingRecord {
        experiment: config.experiment,
        timeline,
        steady,
        nominal,
        other_reading,
        motion_lags,
        catches,
        tolerance: 0.5 * (config.bowl_mm - config.object_mm),
    })
}

/// A catch cell's key: `(group, value, q, speed)`.
type CellKey = (String, f64, f64, f64);
/// A catch cell: its key and its runs.
type Cell<'a> = (CellKey, Vec<&'a CatchRow>);

/// Catch cells in first-seen order.
fn cells(rows: &[CatchRow]) -> Vec<Cell<'_>> {
    let mut out: Vec<Cell<'_>> = Vec::new();
    for r in rows {
        let key = (r.group.clone(), r.value, r.q, r.speed);
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(r),
            None => out.push((key, vec![r])),
        }
    }
    out
}

fn rate(rows: &[&CatchRow]) -> f64 {
    rows.iter().filter(|r| r.outcome.caught).count() as f64 / rows.len().max(1) as f64
}

/// Where catching fails on either side of the assumed lag, for one
/// (q, speed, lag variation) of a `catch-margin` grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    /// Tracking period (ms).
    pub q: f64,
    /// Conveyor speed (mm/s).
    pub speed: f64,
    /// The lag's per-image variation (ms).
    pub lag_sd: f64,
    /// Catch rate at the swept bias nearest zero.
    pub rate_at_zero: f64,
    /// The negative bias (ms) at which the rate falls through 0.9,
    /// interpolated; −∞ when it never does in the swept range, NaN when the
    /// rate is already below 0.9 nearest zero.
    pub low: f64,
    /// The positive one, +∞ beyond the range.
    pub high: f64,
}

impl Boundary {
    /// Distance from zero bias to the nearer boundary (ms): 0 when it
    /// already fails there, ∞ when neither side fails in the range.
    pub fn room(&self) -> f64 {
        if self.low.is_nan() || self.high.is_nan() {
            0.0
        } else {
            (-self.low).min(self.high).max(0.0)
        }
    }
}

/// The failure boundaries of every cell of a `catch-margin` run.
pub fn boundaries(rows: &[CatchRow]) -> Vec<Boundary> {
    let mut keys: Vec<(f64, f64, f64)> = Vec::new();
    for r in rows.iter().filter(|r| r.group.starts_with("margin/")) {
        let k = (r.q, r.speed, r.lag_sd);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(q, speed, lag_sd)| {
            let mut pts: Vec<(f64, f64)> = Vec::new();
            for r in rows.iter().filter(|r| {
                r.group.starts_with("margin/") && r.q == q && r.speed == speed && r.lag_sd == lag_sd
            }) {
                if !pts.iter().any(|p| p.0 == r.value) {
                    let same: Vec<&CatchRow> = rows
                        .iter()
                        .filter(|o| {
                            o.group == r.group && o.q == q && o.speed == speed && o.value == r.value
                        })
                        .collect();
                    pts.push((r.value, rate(&same)));
                }
            }
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let j0 = (0..pts.len())
                .min_by(|&a, &b| pts[a].0.abs().total_cmp(&pts[b].0.abs()))
                .unwrap_or(0);
            let rate_at_zero = pts.get(j0).map_or(f64::NAN, |p| p.1);
            let cross =
                |a: (f64, f64), b: (f64, f64)| a.0 + (a.1 - BREAK_RATE) / (a.1 - b.1) * (b.0 - a.0);
            let (low, high) = if rate_at_zero < BREAK_RATE {
                (f64::NAN, f64::NAN)
            } else {
                let high = (j0 + 1..pts.len())
                    .find(|&j| pts[j].1 < BREAK_RATE)
                    .map_or(f64::INFINITY, |j| cross(pts[j - 1], pts[j]));
                let low = (0..j0)
                    .rev()
                    .find(|&j| pts[j].1 < BREAK_RATE)
                    .map_or(f64::NEG_INFINITY, |j| cross(pts[j + 1], pts[j]));
                (low, high)
            };
            Boundary {
                q,
                speed,
                lag_sd,
                rate_at_zero,
                low,
                high,
            }
        })
        .collect()
}

/// What each metric of a [`TrackingRecord`] means: `metric | meaning`, one a line.
const TRACKING_RECORD_DOCS: &str = r#"
timing.lag_ms | mean lag λ, reality → estimate available, over whole steady-state cycles (ms)
timing.wait_main_ms | mean main-memory buffer wait in the steady state (ms)
timing.wait_grabber_ms | mean frame-grabber buffer wait in the steady state (ms)
timing.warmup_images | images before the waits repeat (the seed: 4)
timing.cycle_images | images per repeating cycle of waits (the seed: 3; 0 with jitter)
timing.images_per_frame | images processed per camera frame (the seed: 3 per 4)
timing.lag_min_ms | smallest lag after the warm-up (ms)
timing.lag_max_ms | largest lag after the warm-up (ms)
timing.other_reading. | the same figures with main memory freed at the other point (after display if the scenario frees it after processing)
timing.motion_lag_ms | mean motion lag a·c + f of one tracking period's sub-motions (ms)
catch.rate | fraction of runs caught (bowl centre within (bowl − object)/2 of the object)
catch.rate_q | catch rate at tracking period q (ms), e.g. catch.rate_q40
catch.error_mm | mean bowl − object distance at impact (mm)
catch.motion_lag_ms | mean motion lag of the lunge, decision → completion, a·c + f (ms)
sweep. | <axis>.breaks_at: first swept value with catch rate below 0.9; rate: all sweep runs
margin.<q>.<v>.<sd>.bias_low_ms | catch-margin, at tracking period q<ms>, speed v<mm/s>, lag variation sd<ms>: the negative lag bias (true − assumed lag, ms) at which the catch rate falls through 0.9 (interpolated; absent when it never does in the swept range)
margin.<q>.<v>.<sd>.bias_high_ms | the positive one
margin.<q>.<v>.<sd>.room_ms | distance from zero bias to the nearer of the two (0: already below 0.9 at the bias nearest zero; absent: neither side fails in the range)
margin.<q>.<v>.<sd>.rate_at_zero | catch rate at the swept bias nearest zero
margin.room_ms | smallest room_ms over the grid (cells where a side fails)
margin.rate | catch rate over every run of the grid
"#;

impl Recorded for TrackingRecord {
    fn summary(&self) -> BTreeMap<String, Real> {
        let mut m = BTreeMap::new();
        if let Some(s) = &self.steady {
            m.insert("timing.lag_ms".into(), s.lag);
            m.insert("timing.wait_main_ms".into(), s.wait_main);
            m.insert("timing.wait_grabber_ms".into(), s.wait_grabber);
            m.insert("timing.warmup_images".into(), s.warmup as f64);
            m.insert("timing.cycle_images".into(), s.period as f64);
            m.insert("timing.images_per_frame".into(), s.images_per_frame);
            let lags: Vec<f64> = self.timeline.images[s.warmup.min(self.timeline.images.len())..]
                .iter()
                .map(|i| i.lag())
                .collect();
            if let (Some(lo), Some(hi)) = (
                lags.iter().copied().reduce(f64::min),
                lags.iter().copied().reduce(f64::max),
            ) {
                m.insert("timing.lag_min_ms".into(), lo);
                m.insert("timing.lag_max_ms".into(), hi);
            }
        }
        if let Some(s) = &self.other_reading {
            m.insert("timing.other_reading.lag_ms".into(), s.lag);
            m.insert("timing.other_reading.wait_main_ms".into(), s.wait_main);
            m.insert(
                "timing.other_reading.wait_grabber_ms".into(),
                s.wait_grabber,
            );
        }
        if !self.motion_lags.is_empty() {
            m.insert(
                "timing.motion_lag_ms".into(),
                mean(self.motion_lags.iter().copied()),
            );
        }
        if !self.catches.is_empty() {
            let all: Vec<&CatchRow> = self.catches.iter().collect();
            if self.experiment == Experiment::Catch {
                m.insert("catch.rate".into(), rate(&all));
                let mut qs: Vec<f64> = self.catches.iter().map(|r| r.q).collect();
                qs.dedup();
                for q in qs {
                    let rows: Vec<&CatchRow> = all.iter().copied().filter(|r| r.q == q).collect();
                    m.insert(format!("catch.rate_q{}", num(q)), rate(&rows));
                }
                let lunge = mean(
                    all.iter()
                        .map(|r| r.outcome.motion_lag)
                        .filter(|x| x.is_finite()),
                );
                if lunge.is_finite() {
                    m.insert("catch.motion_lag_ms".into(), lunge);
                }
                let errs = all
                    .iter()
                    .map(|r| r.outcome.error_x.hypot(r.outcome.error_y));
                let e = mean(errs.filter(|e| e.is_finite()));
                if e.is_finite() {
                    m.insert("catch.error_mm".into(), e);
                }
            } else if self.experiment == Experiment::CatchMargin {
                m.insert("margin.rate".into(), rate(&all));
                let mut room = f64::INFINITY;
                for b in boundaries(&self.catches) {
                    let key = format!("margin.q{}.v{}.sd{}", num(b.q), num(b.speed), num(b.lag_sd));
                    m.insert(format!("{key}.rate_at_zero"), b.rate_at_zero);
                    for (name, v) in [
                        ("bias_low_ms", b.low),
                        ("bias_high_ms", b.high),
                        ("room_ms", b.room()),
                    ] {
                        if v.is_finite() {
                            m.insert(format!("{key}.{name}"), v);
                        }
                    }
                    room = room.min(b.room());
                }
                if room.is_finite() {
                    m.insert("margin.room_ms".into(), room);
                }
            } else {
                for ((axis, value, ..), rows) in cells(&self.catches) {
                    if rate(&rows) < BREAK_RATE {
                        m.entry(format!("sweep.{axis}.breaks_at")).or_insert(value);
                    }
                }
                m.insert("sweep.rate".into(), rate(&all));
            }
        }
        m
    }

    fn metric_docs(&self) -> Vec<(&'static str, &'static str)> {
        doc_table(TRACKING_RECORD_DOCS)
    }

    fn info(&self) -> serde_json::Value {
        let cycle = self
            .steady
            .as_ref()
            .map(|s| s.grabber_cycle.clone())
            .unwrap_or_default();
        let assumed = self.nominal.as_ref().map(|s| s.lag);
        serde_json::json!({
            "experiment": format!("{:?}", self.experiment),
            "images": self.timeline.images.len(),
            "frames": self.timeline.frames,
            "grabber_wait_cycle_ms": cycle,
            "assumed_lag_ms": assumed,
            "catch_runs": self.catches.len(),
        })
    }

    fn files(&self) -> Vec<(String, Vec<u8>)> {
        let mut tl = String::from(
            "image,frame,sensed,grabbed,transfer_start,transfer_end,processing_start,processing_end,available,wait_grabber,wait_main,lag\n",
        );
        for (i, im) in self.timeline.images.iter().enumerate() {
            let _ = writeln!(
                tl,
                "{i},{},{},{},{},{},{},{},{},{},{},{}",
                im.frame,
                im.sensed,
                im.grabbed,
                im.transfer_start,
                im.transfer_end,
                im.processing_start,
                im.processing_end,
                im.available,
                im.wait_grabber(),
                im.wait_main(),
                im.lag()
            );
        }
        let mut files = vec![("timeline.csv".to_string(), tl.into_bytes())];
        if !self.catches.is_empty() {
            let mut c = String::from(
                "group,value,q_ms,speed_mm_s,run,caught,error_x_mm,error_y_mm,a,time_to_impact_ms,f_ms,motion_lag_ms,v_estimated_mm_s,v_mean_mm_s,v_sd_mm_s,lag_ms,failure\n",
            );
            for r in &self.catches {
                let o = &r.outcome;
                let _ = writeln!(
                    c,
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    r.group,
                    r.value,
                    r.q,
                    r.speed,
                    r.run,
                    o.caught,
                    o.error_x,
                    o.error_y,
                    o.a,
                    o.time_to_impact,
                    o.f,
                    o.motion_lag,
                    o.v_estimated * 1000.0,
                    o.v_mean * 1000.0,
                    o.v_sd * 1000.0,
                    o.lag,
                    o.failure.as_deref().unwrap_or("").replace(',', ";")
                );
            }
            files.push(("catches.csv".to_string(), c.into_bytes()));
            let mut t = String::from(
                "group,value,q_ms,speed_mm_s,runs,caught,rate,v_mean_min_mm_s,v_mean_max_mm_s,v_sd_min_mm_s,v_sd_max_mm_s,mean_error_mm\n",
            );
            for ((group, value, q, speed), rows) in cells(&self.catches) {
                let vm = rows.iter().map(|r| r.outcome.v_mean * 1000.0);
                let vs = rows.iter().map(|r| r.outcome.v_sd * 1000.0);
                let _ = writeln!(
                    t,
                    "{group},{value},{q},{speed},{},{},{},{:.1},{:.1},{:.1},{:.1},{:.2}",
                    rows.len(),
                    rows.iter().filter(|r| r.outcome.caught).count(),
                    rate(&rows),
                    vm.clone().fold(f64::INFINITY, f64::min),
                    vm.fold(f64::NEG_INFINITY, f64::max),
                    vs.clone().fold(f64::INFINITY, f64::min),
                    vs.fold(f64::NEG_INFINITY, f64::max),
                    mean(
                        rows.iter()
                            .map(|r| r.outcome.error_x.hypot(r.outcome.error_y))
                            .filter(|e| e.is_finite())
                    ),
                );
            }
            files.push(("metrics.csv".to_string(), t.into_bytes()));
            if self.experiment == Experiment::CatchMargin {
                let mut b = String::from(
                    "q_ms,speed_mm_s,lag_sd_ms,rate_at_zero,bias_low_ms,bias_high_ms,room_ms,tolerance_over_speed_ms\n",
                );
                for x in boundaries(&self.catches) {
                    let _ = writeln!(
                        b,
                        "{},{},{},{},{},{},{},{}",
                        x.q,
                        x.speed,
                        x.lag_sd,
                        x.rate_at_zero,
                        x.low,
                        x.high,
                        x.room(),
                        self.tolerance / (x.speed / 1000.0)
                    );
                }
                files.push(("margin.csv".to_string(), b.into_bytes()));
            }
        }
        files
    }

    fn render(&self, scenario: &Scenario, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let mut out = armyant_plot::timeline(&timeline_plot(self, scenario), dir, "timeline")?;
        out.extend(armyant_plot::learning_curve(&lags_plot(self), dir, "lags")?);
        out.extend(armyant_plot::learning_curve(
            &motion_lag_plot(&self.motion_lags),
            dir,
            "motion_lag",
        )?);
        let groups: Vec<Cell<'_>> = cells(&self.catches);
        if self.experiment == Experiment::Catch {
            let mut qs: Vec<f64> = self.catches.iter().map(|r| r.q).collect();
            qs.dedup();
            let tolerance = 0.5 * scenario_bowl_gap(scenario);
            let mut series: Vec<Series> = Vec::new();
            let mut rates = Vec::new();
            for &q in &qs {
                let pts: Vec<(f64, f64, f64)> = groups
                    .iter()
                    .filter(|(k, _)| k.2 == q)
                    .map(|(k, rows)| {
                        let errs: Vec<f64> = rows
                            .iter()
                            .map(|r| r.outcome.error_x.hypot(r.outcome.error_y))
                            .filter(|e| e.is_finite())
                            .collect();
                        let m = mean(errs.iter().copied());
                        let sd = (mean(errs.iter().map(|e| (e - m).powi(2)))).sqrt();
                        (k.3, m, sd)
                    })
                    .collect();
                let all: Vec<&CatchRow> = self.catches.iter().filter(|r| r.q == q).collect();
                rates.push(format!("q{} {:.0}%", num(q), 100.0 * rate(&all)));
                series.push(Series {
                    name: format!("q = {} ms, mean ± sd", num(q)),
                    x: pts.iter().map(|p| p.0).collect(),
                    mean: pts.iter().map(|p| p.1).collect(),
                    sd: Some(pts.iter().map(|p| p.2).collect()),
                });
            }
            let speeds: Vec<f64> = series.first().map(|s| s.x.clone()).unwrap_or_default();
            series.push(Series {
                name: format!("catch tolerance ({} mm)", num(tolerance)),
                mean: vec![tolerance; speeds.len()],
                x: speeds,
                sd: None,
            });
            let fig = LearningCurve {
                title: format!(
                    "Catch error, {} runs per cell; caught {}",
                    scenario.seeds,
                    rates.join(", ")
                ),
                x_label: "conveyor speed (mm/s)".into(),
                y_label: "bowl − object distance (mm)".into(),
                series,
            };
            out.extend(armyant_plot::learning_curve(&fig, dir, "catch_rate")?);
        }
        if self.experiment == Experiment::CatchMargin {
            out.extend(margin_plots(self, scenario, dir)?);
        }
        if self.experiment == Experiment::CatchSweep {
            let mut axes: Vec<String> = groups.iter().map(|(k, _)| k.0.clone()).collect();
            axes.dedup();
            for axis in axes {
                let pts: Vec<(f64, f64, f64)> = groups
                    .iter()
                    .filter(|(k, _)| k.0 == axis)
                    .map(|(k, rows)| {
                        let err = mean(
                            rows.iter()
                                .map(|r| r.outcome.error_x.hypot(r.outcome.error_y))
                                .filter(|e| e.is_finite()),
                        );
                        (k.1, rate(rows), err)
                    })
                    .collect();
                let tolerance = 0.5 * (scenario_bowl_gap(scenario));
                let fig = LearningCurve {
                    title: format!(
                        "Where catching breaks: {} ({} runs per point)",
                        axis_label(&axis),
                        scenario.seeds
                    ),
                    x_label: axis_label(&axis).to_string(),
                    y_label: "catch rate; mean error / tolerance".into(),
                    series: vec![
                        Series {
                            name: "catch rate".into(),
                            x: pts.iter().map(|p| p.0).collect(),
                            mean: pts.iter().map(|p| p.1).collect(),
                            sd: None,
                        },
                        Series {
                            name: "mean error / tolerance".into(),
                            x: pts.iter().map(|p| p.0).collect(),
                            mean: pts.iter().map(|p| p.2 / tolerance).collect(),
                            sd: None,
                        },
                    ],
                };
                out.extend(armyant_plot::learning_curve(
                    &fig,
                    dir,
                    &format!("sweep_{axis}"),
                )?);
            }
        }
        Ok(out)
    }
}

/// Lag and waits per image: the warm-up, then the repeating cycle.
fn lags_plot(r: &TrackingRecord) -> LearningCurve {
    let x: Vec<f64> = (0..r.timeline.images.len()).map(|i| i as f64).collect();
    let series = |name: &str, f: &dyn Fn(&armyant_tracking::ImageTiming) -> f64| Series {
        name: name.into(),
        x: x.clone(),
        mean: r.timeline.images.iter().map(f).collect(),
        sd: None,
    };
    LearningCurve {
        title: "Lag and buffer waits per image".into(),
        x_label: "image".into(),
        y_label: "ms".into(),
        series: vec![
            series("lag λ (reality → estimate)", &|i| i.lag()),
            series("main-memory wait", &|i| i.wait_main()),
            series("frame-grabber wait", &|i| i.wait_grabber()),
        ],
    }
}

/// The motion-lag distribution as a 1 ms histogram.
fn motion_lag_plot(lags: &[f64]) -> LearningCurve {
    let lo = lags.iter().copied().fold(f64::INFINITY, f64::min).floor();
    let hi = lags
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil();
    let bins = if hi >= lo {
        ((hi - lo) as usize).max(1)
    } else {
        0
    };
    let mut counts = vec![0.0; bins];
    for &l in lags {
        counts[((l - lo).floor() as usize).min(bins - 1)] += 1.0;
    }
    LearningCurve {
        title: format!(
            "Motion lag a·c + f of one tracking period ({} draws)",
            lags.len()
        ),
        x_label: "motion lag (ms)".into(),
        y_label: "draws per 1 ms bin".into(),
        series: vec![Series {
            name: String::new(),
            x: (0..bins).map(|i| lo + i as f64 + 0.5).collect(),
            mean: counts,
            sd: None,
        }],
    }
}

/// `catch-margin` figures: per q, the failure boundary against speed (one
/// pair of lines per lag variation, beside ± tolerance / speed, the bias at
/// which a perfect tracker would miss), and the catch rate against bias.
fn margin_plots(
    r: &TrackingRecord,
    scenario: &Scenario,
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let mut out = Vec::new();
    let bs = boundaries(&r.catches);
    let mut qs: Vec<f64> = bs.iter().map(|b| b.q).collect();
    qs.dedup();
    let mut sds: Vec<f64> = bs.iter().map(|b| b.lag_sd).collect();
    sds.sort_by(f64::total_cmp);
    sds.dedup();
    let fin = |x: f64| if x.is_finite() { x } else { f64::NAN };
    for &q in &qs {
        let mut series = Vec::new();
        for &sd in &sds {
            let cell: Vec<&Boundary> = bs.iter().filter(|b| b.q == q && b.lag_sd == sd).collect();
            let x: Vec<f64> = cell.iter().map(|b| b.speed).collect();
            series.push(Series {
                name: format!("lag sd {} ms: upper", num(sd)),
                x: x.clone(),
                mean: cell.iter().map(|b| fin(b.high)).collect(),
                sd: None,
            });
            series.push(Series {
                name: format!("lag sd {} ms: lower", num(sd)),
                x,
                mean: cell.iter().map(|b| fin(b.low)).collect(),
                sd: None,
            });
        }
        let speeds: Vec<f64> = bs
            .iter()
            .filter(|b| b.q == q && b.lag_sd == sds[0])
            .map(|b| b.speed)
            .collect();
        for sign in [1.0, -1.0] {
            series.push(Series {
                name: format!("{}tolerance / speed", if sign > 0.0 { "+" } else { "−" }),
                x: speeds.clone(),
                mean: speeds
                    .iter()
                    .map(|v| sign * r.tolerance / (v / 1000.0))
                    .collect(),
                sd: None,
            });
        }
        let fig = LearningCurve {
            title: format!(
                "Lag bias at which catching falls below 90%, q = {} ms ({} runs per point)",
                num(q),
                scenario.seeds
            ),
            x_label: "conveyor speed (mm/s)".into(),
            y_label: "lag bias, true − assumed (ms)".into(),
            series,
        };
        out.extend(armyant_plot::learning_curve(
            &fig,
            dir,
            &format!("margin_q{}", num(q)),
        )?);
        for &sd in &sds {
            let group = format!("margin/sd{}", num(sd));
            let mut speeds: Vec<f64> = Vec::new();
            for c in r.catches.iter().filter(|c| c.q == q && c.group == group) {
                if !speeds.contains(&c.speed) {
                    speeds.push(c.speed);
                }
            }
            let series = speeds
                .iter()
                .map(|&v| {
                    let pts: Vec<(f64, f64)> = cells(&r.catches)
                        .iter()
                        .filter(|(k, _)| k.0 == group && k.2 == q && k.3 == v)
                        .map(|(k, rows)| (k.1, rate(rows)))
                        .collect();
                    Series {
                        name: format!("{} mm/s", num(v)),
                        x: pts.iter().map(|p| p.0).collect(),
                        mean: pts.iter().map(|p| p.1).collect(),
                        sd: None,
                    }
                })
                .collect();
            let fig = LearningCurve {
                title: format!(
                    "Catch rate against lag bias, q = {} ms, lag sd {} ms",
                    num(q),
                    num(sd)
                ),
                x_label: "lag bias, true − assumed (ms)".into(),
                y_label: "catch rate".into(),
                series,
            };
            out.extend(armyant_plot::learning_curve(
                &fig,
                dir,
                &format!("margin_rate_q{}_sd{}", num(q), num(sd)),
            )?);
        }
    }
    Ok(out)
}

fn axis_label(axis: &str) -> &str {
    match axis {
        "speed_mm_s" => "conveyor speed (mm/s)",
        "extra_lag_ms" => "unmodelled extra lag (ms)",
        "u_jitter_ms" => "processing jitter ± (ms)",
        "q_ms" => "tracking period q (ms)",
        "velocity_sd_mm_s" => "velocity noise sd (mm/s)",
        other => other,
    }
}

fn scenario_bowl_gap(scenario: &Scenario) -> f64 {
    match &scenario.family {
        armyant_scenario::Family::Tracking(t) => (t.bowl_mm - t.object_mm).max(1e-9),
        _ => 20.0,
    }
}

/// The seed's Figure 6 from the first images of the time line.
fn timeline_plot(r: &TrackingRecord, scenario: &Scenario) -> TimelinePlot {
    let images = &r.timeline.images;
    let window_end = images.get(9).map_or(450.0, |i| i.available + 10.0);
    let s = match &scenario.family {
        armyant_scenario::Family::Tracking(t) => t.timing.s,
        _ => 33.0,
    };
    // At most 10⁴ sensing bars: a frame period of 5e-324 ms (or a window
    // of 1e308 ms) asked for more bars than memory holds (found by
    // bench/boundary.sh); the figure shows the first images only.
    let frames = (window_end / s).ceil().min(1e4) as usize;
    let sensing = (0..frames)
        .map(|k| Bar {
            start: k as f64 * s,
            end: (k + 1) as f64 * s,
            label: format!("b{}", k % 2 + 1),
            colour: k % 2,
        })
        .collect();
    let bars = |f: &dyn Fn(&armyant_tracking::ImageTiming) -> (f64, f64, String)| -> Vec<Bar> {
        images
            .iter()
            .enumerate()
            .map(|(i, im)| {
                let (start, end, label) = f(im);
                Bar {
                    start,
                    end,
                    label,
                    colour: i % 3 + 2,
                }
            })
            .collect()
    };
    let lanes = vec![
        Lane {
            name: format!("sensing ({} ms)", num(s)),
            bars: sensing,
        },
        Lane {
            name: "frame-grabber wait".into(),
            bars: bars(&|im| (im.grabbed, im.transfer_start, label_ms(im.wait_grabber()))),
        },
        Lane {
            name: "PCI transfer → arrival".into(),
            bars: bars(&|im| {
                (
                    im.transfer_start,
                    im.transfer_end,
                    label_ms(im.transfer_end),
                )
            }),
        },
        Lane {
            name: "main-memory wait".into(),
            bars: bars(&|im| {
                (
                    im.transfer_end,
                    im.processing_start,
                    label_ms(im.wait_main()),
                )
            }),
        },
        Lane {
            name: "image processing".into(),
            bars: bars(&|im| {
                (
                    im.processing_start,
                    im.processing_end,
                    label_ms(im.processing_start),
                )
            }),
        },
        Lane {
            name: "display".into(),
            bars: bars(&|im| (im.processing_end, im.available, label_ms(im.available))),
        },
    ];
    let lag = r.steady.as_ref().map_or(f64::NAN, |s| s.lag);
    TimelinePlot {
        title: format!(
            "Information flow (seed 002 Fig. 6): steady-state lag λ = {} ms",
            num((lag * 10.0).round() / 10.0)
        ),
        x_label:
            "time (ms); numbers: waits (ms), arrival in main memory, processing start, display end"
                .into(),
        window: (0.0, window_end),
        lanes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::RunOptions;

    fn scenario(text: &str) -> (Scenario, TrackingConfig) {
        crate::family::test_support::scenario_of!(text, Tracking)
    }

    #[test]
    fn the_timeline_run_records_the_seeds_lag_and_waits() {
        let (s, t) = scenario(
            "[scenario]\nname = \"t\"\nseeds = 1\n[tracking]\nexperiment = \"timeline\"\n",
        );
        let r = run(&RunCtx::new(&s, &RunOptions::default(), &|_, _| {}), &t).unwrap();
        let m = r.summary();
        assert!((m["timing.lag_ms"] - 151.0).abs() < 1e-9);
        assert!((m["timing.wait_main_ms"] - 39.0).abs() < 1e-9);
        assert!((m["timing.wait_grabber_ms"] - 16.0).abs() < 1e-9);
        assert_eq!(m["timing.warmup_images"], 4.0);
    }

    #[test]
    fn the_margin_run_finds_a_boundary_on_both_sides_of_the_assumed_lag() {
        let (s, t) = scenario(
            "[scenario]\nname = \"t\"\nseeds = 4\n[tracking]\nexperiment = \"catch-margin\"\nq_ms = [40.0]\n[tracking.margin]\nlag_bias_ms = [-120.0, -20.0, 0.0, 20.0, 120.0]\nlag_sd_ms = [0.0]\nspeed_mm_s = [200.0]\n",
        );
        let r = run(&RunCtx::new(&s, &RunOptions::default(), &|_, _| {}), &t).unwrap();
        let b = boundaries(&r.catches);
        assert_eq!(b.len(), 1);
        let b = &b[0];
        assert_eq!(b.rate_at_zero, 1.0, "{b:?}");
        // 10 mm at 0.2 mm/ms is 50 ms: both boundaries lie inside ±120 ms.
        assert!(b.high > 20.0 && b.high < 120.0, "{b:?}");
        assert!(b.low < -20.0 && b.low > -120.0, "{b:?}");
        let m = r.summary();
        assert!((m["margin.room_ms"] - b.room()).abs() < 1e-12, "{m:?}");
    }
}
